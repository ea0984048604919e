# Five nonholonomic mobile manipulators carry a pentagonal plate through a
# 1.9 m corridor, a sharp left turn with a crossing dynamic obstacle and two
# 2.0 m doors, in a 10 m x 10 m workspace (the setting of the seed paper's
# simulation section; the exact map of the paper is not published, so this
# one is drawn to its description). Units: metres, radians, seconds.
name: paper_sim
workspace: [[0.0, 0.0], [10.0, 10.0]]     # [min corner, max corner]; its border is a wall

static_obstacles:                          # simple polygons, any orientation, concave allowed
  - [[0.0, 0.0], [5.5, 0.0], [5.5, 0.4], [0.0, 0.4]]                  # lower corridor wall
  - [[0.0, 2.3], [5.5, 2.3], [5.5, 2.9], [1.0, 2.9], [1.0, 5.6], [0.0, 5.6]]  # L-shaped upper wall (concave)
  - [[0.0, 5.6], [5.6, 5.6], [5.6, 6.1], [0.0, 6.1]]                  # divider, west of door 1 (overlaps the L)
  - [[7.6, 5.6], [10.0, 5.6], [10.0, 6.1], [7.6, 6.1]]                # divider, east of door 1
  - [[4.0, 6.1], [4.5, 6.1], [4.5, 7.4], [4.0, 7.4]]                  # wall south of door 2
  - [[4.0, 9.4], [4.5, 9.4], [4.5, 10.0], [4.0, 10.0]]                # wall north of door 2
  - [[9.8, 3.4], [9.8, 5.2], [8.6, 5.2], [8.6, 4.7], [9.3, 4.7], [9.3, 3.9], [8.6, 3.9], [8.6, 3.4]]  # U-shaped trap (concave)
  - [[7.9, 7.7], [8.9, 7.7], [8.9, 8.7], [7.9, 8.7]]                  # crate in the upper room

dynamic_obstacles:                         # ground truth; the planner sees only position and velocity at each replan
  - name: crossing
    radius: 0.2
    waypoints: [[0.0, 9.6, 2.6], [20.0, 9.6, 2.6], [40.0, 7.6, 2.6], [200.0, 7.6, 2.6]]   # [t, x, y], piecewise linear; comes at the turn, halts east of it
  - name: upper_room
    radius: 0.2
    waypoints: [[0.0, 5.2, 9.7], [60.0, 5.2, 9.7], [80.0, 5.2, 7.0], [200.0, 5.2, 7.0]]

object:
  footprint: [[0.25, 0.0], [0.0773, 0.2378], [-0.2023, 0.1469], [-0.2023, -0.1469], [0.0773, -0.2378]]  # regular pentagon, circumradius 0.25
  start: [1.2, 1.35, 0.20, 0.0]            # [x, y, z, yaw] of the object's centre of mass
  goal:  [2.2, 8.4, 0.20, 0.0]

robot:                                     # every robot is of this type unless its entry overrides a field
  base:
    model: differential_drive              # or: holonomic
    length: 0.28                           # footprint rectangle centred on the base frame, x forward
    width: 0.22
  arm:
    mount: [0.08, 0.0, 0.12]               # arm base frame origin in the base frame (axes parallel)
    # Classic (distal) Denavit-Hartenberg, one row per joint: [d, a, alpha, theta_offset].
    # A working 5-joint reading of the seed's Table 1 link lengths (0.070, 0.100, 0.125, 0.120):
    # base yaw, shoulder/elbow/wrist pitch, wrist roll; the end effector is the last frame's origin
    # and its approach direction is the last frame's z axis (horizontal, forward, at q = 0).
    dh:
      - [0.070, 0.000, 1.5707963267948966, 0.0]
      - [0.000, 0.100, 0.0, 0.0]
      - [0.000, 0.125, 0.0, 0.0]
      - [0.000, 0.000, 1.5707963267948966, 1.5707963267948966]
      - [0.120, 0.000, 0.0, 0.0]
    joint_limits: [[-2.6, 2.6], [-1.4, 1.4], [-2.2, 2.2], [-2.0, 2.0], [-2.6, 2.6]]
  limits:
    v: [-0.3, 0.3]                         # base linear velocity, m/s (same forward and reverse)
    omega: [-0.8, 0.8]                     # base angular velocity, rad/s
    joint_velocity: [-0.6, 0.6]            # every arm joint, rad/s
  collision:                               # bounding circles in the ground plane (seed: r_base, r_arm)
    base_radius: 0.18
    arm_radius: 0.10

robots:                                    # grasp pose in the object frame: position, and yaw of the
  - grasp: {position: [0.25, 0.0, 0.0], yaw: 3.141592653589793}        # approach direction (pointing into the object)
  - grasp: {position: [0.0773, 0.2378, 0.0], yaw: -1.8849555921538759}
  - grasp: {position: [-0.2023, 0.1469, 0.0], yaw: -0.6283185307179586}
  - grasp: {position: [-0.2023, -0.1469, 0.0], yaw: 0.6283185307179586}
  - grasp: {position: [0.0773, -0.2378, 0.0], yaw: 1.8849555921538759}

planner:                                   # the seed's values
  v_op: 0.15                               # operational velocity of the formation, m/s
  horizon: 9.0                             # T_h, s
  execute: 3.0                             # T_e, s
  dt: 0.25                                 # T_c, s
  d_safe: 0.05                             # static safety distance, m
  d_safe_dyn: 0.10                         # dynamic safety distance, m
  goal_tolerance: 0.05                     # object position error that counts as arrived, m
  max_time: 300.0                          # simulated seconds before the run counts as failed
  # Ipopt, not the default interior_point: with ours the formation stands
  # still at (5.77, 1.65) from t = 50 s (the shifted standing plan is a local
  # optimum it does not leave), or without shifted multipliers a warm solve
  # fails at the corridor mouth (t = 54 s or 63 s) and every plan from rest
  # after it fails too. Ipopt reaches the goal (bench/README.md).
  solver: ipopt
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]   # per robot: v, omega, then each joint velocity
    tracking: [0.01, 0.01]
    terminal: 1.0e5

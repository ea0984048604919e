# Test fixture: compare.yaml's robots on a 1.5 m hop with a short horizon
# (T_h 3 s), so a closed-loop run takes seconds even under sanitizers.
# The seed paper's motion-planner comparison setting: two mobile
# manipulators, one dynamic obstacle, a simple room, run once with
# differential-drive bases and once with holonomic ones (same robots
# otherwise) to compare per-horizon solve time and control effort.
name: short_hop
workspace: [[0.0, 0.0], [4.0, 3.0]]

static_obstacles:
  - [[2.0, 0.0], [2.4, 0.0], [2.4, 0.7], [2.0, 0.7]]

dynamic_obstacles:
  - name: walker
    radius: 0.15
    waypoints: [[0.0, 3.5, 2.6], [4.0, 3.5, 2.6], [14.0, 3.5, 0.4], [40.0, 3.5, 0.4]]

object:
  footprint: [[-0.35, -0.08], [0.35, -0.08], [0.35, 0.08], [-0.35, 0.08]]
  start: [0.9, 1.5, 0.20, 0.0]
  goal:  [2.4, 1.7, 0.20, 0.0]

robot:
  base: {model: differential_drive, length: 0.28, width: 0.22}
  arm:
    mount: [0.08, 0.0, 0.12]
    dh:
      - [0.070, 0.000, 1.5707963267948966, 0.0]
      - [0.000, 0.100, 0.0, 0.0]
      - [0.000, 0.125, 0.0, 0.0]
      - [0.000, 0.000, 1.5707963267948966, 1.5707963267948966]
      - [0.120, 0.000, 0.0, 0.0]
    joint_limits: [[-2.6, 2.6], [-1.4, 1.4], [-2.2, 2.2], [-2.0, 2.0], [-2.6, 2.6]]
  limits: {v: [-0.3, 0.3], omega: [-0.8, 0.8], joint_velocity: [-0.6, 0.6]}
  collision: {base_radius: 0.18, arm_radius: 0.10}

robots:
  - grasp: {position: [0.35, 0.0, 0.0], yaw: 3.141592653589793}
  - grasp: {position: [-0.35, 0.0, 0.0], yaw: 0.0}

planner:
  v_op: 0.2
  horizon: 3.0
  execute: 1.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 40.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

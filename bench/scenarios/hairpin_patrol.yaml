# Drawn at stop 29's review, never tuned to: a hairpin round the east end of
# a divider (gap 2.5 m; the team needs 2 r_f = 1.59 m), a crate parked in
# the turn's outer corner, and a mover patrolling the upper lane at 0.2 m/s
# across the way to the goal. First run (2cf2939, real time): reached at
# 115.75 s, verified, no standing, 9 elastic horizons, solve mean 0.092 s,
# max 1.38 s, closest to a mover 0.13 m beyond d_safe_dyn.
name: hairpin_patrol
workspace: [[0.0, 0.0], [10.0, 6.0]]

static_obstacles:
  - [[0.0, 2.8], [7.5, 2.8], [7.5, 3.2], [0.0, 3.2]]

dynamic_obstacles:
  - name: crate
    radius: 0.3
    waypoints: [[0.0, 9.4, 4.4], [300.0, 9.4, 4.4]]
  - name: patrol
    radius: 0.25
    waypoints: [[0.0, 3.0, 4.6], [15.0, 6.0, 4.6], [30.0, 3.0, 4.6], [45.0, 6.0, 4.6], [60.0, 3.0, 4.6], [75.0, 6.0, 4.6], [90.0, 3.0, 4.6], [105.0, 6.0, 4.6], [120.0, 3.0, 4.6], [300.0, 3.0, 4.6]]

object:
  footprint: [[-0.35, -0.08], [0.35, -0.08], [0.35, 0.08], [-0.35, 0.08]]
  start: [1.5, 1.4, 0.20, 0.0]
  goal:  [1.5, 4.6, 0.20, 3.141592653589793]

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
  v_op: 0.15
  horizon: 9.0
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 250.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

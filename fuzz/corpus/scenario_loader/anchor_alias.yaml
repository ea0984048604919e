# The seed paper's motion-planner comparison setting: two mobile
# manipulators, one dynamic obstacle, a simple room, run once with
# differential-drive bases and once with holonomic ones (same robots
# otherwise) to compare per-horizon solve time and control effort.
name: compare
workspace: [[0.0, 0.0], [7.0, 5.0]]

static_obstacles:
  - [[3.0, 0.0], [3.6, 0.0], [3.6, 1.6], [3.0, 1.6]]

dynamic_obstacles:
  - name: walker
    radius: 0.25
    waypoints: [[0.0, 4.5, 4.6], [10.0, 4.5, 4.6], [40.0, 4.5, 0.5], [80.0, 4.5, 0.5]]

object:
  footprint: [[-0.35, -0.08], [0.35, -0.08], [0.35, 0.08], [-0.35, 0.08]]
  start: [1.0, 2.5, 0.20, 0.0]
  goal:  [6.0, 2.5, 0.20, 0.0]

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
  v_op: &x 0.15
  d_safe_x: *x
  horizon: 9.0
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 120.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

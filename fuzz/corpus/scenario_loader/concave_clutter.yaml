# Two holonomic mobile manipulators carry a square tray through clutter of
# concave obstacles (L, U and star shapes), some overlapping each other.
name: concave_clutter
workspace: [[0.0, 0.0], [10.0, 8.0]]
static_obstacles:
  - [[2.0, 1.0], [3.2, 1.0], [3.2, 1.4], [2.4, 1.4], [2.4, 2.6], [2.0, 2.6]]
  - [[2.2, 5.0], [3.6, 5.0], [3.6, 6.6], [3.2, 6.6], [3.2, 5.4], [2.6, 5.4], [2.6, 6.6], [2.2, 6.6]]
  - [[5.0, 3.1], [5.3, 3.7], [5.9, 3.8], [5.4, 4.2], [5.6, 4.8], [5.0, 4.4], [4.4, 4.8], [4.6, 4.2], [4.1, 3.8], [4.7, 3.7]]
  - [[5.6, 4.3], [6.6, 4.3], [6.6, 5.0], [5.6, 5.0]]
  - [[7.0, 1.2], [8.4, 1.2], [8.4, 2.8], [8.0, 2.8], [8.0, 1.6], [7.0, 1.6]]
  - [[7.2, 5.8], [8.8, 5.8], [8.8, 6.2], [7.2, 6.2]]
dynamic_obstacles:
  - name: cart
    radius: 0.3
    waypoints: [[0.0, 9.0, 7.0], [50.0, 1.0, 7.0], [300.0, 1.0, 7.0]]
object:
  footprint: [[0.3, 0.0], [0.0, 0.3], [-0.3, 0.0], [0.0, -0.3]]
  start: [1.0, 4.0, 0.20, 0.0]
  goal: [9.0, 4.0, 0.20, 0.0]
robot:
  base: {model: holonomic, length: 0.28, width: 0.22}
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
  - grasp: {position: [0.3, 0.0, 0.0], yaw: 3.141592653589793}
  - grasp: {position: [-0.3, 0.0, 0.0], yaw: 0.0}
planner:
  v_op: 0.15
  horizon: 9.0
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 400.0
  weights:
    control: [0.05, 0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

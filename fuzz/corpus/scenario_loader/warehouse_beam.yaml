# A 2 m beam carried by four robots (two at its ends, two at its sides)
# along the main aisle between shelf rows and turns it a quarter turn at the
# far end: a long object whose formation circle (r_f ~1.4 m) only just fits.
name: warehouse_beam
workspace: [[0.0, 0.0], [17.0, 10.0]]
static_obstacles:
  - [[2.0, 0.0], [3.0, 0.0], [3.0, 3.0], [2.0, 3.0]]
  - [[6.0, 0.0], [7.0, 0.0], [7.0, 3.0], [6.0, 3.0]]
  - [[10.0, 0.0], [11.0, 0.0], [11.0, 3.0], [10.0, 3.0]]
  - [[2.0, 7.0], [3.0, 7.0], [3.0, 10.0], [2.0, 10.0]]
  - [[6.0, 7.0], [7.0, 7.0], [7.0, 10.0], [6.0, 10.0]]
  - [[10.0, 7.0], [11.0, 7.0], [11.0, 10.0], [10.0, 10.0]]
  - [[14.2, 1.5], [15.6, 1.5], [15.6, 8.5], [14.2, 8.5], [14.2, 7.5], [14.7, 7.5], [14.7, 2.5], [14.2, 2.5]]
dynamic_obstacles:
  - name: forklift
    radius: 0.4
    waypoints: [[0.0, 8.5, 9.5], [20.0, 8.5, 9.5], [50.0, 8.5, 0.5], [400.0, 8.5, 0.5]]
object:
  footprint: [[-1.0, -0.1], [1.0, -0.1], [1.0, 0.1], [-1.0, 0.1]]
  start: [1.6, 5.0, 0.20, 0.0]
  goal: [12.4, 5.2, 0.20, 1.5707963267948966]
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
  - grasp: {position: [1.0, 0.0, 0.0], yaw: 3.141592653589793}
  - grasp: {position: [-1.0, 0.0, 0.0], yaw: 0.000000000000000}
  - grasp: {position: [0.4, 0.1, 0.0], yaw: -1.570796326794897}
  - grasp: {position: [-0.4, -0.1, 0.0], yaw: 1.570796326794897}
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
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

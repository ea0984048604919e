# The paper's five-robot pentagon team on holonomic bases around the free
# end of a wall, with the east wall close enough that the turn's free
# space is about twice the formation's width.
name: hairpin_five
workspace:
- [0.0, 0.0]
- [11.0, 9.0]
static_obstacles:
- - [0.0, 4.3]
  - [7.0, 4.3]
  - [7.0, 4.8]
  - [0.0, 4.8]
- - [10.2, 0.0]
  - [11.0, 0.0]
  - [11.0, 9.0]
  - [10.2, 9.0]
dynamic_obstacles: []
object:
  footprint:
  - [0.25, 0.0]
  - [0.0773, 0.2378]
  - [-0.2023, 0.1469]
  - [-0.2023, -0.1469]
  - [0.0773, -0.2378]
  start: [1.5, 2.2, 0.2, 0.0]
  goal: [1.5, 6.9, 0.2, 0.0]
robot:
  base: {model: holonomic, length: 0.28, width: 0.22}
  arm:
    mount: [0.08, 0.0, 0.12]
    dh:
    - [0.07, 0.0, 1.5707963267948966, 0.0]
    - [0.0, 0.1, 0.0, 0.0]
    - [0.0, 0.125, 0.0, 0.0]
    - [0.0, 0.0, 1.5707963267948966, 1.5707963267948966]
    - [0.12, 0.0, 0.0, 0.0]
    joint_limits:
    - [-2.6, 2.6]
    - [-1.4, 1.4]
    - [-2.2, 2.2]
    - [-2.0, 2.0]
    - [-2.6, 2.6]
  limits:
    v: [-0.3, 0.3]
    omega: [-0.8, 0.8]
    joint_velocity: [-0.6, 0.6]
  collision: {base_radius: 0.18, arm_radius: 0.1}
robots:
- grasp:
    position: [0.25, 0.0, 0.0]
    yaw: 3.141592653589793
- grasp:
    position: [0.0773, 0.2378, 0.0]
    yaw: -1.8849555921538759
- grasp:
    position: [-0.2023, 0.1469, 0.0]
    yaw: -0.6283185307179586
- grasp:
    position: [-0.2023, -0.1469, 0.0]
    yaw: 0.6283185307179586
- grasp:
    position: [0.0773, -0.2378, 0.0]
    yaw: 1.8849555921538759
planner:
  v_op: 0.15
  horizon: 9.0
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.1
  goal_tolerance: 0.05
  max_time: 400.0
  weights:
    control: [0.05, 0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

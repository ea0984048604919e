# A corridor whose mouth opens into a room where the route turns back
# north-west at once, and a cart that drives in and parks just beside the
# mouth, on the route's turn: four holonomic robots carry a square plate
# out of the corridor, past the parked cart and up to the north-west.
name: corridor_mouth_parked
workspace:
- [0.0, 0.0]
- [12.0, 10.0]
static_obstacles:
- - [0.0, 0.0]
  - [6.0, 0.0]
  - [6.0, 0.4]
  - [0.0, 0.4]
- - [0.0, 3.0]
  - [6.0, 3.0]
  - [6.0, 3.5]
  - [0.0, 3.5]
- - [8.5, 6.0]
  - [12.0, 6.0]
  - [12.0, 6.4]
  - [8.5, 6.4]
dynamic_obstacles:
- name: cart
  radius: 0.3
  waypoints:
  - [0.0, 11.5, 3.8]
  - [10.0, 11.5, 3.8]
  - [35.0, 6.6, 3.8]
  - [500.0, 6.6, 3.8]
object:
  footprint:
  - [0.3, 0.3]
  - [-0.3, 0.3]
  - [-0.3, -0.3]
  - [0.3, -0.3]
  start: [1.5, 1.7, 0.2, 0.0]
  goal: [4.0, 7.5, 0.2, 0.0]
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
    position: [0.3, 0.0, 0.0]
    yaw: 3.141592653589793
- grasp:
    position: [0.0, 0.3, 0.0]
    yaw: -1.5707963267948966
- grasp:
    position: [-0.3, 0.0, 0.0]
    yaw: 0.0
- grasp:
    position: [0.0, -0.3, 0.0]
    yaw: 1.5707963267948966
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

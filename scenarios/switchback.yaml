# Two hairpins in a row (two walls with free ends on alternate sides):
# three differential-drive robots carry a triangular plate east along the
# bottom lane, round the first wall's east end, west through the middle
# lane, round the second wall's west end and into the top lane to the goal.
# A walker comes down the middle lane from the east and stops in it.
name: switchback
workspace:
- [0.0, 0.0]
- [10.0, 10.0]
static_obstacles:
- - [0.0, 3.0]
  - [7.2, 3.0]
  - [7.2, 3.4]
  - [0.0, 3.4]
- - [2.8, 6.4]
  - [10.0, 6.4]
  - [10.0, 6.8]
  - [2.8, 6.8]
dynamic_obstacles:
- name: crosser
  radius: 0.2
  waypoints:
  - [0.0, 9.5, 4.9]
  - [40.0, 9.5, 4.9]
  - [70.0, 5.0, 4.9]
  - [400.0, 5.0, 4.9]
object:
  footprint:
  - [0.3, 0.0]
  - [-0.15, 0.2598]
  - [-0.15, -0.2598]
  start: [1.4, 1.5, 0.2, 0.0]
  goal: [1.4, 8.5, 0.2, 0.0]
robot:
  base: {model: differential_drive, length: 0.28, width: 0.22}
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
    yaw: -3.141592653589793
- grasp:
    position: [-0.15, 0.2598, 0.0]
    yaw: -1.047197551196598
- grasp:
    position: [-0.15, -0.2598, 0.0]
    yaw: 1.047197551196597
planner:
  v_op: 0.15
  horizon: 9.0
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.1
  goal_tolerance: 0.05
  max_time: 500.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

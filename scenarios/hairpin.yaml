# A 180-degree turn around the free end of a wall (a hairpin): two
# differential-drive robots carry a 0.7 m bar east along the wall, round its
# end and back west. The route's regions at the turn are thin wedges that
# hold the formation only once it has turned the bar along the way: with a
# position-only reference the team stood pressed against the wedge 6.5 m
# short of the goal, every solve "solved" (issue 12).
name: hairpin
workspace:
- [0.0, 0.0]
- [10.0, 7.0]
static_obstacles:
- - [0.0, 3.3]
  - [7.0, 3.3]
  - [7.0, 3.7]
  - [0.0, 3.7]
dynamic_obstacles: []
object:
  footprint:
  - [-0.35, -0.08]
  - [0.35, -0.08]
  - [0.35, 0.08]
  - [-0.35, 0.08]
  start: [1.5, 1.6, 0.2, 0.0]
  goal: [1.5, 5.4, 0.2, 3.141592653589793]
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
    position: [0.35, 0.0, 0.0]
    yaw: 3.141592653589793
- grasp:
    position: [-0.35, 0.0, 0.0]
    yaw: 0.0
planner:
  v_op: 0.15
  horizon: 9.0
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.1
  goal_tolerance: 0.05
  max_time: 300.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

# A maze of walls with concave corners (T and L junctions): three robots
# carry a triangular plate from the south-west to the north-east room.
name: maze
workspace: [[0.0, 0.0], [12.0, 12.0]]
static_obstacles:
  - [[0.0, 3.0], [8.0, 3.0], [8.0, 3.4], [0.0, 3.4]]
  - [[4.0, 6.0], [12.0, 6.0], [12.0, 6.4], [4.0, 6.4]]
  - [[0.0, 9.0], [8.0, 9.0], [8.0, 9.4], [0.0, 9.4]]
  - [[6.0, 3.4], [6.4, 3.4], [6.4, 4.2], [6.0, 4.2]]
  - [[2.0, 5.2], [3.6, 5.2], [3.6, 5.6], [2.4, 5.6], [2.4, 7.2], [2.0, 7.2]]
  - [[9.5, 9.4], [9.9, 9.4], [9.9, 12.0], [9.5, 12.0]]
  - [[10.0, 1.0], [11.0, 1.0], [11.0, 2.0], [10.5, 1.5], [10.0, 2.0]]
dynamic_obstacles:
  - name: walker
    radius: 0.25
    waypoints: [[0.0, 11.0, 4.5], [30.0, 11.0, 4.5], [60.0, 5.0, 4.5], [300.0, 5.0, 4.5]]
object:
  footprint: [[0.3000, 0.0000], [-0.1500, 0.2598], [-0.1500, -0.2598]]
  start: [1.5, 1.5, 0.20, 0.0]
  goal: [11.0, 10.8, 0.20, 0.0]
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
  - grasp: {position: [0.3000, 0.0000, 0.0], yaw: -3.141592653589793}
  - grasp: {position: [-0.1500, 0.2598, 0.0], yaw: -1.047197551196598}
  - grasp: {position: [-0.1500, -0.2598, 0.0], yaw: 1.047197551196597}
planner:
  v_op: 0.15
  horizon: 9.0
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 600.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

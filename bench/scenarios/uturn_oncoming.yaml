# Drawn at stop 31 and run once at its end, untuned: four holonomic robots
# carry a square tray along the lower lane, turn around the end of a long
# divider (a crate parked in that turn) and come back along the upper lane,
# where a walker comes at them head-on at 0.15 m/s and turns back at each
# end; the team re-plans every control period (T_e = dt). First run (6de66ae,
# real time, two runs at a time on the machine): reached at 118.5 s,
# verified, standing 0.25 s, solve mean 0.076 s, max 0.231 s (none over
# 0.25 s of 474), 48 elastic periods, 21 backups, 1 failed period.
name: uturn_oncoming
workspace: [[0.0, 0.0], [10.0, 8.0]]

static_obstacles:
  - [[0.0, 3.8], [7.0, 3.8], [7.0, 4.2], [0.0, 4.2]]
  - [[4.0, 0.0], [4.6, 0.0], [4.6, 0.9], [4.0, 0.9]]

dynamic_obstacles:
  - name: crate
    radius: 0.25
    waypoints: [[0.0, 9.4, 4.0], [400.0, 9.4, 4.0]]
  - name: walker
    radius: 0.2
    waypoints: [[0.0, 1.0, 6.2], [50.0, 8.5, 6.2], [100.0, 1.0, 6.2], [150.0, 8.5, 6.2], [200.0, 1.0, 6.2], [250.0, 8.5, 6.2], [400.0, 8.5, 6.2]]

object:
  footprint: [[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]]
  start: [1.5, 2.0, 0.20, 0.0]
  goal:  [1.5, 6.0, 0.20, 0.0]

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
  - grasp: {position: [0.0, 0.3, 0.0], yaw: -1.5707963267948966}
  - grasp: {position: [-0.3, 0.0, 0.0], yaw: 0.0}
  - grasp: {position: [0.0, -0.3, 0.0], yaw: 1.5707963267948966}

planner:
  v_op: 0.15
  horizon: 9.0
  execute: 0.25
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 400.0
  weights:
    control: [0.05, 0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

# Drawn at stop 30's review and run once, untuned: an S-bend through two
# dividers (top gap 2.2 m over the first, bottom gap 2.2 m under the second),
# a crate parked in the corridor between them, a walker crossing that
# corridor at 0.2 m/s and a patrol in the last room at 0.15 m/s; the team
# re-plans every control period (T_e = dt). First run (5feb165, real time,
# alone on the machine): reached at 124.75 s, verified, standing 0.5 s, solve
# mean 0.035 s, max 0.245 s, 27 elastic periods, 6 backups, 2 failed periods.
name: zigzag_crossers
workspace: [[0.0, 0.0], [12.0, 7.0]]

static_obstacles:
  - [[3.0, 0.0], [3.4, 0.0], [3.4, 4.8], [3.0, 4.8]]
  - [[7.0, 2.2], [7.4, 2.2], [7.4, 7.0], [7.0, 7.0]]

dynamic_obstacles:
  - name: crate
    radius: 0.25
    waypoints: [[0.0, 5.0, 0.6], [400.0, 5.0, 0.6]]
  - name: walker
    radius: 0.2
    waypoints: [[0.0, 5.6, 6.5], [30.0, 5.6, 0.5], [60.0, 5.6, 6.5], [90.0, 5.6, 0.5], [120.0, 5.6, 6.5], [150.0, 5.6, 0.5], [180.0, 5.6, 6.5], [400.0, 5.6, 6.5]]
  - name: patrol
    radius: 0.2
    waypoints: [[0.0, 11.5, 3.6], [20.0, 8.5, 3.6], [40.0, 11.5, 3.6], [60.0, 8.5, 3.6], [80.0, 11.5, 3.6], [100.0, 8.5, 3.6], [120.0, 11.5, 3.6], [140.0, 8.5, 3.6], [160.0, 11.5, 3.6], [400.0, 11.5, 3.6]]

object:
  footprint: [[-0.35, -0.08], [0.35, -0.08], [0.35, 0.08], [-0.35, 0.08]]
  start: [1.5, 1.5, 0.20, 0.0]
  goal:  [10.5, 5.5, 0.20, 0.0]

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
  execute: 0.25
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 300.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

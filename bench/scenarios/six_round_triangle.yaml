# Drawn at stop 32, untuned: six differential-drive robots hold a small
# triangular plate at its three corners and the middles of its three sides,
# so that neighbours' bases stand closer than the wedges between them allow
# (their base margins are lowered and the base-to-base rows keep them apart).
# The team climbs to a 2.8 m door in a long wall, turns down past a cart
# parked just behind it, and crosses the lane of a walker that patrols up
# and down the room. First run (4bc7219, real time, alone on the machine):
# reached at 70.25 s, verified, standing 1.25 s, solve mean 0.450 s, max
# 1.79 s, 1 failed horizon; closest base centres 0.437 m (the rows ask
# 0.36 m). Stop 31's binary, run after it: reached at 80.0 s, verified. So
# this map does not show the gap the rows close; it keeps them exercised.
name: six_round_triangle
workspace: [[0.0, 0.0], [9.0, 6.0]]

static_obstacles:
  - [[3.0, 0.0], [3.4, 0.0], [3.4, 2.6], [3.0, 2.6]]
  - [[3.0, 5.4], [3.4, 5.4], [3.4, 6.0], [3.0, 6.0]]
  - [[5.2, 0.0], [6.2, 0.0], [6.2, 0.8], [5.2, 0.8]]

dynamic_obstacles:
  - name: cart
    radius: 0.3
    waypoints: [[0.0, 4.7, 2.3], [300.0, 4.7, 2.3]]
  - name: walker
    radius: 0.2
    waypoints: [[0.0, 6.6, 0.6], [25.0, 6.6, 5.4], [50.0, 6.6, 0.6], [75.0, 6.6, 5.4], [100.0, 6.6, 0.6], [125.0, 6.6, 5.4], [150.0, 6.6, 0.6], [175.0, 6.6, 5.4], [300.0, 6.6, 5.4]]

object:
  footprint: [[0.3714, 0.0], [-0.1857, 0.3216], [-0.1857, -0.3216]]
  start: [1.4, 1.4, 0.20, 0.0]
  goal:  [7.9, 1.6, 0.20, 0.0]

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
  collision: {base_radius: 0.18, arm_radius: 0.10}
  limits: {v: [-0.3, 0.3], omega: [-0.8, 0.8], joint_velocity: [-0.6, 0.6]}

robots:
  - grasp: {position: [0.3571, 0.0, 0.0], yaw: 3.141593}
  - grasp: {position: [0.0929, 0.1608, 0.0], yaw: -2.094395}
  - grasp: {position: [-0.1714, 0.3093, 0.0], yaw: -1.047198}
  - grasp: {position: [-0.1857, 0.0, 0.0], yaw: 0.0}
  - grasp: {position: [-0.1714, -0.3093, 0.0], yaw: 1.047198}
  - grasp: {position: [0.0929, -0.1608, 0.0], yaw: 2.094395}

planner:
  v_op: 0.15
  horizon: 6.0
  execute: 2.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 150.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

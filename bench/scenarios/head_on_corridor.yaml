# Drawn at stop 28, never tuned to: a corridor 1.9 m wide (the team needs
# 2 r_f = 1.59 m) between two rooms. When the team has entered it, a mover
# comes the other way along the corridor's middle at 0.22 m/s; it cannot pass
# the team, so the team must back out into the west room and stand aside
# until the mover has gone through, then cross. It did better: aligned with
# the corridor the two-robot formation is about 0.4 m wide; it moved to the
# north wall (y = 3.0), stepped back 0.5 m at t = 28-30 s and passed the mover
# along the wall; reached at 58.5 s, verified (bench/README.md "Stop 28").
name: head_on_corridor
workspace: [[0.0, 0.0], [10.0, 5.0]]

static_obstacles:
  - [[3.5, 0.0], [6.5, 0.0], [6.5, 1.55], [3.5, 1.55]]
  - [[3.5, 3.45], [6.5, 3.45], [6.5, 5.0], [3.5, 5.0]]

dynamic_obstacles:
  - name: oncoming
    radius: 0.25
    waypoints: [[0.0, 9.3, 4.5], [12.0, 9.3, 4.5], [20.0, 7.5, 2.5], [50.0, 1.0, 2.5], [60.0, 1.0, 4.5], [300.0, 1.0, 4.5]]

object:
  footprint: [[-0.35, -0.08], [0.35, -0.08], [0.35, 0.08], [-0.35, 0.08]]
  start: [1.0, 2.5, 0.20, 0.0]
  goal:  [8.8, 2.5, 0.20, 0.0]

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
  execute: 3.0
  dt: 0.25
  d_safe: 0.05
  d_safe_dyn: 0.10
  goal_tolerance: 0.05
  max_time: 200.0
  weights:
    control: [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5]
    tracking: [0.01, 0.01]
    terminal: 1.0e5

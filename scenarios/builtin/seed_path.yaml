name: seed_path
description: >-
  The slides' path example: the same polar controller and speed loops following
  Path2D(1.5, 2, 2, 0.01) over three waypoints, on Cart2D(1, 0.15, 0.8, 0.8).
  The slides start at (0, 0, 0) with waypoints (0.5, 0.2), (0.5, 0.4), (0.2, 0.2); here
  everything is shifted by (0.5, 0.5) m so the start lies well inside the walls.
dt: 0.001
duration: 25.0
seed: 0
arena:
  size: [2.0, 2.0]
defaults:
  mass: 1.0
  radius: 0.15
  linear_friction: 0.8
  angular_friction: 0.8
  grip: 0.8
  control:
    mode: trajectory
    linear_speed: {kp: 10.0, ki: 3.5, kd: 0.0, saturation: 5.0}
    angular_speed: {kp: 6.0, ki: 10.0, kd: 0.0, saturation: 4.0}
    polar: {kp_linear: 0.5, v_max: 2.0, kp_heading: 2.0, w_max: 2.0}
    motion: {v_max: 1.5, accel: 2.0, decel: 2.0, threshold: 0.01}
robots:
  - name: robot
    start: [0.5, 0.5, 0.0]
    path: [[1.0, 0.7], [1.0, 0.9], [0.7, 0.7]]
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

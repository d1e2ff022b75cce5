name: seed_speed_profile
description: >-
  The slides' speed-profile example: SpeedProfileGenerator2D(target, v_max 0.2, accel 0.5,
  decel 0.5) gives the speed target and SpeedProfileGenerator(0, 2, 4, 4), retargeted each
  step to the target heading, gives the turn-rate target; speed loops PIDSat(10, 3.5, 0, 5)
  and PIDSat(6, 10, 0, 4) on Cart2D(1, 0.15, 0.8, 0.8). The slides start at (0, 0, 0) with
  target (0.8, 0.5); here everything is shifted by (0.5, 0.5) m so the start lies well
  inside the walls.
dt: 0.001
duration: 10.0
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
    mode: speed_profile
    linear_speed: {kp: 10.0, ki: 3.5, kd: 0.0, saturation: 5.0}
    angular_speed: {kp: 6.0, ki: 10.0, kd: 0.0, saturation: 4.0}
    speed_profile: {v_max: 0.2, accel: 0.5, decel: 0.5, w_max: 2.0, w_accel: 4.0, w_decel: 4.0}
    motion: {threshold: 0.01}
robots:
  - name: robot
    start: [0.5, 0.5, 0.0]
    path: [[1.3, 1.0]]
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

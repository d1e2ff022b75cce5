name: seed_path_pursuit
description: >-
  The slides' path example (seed_path: the same robot, speed loops and three waypoints)
  followed by the shipped pure pursuit instead of the slides' virtual-robot follower: the
  robot chases a point 0.1 m ahead of its projection on the current segment, cruising at
  0.5 m/s and braking to 0.1 m/s at each waypoint. README compares the two.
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
    mode: custom
    controller: robotarena.control.examples:PurePursuit
    params: {lookahead: 0.1, v_max: 0.5, accel: 2.0, decel: 2.0, corner_speed: 0.1}
    linear_speed: {kp: 10.0, ki: 3.5, kd: 0.0, saturation: 5.0}
    angular_speed: {kp: 6.0, ki: 10.0, kd: 0.0, saturation: 4.0}
    motion: {v_max: 1.5, accel: 2.0, decel: 2.0, threshold: 0.01}
robots:
  - name: robot
    start: [0.5, 0.5, 0.0]
    path: [[1.0, 0.7], [1.0, 0.9], [0.7, 0.7]]
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

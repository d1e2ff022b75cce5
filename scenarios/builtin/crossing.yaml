name: crossing
description: >-
  Four robots cross the centre of a 4 x 4 m arena at the same time, one from each side.
  Each lane is offset 0.3 m from the centre line (to the robot's right), so the four pass
  around the centre like a roundabout, at least 0.4 m apart centre to centre, and all
  complete without deadlock.
dt: 0.001
duration: 10.0
seed: 0
arena:
  size: [4.0, 4.0]
defaults:
  mass: 1.0
  radius: 0.15
  linear_friction: 0.8
  angular_friction: 0.8
  grip: 0.8
  control:
    mode: trajectory
    polar: {kp_linear: 2.0, v_max: 2.0, kp_heading: 5.0, w_max: 2.0}  # stiffer than the slides' 0.5 / 2.0
    motion: {v_max: 1.0, accel: 1.0, decel: 1.0, threshold: 0.01}
robots:
  - name: west
    start: [0.5, 1.7, 0.0]
    path: [[3.5, 1.7]]
    color: "#e41a1c"
  - name: south
    start: [2.3, 0.5, 1.5707963267948966]
    path: [[2.3, 3.5]]
    color: "#377eb8"
  - name: east
    start: [3.5, 2.3, 3.141592653589793]
    path: [[0.5, 2.3]]
    color: "#4daf4a"
  - name: north
    start: [1.7, 3.5, -1.5707963267948966]
    path: [[1.7, 0.5]]
    color: "#984ea3"
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

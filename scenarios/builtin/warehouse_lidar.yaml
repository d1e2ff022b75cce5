name: warehouse_lidar
description: >-
  The warehouse, navigated by sensors alone. Six robots cross from one aisle end to another
  aisle's far end, round the 6 m shelves and past each other, with no global pose: each
  knows where it is from its odometry (dead reckoning that drifts) and what is in the way
  from a 72-ray lidar, and follows the free gap closest to its goal
  (robotarena.control.gap_follow:GapFollower). Frames show the lidar hits and the odometry
  pose.
dt: 0.001
control_dt: 0.01
duration: 60.0
seed: 0
arena:
  size: [10.0, 8.0]
  obstacles:
    - {type: box, center: [5.0, 2.0], size: [6.0, 0.6]}
    - {type: box, center: [5.0, 4.0], size: [6.0, 0.6]}
    - {type: box, center: [5.0, 6.0], size: [6.0, 0.6]}
defaults:
  control:
    mode: custom
    controller: "robotarena.control.gap_follow:GapFollower"
    params: {v_max: 0.8, lookahead: 1.0}
    motion: {threshold: 0.15}
    # at a 10 ms control period the slides' angular gains (tuned for 1 ms) overshoot the
    # robot's small moment of inertia: a gentler loop
    angular_speed: {kp: 0.8, ki: 1.0, kd: 0.0, saturation: 4.0}
    stall_timeout: 20.0
  sensors:
    lidar: {rays: 72, range: 4.0, noise_std: 0.005, rate: 25}
    odometry: {linear_noise: 0.005, angular_noise: 0.002}
robots:
  - {name: east1, start: [0.6, 3.0, 0.0], path: [[9.4, 5.0]], color: "#e41a1c"}
  - {name: east2, start: [0.6, 5.0, 0.0], path: [[9.4, 3.0]], color: "#377eb8"}
  - {name: east3, start: [0.6, 1.0, 0.0], path: [[9.4, 7.0]], color: "#4daf4a"}
  - {name: west1, start: [9.4, 1.0, 3.141592653589793], path: [[0.6, 7.0]], color: "#984ea3"}
  - {name: west2, start: [9.4, 5.0, 3.141592653589793], path: [[0.6, 1.0]], color: "#ff7f00"}
  - {name: west3, start: [9.4, 7.0, 3.141592653589793], path: [[0.6, 3.0]], color: "#a65628"}
record: {rate: 20, sensors: true}
render: {fps: 20, size: [1000, 800], paths: false, targets: false, lidar: true, odometry: true}

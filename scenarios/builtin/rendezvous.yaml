name: rendezvous
description: >-
  Eight free robots (task: {kind: free}: no path, no goal) start on a 2.5 m circle and meet:
  each drives toward the centroid of the robots it sees, its 4 nearest neighbours within
  6 m (robotarena.control.examples:Consensus). What success means is the scenario's: the
  rule robotarena.control.examples:gathered, called every control period, completes all
  of them once every robot is within 0.85 m (a diameter times sqrt(8)) of their centroid.
dt: 0.001
control_dt: 0.01
duration: 30.0
seed: 0
arena:
  size: [8.0, 8.0]
defaults:
  control:
    mode: custom
    controller: "robotarena.control.examples:Consensus"
    params: {gain: 0.8, v_max: 0.5, stop: 0.3}
    angular_speed: {kp: 0.8, ki: 1.0, kd: 0.0, saturation: 4.0}  # a 10 ms control period
  sensors:
    neighbours: {k: 4, range: 6.0}
  task: {kind: free, success: "robotarena.control.examples:gathered"}
robots:
  - group: meet
    count: 8
    layout: {type: circle, center: [4.0, 4.0], radius: 2.5, start_angle: 0.3}

name: swap_circle
description: >-
  Eight robots evenly on a circle of radius 1.5 m swap to the antipodal places around a
  central circular obstacle. Each first drives a quarter turn round the circle (via_angle
  90 degrees, a chord passing 1.06 m from the centre) and then on to its antipodal point,
  so the eight move like a roundabout and stay a regular octagon, clear of each other and
  of the obstacle.
dt: 0.001
duration: 15.0
seed: 0
arena:
  size: [4.0, 4.0]
  obstacles:
    - {type: circle, center: [2.0, 2.0], radius: 0.4}
defaults:
  control:
    polar: {kp_linear: 2.0, v_max: 2.0, kp_heading: 5.0, w_max: 2.0}  # stiffer than the slides' 0.5 / 2.0
    motion: {v_max: 1.0, accel: 1.0, decel: 1.0, threshold: 0.01}
robots:
  - group: swap
    count: 8
    layout: {type: circle, center: [2.0, 2.0], radius: 1.5}
    goals: {type: antipodal, via_angle: 1.5707963267948966}
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

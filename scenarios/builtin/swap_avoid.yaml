name: swap_avoid
description: >-
  Ten robots evenly on a circle of radius 1.6 m swap to the antipodal places straight
  through the empty centre, where the slides' controllers pile up. Each runs the shipped
  reactive avoidance (robotarena.control.examples.ReactiveAvoidance: a potential field
  with a keep-right vortex over its 8 nearest neighbours, and a barrier that caps how fast
  a gap may close): they turn the crowd at the centre into a roundabout and all arrive
  without touching.
dt: 0.001
duration: 30.0
seed: 0
arena:
  size: [4.4, 4.4]
defaults:
  control:
    mode: custom
    controller: robotarena.control.examples:ReactiveAvoidance
    params: {v_max: 0.8}
    motion: {v_max: 0.8, accel: 1.0, decel: 1.0, threshold: 0.01}
  sensors:
    neighbours: {range: 2.0, k: 8}
robots:
  - group: swap
    count: 10
    layout: {type: circle, center: [2.2, 2.2], radius: 1.6}
    goals: {type: antipodal}
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

name: swarm
description: >-
  A benchmark: a group of 1000 robots (radius 0.15 m) on a grid in a 10 x 56 m strip at the
  west side of a 60 x 60 m arena, each driving to its mirror image across the arena's
  vertical centre line (mirror goals, axis x). In the 10 s run they accelerate and cruise
  east in formation, at equal speeds, without touching; the goals lie 36 m or more away.
dt: 0.001
duration: 10.0
seed: 0
arena:
  size: [60.0, 60.0]
defaults:
  radius: 0.15
  control:
    polar: {kp_linear: 2.0, v_max: 2.0, kp_heading: 5.0, w_max: 2.0}  # stiffer than the slides' 0.5 / 2.0
robots:
  - group: swarm
    count: 1000
    layout: {type: grid, region: [[2.0, 2.0], [12.0, 58.0]]}
    goals: {type: mirror, axis: x}
record: {rate: 10}
render: {fps: 10, size: [1000, 1000], trail: 0.0}

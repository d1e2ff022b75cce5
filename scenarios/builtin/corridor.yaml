name: corridor
description: >-
  Two groups of four robots pass each other in a 4 m long, 0.9 m wide corridor between two
  box obstacles. Each group drives in single file in its own lane on its right-hand side
  (west group at y = 1.3 m eastbound, east group at y = 1.7 m westbound, 0.1 m clearance to
  each other and to the walls) and ends on the far side in the same order (offset goals).
dt: 0.001
duration: 15.0
seed: 0
arena:
  size: [8.0, 3.0]
  obstacles:
    - {type: box, center: [4.0, 0.55], size: [4.0, 1.0]}
    - {type: box, center: [4.0, 2.45], size: [4.0, 1.0]}
defaults:
  control:
    polar: {kp_linear: 2.0, v_max: 2.0, kp_heading: 5.0, w_max: 2.0}  # stiffer than the slides' 0.5 / 2.0
    motion: {v_max: 1.0, accel: 1.0, decel: 1.0, threshold: 0.01}
robots:
  - group: west
    count: 4
    layout: {type: grid, region: [[0.3, 1.2], [1.9, 1.4]]}
    goals: {type: offset, offset: [5.8, 0.0]}
    color: "#e41a1c"
  - group: east
    count: 4
    layout: {type: grid, region: [[6.1, 1.6], [7.7, 1.8]]}
    goals: {type: offset, offset: [-5.8, 0.0]}
    color: "#377eb8"
record: {rate: 100}
render: {fps: 30, size: [1200, 450]}

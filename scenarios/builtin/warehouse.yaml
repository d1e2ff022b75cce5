name: warehouse
description: >-
  A 10 x 8 m warehouse with three 6 m shelves. Twelve robots, four per shelf, each drive one
  counter-clockwise lap round their shelf through the aisles on both sides (waypoints at
  the corners) and back to where they started. Traffic is one-way: every aisle between two
  shelves has two lanes 0.5 m apart, eastbound for the shelf above and westbound for the
  shelf below, and the robots on one lap start spread round it so they do not catch up.
dt: 0.001
duration: 40.0
seed: 0
arena:
  size: [10.0, 8.0]
  obstacles:
    - {type: box, center: [5.0, 2.0], size: [6.0, 0.6]}
    - {type: box, center: [5.0, 4.0], size: [6.0, 0.6]}
    - {type: box, center: [5.0, 6.0], size: [6.0, 0.6]}
defaults:
  control:
    polar: {kp_linear: 2.0, v_max: 2.0, kp_heading: 5.0, w_max: 2.0}  # stiffer than the slides' 0.5 / 2.0
    motion: {v_max: 1.0, accel: 1.0, decel: 1.0, threshold: 0.01}
robots:
  # shelf 1 (y = 2 m): lanes y = 1.25 eastbound, y = 2.75 westbound
  - name: bot01
    start: [1.4, 1.25, 0.0]
    path: [[8.6, 1.25], [8.6, 2.75], [1.4, 2.75], [1.4, 1.25]]
    color: "#e41a1c"
  - name: bot02
    start: [5, 1.25, 0.0]
    path: [[8.6, 1.25], [8.6, 2.75], [1.4, 2.75], [1.4, 1.25], [5, 1.25]]
    color: "#e41a1c"
  - name: bot03
    start: [8.6, 2.75, 3.141592653589793]
    path: [[1.4, 2.75], [1.4, 1.25], [8.6, 1.25], [8.6, 2.75]]
    color: "#e41a1c"
  - name: bot04
    start: [5, 2.75, 3.141592653589793]
    path: [[1.4, 2.75], [1.4, 1.25], [8.6, 1.25], [8.6, 2.75], [5, 2.75]]
    color: "#e41a1c"
  # shelf 2 (y = 4 m): lanes y = 3.25 eastbound, y = 4.75 westbound
  - name: bot05
    start: [1.4, 3.25, 0.0]
    path: [[8.6, 3.25], [8.6, 4.75], [1.4, 4.75], [1.4, 3.25]]
    color: "#377eb8"
  - name: bot06
    start: [5, 3.25, 0.0]
    path: [[8.6, 3.25], [8.6, 4.75], [1.4, 4.75], [1.4, 3.25], [5, 3.25]]
    color: "#377eb8"
  - name: bot07
    start: [8.6, 4.75, 3.141592653589793]
    path: [[1.4, 4.75], [1.4, 3.25], [8.6, 3.25], [8.6, 4.75]]
    color: "#377eb8"
  - name: bot08
    start: [5, 4.75, 3.141592653589793]
    path: [[1.4, 4.75], [1.4, 3.25], [8.6, 3.25], [8.6, 4.75], [5, 4.75]]
    color: "#377eb8"
  # shelf 3 (y = 6 m): lanes y = 5.25 eastbound, y = 6.75 westbound
  - name: bot09
    start: [1.4, 5.25, 0.0]
    path: [[8.6, 5.25], [8.6, 6.75], [1.4, 6.75], [1.4, 5.25]]
    color: "#4daf4a"
  - name: bot10
    start: [5, 5.25, 0.0]
    path: [[8.6, 5.25], [8.6, 6.75], [1.4, 6.75], [1.4, 5.25], [5, 5.25]]
    color: "#4daf4a"
  - name: bot11
    start: [8.6, 6.75, 3.141592653589793]
    path: [[1.4, 6.75], [1.4, 5.25], [8.6, 5.25], [8.6, 6.75]]
    color: "#4daf4a"
  - name: bot12
    start: [5, 6.75, 3.141592653589793]
    path: [[1.4, 6.75], [1.4, 5.25], [8.6, 5.25], [8.6, 6.75], [5, 6.75]]
    color: "#4daf4a"
record: {rate: 100}
render: {fps: 30, size: [1000, 800]}

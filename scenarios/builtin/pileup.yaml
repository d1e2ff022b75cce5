name: pileup
description: >-
  Six robots evenly on a circle of radius 1.5 m all drive straight across
  through the centre of a 4 x 4 m arena, with no traffic rule: they meet in the
  middle (each aims 10 degrees past the antipodal point, and every other robot is twice
  as heavy), collide, push and slide past each other under the Coulomb grip (0.3), and
  all get through. A showcase for contacts, impulses and the contact timeline.
dt: 0.001
duration: 15.0
seed: 0
arena:
  size: [4.0, 4.0]
defaults:
  grip: 0.3
  control:
    polar: {kp_linear: 2.0, v_max: 2.0, kp_heading: 5.0, w_max: 2.0}  # stiffer than the slides' 0.5 / 2.0
    motion: {v_max: 1.0, accel: 1.0, decel: 1.0, threshold: 0.01}
robots:  # odd robots are twice as heavy; goals 10 degrees past antipodal
  - {name: p0, start: [3.5000, 2.0000, 3.1416], path: [[0.5228, 1.7395]], color: "#e41a1c"}
  - {name: p1, start: [2.7500, 3.2990, -2.0944], path: [[1.4870, 0.5905]], color: "#377eb8", mass: 2.0}
  - {name: p2, start: [1.2500, 3.2990, -1.0472], path: [[2.9642, 0.8509]], color: "#4daf4a"}
  - {name: p3, start: [0.5000, 2.0000, 0.0000], path: [[3.4772, 2.2605]], color: "#984ea3", mass: 2.0}
  - {name: p4, start: [1.2500, 0.7010, 1.0472], path: [[2.5130, 3.4095]], color: "#ff7f00"}
  - {name: p5, start: [2.7500, 0.7010, 2.0944], path: [[1.0358, 3.1491]], color: "#a65628", mass: 2.0}
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

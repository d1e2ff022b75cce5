name: orca_circle
description: >-
  Sixteen robots evenly on a circle of radius 3 m swap to the antipodal places through the
  centre, each running the shipped ORCA controller (robotarena.control.examples.ORCA:
  optimal reciprocal collision avoidance over its 10 nearest neighbours, time horizon 2 s,
  steering a point 0.1 m ahead of the robot inside a disc 0.15 m wider than the body).
  Straight at their goals they would lock into a ring round the centre, every velocity
  obstacle mirrored by another (RVO2 does the same); turning each preferred velocity
  0.8 rad clockwise makes the ring a roundabout: all arrive, and no two robots touch.
dt: 0.001
control_dt: 0.01
duration: 40.0
seed: 0
arena:
  size: [8.0, 8.0]
defaults:
  control:
    mode: custom
    controller: robotarena.control.examples:ORCA
    params: {max_speed: 0.6, time_horizon: 2.0, clearance: 0.05, neighbours: 10, keep_right: 0.8}
    stall_timeout: 30.0
    motion: {v_max: 0.6, accel: 1.0, decel: 1.0, threshold: 0.01}
  sensors:
    neighbours: {range: 2.0, k: 10}
robots:
  - group: swap
    count: 16
    layout: {type: circle, center: [4.0, 4.0], radius: 3.0}
    goals: {type: antipodal}
record: {rate: 100}
render: {fps: 30, size: [800, 800]}

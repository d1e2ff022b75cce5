name: maze
description: >-
  Three robots cross a 8 x 6 m arena split by two staggered walls. Each is given only its
  goal (task: {kind: goal}); at load time the planner makes the shortest path among the
  walls grown by the robot's radius plus a 0.1 m clearance, round the first wall's top and
  under the second, and the resolved scenario.yaml keeps it. Pure pursuit drives the planned
  paths; every robot completes within 5 cm of its goal without touching a wall.
dt: 0.001
duration: 40.0
seed: 0
arena:
  size: [8.0, 6.0]
  obstacles:
    - {type: box, center: [2.6, 2.0], size: [0.3, 4.0]}
    - {type: box, center: [5.4, 4.0], size: [0.3, 4.0]}
    - {type: circle, center: [4.0, 2.6], radius: 0.35}
defaults:
  control:
    mode: custom
    controller: "robotarena.control.examples:PurePursuit"
    params: {lookahead: 0.3}
  task: {kind: goal, plan: shortest, clearance: 0.1, tolerance: 0.05}
robots:
  - name: low
    start: [0.8, 1.0, 1.5707963267948966]
    task: {goal: [7.2, 5.0]}
  - name: mid
    start: [0.8, 2.5, 1.5707963267948966]
    task: {goal: [7.2, 3.5]}
  - name: high
    start: [0.8, 4.0, 1.5707963267948966]
    task: {goal: [7.2, 2.0]}

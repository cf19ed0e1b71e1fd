# Held-out room: a gym, machines at angles and rubber mats; a plyo box goes to the stretching corner.
name: gym
arena: {width: 20.0, height: 14.0}
floor:
  friction: 0.45
  zones:
    - {name: mat_a, polygon: [[2.0, 2.0], [8.0, 2.0], [8.0, 6.0], [2.0, 6.0]], friction: 0.9}
    - {name: mat_b, polygon: [[12.0, 8.0], [19.0, 8.0], [19.0, 13.0], [12.0, 13.0]], friction: 0.9}
agents:
  - {name: agent, position: [10.0, 1.2], angle: 1.57, radius: 0.48, mass: 80.0, max_force: 750.0, max_speed: 2.0}
boxes:
  - {name: plyo_box, position: [10.0, 3.0], size: [0.8, 0.8], mass: 20.0}
obstacles:
  - {name: treadmill_1, position: [4.0, 12.0], size: [2.0, 0.9], angle: 1.5708}
  - {name: treadmill_2, position: [6.0, 12.0], size: [2.0, 0.9], angle: 1.5708}
  - {name: rack, position: [13.0, 4.0], size: [2.2, 1.2], angle: 0.5}
  - {name: bench, position: [16.5, 3.0], size: [1.4, 0.5], angle: -0.4}
  - {name: rower, position: [9.5, 9.0], size: [2.2, 0.6], angle: 0.9}
  - {name: kettlebells, position: [19.5, 6.0], size: [0.6, 1.4]}
  - {name: column, position: [10.0, 6.5], size: [0.6, 0.6]}
goal:
  kind: box_pose
  box: plyo_box
  position: [17.0, 11.5]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.3}

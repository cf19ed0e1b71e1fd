# Held-out room: a small nursery, toys on the floor; a small, light agent moves the toy chest.
name: nursery
arena: {width: 10.0, height: 9.0}
floor:
  friction: 0.5
  zones:
    - {name: play_mat, polygon: [[3.0, 2.5], [7.0, 2.5], [7.0, 6.0], [3.0, 6.0]], friction: 0.9}
agents:
  - {name: agent, position: [1.0, 1.0], radius: 0.32, mass: 35.0, max_force: 400.0, max_speed: 1.2}
boxes:
  - {name: toy_chest, position: [2.2, 2.5], size: [0.8, 0.5], mass: 10.0}
obstacles:
  - {name: crib, position: [8.6, 7.6], size: [1.4, 2.0]}
  - {name: changing_table, position: [1.0, 8.5], size: [1.6, 0.8]}
  - {name: rocking_chair, position: [4.0, 7.8], size: [0.8, 0.8], angle: 0.5}
  - {name: toy_1, position: [5.0, 4.5], size: [0.3, 0.3], angle: 0.4}
  - {name: toy_2, position: [6.2, 3.3], size: [0.4, 0.3], angle: 1.0}
  - {name: toy_3, position: [3.8, 5.6], size: [0.35, 0.35]}
  - {name: shelf, position: [9.7, 3.0], size: [0.6, 2.0]}
goal:
  kind: box_pose
  box: toy_chest
  position: [8.2, 1.2]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.3}

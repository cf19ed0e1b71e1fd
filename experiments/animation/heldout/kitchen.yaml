# Held-out room (never used for training or tuning): a kitchen; the bin goes from the island to the back door.
name: kitchen
arena: {width: 12.0, height: 9.0}
floor: {friction: 0.35}          # tiles
agents:
  - {name: agent, position: [1.5, 4.5], radius: 0.4, mass: 60.0, max_force: 500.0, max_speed: 1.4}
boxes:
  - {name: bin, position: [4.0, 2.2], size: [0.6, 0.6], mass: 12.0}
obstacles:
  - {name: counter_south, position: [7.0, 0.35], size: [8.0, 0.7]}
  - {name: counter_east, position: [11.65, 4.5], size: [0.7, 5.0]}
  - {name: island, position: [6.5, 4.8], size: [2.6, 1.2]}
  - {name: fridge, position: [0.5, 8.4], size: [0.9, 0.9]}
  - {name: table, position: [3.2, 6.9], size: [1.6, 1.0]}
  - {name: stool, position: [6.5, 3.6], size: [0.4, 0.4]}
goal:
  kind: box_pose
  box: bin
  position: [9.8, 7.8]
  tolerance: {position: 0.5, angle: 0.26}

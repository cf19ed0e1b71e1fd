# Held-out room: a server room, two rows of racks and a cold aisle; the spare unit goes into the aisle.
name: server_room
arena: {width: 16.0, height: 10.0}
floor: {friction: 0.4}           # raised floor tiles
agents:
  - {name: agent, position: [1.2, 8.8], radius: 0.36, mass: 55.0, max_force: 450.0, max_speed: 1.3}
boxes:
  - {name: unit, position: [2.5, 7.0], size: [0.8, 0.6], mass: 25.0}
obstacles:
  - {name: racks_a, position: [9.0, 3.2], size: [10.0, 1.1]}
  - {name: racks_b, position: [9.0, 6.8], size: [10.0, 1.1]}
  - {name: cooling_unit, position: [15.5, 5.0], size: [1.0, 2.0]}
  - {name: ups, position: [1.0, 1.0], size: [1.4, 1.0]}
  - {name: desk, position: [5.0, 9.6], size: [1.6, 0.8]}
goal:
  kind: box_pose
  box: unit
  position: [9.0, 5.0]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

# Held-out room: a dining room, chairs round the long table; the serving trolley goes to the sideboard.
name: dining_room
arena: {width: 16.0, height: 12.0}
floor: {friction: 0.45}
agents:
  - {name: agent, position: [1.5, 10.5], radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: trolley, position: [3.0, 9.0], angle: -0.3, size: [0.9, 0.6], mass: 20.0}
obstacles:
  - {name: table, position: [8.0, 6.0], size: [3.2, 1.2]}
  - {name: chair_n1, position: [7.0, 7.1], size: [0.5, 0.5]}
  - {name: chair_n2, position: [9.0, 7.1], size: [0.5, 0.5]}
  - {name: chair_s1, position: [7.0, 4.9], size: [0.5, 0.5]}
  - {name: chair_s2, position: [9.0, 4.9], size: [0.5, 0.5]}
  - {name: chair_w, position: [5.9, 6.0], size: [0.5, 0.5]}
  - {name: chair_e, position: [10.1, 6.0], size: [0.5, 0.5]}
  - {name: sideboard, position: [13.0, 0.35], size: [3.0, 0.7]}
  - {name: cabinet, position: [15.6, 9.0], size: [0.8, 2.0]}
goal:
  kind: box_pose
  box: trolley
  position: [13.0, 1.4]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

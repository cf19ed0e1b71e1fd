# Held-out room: a conference room, a long table and chairs; the AV cart goes to the screen wall.
name: conference_room
arena: {width: 18.0, height: 12.0}
floor: {friction: 0.5}
agents:
  - {name: agent, position: [1.2, 1.2], radius: 0.42, mass: 65.0, max_force: 550.0, max_speed: 1.5}
boxes:
  - {name: av_cart, position: [2.5, 3.0], angle: 0.5, size: [0.8, 0.6], mass: 18.0}
obstacles:
  - {name: table, position: [9.0, 6.0], size: [6.0, 1.8]}
  - {name: chair_1, position: [7.0, 7.4], size: [0.55, 0.55]}
  - {name: chair_2, position: [9.0, 7.4], size: [0.55, 0.55]}
  - {name: chair_3, position: [11.0, 7.4], size: [0.55, 0.55]}
  - {name: chair_4, position: [7.0, 4.6], size: [0.55, 0.55]}
  - {name: chair_5, position: [9.0, 4.6], size: [0.55, 0.55]}
  - {name: chair_6, position: [11.0, 4.6], size: [0.55, 0.55]}
  - {name: credenza, position: [9.0, 11.6], size: [3.0, 0.8]}
  - {name: coat_stand, position: [0.6, 11.4], size: [0.5, 0.5]}
goal:
  kind: box_pose
  box: av_cart
  position: [16.5, 6.0]
  angle: 1.5708
  tolerance: {position: 0.5, angle: 0.3}

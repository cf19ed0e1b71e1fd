# Held-out room: an L-shaped hallway (a block fills the inner corner); the parcel goes round the corner.
name: hallway
arena: {width: 20.0, height: 14.0}
floor: {friction: 0.4}
agents:
  - {name: agent, position: [1.2, 1.5], radius: 0.42, mass: 65.0, max_force: 550.0, max_speed: 1.6}
boxes:
  - {name: parcel, position: [3.5, 2.0], size: [0.8, 0.8], mass: 10.0}
obstacles:
  - {name: block, position: [9.0, 8.75], size: [18.0, 10.5]}
  - {name: radiator, position: [12.0, 0.2], size: [1.5, 0.4]}
  - {name: shoe_rack, position: [19.7, 6.0], size: [0.6, 1.6]}
  - {name: umbrella_stand, position: [7.0, 3.1], size: [0.5, 0.5]}
goal:
  kind: box_pose
  box: parcel
  position: [19.0, 12.0]
  tolerance: {position: 0.5, angle: 0.26}

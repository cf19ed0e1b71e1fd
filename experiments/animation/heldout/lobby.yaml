# Held-out room: a hotel lobby, reception desk, sofas and plants; the luggage cart goes to the lift.
name: lobby
arena: {width: 20.0, height: 16.0}
floor:
  friction: 0.35
  zones:
    - {name: carpet, polygon: [[6.0, 5.0], [14.0, 5.0], [14.0, 11.0], [6.0, 11.0]], friction: 0.75}
agents:
  - {name: agent, position: [10.0, 1.2], angle: 1.57, radius: 0.45, mass: 70.0, max_force: 650.0, max_speed: 1.5}
boxes:
  - {name: luggage_cart, position: [10.0, 3.0], size: [1.4, 0.8], mass: 35.0}
obstacles:
  - {name: reception, polygon: [[14.0, 12.0], [19.0, 12.0], [19.0, 13.0], [14.0, 13.0]]}
  - {name: sofa_1, position: [8.0, 8.0], size: [0.9, 2.2]}
  - {name: sofa_2, position: [12.0, 8.0], size: [0.9, 2.2]}
  - {name: table, position: [10.0, 8.0], size: [1.0, 1.0], angle: 0.785}
  - {name: plant_1, position: [1.0, 15.0], size: [0.8, 0.8]}
  - {name: plant_2, position: [19.0, 1.0], size: [0.8, 0.8]}
  - {name: pillar_1, position: [5.0, 12.0], size: [0.7, 0.7]}
  - {name: pillar_2, position: [15.0, 4.0], size: [0.7, 0.7]}
  - {name: brochure_stand, position: [3.0, 4.0], size: [0.5, 0.5]}
goal:
  kind: box_pose
  box: luggage_cart
  position: [3.0, 13.0]
  angle: 1.5708
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

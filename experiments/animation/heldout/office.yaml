# Held-out room: an open-plan office with two rows of desks; a small, light agent moves the copier cart.
name: office
arena: {width: 18.0, height: 12.0}
floor: {friction: 0.5}           # carpet tiles
agents:
  - {name: agent, position: [1.2, 1.2], radius: 0.35, mass: 50.0, max_force: 500.0, max_speed: 1.8}
boxes:
  - {name: copier_cart, position: [2.5, 6.0], size: [0.9, 0.6], mass: 35.0}
obstacles:
  - {name: desk_a1, position: [6.0, 3.5], size: [2.4, 1.0]}
  - {name: desk_a2, position: [10.0, 3.5], size: [2.4, 1.0]}
  - {name: desk_a3, position: [14.0, 3.5], size: [2.4, 1.0]}
  - {name: desk_b1, position: [6.0, 8.5], size: [2.4, 1.0]}
  - {name: desk_b2, position: [10.0, 8.5], size: [2.4, 1.0]}
  - {name: desk_b3, position: [14.0, 8.5], size: [2.4, 1.0]}
  - {name: filing_cabinets, position: [17.6, 6.0], size: [0.8, 3.0]}
  - {name: plant, position: [0.6, 11.4], size: [0.8, 0.8]}
  - {name: printer, position: [9.0, 11.55], size: [1.2, 0.9]}
goal:
  kind: box_pose
  box: copier_cart
  position: [15.5, 6.0]
  angle: 1.5708
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

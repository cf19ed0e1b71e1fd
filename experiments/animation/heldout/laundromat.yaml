# Held-out room: a laundromat, machines along both walls, folding table in the middle.
name: laundromat
arena: {width: 16.0, height: 10.0}
floor: {friction: 0.35}
agents:
  - {name: agent, position: [1.2, 5.0], radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: laundry_cart, position: [3.0, 5.0], size: [0.9, 0.6], mass: 15.0}
obstacles:
  - {name: washers, position: [8.0, 0.45], size: [10.0, 0.9]}
  - {name: dryers, position: [8.0, 9.55], size: [10.0, 0.9]}
  - {name: folding_table, position: [8.5, 5.0], size: [5.0, 1.0]}
  - {name: vending, position: [15.6, 2.0], size: [0.8, 1.0]}
  - {name: bench, position: [15.7, 7.5], size: [0.6, 2.0]}
  - {name: basket, position: [5.5, 7.2], size: [0.5, 0.5]}
goal:
  kind: box_pose
  box: laundry_cart
  position: [13.5, 3.0]
  tolerance: {position: 0.5, angle: 0.26}

# Held-out room: a shop with three aisles of display shelves; the pallet goes down the last aisle.
name: shop
arena: {width: 22.0, height: 14.0}
floor: {friction: 0.4}
agents:
  - {name: agent, position: [1.5, 1.5], radius: 0.45, mass: 75.0, max_force: 700.0, max_speed: 1.5}
boxes:
  - {name: pallet, position: [4.0, 2.0], size: [1.2, 1.0], mass: 30.0}
obstacles:
  - {name: shelf_1, position: [11.0, 4.5], size: [12.0, 0.8]}
  - {name: shelf_2, position: [11.0, 8.0], size: [12.0, 0.8]}
  - {name: shelf_3, position: [11.0, 11.5], size: [12.0, 0.8]}
  - {name: checkout, position: [2.0, 7.0], size: [1.2, 2.5]}
  - {name: promo_stand, position: [19.5, 2.0], size: [1.0, 1.0], angle: 0.785}
goal:
  kind: box_pose
  box: pallet
  position: [12.0, 9.75]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

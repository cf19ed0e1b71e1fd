# Held-out room: a bedroom; the chest goes to the foot of the bed, turned across it.
name: bedroom
arena: {width: 14.0, height: 11.0}
floor:
  friction: 0.45
  zones:
    - {name: rug, polygon: [[4.0, 2.0], [10.0, 2.0], [10.0, 5.5], [4.0, 5.5]], friction: 0.85}
agents:
  - {name: agent, position: [12.5, 1.5], angle: 3.14, radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: chest, position: [11.0, 4.0], angle: 0.4, size: [1.0, 0.5], mass: 25.0}
obstacles:
  - {name: bed, position: [7.0, 8.9], size: [2.0, 2.2]}
  - {name: nightstand_l, position: [5.5, 10.5], size: [0.6, 0.6]}
  - {name: nightstand_r, position: [8.5, 10.5], size: [0.6, 0.6]}
  - {name: wardrobe, position: [0.4, 5.5], size: [0.8, 2.4]}
  - {name: desk, position: [12.0, 10.5], size: [1.8, 0.8]}
  - {name: chair, position: [12.0, 9.3], size: [0.6, 0.6], angle: 0.3}
  - {name: laundry_basket, position: [2.0, 1.0], size: [0.6, 0.6]}
goal:
  kind: box_pose
  box: chest
  position: [7.0, 6.9]
  angle: 0.0
  tolerance: {position: 0.5, angle: 0.26}

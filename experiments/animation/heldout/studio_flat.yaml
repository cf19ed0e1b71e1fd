# Held-out room: a crowded studio flat; a light box goes from the kitchenette to under the window.
name: studio_flat
arena: {width: 12.0, height: 10.0}
floor: {friction: 0.5}
agents:
  - {name: agent, position: [10.8, 8.8], radius: 0.38, mass: 55.0, max_force: 450.0, max_speed: 1.4}
boxes:
  - {name: box, position: [9.0, 7.5], angle: 1.0, size: [0.7, 0.5], mass: 8.0}
obstacles:
  - {name: kitchenette, position: [10.0, 9.65], size: [4.0, 0.7]}
  - {name: bed, position: [1.0, 7.5], size: [2.0, 1.6], angle: 1.5708}
  - {name: sofa, position: [6.0, 2.5], size: [2.2, 0.9]}
  - {name: coffee_table, position: [6.0, 4.3], size: [1.1, 0.6]}
  - {name: desk, position: [11.6, 3.5], size: [0.8, 1.6]}
  - {name: wardrobe, position: [3.0, 0.35], size: [1.6, 0.7]}
  - {name: plant, position: [4.5, 9.4], size: [0.6, 0.6]}
  - {name: pouffe, position: [8.4, 5.2], size: [0.5, 0.5], angle: 0.6}
goal:
  kind: box_pose
  box: box
  position: [1.4, 3.2]
  tolerance: {position: 0.5, angle: 0.26}

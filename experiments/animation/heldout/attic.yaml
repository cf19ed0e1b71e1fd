# Held-out room: an attic with roof posts and stored boxes; the trunk goes to the hatch.
name: attic
arena: {width: 14.0, height: 9.0}
floor: {friction: 0.55}          # boards
agents:
  - {name: agent, position: [12.8, 7.8], radius: 0.45, mass: 70.0, max_force: 650.0, max_speed: 1.2}
boxes:
  - {name: trunk, position: [11.0, 6.5], angle: 0.2, size: [1.2, 0.7], mass: 30.0}
obstacles:
  - {name: post_1, position: [4.0, 4.5], size: [0.35, 0.35]}
  - {name: post_2, position: [7.0, 4.5], size: [0.35, 0.35]}
  - {name: post_3, position: [10.0, 4.5], size: [0.35, 0.35]}
  - {name: stored_1, position: [1.0, 1.0], size: [1.2, 1.2]}
  - {name: stored_2, position: [2.5, 0.6], size: [1.0, 0.8], angle: 0.3}
  - {name: stored_3, position: [6.5, 8.3], size: [2.0, 0.8]}
  - {name: chimney, position: [13.3, 2.0], size: [0.9, 1.4]}
  - {name: rolled_carpet, position: [8.5, 1.5], size: [2.4, 0.4], angle: 0.15}
goal:
  kind: box_pose
  box: trunk
  position: [2.5, 4.0]
  angle: 0.0
  tolerance: {position: 0.5, angle: 0.26}

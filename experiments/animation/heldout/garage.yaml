# Held-out room: a garage; a big, heavy agent pushes a heavy tool chest past the car to the workbench.
name: garage
arena: {width: 14.0, height: 8.0}
floor: {friction: 0.6}           # concrete
agents:
  - {name: agent, position: [12.5, 1.2], radius: 0.55, mass: 90.0, max_force: 900.0, max_speed: 1.2}
boxes:
  - {name: tool_chest, position: [11.0, 2.5], size: [1.1, 0.6], mass: 40.0}
obstacles:
  - {name: car, position: [6.0, 3.0], size: [4.5, 1.9]}
  - {name: workbench, position: [4.0, 7.6], size: [3.5, 0.8]}
  - {name: shelves, position: [0.3, 3.5], size: [0.6, 3.0]}
  - {name: bike, position: [9.5, 6.9], size: [1.7, 0.5], angle: 0.2}
  - {name: lawnmower, position: [12.8, 6.5], size: [0.8, 1.0]}
goal:
  kind: box_pose
  box: tool_chest
  position: [2.0, 6.4]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

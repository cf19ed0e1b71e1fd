# Held-out room: a classroom with a grid of tables; the lectern goes to the front, facing the class.
name: classroom
arena: {width: 16.0, height: 12.0}
floor: {friction: 0.4}
agents:
  - {name: agent, position: [14.8, 1.2], angle: 1.57, radius: 0.5, mass: 80.0, max_force: 700.0, max_speed: 1.3}
boxes:
  - {name: lectern, position: [13.5, 3.0], size: [0.7, 0.6], mass: 18.0}
obstacles:
  - {name: table_11, position: [4.0, 3.0], size: [1.4, 0.8]}
  - {name: table_12, position: [7.0, 3.0], size: [1.4, 0.8]}
  - {name: table_13, position: [10.0, 3.0], size: [1.4, 0.8]}
  - {name: table_21, position: [4.0, 5.8], size: [1.4, 0.8]}
  - {name: table_22, position: [7.0, 5.8], size: [1.4, 0.8]}
  - {name: table_23, position: [10.0, 5.8], size: [1.4, 0.8]}
  - {name: teacher_desk, position: [7.0, 10.2], size: [2.0, 0.9]}
  - {name: whiteboard, position: [7.0, 11.85], size: [5.0, 0.3]}
  - {name: bookcase, position: [0.3, 6.0], size: [0.6, 3.0]}
goal:
  kind: box_pose
  box: lectern
  position: [10.5, 9.8]
  angle: -1.5708
  tolerance: {position: 0.5, angle: 0.3}

# Non-convex obstacle polygon: an L-shaped polygon must be split into convex pieces.
name: non_convex
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [2.0, 5.0], size: [1.0, 1.0]}
obstacles:
  - {name: l_shape, polygon: [[5.0, 5.0], [8.0, 5.0], [8.0, 6.0], [6.0, 6.0], [6.0, 8.0], [5.0, 8.0]]}
goal: {kind: box_pose, box: crate, position: [3.0, 8.0]}

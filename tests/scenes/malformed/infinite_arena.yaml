# Infinite number: the arena is .inf metres wide.
name: infinite_arena
arena: {width: .inf, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

# Object outside the arena: the box's centre lies at x = 12 in a 10 m wide arena.
name: box_outside
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [12.0, 3.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

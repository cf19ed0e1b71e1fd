# Zero box size: the box is 0 m wide.
name: zero_size
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], size: [0.0, 1.0]}
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

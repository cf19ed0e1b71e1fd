# NaN number: the box's x position is .nan.
name: nan_position
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [.nan, 3.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

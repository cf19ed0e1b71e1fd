# Unknown key inside an object: the box says 'sise' instead of 'size'.
name: typo_in_box
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], sise: [1.0, 1.0]}
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

# Box overlapping a box: 'left' spans x in [2.5, 3.5], 'right' spans x in [3.2, 4.2].
name: boxes_overlap
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: left, position: [3.0, 5.0], size: [1.0, 1.0]}
  - {name: right, position: [3.7, 5.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: left, position: [8.0, 8.0]}

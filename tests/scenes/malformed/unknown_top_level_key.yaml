# Unknown top-level key: 'obstacels' is a typo of 'obstacles'.
name: typo_top_level
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: box, position: [3.0, 3.0], size: [1.0, 1.0]}
obstacels:
  - {name: table, position: [7.0, 3.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: box, position: [7.0, 7.0]}

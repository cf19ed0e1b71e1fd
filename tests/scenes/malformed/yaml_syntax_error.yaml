# YAML syntax error: the flow mapping of the box is never closed.
name: broken_yaml
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], size: [1.0, 1.0]
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

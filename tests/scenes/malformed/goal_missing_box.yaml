# Goal naming a missing box: the goal asks for 'cart' but the only box is 'crate'.
name: goal_missing_box
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: cart, position: [7.0, 7.0]}

# Negative mass: a box of -5 kg.
name: negative_mass
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], size: [1.0, 1.0], mass: -5.0}
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

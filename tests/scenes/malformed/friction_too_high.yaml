# Friction 2.5: the floor's Coulomb coefficient must lie in [0, 2].
name: friction_too_high
arena: {width: 10.0, height: 10.0}
floor: {friction: 2.5}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: crate, position: [7.0, 7.0]}

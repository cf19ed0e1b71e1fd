# Goal kind missing a required field: 'box_outside_circle' needs a 'radius'.
name: goal_missing_radius
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [5.0, 5.0]}
boxes:
  - {name: crate, position: [3.0, 3.0], size: [1.0, 1.0]}
goal: {kind: box_outside_circle, center: [5.0, 5.0]}

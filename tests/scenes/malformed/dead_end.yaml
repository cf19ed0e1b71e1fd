# Dead end: four walls enclose the box (0.5 m gaps, nothing overlaps), so it cannot reach the goal.
name: dead_end
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [1.0, 1.0]}
boxes:
  - {name: crate, position: [5.0, 5.0], size: [1.0, 1.0]}      # spans [4.5, 5.5] x [4.5, 5.5]
obstacles:
  - {name: wall_w, position: [3.75, 5.0], size: [0.5, 3.0]}   # [3.5, 4.0] x [3.5, 6.5]
  - {name: wall_e, position: [6.25, 5.0], size: [0.5, 3.0]}   # [6.0, 6.5] x [3.5, 6.5]
  - {name: wall_s, position: [5.0, 3.75], size: [2.0, 0.5]}   # [4.0, 6.0] x [3.5, 4.0]
  - {name: wall_n, position: [5.0, 6.25], size: [2.0, 0.5]}   # [4.0, 6.0] x [6.0, 6.5]
goal: {kind: box_pose, box: crate, position: [8.5, 8.5]}

# Development room (not held out: the planner and controller may be tuned on it). Two rows of
# offices either side of a 2.2 m corridor; a filing cabinet goes from the south-west office, out of
# its door, along the corridor and into the north-east office, to stand against its north wall.
# Units: metres, kilograms, radians.
name: office_corridor
arena: {width: 20.0, height: 12.0}
floor:
  friction: 0.5                  # office carpet tiles
  zones:
    - {name: corridor_vinyl, polygon: [[0.0, 5.0], [20.0, 5.0], [20.0, 7.2], [0.0, 7.2]], friction: 0.35}
agents:
  - {name: agent, position: [1.5, 1.5], angle: 0.0, radius: 0.4, mass: 65.0, max_force: 550.0, max_speed: 1.4}
boxes:
  - {name: cabinet, position: [3.0, 2.6], angle: 0.0, size: [0.9, 0.6], mass: 35.0}
obstacles:
  # the corridor's south wall, with the doors of the two south offices
  - {name: wall_s1, polygon: [[0.0, 4.8], [4.2, 4.8], [4.2, 5.0], [0.0, 5.0]]}
  - {name: wall_s2, polygon: [[5.8, 4.8], [14.2, 4.8], [14.2, 5.0], [5.8, 5.0]]}
  - {name: wall_s3, polygon: [[15.8, 4.8], [20.0, 4.8], [20.0, 5.0], [15.8, 5.0]]}
  # its north wall, with the doors of the two north offices
  - {name: wall_n1, polygon: [[0.0, 7.2], [3.2, 7.2], [3.2, 7.4], [0.0, 7.4]]}
  - {name: wall_n2, polygon: [[4.8, 7.2], [13.6, 7.2], [13.6, 7.4], [4.8, 7.4]]}
  - {name: wall_n3, polygon: [[15.2, 7.2], [20.0, 7.2], [20.0, 7.4], [15.2, 7.4]]}
  # the walls between the offices
  - {name: divider_s, polygon: [[9.9, 0.0], [10.1, 0.0], [10.1, 4.8], [9.9, 4.8]]}
  - {name: divider_n, polygon: [[9.9, 7.4], [10.1, 7.4], [10.1, 12.0], [9.9, 12.0]]}
  # furniture
  - {name: desk_sw, position: [6.8, 1.5], size: [1.6, 0.8], angle: 0.0}
  - {name: chair_sw, position: [6.8, 2.4], size: [0.5, 0.5], angle: 0.4}
  - {name: desk_se, position: [15.0, 2.0], size: [1.6, 0.8], angle: 1.5708}
  - {name: shelf_se, position: [19.6, 2.4], size: [0.6, 3.0], angle: 0.0}
  - {name: desk_nw, position: [2.0, 10.8], size: [1.6, 0.8], angle: 0.0}
  - {name: sofa_ne, position: [19.5, 9.0], size: [0.8, 2.0], angle: 0.0}
  - {name: table_ne, position: [13.0, 9.8], size: [1.2, 1.2], angle: 0.0}
  - {name: plant_corridor, position: [9.0, 6.9], size: [0.4, 0.4], angle: 0.0}
goal:
  kind: box_pose
  box: cabinet
  position: [16.5, 11.3]
  angle: 0.0
  tolerance: {position: 0.5, angle: 0.26}

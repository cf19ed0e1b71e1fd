# A two-aisle warehouse, authored as a new user would: two long racks split the floor into three
# aisles; a crate waits at the west end of the south aisle and must go, turned along the aisle, to
# the east end of the north aisle, round a rack end. The racks' ends and the pallets by them are
# where a box jams. Units: metres, kilograms, radians.
name: warehouse
arena: {width: 22.0, height: 12.0}
floor:
  friction: 0.5                  # concrete
  zones:
    - {name: loading_mat, polygon: [[18.5, 0.0], [22.0, 0.0], [22.0, 3.5], [18.5, 3.5]], friction: 0.8}
agents:
  - {name: agent, position: [1.5, 1.8], angle: 0.0, radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: crate, position: [4.0, 2.0], angle: 0.0, size: [1.2, 0.8], mass: 20.0}
obstacles:
  - {name: rack_south, position: [10.5, 4.0], size: [14.0, 0.9], angle: 0.0}
  - {name: rack_north, position: [10.5, 8.0], size: [14.0, 0.9], angle: 0.0}
  - {name: pallet_east, position: [18.3, 6.0], size: [1.2, 1.0], angle: 0.0}
  - {name: pallet_west, position: [2.2, 6.0], size: [1.2, 1.0], angle: 0.3}
  - {name: column_a, position: [9.0, 1.2], size: [0.5, 0.5], angle: 0.0}
  - {name: column_b, position: [12.0, 10.8], size: [0.5, 0.5], angle: 0.0}
  - {name: bin, position: [21.3, 11.3], size: [0.8, 0.8], angle: 0.0}
goal:
  kind: box_pose
  box: crate
  position: [16.0, 10.0]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

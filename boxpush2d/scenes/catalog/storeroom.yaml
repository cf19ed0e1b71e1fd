# A storeroom for animation with two boxes, each with its own goal pose: the crates swap sides of
# the shelf in the middle. `goal` is crate_a's pose (the one the envs use); `goals` adds crate_b's.
# `boxpush2d animate storeroom --order crate_b,crate_a` moves crate_b first. Units: metres, kg, rad.
name: storeroom
arena: {width: 16.0, height: 10.0}
floor:
  friction: 0.5
agents:
  - {name: agent, position: [1.5, 5.0], angle: 0.0, radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: crate_a, position: [4.0, 2.5], angle: 0.0, size: [1.0, 1.0], mass: 15.0}
  - {name: crate_b, position: [4.0, 7.5], angle: 0.0, size: [1.2, 0.8], mass: 15.0, color: [200, 120, 60]}
obstacles:
  - {name: shelf, position: [8.0, 5.0], size: [0.8, 4.0], angle: 0.0}
  - {name: pallet, position: [13.5, 5.0], size: [1.5, 1.2], angle: 0.0}
  - {name: bin, polygon: [[0.2, 0.2], [1.0, 0.2], [1.0, 1.0], [0.2, 1.0]]}
goal:
  kind: box_pose
  box: crate_a
  position: [12.0, 7.8]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}
goals:
  - kind: box_pose
    box: crate_b
    position: [12.0, 2.2]
    angle: 0.0
    symmetric: true
    tolerance: {position: 0.5, angle: 0.26}

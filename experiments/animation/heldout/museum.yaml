# Held-out room: a museum hall with pedestals and benches; a large crate goes to the far wall.
name: museum
arena: {width: 24.0, height: 16.0}
floor:
  friction: 0.35                 # polished stone
  zones:
    - {name: runner, polygon: [[2.0, 7.0], [22.0, 7.0], [22.0, 9.0], [2.0, 9.0]], friction: 0.7}
agents:
  - {name: agent, position: [1.5, 8.0], radius: 0.5, mass: 85.0, max_force: 800.0, max_speed: 1.6}
boxes:
  - {name: crate, position: [3.5, 4.0], size: [1.5, 1.0], mass: 30.0}
obstacles:
  - {name: pedestal_1, position: [7.0, 4.0], size: [0.8, 0.8]}
  - {name: pedestal_2, position: [12.0, 4.0], size: [0.8, 0.8]}
  - {name: pedestal_3, position: [17.0, 4.0], size: [0.8, 0.8]}
  - {name: pedestal_4, position: [7.0, 12.0], size: [0.8, 0.8]}
  - {name: pedestal_5, position: [12.0, 12.0], size: [0.8, 0.8]}
  - {name: pedestal_6, position: [17.0, 12.0], size: [0.8, 0.8]}
  - {name: bench_1, position: [9.5, 8.0], size: [2.0, 0.6]}
  - {name: bench_2, position: [14.5, 8.0], size: [2.0, 0.6]}
  - {name: statue, polygon: [[20.0, 13.5], [22.0, 13.5], [21.0, 15.2]]}
goal:
  kind: box_pose
  box: crate
  position: [21.5, 5.0]
  angle: 1.5708
  tolerance: {position: 0.5, angle: 0.26}

# Held-out room: a workshop with machines and workbenches; a heavy crate needs a strong agent.
name: workshop
arena: {width: 20.0, height: 14.0}
floor:
  friction: 0.5
  zones:
    - {name: oily_patch, polygon: [[8.0, 6.0], [12.0, 6.0], [12.0, 9.0], [8.0, 9.0]], friction: 0.2}
agents:
  - {name: agent, position: [18.5, 1.5], radius: 0.55, mass: 95.0, max_force: 900.0, max_speed: 1.1}
boxes:
  - {name: crate, position: [16.5, 2.5], size: [1.3, 1.0], mass: 50.0}
obstacles:
  - {name: lathe, position: [5.0, 3.0], size: [2.5, 1.0]}
  - {name: drill_press, position: [10.0, 2.0], size: [1.0, 1.0]}
  - {name: bench_1, position: [0.45, 8.0], size: [0.9, 4.0]}
  - {name: bench_2, position: [6.0, 13.55], size: [5.0, 0.9]}
  - {name: saw, position: [14.0, 9.5], size: [2.0, 1.4], angle: 0.3}
  - {name: compressor, position: [19.4, 13.4], size: [1.0, 1.0]}
  - {name: scrap_bin, position: [2.0, 1.0], size: [1.2, 1.0]}
goal:
  kind: box_pose
  box: crate
  position: [5.0, 10.0]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

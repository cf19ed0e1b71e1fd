# Held-out room: a laboratory, two long benches; the cart goes from the fume hood to the far end.
name: lab
arena: {width: 18.0, height: 10.0}
floor: {friction: 0.3}           # vinyl
agents:
  - {name: agent, position: [1.2, 5.0], radius: 0.4, mass: 60.0, max_force: 500.0, max_speed: 1.5}
boxes:
  - {name: cart, position: [3.0, 8.3], size: [1.0, 0.6], mass: 22.0}
obstacles:
  - {name: bench_1, position: [9.0, 3.5], size: [10.0, 1.0]}
  - {name: bench_2, position: [9.0, 6.5], size: [10.0, 1.0]}
  - {name: fume_hood, position: [1.0, 9.55], size: [2.0, 0.9]}
  - {name: sink, position: [17.6, 1.0], size: [0.8, 1.2]}
  - {name: fridge, position: [17.55, 9.0], size: [0.9, 0.9]}
goal:
  kind: box_pose
  box: cart
  position: [15.5, 5.0]
  angle: 1.5708
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

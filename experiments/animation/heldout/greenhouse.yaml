# Held-out room: a greenhouse with planting tables and a wet, slippery path; a planter goes to the door.
name: greenhouse
arena: {width: 18.0, height: 10.0}
floor:
  friction: 0.6                  # gravel
  zones:
    - {name: wet_path, polygon: [[0.0, 4.0], [18.0, 4.0], [18.0, 6.0], [0.0, 6.0]], friction: 0.25}
agents:
  - {name: agent, position: [15.5, 8.8], radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.6}
boxes:
  - {name: planter, position: [14.5, 7.2], size: [0.9, 0.9], mass: 28.0}
obstacles:
  - {name: table_n1, position: [4.0, 8.0], size: [4.0, 1.2]}
  - {name: table_n2, position: [10.0, 8.0], size: [4.0, 1.2]}
  - {name: table_s1, position: [4.0, 2.0], size: [4.0, 1.2]}
  - {name: table_s2, position: [10.0, 2.0], size: [4.0, 1.2]}
  - {name: water_tank, position: [16.5, 1.5], size: [1.2, 1.2]}
  - {name: sacks, position: [0.8, 9.1], size: [1.0, 1.2], angle: 0.2}
goal:
  kind: box_pose
  box: planter
  position: [1.5, 5.0]
  tolerance: {position: 0.5, angle: 0.26}

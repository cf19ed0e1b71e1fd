name: friction_bands
arena: {width: 16.0, height: 8.0, wall_thickness: 1.0}
floor:
  friction: 0.8
  zones:
  - name: low_band
    polygon:
    - [0.0, 0.0]
    - [16.0, 0.0]
    - [16.0, 4.0]
    - [0.0, 4.0]
    friction: 0.2
  - name: high_band
    polygon:
    - [0.0, 4.0]
    - [16.0, 4.0]
    - [16.0, 8.0]
    - [0.0, 8.0]
    friction: 0.8
agents:
- name: agent
  position: [1.0038467166124672, 3.072212829762708]
  angle: -2.930568260297326
  radius: 0.4
  mass: 10.0
  max_force: 400.0
  max_speed: 3.0
  max_angular_speed: 3.0
  friction: 0.5
  tag: agent
  color: [40, 110, 220]
boxes:
- name: box
  position: [2.9046800706458056, 2.2191386997143265]
  angle: -2.8841484100105235
  size: [1.0, 1.0]
  mass: 10.0
  friction: 0.5
  tag: box
  color: [235, 140, 40]
obstacles: []
goal:
  kind: box_in_region
  box: box
  polygon:
  - [10.533055271057059, 5.031943215280245]
  - [13.533055271057059, 5.031943215280245]
  - [13.533055271057059, 7.531943215280245]
  - [10.533055271057059, 7.531943215280245]
meta:
  family: friction_bands
  params:
    arena: [16.0, 8.0]
    low_friction: 0.2
    high_friction: 0.8
    start_band: low
    box_size: [1.0, 1.0]
    box_mass: 10.0
    region_size: [3.0, 2.5]
    region_gap: 0.3
    agent_radius: 0.4

name: variable_mass
arena: {width: 12.0, height: 12.0, wall_thickness: 1.0}
floor:
  friction: 0.5
  zones: []
agents:
- name: agent
  position: [6.0, 6.0]
  angle: 4.71238898038469
  radius: 0.4
  mass: 10.0
  max_force: 400.0
  max_speed: 3.0
  max_angular_speed: 3.0
  friction: 0.5
  tag: agent
  color: [40, 110, 220]
boxes:
- name: light_box
  position: [4.0, 6.0]
  angle: 4.71238898038469
  size: [1.0, 1.0]
  mass: 10.0
  friction: 0.5
  tag: box
  color: [240, 190, 80]
- name: heavy_box
  position: [8.0, 5.999999999999999]
  angle: 4.71238898038469
  size: [1.0, 1.0]
  mass: 50.0
  friction: 0.5
  tag: box
  color: [150, 80, 30]
obstacles: []
goal:
  kind: box_outside_circle
  center: [6.0, 6.0]
  radius: 4.0
meta:
  family: variable_mass
  params:
    arena: [12.0, 12.0]
    circle_radius: 4.0
    box_distance: 2.0
    box_size: [1.0, 1.0]
    light_mass: 10.0
    heavy_mass: 50.0
    configuration: 0
    configurations: null
    facing: null
    friction: 0.5
    agent_radius: 0.4
  configuration: 0
  facing: 3

name: furnished_room
arena: {width: 20.917, height: 11.428, wall_thickness: 1.0}
floor:
  friction: 0.312
  zones: []
agents:
- name: agent
  position: [11.183, 5.138]
  angle: 2.8727
  radius: 0.548
  mass: 88.396
  max_force: 863.712
  max_speed: 1.022
  max_angular_speed: 3.0
  friction: 0.5
  tag: agent
  color: [40, 110, 220]
boxes:
- name: box
  position: [14.872, 7.684]
  angle: -0.3746
  size: [1.328, 1.056]
  mass: 30.516
  friction: 0.5
  tag: box
  color: [235, 140, 40]
obstacles:
- name: cupboard_0
  position: [16.578, 10.991]
  size: [1.544, 0.874]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: bookshelf_1
  position: [0.432, 2.427]
  size: [0.692, 1.294]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: sofa_2
  position: [1.639, 10.974]
  size: [2.22, 0.885]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: column_0
  position: [14.4, 4.445]
  size: [0.674, 0.674]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: pallet_1
  position: [6.489, 5.552]
  size: [1.433, 1.01]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: stool_0
  position: [13.035, 0.96]
  size: [0.345, 0.345]
  angle: 2.0901
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: bin_1
  position: [18.333, 0.669]
  size: [0.42, 0.42]
  angle: -1.0297
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: stool_2
  position: [9.42, 9.1]
  size: [0.33, 0.33]
  angle: -1.6924
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: stool_3
  position: [4.152, 1.037]
  size: [0.381, 0.381]
  angle: 0.5047
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: plant_4
  position: [2.207, 7.189]
  size: [0.619, 0.619]
  angle: 2.6839
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
goal:
  kind: box_pose
  box: box
  position: [10.975, 4.251]
  angle: 2.9696
  symmetric: false
  tolerance: {position: 0.722, angle: 0.334}
meta:
  family: furnished_room
  params:
    width: [12.0, 26.0]
    height: [9.0, 18.0]
    wall_pieces: [3, 7]
    free_pieces: [2, 6]
    clutter: [1, 6]
    zones: [0, 2]
    floor_friction: [0.3, 0.6]
    zone_friction: [0.2, 0.9]
    agent_radius: [0.32, 0.6]
    agent_mass: [40.0, 90.0]
    agent_max_force: [400.0, 900.0]
    agent_max_speed: [1.0, 2.5]
    box_short_side: [0.6, 1.1]
    box_long_side: [0.6, 1.8]
    box_mass: [5.0, 40.0]
    goal_distance: [1.0, 5.5]
    oriented: 0.5
    symmetric: 0.3
    tolerance_position: [0.5, 0.75]
    tolerance_angle: [0.26, 0.35]
    agent_spawn_radius: [1.2, 5.0]
    agent_spawn_arc: 3.141592653589793
    push_force_margin: 1.5
    aisle_room: 0.0
    aisle_racks: [2, 6]
    aisle_width: [1.8, 3.6]
    aisle_box_gap: [0.05, 0.5]

name: dense
arena: {width: 24.0, height: 16.0, wall_thickness: 1.0}
floor:
  friction: 0.5
  zones: []
agents:
- name: agent
  position: [8.102804745059633, 8.55364067828841]
  angle: -3.03774645687452
  radius: 0.5
  mass: 10.0
  max_force: 400.0
  max_speed: 3.0
  max_angular_speed: 3.0
  friction: 0.5
  tag: agent
  color: [40, 110, 220]
boxes:
- name: box
  position: [6.0, 8.0]
  angle: 0.8605556614246863
  size: [1.5, 1.0]
  mass: 10.0
  friction: 0.5
  tag: box
  color: [235, 140, 40]
obstacles:
- name: obstacle_0
  position: [9.5, 2.5]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_1
  position: [9.5, 8.0]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_2
  position: [9.5, 13.5]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_3
  position: [12.5, 5.0]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_4
  position: [12.5, 11.0]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_5
  position: [15.5, 2.5]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_6
  position: [15.5, 8.0]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_7
  position: [15.5, 13.5]
  size: [1.0, 2.5]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
goal:
  kind: box_pose
  box: box
  position: [18.0, 8.0]
  angle: 1.9683349641197863
  symmetric: false
  tolerance: {position: 0.75, angle: 0.35}
meta:
  family: dense
  params:
    arena: [24.0, 16.0]
    box_position: [6.0, 8.0]
    goal_position: [18.0, 8.0]
    box_angle: null
    goal_angle: null
    ignore_orientation: false
    tolerance_position: 0.75
    tolerance_angle: 0.35
    symmetric_goal: false
    box_size: [1.5, 1.0]
    box_level: 1
    box_mass: 10.0
    agent_radius: 0.5
    agent_spawn_radius: [1.5, 4.0]
    agent_spawn_arc: 3.141592653589793
    obstacle_layout: fixed
    obstacle_positions: null
    n_random_obstacles: 6
    obstacle_size: [1.0, 1.0]
    obstacle_scale: none
    scale_factors: [1.0, 2.0, 3.0, 4.0]
    friction: 0.5

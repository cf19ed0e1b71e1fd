name: explore
arena: {width: 50.0, height: 50.0, wall_thickness: 1.0}
floor:
  friction: 0.5
  zones: []
agents:
- name: agent
  position: [42.155405276203325, 2.612107614662289]
  angle: -2.0379158390962826
  radius: 0.5
  mass: 10.0
  max_force: 400.0
  max_speed: 5.0
  max_angular_speed: 3.0
  friction: 0.5
  tag: agent
  color: [40, 110, 220]
boxes: []
obstacles:
- name: obstacle_0
  position: [42.06940935044467, 26.94867735170731]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_1
  position: [15.586458855257085, 21.366299396289946]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_2
  position: [2.8310245438367594, 7.3413139954795055]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_3
  position: [33.01934749060062, 31.917907043989754]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_4
  position: [30.423100239618933, 19.53284505030852]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_5
  position: [7.849535736053327, 35.409951989121836]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_6
  position: [24.334261865094085, 43.30592821440301]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_7
  position: [45.40004524994374, 18.3163742453263]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_8
  position: [5.448721148372087, 40.6342749397097]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: obstacle_9
  position: [38.49362045196812, 12.75036382066875]
  size: [3.0, 3.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
goal:
  kind: touch_target
  target:
    position: [47.892039533650504, 47.244954570646215]
    size: [3.0, 3.0]
    tag: target
meta:
  family: explore
  params:
    arena: [50.0, 50.0]
    n_obstacles: 10
    obstacle_size: 3.0
    min_spawn_distance: 2.0
    target_distance: 45.0
    target_size: 3.0
    agent_radius: 0.5
    agent_max_speed: 5.0

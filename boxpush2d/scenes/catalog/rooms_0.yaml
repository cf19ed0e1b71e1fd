name: rooms
arena: {width: 40.0, height: 20.0, wall_thickness: 1.0}
floor:
  friction: 0.5
  zones: []
agents:
- name: agent
  position: [5.9514807771038605, 2.1965499069153096]
  angle: -3.03774645687452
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
- name: wall_lower
  position: [20.0, 5.277212654910907]
  size: [1.0, 10.554425309821815]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: wall_upper
  position: [20.0, 16.777212654910908]
  size: [1.0, 6.445574690178185]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
goal:
  kind: touch_target
  target:
    position: [35.10568870760422, 16.60408923644355]
    size: [3.0, 3.0]
    tag: target
meta:
  family: rooms
  params:
    target_size: 3.0
    agent_radius: 0.5
    agent_max_speed: 5.0
    arena: [40.0, 20.0]
    wall_thickness: 1.0
    gap: 3.0

name: turn
arena: {width: 30.0, height: 30.0, wall_thickness: 1.0}
floor:
  friction: 0.5
  zones: []
agents:
- name: agent
  position: [2.0, 3.2739233746429086]
  angle: 0.0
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
- name: inner_block
  position: [12.0, 18.0]
  size: [24.0, 24.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
goal:
  kind: touch_target
  target:
    position: [27.0, 28.0]
    size: [3.0, 3.0]
    tag: target
meta:
  family: turn
  params:
    target_size: 3.0
    agent_radius: 0.5
    agent_max_speed: 5.0
    arena: [30.0, 30.0]
    width: 6.0

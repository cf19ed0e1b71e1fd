name: crossroad
arena: {width: 40.0, height: 40.0, wall_thickness: 1.0}
floor:
  friction: 0.5
  zones: []
agents:
- name: agent
  position: [20.27392337464291, 2.0]
  angle: 1.5707963267948966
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
- name: block_sw
  position: [8.5, 8.5]
  size: [17.0, 17.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: block_se
  position: [31.5, 8.5]
  size: [17.0, 17.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: block_nw
  position: [8.5, 31.5]
  size: [17.0, 17.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
- name: block_ne
  position: [31.5, 31.5]
  size: [17.0, 17.0]
  angle: 0.0
  friction: 0.5
  tag: obstacle
  color: [110, 110, 110]
goal:
  kind: touch_target
  target:
    position: [20.0, 38.0]
    size: [3.0, 3.0]
    tag: target
meta:
  family: crossroad
  params:
    target_size: 3.0
    agent_radius: 0.5
    agent_max_speed: 5.0
    arena: [40.0, 40.0]
    width: 6.0
    exit: random
  exit: straight

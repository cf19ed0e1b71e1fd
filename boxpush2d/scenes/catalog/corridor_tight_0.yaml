name: corridor_tight
arena: {width: 60.0, height: 2.5, wall_thickness: 1.0}
floor:
  friction: 0.5
  zones: []
agents:
- name: agent
  position: [2.0, 1.3732655185893088]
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
obstacles: []
goal:
  kind: touch_target
  target:
    position: [58.35, 1.25]
    size: [2.3, 2.3]
    tag: target
meta:
  family: corridor_tight
  params: {target_size: 3.0, agent_radius: 0.5, agent_max_speed: 5.0, length: 60.0, width: 2.5}

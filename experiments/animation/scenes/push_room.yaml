# The training room of the animation push policies: the catalog scenes' agent (70 kg, 1.5 m/s) behind
# a box, its goal 3 m ahead without an orientation; the envs turn the box and the agent at random at
# every reset (`randomize` in the configs). Units: metres, kilograms, radians.
name: push_room
arena: {width: 14.0, height: 10.0}
floor: {friction: 0.45}
agents:
  - {name: agent, position: [4.3, 5.0], angle: 0.0, radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: box, position: [6.0, 5.0], angle: 0.0, size: [1.3, 0.8], mass: 20.0}
obstacles:
  - {name: cupboard, position: [3.0, 8.6], size: [1.6, 0.9], angle: 0.0}
  - {name: table, position: [11.0, 1.6], size: [2.0, 0.9], angle: 0.0}
goal:
  kind: box_pose
  box: box
  position: [9.0, 5.0]
  tolerance: {position: 0.6, angle: 0.26}

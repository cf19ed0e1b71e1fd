# A living room for animation: the agent moves an ottoman from the middle of the room to the
# reading corner, past the sofa and the coffee table. Units: metres, kilograms, radians.
name: living_room
arena: {width: 20.0, height: 14.0}
floor:
  friction: 0.45                 # wooden floor
  zones:
    - {name: rug, polygon: [[6.0, 4.0], [13.0, 4.0], [13.0, 10.0], [6.0, 10.0]], friction: 0.8}
agents:
  - {name: agent, position: [2.0, 2.0], angle: 0.0, radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: ottoman, position: [9.5, 6.5], angle: 0.2, size: [1.2, 0.8], mass: 15.0, friction: 0.5}
obstacles:
  - {name: sofa, polygon: [[5.5, 11.0], [13.5, 11.0], [13.5, 12.8], [5.5, 12.8]]}
  - {name: coffee_table, position: [9.5, 9.0], size: [2.4, 0.9], angle: 0.0}
  - {name: armchair, position: [3.0, 8.5], size: [1.4, 1.4], angle: 0.5}
  - {name: tv_stand, position: [9.5, 0.6], size: [3.0, 0.8], angle: 0.0}
  - {name: side_table, position: [15.0, 11.5], size: [0.8, 0.8], angle: 0.0}
  - {name: bookshelf, position: [19.4, 4.0], size: [0.8, 4.0], angle: 0.0}
  - {name: plant, polygon: [[0.4, 12.4], [1.6, 12.4], [1.6, 13.6], [0.4, 13.6]]}
goal:
  kind: box_pose
  box: ottoman
  position: [17.0, 10.5]
  angle: 1.5708
  tolerance: {position: 0.5, angle: 0.26}

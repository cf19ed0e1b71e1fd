# Development room (not held out). A corner shop: four gondola shelves make five aisles 2.4 m wide,
# with display ends and a checkout counter by the door; a roll cage goes from the door to the back
# of the third aisle, lengthwise along it. Units: metres, kilograms, radians.
name: shop_aisles
arena: {width: 18.0, height: 14.0}
floor:
  friction: 0.45                 # shop tiles
  zones:
    - {name: door_mat, polygon: [[0.0, 0.0], [2.5, 0.0], [2.5, 2.0], [0.0, 2.0]], friction: 0.8}
agents:
  - {name: agent, position: [1.0, 1.0], angle: 0.0, radius: 0.42, mass: 75.0, max_force: 650.0, max_speed: 1.5}
boxes:
  - {name: roll_cage, position: [3.0, 1.6], angle: 0.0, size: [1.0, 0.8], mass: 30.0}
obstacles:
  - {name: gondola_1, position: [4.0, 8.0], size: [1.0, 7.0], angle: 0.0}
  - {name: gondola_2, position: [7.4, 8.0], size: [1.0, 7.0], angle: 0.0}
  - {name: gondola_3, position: [10.8, 8.0], size: [1.0, 7.0], angle: 0.0}
  - {name: gondola_4, position: [14.2, 8.0], size: [1.0, 7.0], angle: 0.0}
  - {name: display_1, position: [4.0, 3.9], size: [0.8, 0.6], angle: 0.0}
  - {name: display_3, position: [10.8, 3.9], size: [0.8, 0.6], angle: 0.0}
  - {name: checkout, position: [7.0, 1.0], size: [2.4, 0.8], angle: 0.0}
  - {name: wall_fridges, position: [17.6, 8.0], size: [0.8, 9.0], angle: 0.0}
  - {name: back_shelf, position: [9.0, 13.7], size: [12.0, 0.6], angle: 0.0}
  - {name: bin, position: [16.8, 1.0], size: [0.6, 0.6], angle: 0.0}
goal:
  kind: box_pose
  box: roll_cage
  position: [9.1, 10.6]
  angle: 1.5708
  symmetric: true
  tolerance: {position: 0.5, angle: 0.3}

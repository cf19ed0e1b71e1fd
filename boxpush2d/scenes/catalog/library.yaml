# A library for animation: the agent pushes a book cart from the entrance, along an aisle between
# bookshelves, to the reading table. Units: metres, kilograms, radians.
name: library
arena: {width: 24.0, height: 16.0}
floor:
  friction: 0.4                  # polished stone
  zones:
    - {name: carpet, polygon: [[15.0, 0.0], [24.0, 0.0], [24.0, 16.0], [15.0, 16.0]], friction: 0.7}
agents:
  - {name: agent, position: [1.5, 1.5], angle: 0.0, radius: 0.45, mass: 70.0, max_force: 600.0, max_speed: 1.5}
boxes:
  - {name: cart, position: [3.5, 2.0], angle: 0.0, size: [1.4, 0.8], mass: 30.0, friction: 0.4}
obstacles:
  - {name: shelf_a1, position: [5.0, 7.0], size: [0.8, 6.0], angle: 0.0}
  - {name: shelf_a2, position: [8.5, 7.0], size: [0.8, 6.0], angle: 0.0}
  - {name: shelf_a3, position: [12.0, 7.0], size: [0.8, 6.0], angle: 0.0}
  - {name: shelf_b1, position: [5.0, 14.2], size: [0.8, 3.6], angle: 0.0}
  - {name: shelf_b2, position: [8.5, 14.2], size: [0.8, 3.6], angle: 0.0}
  - {name: shelf_b3, position: [12.0, 14.2], size: [0.8, 3.6], angle: 0.0}
  - {name: wall_shelf, position: [23.6, 8.0], size: [0.8, 8.0], angle: 0.0}
  - {name: reading_table, position: [19.0, 11.0], size: [3.0, 1.6], angle: 0.0}
  - {name: desk, polygon: [[17.0, 1.0], [21.0, 1.0], [21.0, 2.2], [17.0, 2.2]]}
  - {name: column, polygon: [[15.5, 6.5], [16.3, 6.5], [16.3, 7.3], [15.5, 7.3]]}
goal:
  kind: box_pose
  box: cart
  position: [19.0, 8.6]
  angle: 0.0
  symmetric: true                # a cart's two ends look alike
  tolerance: {position: 0.5, angle: 0.26}

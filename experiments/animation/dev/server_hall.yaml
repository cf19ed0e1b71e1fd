# Development room (not held out). Three rows of server racks with 1.9 m aisles, a cooling unit
# and a cable tray post; a crate of spare parts goes from the loading door, round the rows' east
# ends, into the middle of the second aisle, lengthwise along it. Units: metres, kilograms, radians.
name: server_hall
arena: {width: 20.0, height: 12.0}
floor:
  friction: 0.4                  # raised floor tiles
agents:
  - {name: agent, position: [18.5, 1.2], angle: 3.1416, radius: 0.4, mass: 70.0, max_force: 600.0, max_speed: 1.4}
boxes:
  - {name: crate, position: [16.5, 1.2], angle: 0.0, size: [1.1, 0.7], mass: 25.0}
obstacles:
  - {name: racks_1, position: [10.5, 3.4], size: [12.0, 1.0], angle: 0.0}
  - {name: racks_2, position: [10.5, 6.3], size: [12.0, 1.0], angle: 0.0}
  - {name: racks_3, position: [10.5, 9.2], size: [12.0, 1.0], angle: 0.0}
  - {name: cooling, position: [19.4, 6.0], size: [1.2, 2.4], angle: 0.0}
  - {name: tray_post, position: [2.2, 6.3], size: [0.4, 0.4], angle: 0.0}
  - {name: ups, position: [1.0, 11.0], size: [1.6, 1.0], angle: 0.0}
goal:
  kind: box_pose
  box: crate
  position: [9.0, 4.85]
  angle: 0.0
  symmetric: true
  tolerance: {position: 0.5, angle: 0.26}

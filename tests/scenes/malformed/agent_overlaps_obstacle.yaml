# Agent overlapping an obstacle: the agent's disc (radius 0.5) reaches into the pillar.
name: agent_in_pillar
arena: {width: 10.0, height: 10.0}
agents:
  - {name: agent, position: [5.0, 5.0], radius: 0.5}
boxes:
  - {name: crate, position: [2.0, 2.0], size: [1.0, 1.0]}
obstacles:
  - {name: pillar, position: [5.6, 5.0], size: [1.0, 1.0]}
goal: {kind: box_pose, box: crate, position: [8.0, 8.0]}

# Top-level list instead of mapping: the scene's keys are written as list items.
- name: a_list
- arena: {width: 10.0, height: 10.0}
- agents: [{name: agent, position: [1.0, 1.0]}]

# the key 'name' is given twice in the agent: YAML would silently keep the last one
name: duplicate_key
arena: {width: 10.0, height: 10.0}
agents:
  - name: agent
    position: [2.0, 2.0]
    name: walker

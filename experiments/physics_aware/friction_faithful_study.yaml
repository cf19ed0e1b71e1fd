# The physics-aware study's friction comparison on the faithful floor (friction_faithful.yaml): basic
# (a flat -0.5 per pushing step) against energy-aware (-0.5 c(t), the adaptive energy cost, in its
# place), the slides' other terms the same and no shaping, 5 seeds. The recipe is the one probe of
# friction_faithful_probes.yaml that learned (goal_in_agent_long: the region's centre in the agent's
# frame added to the state, 6M steps); boxpush2d's choices as in friction_faithful.yaml.
#   boxpush2d ablate experiments/physics_aware/friction_faithful_study.yaml --out experiments/physics_aware/friction_faithful/study --workers 2
#   python experiments/readme_tables.py
name: friction_faithful
base: friction_faithful.yaml
seeds: [0, 1, 2, 3, 4]
baseline: basic
variants:
  basic: {}
  energy_aware:
    rewards: {preset: friction_energy}
overrides:
  env.kwargs.observation: [goal_in_box, box_in_agent, box_position, agent_velocity, goal_in_agent]
  total_timesteps: 6000000
eval: {episodes: 100}
metrics: [success_rate, energy, low_band_fraction, time_to_goal, collisions]

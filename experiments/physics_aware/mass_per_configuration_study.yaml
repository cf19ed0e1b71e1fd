# The physics-aware study's variable mass as seed 000 runs it (issue 16's faithful set-up): "each
# training trial will correspond to a configuration covering all four directions", "one facing
# direction is randomly selected" per episode, trials on 10 of the 16 configurations picked at random
# (Training Configurations, Figure 5); Figure 7 counts heavy boxes pushed over the 10 configurations.
# One variant per reward and configuration, one trial each: trained and evaluated on that
# configuration only. boxpush2d's choices: which 10 (mass.yaml's draw), seed 0 for every trial, the
# 100k-step budget, the network and PPO settings of mass.yaml (the slides give none).
#   boxpush2d ablate experiments/physics_aware/mass_per_configuration_study.yaml \
#     --out experiments/physics_aware/mass_per_configuration --workers 1
#   boxpush2d report experiments/physics_aware/mass_per_configuration
#   python experiments/eval_grid.py experiments/physics_aware/mass_per_configuration --cell 'own={}' \
#     --episodes 100 --metrics success_rate,heavy_pushed_rate,energy --keep success,energy,pushed_heavy \
#     --workers 1 --out experiments/physics_aware/mass_per_configuration/episodes.json
name: variable_mass_per_configuration
base: mass.yaml
seeds: [0]
baseline: basic_c0
variants:
  # paired by configuration, so that a partial study has both rewards on the same configurations
  basic_c0: {env.kwargs.scene_params: {configurations: null, configuration: 0}}
  energy_aware_c0: {env.kwargs.scene_params: {configurations: null, configuration: 0}, rewards: {preset: mass_energy}}
  basic_c1: {env.kwargs.scene_params: {configurations: null, configuration: 1}}
  energy_aware_c1: {env.kwargs.scene_params: {configurations: null, configuration: 1}, rewards: {preset: mass_energy}}
  basic_c2: {env.kwargs.scene_params: {configurations: null, configuration: 2}}
  energy_aware_c2: {env.kwargs.scene_params: {configurations: null, configuration: 2}, rewards: {preset: mass_energy}}
  basic_c4: {env.kwargs.scene_params: {configurations: null, configuration: 4}}
  energy_aware_c4: {env.kwargs.scene_params: {configurations: null, configuration: 4}, rewards: {preset: mass_energy}}
  basic_c5: {env.kwargs.scene_params: {configurations: null, configuration: 5}}
  energy_aware_c5: {env.kwargs.scene_params: {configurations: null, configuration: 5}, rewards: {preset: mass_energy}}
  basic_c6: {env.kwargs.scene_params: {configurations: null, configuration: 6}}
  energy_aware_c6: {env.kwargs.scene_params: {configurations: null, configuration: 6}, rewards: {preset: mass_energy}}
  basic_c8: {env.kwargs.scene_params: {configurations: null, configuration: 8}}
  energy_aware_c8: {env.kwargs.scene_params: {configurations: null, configuration: 8}, rewards: {preset: mass_energy}}
  basic_c10: {env.kwargs.scene_params: {configurations: null, configuration: 10}}
  energy_aware_c10: {env.kwargs.scene_params: {configurations: null, configuration: 10}, rewards: {preset: mass_energy}}
  basic_c13: {env.kwargs.scene_params: {configurations: null, configuration: 13}}
  energy_aware_c13: {env.kwargs.scene_params: {configurations: null, configuration: 13}, rewards: {preset: mass_energy}}
  basic_c15: {env.kwargs.scene_params: {configurations: null, configuration: 15}}
  energy_aware_c15: {env.kwargs.scene_params: {configurations: null, configuration: 15}, rewards: {preset: mass_energy}}
eval: {episodes: 100}
metrics: [success_rate, heavy_pushed_rate, energy, time_to_goal]

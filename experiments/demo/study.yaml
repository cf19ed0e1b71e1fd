# The demo study (`make demo`): the full reward against the reward without forward progress on the
# easy push scene, two seeds, short budgets.
name: demo_forward_progress
base: ../../configs/push_easy.yaml
seeds: [0, 1]
baseline: full
variants:
  full: {}
  no_forward: {rewards: {forward: 0.0, orientation: 0.1, collision: -1.0, time: -0.1, success: 10.0}}
overrides:
  total_timesteps: 40000
  n_envs: 4
  eval.every: 20000
  eval.episodes: 30
  checkpoint_every: 20000
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, path_optimality, final_position_error]

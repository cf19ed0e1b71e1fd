# Number of agent rays {4, 8, 12, 30} on the (scaled) sparse task: learning curves (eval every 10k
# steps) and final success.
#   boxpush2d ablate experiments/box_manipulation/rays.yaml --out experiments/box_manipulation/rays
#   boxpush2d report experiments/box_manipulation/rays
name: box_rays
base: push_orient.yaml
seeds: [0, 1, 2, 3, 4]
baseline: n_rays_8
variants: {}
generate:
  sweep: {env.kwargs.sensors.agent.n_rays: [4, 8, 12, 30]}
overrides: {vec_env: batched, eval.every: 10000, eval.episodes: 20}
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_position_error]

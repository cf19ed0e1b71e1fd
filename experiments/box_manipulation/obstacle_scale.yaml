# Obstacle scale: CA (one factor drawn for all obstacles of an episode) against CB (a factor drawn per
# obstacle), factors {1, 1.5, 2, 2.5}, on the (scaled) sparse task with six random obstacles.
#   boxpush2d ablate experiments/box_manipulation/obstacle_scale.yaml --out experiments/box_manipulation/obstacle_scale
#   boxpush2d report experiments/box_manipulation/obstacle_scale
name: box_obstacle_scale
base: push_orient.yaml
seeds: [0, 1, 2, 3, 4]
baseline: CA
variants:
  CA: {env.kwargs.scene_params.obstacle_scale: CA}
  CB: {env.kwargs.scene_params.obstacle_scale: CB}
overrides:
  env.kwargs.scene_params.scale_factors: [1.0, 1.5, 2.0, 2.5]
  env.kwargs.scene_params.n_random_obstacles: 6
  vec_env: batched
  eval.every: 10000
  eval.episodes: 20
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_position_error]

# Why did dropping the collision term not raise collisions on the scaled sparse task? A check in a
# more cluttered floor: six random obstacles of scale 1-2.5 each (CB), full reward against no collision.
#   boxpush2d ablate experiments/box_manipulation/collision_clutter.yaml --out experiments/box_manipulation/collision_clutter
#   boxpush2d report experiments/box_manipulation/collision_clutter
name: box_collision_clutter
base: push_orient.yaml
seeds: [0, 1, 2, 3, 4]
baseline: full
variants:
  full: {}
  no_collision: {rewards: {forward: 1.0, orientation: 0.1, collision: 0.0, time: -0.1, success: 10.0}}
overrides:
  env.kwargs.scene_params.obstacle_scale: CB
  env.kwargs.scene_params.scale_factors: [1.0, 1.5, 2.0, 2.5]
  env.kwargs.scene_params.n_random_obstacles: 6
  vec_env: batched
eval: {episodes: 100}
metrics: [success_rate, collisions, time_to_goal, final_position_error]

# Why does dropping forward progress not hurt on the scaled sparse task? A check: the same pair of
# rewards when the box is 6 m from its goal and the agent spawns anywhere around it (2-4 m away),
# 120 decisions, 120k steps.
#   boxpush2d ablate experiments/box_manipulation/forward_distance.yaml --out experiments/box_manipulation/forward_distance
#   boxpush2d report experiments/box_manipulation/forward_distance
name: box_forward_distance
base: push_orient.yaml
seeds: [0, 1, 2, 3, 4]
baseline: full
variants:
  full: {}
  no_forward: {rewards: {forward: 0.0, orientation: 0.1, collision: -1.0, time: -0.1, success: 10.0}}
overrides:
  env.kwargs.scene_params.box_position: [8.0, 8.0]
  env.kwargs.scene_params.goal_position: [14.0, 8.0]
  env.kwargs.scene_params.agent_spawn_radius: [2.0, 4.0]
  env.kwargs.scene_params.agent_spawn_arc: 3.14159
  env.kwargs.max_steps: 120
  total_timesteps: 120000
  vec_env: batched
  eval.every: 20000
  eval.episodes: 20
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_position_error]

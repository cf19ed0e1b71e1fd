# Obstacle scale as the box study's 6.3.2 sets it: the obstacles at fixed places, their sizes scaled
# by one of four factors; CA: one factor for all per episode, CB: one per obstacle. The places are
# boxpush2d's: two gates of two obstacles each across the 12 m push (x = 11 and 15, y = 8 +- 3.5), so
# that at the largest factor (4 m obstacles) they join into one 3 m wide channel the box still goes
# through, and at factor 1 they leave 6 m gaps. On the Push-v0 recipe (configs/push_sparse.yaml: the
# full task, its curriculum, evaluation on the full task), 3M steps, 3 seeds (the 1M study, obstacle_scale_fixed.yaml, learned neither variant).
#   boxpush2d ablate experiments/box_manipulation/obstacle_scale_fixed_long.yaml --out experiments/box_manipulation/obstacle_scale_fixed_long --workers 1
#   python experiments/convergence.py experiments/box_manipulation/obstacle_scale_fixed_long --threshold 0.6 --out experiments/box_manipulation/obstacle_scale_fixed_long/convergence.json
#   python experiments/readme_tables.py
name: box_obstacle_scale_fixed_long
base: ../../configs/push_sparse.yaml
seeds: [0, 1, 2]
baseline: CA
variants:
  CA: {env.kwargs.scene_params.obstacle_scale: CA}
  CB: {env.kwargs.scene_params.obstacle_scale: CB}
overrides:
  env.kwargs.scene_params.obstacle_positions: [[11.0, 4.5], [11.0, 11.5], [15.0, 4.5], [15.0, 11.5]]
  env.kwargs.scene_params.scale_factors: [1.0, 2.0, 3.0, 4.0]
  total_timesteps: 3000000
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_position_error]

# The box study's reward-term ablation (6.1) on the full task, where the orientation is part of
# success: the Push-v0 recipe (configs/push_sparse.yaml: the four terms and the success bonus, the
# `approach` shaping, gamma 0.995, the distance and orientation curriculum, evaluation on the full
# 12 m task with epsilon_phi 0.35 rad), each of the paper's four terms dropped in turn, 1M steps,
# 3 seeds. The recipe, its weights, bonus and shaping are boxpush2d's (the paper gives no weights);
# the scaled study (reward_terms.yaml) could not test the orientation findings.
#   boxpush2d ablate experiments/box_manipulation/reward_terms_full_task.yaml --out experiments/box_manipulation/reward_terms_full_task --workers 1
#   python experiments/readme_tables.py
name: box_reward_terms_full_task
base: ../../configs/push_sparse.yaml
seeds: [0, 1, 2]
baseline: full
variants:
  full: {}
  no_forward: {rewards.forward: 0.0}
  no_orientation: {rewards.orientation: 0.0}
  no_collision: {rewards.collision: 0.0}
  no_time: {rewards.time: 0.0}
overrides:
  total_timesteps: 1000000
eval: {episodes: 50}
metrics: [success_rate, final_orientation_error, final_position_error, time_to_goal, collisions]

# Why is the orientation left unmatched with and without the orientation term? A check: the term's
# weight swept from boxpush2d's 0.1 (the paper gives no weights) to 30x, on the same scaled sparse task and budget.
#   boxpush2d ablate experiments/box_manipulation/orientation_weight.yaml --out experiments/box_manipulation/orientation_weight
#   boxpush2d report experiments/box_manipulation/orientation_weight
name: box_orientation_weight
base: push_orient.yaml
seeds: [0, 1, 2, 3, 4]
baseline: w0.1
variants:
  w0.1: {}
  w1: {rewards: {forward: 1.0, orientation: 1.0, collision: -1.0, time: -0.1, success: 10.0}}
  w3: {rewards: {forward: 1.0, orientation: 3.0, collision: -1.0, time: -0.1, success: 10.0}}
overrides: {vec_env: batched}
eval: {episodes: 50}
metrics: [success_rate, final_orientation_error, final_position_error, time_to_goal]

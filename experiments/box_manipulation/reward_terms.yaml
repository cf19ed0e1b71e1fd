# The box study's reward-term ablation on the (scaled) sparse scene: all four terms, each dropped, each
# weight x2 and x1/2; the success bonus stays (boxpush2d's addition: the paper names none). The base
# weights are boxpush2d's (the paper does not give its standard set). Run and report:
#   boxpush2d ablate experiments/box_manipulation/reward_terms.yaml --out experiments/box_manipulation/reward_terms
#   boxpush2d report experiments/box_manipulation/reward_terms
name: box_reward_terms
base: push_orient.yaml
seeds: [0, 1, 2, 3, 4]
baseline: full
variants:
  full: {}
  no_forward:       {rewards: {forward: 0.0, orientation: 0.1,  collision: -1.0, time: -0.1,  success: 10.0}}
  no_orientation:   {rewards: {forward: 1.0, orientation: 0.0,  collision: -1.0, time: -0.1,  success: 10.0}}
  no_collision:     {rewards: {forward: 1.0, orientation: 0.1,  collision: 0.0,  time: -0.1,  success: 10.0}}
  no_time:          {rewards: {forward: 1.0, orientation: 0.1,  collision: -1.0, time: 0.0,   success: 10.0}}
  forward_x2:       {rewards: {forward: 2.0, orientation: 0.1,  collision: -1.0, time: -0.1,  success: 10.0}}
  forward_x0.5:     {rewards: {forward: 0.5, orientation: 0.1,  collision: -1.0, time: -0.1,  success: 10.0}}
  orientation_x2:   {rewards: {forward: 1.0, orientation: 0.2,  collision: -1.0, time: -0.1,  success: 10.0}}
  orientation_x0.5: {rewards: {forward: 1.0, orientation: 0.05, collision: -1.0, time: -0.1,  success: 10.0}}
  collision_x2:     {rewards: {forward: 1.0, orientation: 0.1,  collision: -2.0, time: -0.1,  success: 10.0}}
  collision_x0.5:   {rewards: {forward: 1.0, orientation: 0.1,  collision: -0.5, time: -0.1,  success: 10.0}}
  time_x2:          {rewards: {forward: 1.0, orientation: 0.1,  collision: -1.0, time: -0.2,  success: 10.0}}
  time_x0.5:        {rewards: {forward: 1.0, orientation: 0.1,  collision: -1.0, time: -0.05, success: 10.0}}
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_orientation_error, final_position_error]

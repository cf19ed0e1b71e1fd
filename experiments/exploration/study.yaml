# The exploration study at half size (explore_half.yaml): the fixed-parameter baseline, the
# seven-lesson curriculum and the curriculum with the harder collision penalty, all evaluated on
# one shared environment (the baseline's parameters) over 300 s of simulated time (CPM, TPM, CPT),
# and on the structured transfer scenes at their own (unscaled) sizes.
#   boxpush2d ablate experiments/exploration/study.yaml --out experiments/exploration/study
#   boxpush2d report experiments/exploration/study
# The committed store (study/results.sqlite) was made with the earlier `collision_hard` rule (the
# n-th collision of an episode cost offset + n, so the -5 floor ended episodes at the 3rd collision
# with offset 0.5 and the 2nd with 2.5). The term now follows the paper's p = offset + c_o; resuming
# into that directory would mix the two rules: run a new --out.
name: exploration
base: explore_half.yaml
seeds: [0, 1, 2, 3, 4]
baseline: baseline
variants:
  baseline: {}
  curriculum: {curriculum: experiments/exploration/scaled/curriculum.yaml}
  curriculum_hard_penalty:
    curriculum: experiments/exploration/scaled/curriculum_hard_penalty.yaml
    rewards: {preset: exploration_hard}
    env.kwargs.reward_floor: -5.0
eval: {episodes: 20, wall: 300.0, scenes: ["", rooms, corridor, corridor_tight, turn, crossroad]}
metrics: [targets_per_minute, collisions_per_minute, collisions_per_target, success_rate]

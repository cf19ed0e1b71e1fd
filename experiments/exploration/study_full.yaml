# The exploration study as seed 002 sets it up (explore_full.yaml: the 50 x 50 world, curiosity,
# 700k steps): the fixed-parameter baseline, the seven-lesson curriculum (6.2) and the curriculum
# with the harder collision penalty (6.3), each evaluated on one shared environment, the baseline's
# (section 6), and on the structured transfer scenes (6.5) at boxpush2d's sizes. 5 seeds each
# (boxpush2d's choice: the paper reports one model per variant).
#   boxpush2d ablate experiments/exploration/study_full.yaml --out experiments/exploration/study_full --workers 1
#   boxpush2d report experiments/exploration/study_full
name: exploration_full
base: explore_full.yaml
seeds: [0, 1, 2, 3, 4]
baseline: baseline
variants:
  baseline: {}
  curriculum: {curriculum: experiments/exploration/curriculum.yaml}
  curriculum_hard_penalty:
    curriculum: experiments/exploration/curriculum_hard_penalty.yaml
    rewards: {preset: exploration_hard}
    env.kwargs.reward_floor: -5.0
eval: {episodes: 20, wall: 300.0, scenes: ["", rooms, corridor, corridor_tight, turn, crossroad]}
metrics: [targets_per_minute, collisions_per_minute, collisions_per_target, success_rate]

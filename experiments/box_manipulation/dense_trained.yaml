# The box study's 6.1: "we also trained the agents in the dense environment ... the agents failed to
# push the target box to the goal most of the time". The Push-v0 recipe (configs/push_sparse.yaml:
# the box study's four terms with the success bonus, approach shaping, gamma 0.995, a distance and
# orientation curriculum, evaluation on the full task) trained on PushDense-v0 (the dense scene:
# three layers of obstacles between the box and its goal), 1M steps, 3 seeds; the same recipe on
# the sparse scene is experiments/benchmarks/push_sparse_curve.json (5 seeds).
#   boxpush2d ablate experiments/box_manipulation/dense_trained.yaml --out experiments/box_manipulation/dense_trained --workers 2
#   python experiments/readme_tables.py
name: box_dense_trained
base: ../../configs/push_sparse.yaml
seeds: [0, 1, 2]
baseline: dense
variants:
  dense: {env.id: boxpush2d/PushDense-v0, curriculum: experiments/box_manipulation/dense_curriculum.yaml}
overrides:
  total_timesteps: 1000000
eval: {episodes: 50}
metrics: [success_rate, final_position_error, time_to_goal, collisions]

# The box study's ray-count comparison (6.3.1: 4, 8, 12 rays; 30 in Fig. 10b) on the full task: the
# Push-v0 recipe (configs/push_sparse.yaml: the 24 x 16 m floor, the 12 m push, box and goal angles
# drawn, its curriculum, evaluation on the full task), the agent's rays swept (the box's rays as the
# recipe has them), 1M steps, 3 seeds. The recipe and the budget are boxpush2d's; the scaled study
# (rays.yaml) ran on a 2.5 m push.
#   boxpush2d ablate experiments/box_manipulation/rays_full_task.yaml --out experiments/box_manipulation/rays_full_task --workers 1
#   python experiments/convergence.py experiments/box_manipulation/rays_full_task --threshold 0.6 --out experiments/box_manipulation/rays_full_task/convergence.json
#   python experiments/readme_tables.py
name: box_rays_full_task
base: ../../configs/push_sparse.yaml
seeds: [0, 1, 2]
baseline: n_rays_8
variants: {}
generate:
  sweep: {env.kwargs.sensors.agent.n_rays: [4, 8, 12, 30]}
overrides:
  total_timesteps: 1000000
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_position_error]

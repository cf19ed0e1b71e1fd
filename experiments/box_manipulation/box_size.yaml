# Box size: DA (one policy per size LV1, LV6, LV11, no size input), DB (the size as input, trained
# LV1 -> LV6 -> LV11 and held), DC (as DB, then a random one of the three sizes per episode). Every
# condition spends 120k steps in all (DA: 40k per policy). Success on every size after training:
#   boxpush2d ablate experiments/box_manipulation/box_size.yaml --out experiments/box_manipulation/box_size
#   python experiments/eval_grid.py experiments/box_manipulation/box_size \
#     --cell 'LV1={"scene_params": {"box_level": 1}}' --cell 'LV6={"scene_params": {"box_level": 6}}' \
#     --cell 'LV11={"scene_params": {"box_level": 11}}' --episodes 50 --metrics success_rate \
#     --out experiments/box_manipulation/box_size/sizes.json
name: box_size
base: push_orient.yaml
seeds: [0, 1, 2, 3, 4]
baseline: DC
variants:
  DA_LV1: {env.kwargs.scene_params.box_level: 1, total_timesteps: 40000}
  DA_LV6: {env.kwargs.scene_params.box_level: 6, total_timesteps: 40000}
  DA_LV11: {env.kwargs.scene_params.box_level: 11, total_timesteps: 40000}
  DB:
    env.kwargs.observation: [goal_in_box, orientation, box_in_agent, agent_velocity, agent_rays, box_rays, box_size]
    total_timesteps: 120000
    curriculum:
      schedules:
        - {schedule: sequence, parameter: scene_params.box_level, levels: [1, 6, 11], timesteps_per_level: 40000, then: hold}
  DC:
    env.kwargs.observation: [goal_in_box, orientation, box_in_agent, agent_velocity, agent_rays, box_rays, box_size]
    total_timesteps: 120000
    curriculum:
      schedules:
        - {schedule: sequence, parameter: scene_params.box_level, levels: [1, 6, 11], timesteps_per_level: 30000, then: mix}
overrides: {eval.every: 30000, eval.episodes: 20}
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_position_error]

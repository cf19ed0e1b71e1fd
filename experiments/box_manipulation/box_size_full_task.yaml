# The box study's box-size conditions (6.4) on the full task, with budgets long enough to learn each
# size and for DB to forget: the Push-v0 recipe (configs/push_sparse.yaml: the 24 x 16 m floor, the
# 12 m push with the orientation in the success test, its distance and orientation curriculum,
# evaluation on the full task), box sides x1 (LV1), x1.5 (LV6), x2 (LV11) of its 1.5 x 1 m box.
# - DA: one policy per size, no size input, 1M steps each (the recipe reaches 0.9 success on LV1 by
#   0.9M, experiments/benchmarks/push_sparse_curve.json).
# - DB: the box size as input, LV1 -> LV6 -> LV11 for 1M steps each, held at LV11.
# - DC: the box size as input, LV1 -> LV6 -> LV11 for 750k steps each, then 750k steps of a random
#   one of the three per episode.
# DB and DC also run the recipe's distance and orientation lessons (configs/push_curriculum.yaml's,
# copied below), which are done during LV1. The names LV1/LV6/LV11 and the conditions are the
# paper's; the scale factors, the budgets, the floor and the recipe are boxpush2d's. Success on
# every size after training (the paper's "could not achieve what we expected when the block size
# was set to LV1 and LV6"):
#   boxpush2d ablate experiments/box_manipulation/box_size_full_task.yaml --out experiments/box_manipulation/box_size_full_task --workers 1
#   python experiments/eval_grid.py experiments/box_manipulation/box_size_full_task \
#     --cell 'LV1={"scene_params": {"box_level": 1}}' --cell 'LV6={"scene_params": {"box_level": 6}}' \
#     --cell 'LV11={"scene_params": {"box_level": 11}}' --episodes 50 --metrics success_rate \
#     --out experiments/box_manipulation/box_size_full_task/sizes.json
#   python experiments/readme_tables.py
name: box_size_full_task
base: ../../configs/push_sparse.yaml
seeds: [0, 1, 2, 3, 4]
baseline: DC
variants:
  DA_LV1: {env.kwargs.scene_params.box_level: 1, total_timesteps: 1000000}
  DA_LV6: {env.kwargs.scene_params.box_level: 6, total_timesteps: 1000000}
  DA_LV11: {env.kwargs.scene_params.box_level: 11, total_timesteps: 1000000}
  DB:
    env.kwargs.observation: [goal_in_box, orientation, box_in_agent, agent_velocity, agent_rays, box_rays, box_size]
    total_timesteps: 3000000
    curriculum:
      environment_parameters: &lessons
        scene_params.goal_position:
          curriculum:
            - {name: Near, completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}, value: [9.0, 8.0]}
            - {name: Middle, completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}, value: [12.0, 8.0]}
            - {name: Far, completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}, value: [18.0, 8.0]}
            - {name: Full, value: [18.0, 8.0]}
        scene_params.tolerance_angle:
          curriculum:
            - {name: Near, completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}, value: 3.1416}
            - {name: Middle, completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}, value: 1.0}
            - {name: Far, completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}, value: 0.6}
            - {name: Full, value: 0.35}
      schedules:
        - {schedule: sequence, parameter: scene_params.box_level, levels: [1, 6, 11], timesteps_per_level: 1000000, then: hold}
  DC:
    env.kwargs.observation: [goal_in_box, orientation, box_in_agent, agent_velocity, agent_rays, box_rays, box_size]
    total_timesteps: 3000000
    curriculum:
      environment_parameters: *lessons
      schedules:
        - {schedule: sequence, parameter: scene_params.box_level, levels: [1, 6, 11], timesteps_per_level: 750000, then: mix}
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_position_error]

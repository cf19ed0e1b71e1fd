# The exploration study's camera variant (seed 002, 6.4) as the seed sets it up: the curriculum and
# penalty of the second experiment (the seven-lesson curriculum of 6.2, preset `exploration`), an
# 84x84 RGB camera instead of the LIDAR fan (6.4, item 3), in the 50 x 50 world with curiosity
# (explore_full.yaml), trained 74k steps, the camera model's budget in 6.4 (the LIDAR models had
# 700k). The curiosity module encodes the camera's image with ML-Agents' simple visual encoder
# (boxpush2d/training/curiosity.py). boxpush2d's choices: the camera is egocentric, turns with the
# agent and sees a 40 m x 40 m patch round it (20 m to each side, as far as the rays reach; the seed
# gives no placement), the agent's velocity is its only other input, 5 seeds, and the evaluation of
# study_full.yaml (the baseline's environment and the transfer scenes). Compared with
# study_full.yaml's curriculum runs by readme_tables.py.
#   boxpush2d ablate experiments/exploration/camera_full_study.yaml --out experiments/exploration/camera_full --workers 1
#   python experiments/readme_tables.py
name: exploration_camera_full
base: explore_full.yaml
seeds: [0, 1, 2, 3, 4]
baseline: camera
variants:
  camera:
    curriculum: experiments/exploration/curriculum.yaml
    env.kwargs.sensors: {agent: null, camera: {size: [84, 84], fov: 40.0, rotate: true, channels: rgb}}
    env.kwargs.observation: [agent_velocity]
    total_timesteps: 74000
    eval.every: 37000
eval: {episodes: 20, wall: 300.0, scenes: ["", rooms, corridor, corridor_tight, turn, crossroad]}
metrics: [targets_per_minute, collisions_per_minute, collisions_per_target, success_rate]

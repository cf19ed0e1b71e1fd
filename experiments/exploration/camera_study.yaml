# The exploration study's camera variant (seed study, section 6.4): the curriculum and penalty of the
# second experiment (the seven-lesson curriculum, preset `exploration`), with the LIDAR fan replaced by
# an 84x84 RGB camera, beside the same curriculum with rays. Half-size world (explore_half.yaml, see
# README.md); the camera is egocentric, turns with the agent and sees 20 m x 20 m around it (the rays
# reach 20 m; boxpush2d's choice: the study's camera placement is not given). Both variants get the
# same training budget here; the study trained its camera model for 74k steps against 700k.
#   boxpush2d ablate experiments/exploration/camera_study.yaml --out experiments/exploration/camera_study
#   boxpush2d report experiments/exploration/camera_study
name: exploration_camera
base: explore_half.yaml
seeds: [0, 1, 2, 3, 4]
baseline: curriculum
variants:
  curriculum: {curriculum: experiments/exploration/scaled/curriculum.yaml}
  camera:
    curriculum: experiments/exploration/scaled/curriculum.yaml
    env.kwargs.sensors: {agent: null, camera: {size: [84, 84], fov: 20.0, rotate: true, channels: rgb}}
    env.kwargs.observation: [agent_velocity]
eval: {episodes: 20, wall: 300.0, scenes: ["", rooms, corridor, corridor_tight, turn, crossroad]}
metrics: [targets_per_minute, collisions_per_minute, collisions_per_target, success_rate]

# Push policy of the animation style "hasty" (finish-time weight doubled). Short pushes (3 m) to a goal without an
# orientation, as the waypoints of the animation process ask for, by the catalog scenes' agent; it
# starts behind the box, where the navigation policy brings it; box and agent turned at random. Train:
#   boxpush2d train experiments/animation/configs/push_hasty.yaml --run-dir runs/animation/push_hasty
env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: experiments/animation/scenes/push_room.yaml
    randomize: {box_angle: true, agent_angle: true}
    max_steps: 80
rewards: {preset: box_manipulation, time: -0.2}
algo: ppo
hyperparameters: {learning_rate: 1.0e-3, n_steps: 128, batch_size: 256, gamma: 0.98, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh}
n_envs: 4
vec_env: dummy
total_timesteps: 120000
seed: 0
eval: {every: 60000, episodes: 30}
checkpoint_every: 60000

# An easy push: the box 2.5 m from its goal, orientation ignored, the agent spawned behind the box.
# `make test` trains this through `boxpush2d train` and requires a success rate of at least 0.8.
env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: sparse
    scene_params:
      box_position: [10.0, 8.0]
      goal_position: [12.5, 8.0]
      ignore_orientation: true
      tolerance_position: 1.0
      agent_spawn_radius: [1.2, 2.0]
      agent_spawn_arc: 0.8
      box_size: [1.0, 1.0]
    max_steps: 60
    sensors:
      agent: {n_rays: 8}
      box: {n_rays: 4}
algo: ppo
hyperparameters: {learning_rate: 1.0e-3, n_steps: 128, batch_size: 256, gamma: 0.98, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh}
n_envs: 4
vec_env: batched  # the batched core: the same learning as dummy (tests/training/test_train.py), faster
total_timesteps: 60000
seed: 0
eval: {every: 20000, episodes: 50}
checkpoint_every: 20000

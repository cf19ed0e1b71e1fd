# The exploration study's task at half size (see README.md): a 25 x 25 m arena, 1.5 m obstacles and
# target, and the baseline's fixed parameters with distances halved (10 obstacles, spawn distance 1 m,
# target distance 22.5 m). 14 rays over +-120 degrees, length 20 m; multidiscrete actions.
env:
  id: boxpush2d/Explore-v0
  kwargs:
    scene: explore
    scene_params:
      arena: [25.0, 25.0]
      obstacle_size: 1.5
      target_size: 1.5
      n_obstacles: 10
      min_spawn_distance: 1.0
      target_distance: 22.5
    max_steps: 500
rewards: {preset: exploration}
algo: ppo
hyperparameters: {learning_rate: 1.0e-3, n_steps: 256, batch_size: 256, gamma: 0.99, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh}
n_envs: 4
vec_env: dummy
total_timesteps: 100000
seed: 0
eval: {every: 50000, episodes: 20, wall: 300.0}
checkpoint_every: 50000

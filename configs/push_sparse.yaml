# The box study's sparse scene at boxpush2d's defaults: box and goal positions fixed, orientations
# random (the paper's section 5); the paper's four terms with boxpush2d's weights and success bonus
# (the paper gives neither); the paper's network (two hidden layers of 256, swish = silu, 6.1).
env:
  id: boxpush2d/Push-v0
  kwargs: {scene: sparse, action_mode: discrete6}
rewards: {preset: box_manipulation}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 256, batch_size: 512, n_epochs: 5, gamma: 0.99, ent_coef: 0.005}
network: {hidden_units: 256, num_layers: 2, activation: silu}
n_envs: 8
vec_env: dummy
total_timesteps: 1000000
seed: 0
eval: {every: 50000, episodes: 50}
checkpoint_every: 100000

# Probe p0: configs/push_sparse.yaml as it was (the study's four terms + success 10, 2x256 silu,
# discrete6), on the batched vector env with 16 envs. The full task at every eval.
env:
  id: boxpush2d/Push-v0
  kwargs: {scene: sparse, action_mode: discrete6}
rewards: {preset: box_manipulation}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 256, batch_size: 512, n_epochs: 5, gamma: 0.99, ent_coef: 0.005}
network: {hidden_units: 256, num_layers: 2, activation: silu}
n_envs: 16
vec_env: batched
total_timesteps: 300000
seed: 0
eval: {every: 100000, episodes: 30}
checkpoint_every: 100000

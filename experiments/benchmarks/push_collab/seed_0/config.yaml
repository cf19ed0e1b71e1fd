env:
  id: boxpush2d/PushCollab-v0
  kwargs:
    max_steps: 400
rewards: null
algo: ppo
hyperparameters:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 512
  n_epochs: 5
  gamma: 0.99
network:
  hidden_units: 128
  num_layers: 2
  activation: silu
  normalize_observations: false
n_envs: 8
vec_env: dummy
workers: 1
total_timesteps: 500000
seed: 0
eval:
  every: 100000
  episodes: 20
  seed: 10000
  deterministic: true
  wall: null
  follow_curriculum: true
checkpoint_every: 100000
curriculum: null
intrinsic: null
torch_threads: 1
init_from: null

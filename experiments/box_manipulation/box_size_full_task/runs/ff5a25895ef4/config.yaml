env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: sparse
    action_mode: discrete6
    scene_params:
      box_level: 11
rewards:
  preset: box_manipulation
  approach: 0.5
algo: ppo
hyperparameters:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.005
network:
  hidden_units: 256
  num_layers: 2
  activation: silu
  normalize_observations: true
n_envs: 16
vec_env: batched
workers: 1
total_timesteps: 1000000
seed: 1
eval:
  every: 100000
  episodes: 30
  seed: 10000
  deterministic: true
  wall: null
  follow_curriculum: false
checkpoint_every: 100000
curriculum: configs/push_curriculum.yaml
intrinsic: null
torch_threads: 1
init_from: null

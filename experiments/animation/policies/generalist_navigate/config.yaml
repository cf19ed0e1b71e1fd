env:
  id: boxpush2d/Navigate-v0
  kwargs:
    scene: furnished_room
    scene_params:
      agent_spawn_radius:
      - 1.5
      - 8.0
    max_steps: 400
rewards:
  preset: navigation
algo: ppo
hyperparameters:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.005
  clip_range: 0.2
network:
  hidden_units: 256
  num_layers: 2
  activation: silu
  normalize_observations: true
n_envs: 32
vec_env: batched
total_timesteps: 500000
seed: 0
eval:
  every: 500000
  episodes: 60
  seed: 10000
  deterministic: true
  wall: null
  follow_curriculum: true
checkpoint_every: 100000
curriculum: null
intrinsic: null
torch_threads: 1

env:
  id: boxpush2d/Navigate-v0
  kwargs:
    scene: sparse
    scene_params:
      agent_spawn_radius:
      - 2.0
      - 6.0
      agent_radius: 0.45
      box_size:
      - 1.3
      - 0.8
    max_steps: 150
rewards:
  preset: navigation
algo: ppo
hyperparameters:
  learning_rate: 0.001
  n_steps: 128
  batch_size: 256
  gamma: 0.98
  ent_coef: 0.01
network:
  hidden_units: 64
  num_layers: 2
  activation: tanh
n_envs: 4
vec_env: dummy
total_timesteps: 120000
seed: 0
eval:
  every: 60000
  episodes: 30
  seed: 10000
  deterministic: true
  wall: null
checkpoint_every: 60000
curriculum: null
intrinsic: null
torch_threads: 1

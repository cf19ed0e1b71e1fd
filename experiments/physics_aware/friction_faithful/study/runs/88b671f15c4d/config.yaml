env:
  id: boxpush2d/FrictionBands-v0
  kwargs:
    scene_params:
      arena:
      - 14.0
      - 8.0
      region_size:
      - 2.5
      - 2.0
      region_gap: 1.5
    action_mode: diffdrive
    observation:
    - goal_in_box
    - box_in_agent
    - box_position
    - agent_velocity
    - goal_in_agent
    max_steps: 400
rewards:
  preset: friction_energy
algo: ppo
hyperparameters:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.01
network:
  hidden_units: 64
  num_layers: 2
  activation: tanh
  normalize_observations: true
n_envs: 16
vec_env: batched
workers: 1
total_timesteps: 6000000
seed: 4
eval:
  every: 100000
  episodes: 30
  seed: 10000
  deterministic: true
  wall: null
  follow_curriculum: false
checkpoint_every: 100000
curriculum: experiments/physics_aware/friction_faithful_curriculum.yaml
intrinsic: null
torch_threads: 1
init_from: null

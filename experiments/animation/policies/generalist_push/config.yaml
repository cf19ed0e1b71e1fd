env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: furnished_room
    scene_params:
      agent_spawn_radius:
      - 1.0
      - 2.5
      agent_spawn_arc: 1.2
      aisle_room: 0.5
    observation:
    - goal_in_box
    - goal_in_agent
    - orientation
    - box_in_agent
    - agent_velocity
    - agent_rays
    - box_rays
    - box_size
    max_steps: 400
rewards:
  preset: box_manipulation
  approach: 0.5
algo: ppo
hyperparameters:
  learning_rate: 0.0001
  n_steps: 256
  batch_size: 2048
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
network:
  hidden_units: 256
  num_layers: 2
  activation: silu
  normalize_observations: true
n_envs: 32
vec_env: batched
workers: 1
total_timesteps: 2000000
seed: 1
eval:
  every: 250000
  episodes: 60
  seed: 10000
  deterministic: true
  wall: null
  follow_curriculum: false
checkpoint_every: 100000
curriculum: null
intrinsic: null
torch_threads: 1
init_from: experiments/animation/policies/generalist_push

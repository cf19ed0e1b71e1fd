env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: sparse
    scene_params:
      box_position:
      - 10.0
      - 8.0
      goal_position:
      - 12.5
      - 8.0
      ignore_orientation: true
      tolerance_position: 1.0
      agent_spawn_radius:
      - 1.2
      - 2.0
      agent_spawn_arc: 0.8
      box_size:
      - 1.0
      - 1.0
    max_steps: 60
    observation:
    - agent_velocity
    sensors:
      camera:
        size:
        - 36
        - 36
        fov: 8.0
        rotate: true
        channels: tags
        tags:
        - box
        - goal
        - wall
rewards: null
algo: ppo
hyperparameters:
  learning_rate: 0.0005
  n_steps: 128
  batch_size: 512
  n_epochs: 4
  gamma: 0.98
  ent_coef: 0.01
network:
  hidden_units: 256
  num_layers: 2
  activation: silu
  normalize_observations: false
n_envs: 16
vec_env: batched
total_timesteps: 100000
seed: 2
eval:
  every: 25000
  episodes: 50
  seed: 10000
  deterministic: true
  wall: null
  follow_curriculum: true
checkpoint_every: 25000
curriculum: null
intrinsic: null
torch_threads: 1
init_from: null

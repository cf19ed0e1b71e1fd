env:
  id: boxpush2d/Explore-v0
  kwargs:
    scene: explore
    sensors:
      agent: null
      camera:
        size:
        - 84
        - 84
        fov: 40.0
        rotate: true
        channels: rgb
    observation:
    - agent_velocity
rewards:
  preset: exploration
algo: ppo
hyperparameters:
  learning_rate: 0.0003
  n_steps: 512
  batch_size: 512
  n_epochs: 5
  gamma: 0.99
network:
  hidden_units: 256
  num_layers: 2
  activation: silu
  normalize_observations: false
n_envs: 8
vec_env: batched
workers: 1
total_timesteps: 74000
seed: 3
eval:
  every: 37000
  episodes: 20
  seed: 10000
  deterministic: true
  wall: 300.0
  follow_curriculum: true
checkpoint_every: 50000
curriculum: experiments/exploration/curriculum.yaml
intrinsic:
  curiosity:
    strength: 0.02
    gamma: 0.99
torch_threads: 1
init_from: null

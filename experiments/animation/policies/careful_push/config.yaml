env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: experiments/animation/scenes/push_room.yaml
    randomize:
      box_angle: true
      agent_angle: true
    max_steps: 80
rewards:
  preset: box_manipulation
  collision: -2.0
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

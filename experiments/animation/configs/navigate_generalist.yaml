# Generalist navigation policy of the animation style "generalist": Navigate-v0 (goal: the pushing side
# of the box, behind it as seen from its goal) on the `furnished_room` family, a new room at every
# reset, the agent anywhere 1.5-8 m around the box, furniture and clutter in the way.
# Long (millions of steps): run it in the background, resumable, with
#   bash experiments/animation/train_generalist.sh
# `network.normalize_observations` standardises observations inside the policy (boxpush2d/training/normalize.py).
env:
  id: boxpush2d/Navigate-v0
  kwargs:
    scene: furnished_room
    scene_params:
      agent_spawn_radius: [1.5, 8.0]
    max_steps: 400
rewards: {preset: navigation}
algo: ppo
hyperparameters:
  learning_rate: 3.0e-4
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.005
  clip_range: 0.2
network: {hidden_units: 256, num_layers: 2, activation: silu, normalize_observations: true}
n_envs: 32
vec_env: batched
total_timesteps: 3000000
seed: 0
eval: {every: 500000, episodes: 60}
checkpoint_every: 100000

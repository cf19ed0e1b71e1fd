# The exploration study's curriculum run: 7 lessons on obstacle count, spawn distance and target
# distance (experiments/exploration/curriculum.yaml), PPO with curiosity, LIDAR rays. The network and
# the 2M-step budget are boxpush2d's choice (the paper trains its LIDAR models for 700k steps, 6.4).
env:
  id: boxpush2d/Explore-v0
  kwargs: {scene: explore}
rewards: {preset: exploration}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 512, batch_size: 512, n_epochs: 5, gamma: 0.99}
network: {hidden_units: 256, num_layers: 2, activation: silu}
n_envs: 8
vec_env: subproc
total_timesteps: 2000000
seed: 0
eval: {every: 100000, episodes: 20, wall: 600.0}
checkpoint_every: 100000
curriculum: experiments/exploration/curriculum.yaml
intrinsic: {curiosity: {strength: 0.02, gamma: 0.99}}

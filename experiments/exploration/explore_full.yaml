# The exploration study's task at its own size, with curiosity, for the faithful reproduction
# (study_full.yaml). From seed 002: the 50 x 50 world with 3 x 3 obstacles and target (3.4; units
# read as metres), the baseline's parameters 10 obstacles, spawn distance 2, target distance 45
# (6.1), 14 rays over +-120 degrees of length 20 (3.2), forward/side/rotation actions in {-1, 0, 1}
# (3.3), the reward 5 c_t - (0.1 c_o + 0.001 t) (5.2), PPO with curiosity (4.2, 5.2) and 700k
# steps for the LIDAR models (6.4): all Explore-v0's defaults, or set here.
# boxpush2d's choices (the paper gives none): the agent's speed (the env's default), episodes of
# 1000 decisions, the network, PPO's hyperparameters, 8 envs on the batched core, the curiosity
# strength 0.02 (ML-Agents' default), the evaluation (20 episodes over 300 s).
env:
  id: boxpush2d/Explore-v0
  kwargs: {scene: explore}
rewards: {preset: exploration}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 512, batch_size: 512, n_epochs: 5, gamma: 0.99}
network: {hidden_units: 256, num_layers: 2, activation: silu}
n_envs: 8
vec_env: batched
total_timesteps: 700000
seed: 0
eval: {every: 100000, episodes: 20, wall: 300.0}
checkpoint_every: 50000
intrinsic: {curiosity: {strength: 0.02, gamma: 0.99}}

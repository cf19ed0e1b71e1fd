# Cooperative push (boxpush2d/PushCollab-v0): two agents, one box that neither can slide alone.
# Parameter sharing: one PPO policy over every agent of every env (each agent one VecEnv slot).
env:
  id: boxpush2d/PushCollab-v0
  kwargs: {max_steps: 400}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 256, batch_size: 512, n_epochs: 5, gamma: 0.99}
network: {hidden_units: 128, num_layers: 2, activation: silu}
n_envs: 8
total_timesteps: 2000000
seed: 0
eval: {every: 100000, episodes: 20}
checkpoint_every: 100000

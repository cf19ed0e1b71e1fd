# The physics-aware study's variable mass: the agent at the centre of a 4 m circle, a 10 kg and a
# 50 kg box 2 m either side. boxpush2d's design, not the paper's: one policy trained on 10 of the 16
# configurations (drawn per episode), evaluated on all 16 (python experiments/eval_grid.py, see
# mass_study.yaml). The paper trains one policy per configuration, on 10 picked at random, and has no
# held-out test.
env:
  id: boxpush2d/VariableMass-v0
  kwargs:
    scene_params: {configurations: [0, 1, 2, 4, 5, 6, 8, 10, 13, 15]}
    max_steps: 200
rewards: {preset: mass_basic}
algo: ppo
hyperparameters: {learning_rate: 1.0e-3, n_steps: 128, batch_size: 256, gamma: 0.98, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh}
n_envs: 4
vec_env: dummy
total_timesteps: 100000
seed: 0
eval: {every: 25000, episodes: 20}
checkpoint_every: 50000

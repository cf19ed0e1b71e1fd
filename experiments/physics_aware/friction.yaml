# The physics-aware study's friction bands, scaled to this machine's budget (see README.md): a
# 9.5 x 6 m floor of two bands (mu 0.2 below, 0.8 above), the box on the low band, a 2.5 x 2 m
# region on the high band; discrete6 actions. Both rewards add the same shaping (forward progress of
# the box, approach of the agent to the box) to the study's terms.
env:
  id: boxpush2d/FrictionBands-v0
  kwargs:
    scene_params: {arena: [9.5, 6.0], region_size: [2.5, 2.0]}
    max_steps: 150
    action_mode: discrete6
rewards: {success: 10.0, wall_collision: -10.0, pushing: -0.5, not_pushing: -1.0, forward: 1.0, approach: 1.0}
algo: ppo
hyperparameters: {learning_rate: 1.0e-3, n_steps: 128, batch_size: 256, gamma: 0.98, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh}
n_envs: 4
vec_env: dummy
total_timesteps: 150000
seed: 0
eval: {every: 25000, episodes: 20}
checkpoint_every: 50000

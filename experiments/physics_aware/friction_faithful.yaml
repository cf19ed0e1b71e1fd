# The physics-aware study's friction task as seed 000's slides set it up (Variable Friction Pushing
# Task): the slides' wheeled base (diffdrive: forward [v, v], turn left [0.5v, -0.5v], turn right
# [-0.5v, 0.5v], stop [0, 0]), the slides' rewards and nothing else (10 success, -10 per collision
# with a wall, -0.5 while pushing, -1 otherwise: no shaping that pays for the straight push), and a
# state of poses only (no rays). boxpush2d's choices: a 14 x 8 m floor (the slides give no size),
# the 2.5 x 2 m region kept 1.5 m or more from the band boundary (region_gap) so that a detour over
# the low band differs from the straight push, 400 decisions of 0.1 s, the PPO settings below,
# and a floor-width curriculum (friction_faithful_curriculum.yaml: 9.5 -> 12 -> 14 m), evaluated on the
# 14 m floor. Its recipe probes: friction_faithful_probes.yaml.
env:
  id: boxpush2d/FrictionBands-v0
  kwargs:
    scene_params: {arena: [14.0, 8.0], region_size: [2.5, 2.0], region_gap: 1.5}
    action_mode: diffdrive
    observation: [goal_in_box, box_in_agent, box_position, agent_velocity]
    max_steps: 400
rewards: {preset: friction_basic}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 256, batch_size: 1024, n_epochs: 5, gamma: 0.995, gae_lambda: 0.95, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh, normalize_observations: true}
n_envs: 16
vec_env: batched
total_timesteps: 2000000
seed: 0
eval: {every: 100000, episodes: 30, follow_curriculum: false}
curriculum: experiments/physics_aware/friction_faithful_curriculum.yaml
checkpoint_every: 100000

# The recipe that learns boxpush2d/Push-v0 at its defaults (24 x 16 m floor, the box 12 m from its
# goal, box and goal angles drawn, epsilon_p 0.75 m, epsilon_phi 0.35 rad, the agent anywhere round
# the box), found by the probes of experiments/push_recipe/PROBES.md:
# - observations standardised inside the policy (network.normalize_observations);
# - the box study's four terms and the success bonus (preset box_manipulation) plus the `approach`
#   shaping term (agent progress towards the box), weight 0.5;
# - gamma 0.995 (a 12 m push lasts 100-400 decisions);
# - a distance and orientation curriculum (configs/push_curriculum.yaml): goal 3 m -> 6 m -> 12 m,
#   orientation tolerance pi -> 1.0 -> 0.6 -> 0.35 rad, advanced on the success rate;
# - evaluation always on the full task (eval.follow_curriculum: false).
# All of these are boxpush2d's choices. Five seeds: experiments/benchmarks/push_sparse_seeds.sh.
env:
  id: boxpush2d/Push-v0
  kwargs: {scene: sparse, action_mode: discrete6}
rewards: {preset: box_manipulation, approach: 0.5}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 256, batch_size: 1024, n_epochs: 5, gamma: 0.995, gae_lambda: 0.95, ent_coef: 0.005}
network: {hidden_units: 256, num_layers: 2, activation: silu, normalize_observations: true}
n_envs: 16
vec_env: batched
total_timesteps: 2000000
seed: 0
eval: {every: 100000, episodes: 30, follow_curriculum: false}
curriculum: configs/push_curriculum.yaml
checkpoint_every: 100000

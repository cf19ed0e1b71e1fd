# Fine-tuning of the generalist push policy (boxpush2d's choices throughout): the 5M-step policy of
# push_generalist.yaml (experiments/animation/probes/push_generalist_5M) trained on, on the family's
# full ranges (no curriculum: it had passed every lesson by 1M steps), with a third of the learning
# rate, no entropy bonus and twice the envs (batches of 8192 steps).
# Why: at 5M steps its rollouts (actions sampled) succeeded 0.86 of the time but its evaluation on the
# mean action only 0.73, and it had been flat since 2.25M; sharper action probabilities should bring
# the mean action's behaviour to the sampled one's.
#   boxpush2d train experiments/animation/configs/push_generalist_finetune.yaml --run-dir runs/animation/push_generalist_ft
env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: furnished_room
    scene_params:
      agent_spawn_radius: [1.0, 2.5]
      agent_spawn_arc: 1.2
    observation: [goal_in_box, goal_in_agent, orientation, box_in_agent, agent_velocity, agent_rays, box_rays, box_size]
    max_steps: 400
rewards: {preset: box_manipulation, approach: 0.5}
algo: ppo
hyperparameters:
  learning_rate: 1.0e-4
  n_steps: 256
  batch_size: 2048
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
network: {hidden_units: 256, num_layers: 2, activation: silu, normalize_observations: true}
n_envs: 32
vec_env: batched
total_timesteps: 1500000
seed: 1
eval: {every: 250000, episodes: 60, seed: 10000, follow_curriculum: false}
checkpoint_every: 100000
init_from: experiments/animation/probes/push_generalist_5M

# Generalist push policy of the animation style "generalist": Push-v0 on the `furnished_room` family, a
# new room at every reset (size, furniture, rugs, the agent's radius/mass/force/speed, the box's size
# and mass, a goal 1-5.5 m away with an orientation half the time). The agent starts 1-2.5 m from the
# box on its far side from the goal (within +-70 degrees), where the navigation policy leaves it.
# The box's size is observed (what the env gives; no simulator state).
# Long (millions of steps): run it in the background, resumable, with
#   bash experiments/animation/train_generalist.sh
# The Push-v0 recipe (configs/push_sparse.yaml): observations standardised inside the policy
# (`network.normalize_observations`), the `approach` term at 0.5, gamma 0.995 and a goal-distance and
# orientation curriculum (push_generalist_curriculum.yaml); evaluation on the family's full ranges.
# Without them it did not learn: rollout success 0.01-0.06 up to 620k steps (boxpush2d's choices).
# The goal is also given in the agent's frame (`goal_in_agent`): without it the recipe stalled in its
# first lesson by 1.5M steps; with it the run left both lessons by 1M steps (experiments/animation/probes/).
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
  learning_rate: 3.0e-4
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.005
  clip_range: 0.2
network: {hidden_units: 256, num_layers: 2, activation: silu, normalize_observations: true}
n_envs: 16
vec_env: batched
total_timesteps: 6000000
seed: 0
eval: {every: 250000, episodes: 60, follow_curriculum: false}
curriculum: experiments/animation/configs/push_generalist_curriculum.yaml
checkpoint_every: 100000

# The generalist push policy trained on in store rooms of aisles as well (boxpush2d's choices
# throughout): the shipped generalist (experiments/animation/policies/generalist_push) trained on for
# 1M more steps on the furnished_room family with `aisle_room: 0.5`: half the rooms are long racks in
# parallel, the box in an aisle as close as 0.05-0.5 m to a rack or wall, its goal mostly along the
# aisle (generators.py, `_aisles`). Otherwise the config of push_generalist_finetune.yaml.
# (Trained with init_from naming policies/generalist_push, which then held the same weights.)
# Why: in the warehouse and the development rooms (an office corridor, a shop's aisles, a server
# hall) the push drifts a box into a rack's side or a wall at a turn, where the agent cannot get
# behind it (experiments/animation/README.md, "what still fails"); the family had put every box at
# least the agent's radius from everything, so pushing along a rack was never trained.
#   boxpush2d train experiments/animation/configs/push_generalist_aisles.yaml --run-dir runs/animation/push_generalist_aisles --resume
#   python experiments/animation/ship_policy.py runs/animation/push_generalist_aisles 1000000 experiments/animation/policies/generalist_push
env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: furnished_room
    scene_params:
      agent_spawn_radius: [1.0, 2.5]
      agent_spawn_arc: 1.2
      aisle_room: 0.5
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
total_timesteps: 1000000
seed: 1
eval: {every: 250000, episodes: 60, seed: 10000, follow_curriculum: false}
checkpoint_every: 100000
init_from: experiments/animation/probes/push_generalist_ft  # the generalist shipped before: that run's 1M checkpoint

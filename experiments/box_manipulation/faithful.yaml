# The box study's reward-term set-up as seed 001 gives it (section 5, 6.1), for the faithful study:
# - the sparse environment: obstacles fixed in every episode; the box and goal positions the same in
#   every episode, the box's and the goal's orientations drawn at each reset (section 5);
# - the agent 1 m across (radius 0.5) and the box 6 x 3 (section 5: 1^3 and 6 x 3 x 2);
# - the orientation part of success (the goal is finished when C_p and C_phi hold, section 3);
# - the paper's four terms only, no success bonus (its appendix has none);
# - continuous actions and a 2 x 256 swish network (6.1);
# - the agent spawned anywhere 4-7 m from the box's centre, so that it can wander.
# boxpush2d's choices: the floor (24 x 16 m), the places (the box 12 m from its goal), epsilon_p
# 0.75 m and epsilon_phi 0.35 rad (the Push-v0 defaults), the goal symmetric under a half turn (a 6 x 3
# box looks the same turned by pi), the box's 10 kg, the weights (the paper gives none; the time
# cost per decision, 0.1, is above the aligned orientation reward per decision, at most 0.05, so that
# finishing pays more than hovering aligned near the goal), and the PPO settings of the Push-v0 recipe.
env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: sparse
    action_mode: continuous
    scene_params:
      box_size: [6.0, 3.0]
      agent_radius: 0.5
      symmetric_goal: true
      agent_spawn_radius: [4.0, 7.0]
      agent_spawn_arc: 3.14159
rewards: {forward: 1.0, orientation: 0.05, collision: -1.0, time: -1.0}
algo: ppo
hyperparameters: {learning_rate: 3.0e-4, n_steps: 256, batch_size: 1024, n_epochs: 5, gamma: 0.995, gae_lambda: 0.95, ent_coef: 0.005}
network: {hidden_units: 256, num_layers: 2, activation: silu, normalize_observations: true}
n_envs: 16
vec_env: batched
total_timesteps: 1000000
seed: 0
eval: {every: 100000, episodes: 30, follow_curriculum: false}
checkpoint_every: 100000

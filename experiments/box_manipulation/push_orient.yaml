# The box study's sparse task, scaled to this machine's budget (see README.md): box and goal
# positions fixed 2.5 m apart (boxpush2d's choice: the paper gives no distance), both orientations drawn at every reset, four random
# obstacles, the agent spawned behind the box. Success is the goal position within 1 m; the goal's
# angle is scored by the orientation reward term and the final orientation error (tolerance_angle
# above pi/2 with a symmetric goal: any orientation completes the episode).
env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: sparse
    scene_params:
      box_position: [10.0, 8.0]
      goal_position: [12.5, 8.0]
      tolerance_position: 1.0
      tolerance_angle: 1.6
      symmetric_goal: true
      agent_spawn_radius: [1.2, 2.0]
      agent_spawn_arc: 0.8
      box_size: [1.0, 1.0]
      obstacle_layout: random
      n_random_obstacles: 4
    max_steps: 60
    sensors:
      agent: {n_rays: 8}
      box: {n_rays: 4}
rewards: {preset: box_manipulation}
algo: ppo
hyperparameters: {learning_rate: 1.0e-3, n_steps: 128, batch_size: 256, gamma: 0.98, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh}
n_envs: 4
vec_env: dummy
total_timesteps: 60000
seed: 0
eval: {every: 20000, episodes: 40}
checkpoint_every: 20000

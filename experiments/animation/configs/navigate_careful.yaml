# Navigation policy of the animation style "careful" (collision weight doubled): walk to the pushing side of the box
# (behind it, seen from its goal) from anywhere 2-6 m around it. Train with
#   boxpush2d train experiments/animation/configs/navigate_careful.yaml --run-dir runs/animation/navigate_careful
env:
  id: boxpush2d/Navigate-v0
  kwargs:
    scene: sparse
    scene_params:
      agent_spawn_radius: [2.0, 6.0]
      agent_radius: 0.45
      box_size: [1.3, 0.8]
    max_steps: 150
rewards: {preset: navigation, collision: -2.0}
algo: ppo
hyperparameters: {learning_rate: 1.0e-3, n_steps: 128, batch_size: 256, gamma: 0.98, ent_coef: 0.01}
network: {hidden_units: 64, num_layers: 2, activation: tanh}
n_envs: 4
vec_env: dummy
total_timesteps: 120000
seed: 0
eval: {every: 60000, episodes: 30}
checkpoint_every: 60000

# The easy push (configs/push_easy.yaml's task) learned from pixels: the policy sees an egocentric
# top-down tag image (box, goal, wall channels; 36x36 px over 8 m, the agent's heading up) and its own
# velocity, and no goal or box coordinates and no rays. SB3's MultiInputPolicy: NatureCNN on the image,
# concatenated with the vector part. Issue 17's learning benchmark (aim: >= 0.8 success); the settings
# are boxpush2d's choices. Run and plot:
#   boxpush2d train experiments/benchmarks/pixels/push_easy_camera.yaml --run-dir runs/pixels/seed_0
#   python experiments/benchmarks/learning_curve.py --runs runs/pixels/seed_0 --keep experiments/benchmarks/pixels \
#       --target 0.8 --json experiments/benchmarks/pixels_curve.json --png experiments/benchmarks/pixels_curve.png
env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: sparse
    scene_params:
      box_position: [10.0, 8.0]
      goal_position: [12.5, 8.0]
      ignore_orientation: true
      tolerance_position: 1.0
      agent_spawn_radius: [1.2, 2.0]
      agent_spawn_arc: 0.8
      box_size: [1.0, 1.0]
    max_steps: 60
    observation: [agent_velocity]
    sensors:
      camera: {size: [36, 36], fov: 8.0, rotate: true, channels: tags, tags: [box, goal, wall]}
algo: ppo
hyperparameters: {learning_rate: 5.0e-4, n_steps: 128, batch_size: 512, n_epochs: 4, gamma: 0.98, ent_coef: 0.01}
n_envs: 16
vec_env: batched
total_timesteps: 400000
seed: 0
eval: {every: 25000, episodes: 50}
checkpoint_every: 25000

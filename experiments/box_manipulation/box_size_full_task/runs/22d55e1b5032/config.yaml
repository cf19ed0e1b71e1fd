env:
  id: boxpush2d/Push-v0
  kwargs:
    scene: sparse
    action_mode: discrete6
    observation:
    - goal_in_box
    - orientation
    - box_in_agent
    - agent_velocity
    - agent_rays
    - box_rays
    - box_size
rewards:
  preset: box_manipulation
  approach: 0.5
algo: ppo
hyperparameters:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  ent_coef: 0.005
network:
  hidden_units: 256
  num_layers: 2
  activation: silu
  normalize_observations: true
n_envs: 16
vec_env: batched
workers: 1
total_timesteps: 3000000
seed: 1
eval:
  every: 100000
  episodes: 30
  seed: 10000
  deterministic: true
  wall: null
  follow_curriculum: false
checkpoint_every: 100000
curriculum:
  environment_parameters:
    scene_params.goal_position:
      curriculum:
      - name: Near
        completion_criteria:
          measure: success_rate
          threshold: 0.7
          min_lesson_length: 200
        value:
        - 9.0
        - 8.0
      - name: Middle
        completion_criteria:
          measure: success_rate
          threshold: 0.7
          min_lesson_length: 200
        value:
        - 12.0
        - 8.0
      - name: Far
        completion_criteria:
          measure: success_rate
          threshold: 0.7
          min_lesson_length: 200
        value:
        - 18.0
        - 8.0
      - name: Full
        value:
        - 18.0
        - 8.0
    scene_params.tolerance_angle:
      curriculum:
      - name: Near
        completion_criteria:
          measure: success_rate
          threshold: 0.7
          min_lesson_length: 200
        value: 3.1416
      - name: Middle
        completion_criteria:
          measure: success_rate
          threshold: 0.7
          min_lesson_length: 200
        value: 1.0
      - name: Far
        completion_criteria:
          measure: success_rate
          threshold: 0.7
          min_lesson_length: 200
        value: 0.6
      - name: Full
        value: 0.35
  schedules:
  - schedule: sequence
    parameter: scene_params.box_level
    levels:
    - 1
    - 6
    - 11
    timesteps_per_level: 750000
    then: mix
intrinsic: null
torch_threads: 1
init_from: null

# The Push-v0 recipe's distance and orientation curriculum (configs/push_curriculum.yaml) for
# PushDense-v0: the same lessons, but the first goal 2 m from the box (8, 8), not 3 m: at (9, 8) it
# would stand on the first layer's middle obstacle, and the dense family draws no scene. The goal
# then 6 m (between the first two layers) and 12 m (the task's own). boxpush2d's choice throughout.
environment_parameters:
  scene_params.goal_position:
    curriculum:
      - name: Near
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [8.0, 8.0]
      - name: Middle
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [12.0, 8.0]
      - name: Far
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [18.0, 8.0]
      - name: Full
        value: [18.0, 8.0]
  scene_params.tolerance_angle:
    curriculum:
      - name: Near
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: 3.1416
      - name: Middle
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: 1.0
      - name: Far
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: 0.6
      - name: Full
        value: 0.35

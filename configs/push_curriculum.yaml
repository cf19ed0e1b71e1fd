# A distance and orientation curriculum for Push-v0 (ML-Agents environment_parameters format):
# the goal 3 m, then 6 m, then 12 m from the box (the task's own distance), and the orientation
# tolerance pi (any angle), 1.0, 0.6, then 0.35 rad (the task's own). The agent spawns anywhere
# round the box in every lesson, as in the task. A lesson ends when the smoothed success rate of
# the last 200 episodes exceeds 0.7. boxpush2d's choice throughout; evaluation is on the full task.
environment_parameters:
  scene_params.goal_position:
    curriculum:
      - name: Near
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [9.0, 8.0]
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

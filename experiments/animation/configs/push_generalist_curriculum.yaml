# A goal-distance and orientation curriculum for the generalist push policy (ML-Agents
# environment_parameters format), the furnished_room family's own ranges in the last lesson: goals
# 1-2.5 m away and never oriented, then 1-4 m and oriented a quarter of the time, then the family's
# 1-5.5 m, oriented half the time. A lesson ends when the smoothed success rate of the last 200
# episodes exceeds 0.7. boxpush2d's choice (as configs/push_curriculum.yaml for Push-v0); evaluation
# is on the family's full ranges.
environment_parameters:
  scene_params.goal_distance:
    curriculum:
      - name: Near
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [1.0, 2.5]
      - name: Middle
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [1.0, 4.0]
      - name: Full
        value: [1.0, 5.5]
  scene_params.oriented:
    curriculum:
      - name: Near
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: 0.0
      - name: Middle
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: 0.25
      - name: Full
        value: 0.5

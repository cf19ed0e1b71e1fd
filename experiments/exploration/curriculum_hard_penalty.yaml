# The exploration study's seven-lesson curriculum with the harder collision penalty: the same
# table as curriculum.yaml (reward threshold, n_obstacles, min_spawn_distance, target_distance per
# lesson) plus its penalty offset column, for the reward preset `exploration_hard`
# (env kwargs: rewards=exploration_hard, reward_floor=-5; the floor is boxpush2d's choice).
#
#   lesson               1    2    3    4    5    6    7
#   reward threshold     1    2    2.5  2.8  3    3.5  4
#   n_obstacles          8    10   13   15   17   18   20
#   min_spawn_distance   6    6    4    4    3    3    2     [m]
#   target_distance      25   28   30   33   35   37   40    [m]
#   penalty_offset       0.5  1.5  2    2.5  2.5  2.5  2.5
#
# As in curriculum.yaml: the last lesson's threshold is omitted (a last lesson never completes),
# min_lesson_length 100 and signal_smoothing are our choices, behavior is ignored by boxpush2d.

environment_parameters:
  scene_params.n_obstacles:
    curriculum:
      - name: Lesson1
        completion_criteria: {measure: reward, behavior: Explore, threshold: 1, min_lesson_length: 100, signal_smoothing: true}
        value: 8
      - name: Lesson2
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2, min_lesson_length: 100, signal_smoothing: true}
        value: 10
      - name: Lesson3
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.5, min_lesson_length: 100, signal_smoothing: true}
        value: 13
      - name: Lesson4
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.8, min_lesson_length: 100, signal_smoothing: true}
        value: 15
      - name: Lesson5
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3, min_lesson_length: 100, signal_smoothing: true}
        value: 17
      - name: Lesson6
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3.5, min_lesson_length: 100, signal_smoothing: true}
        value: 18
      - name: Lesson7
        value: 20
  scene_params.min_spawn_distance:
    curriculum:
      - name: Lesson1
        completion_criteria: {measure: reward, behavior: Explore, threshold: 1, min_lesson_length: 100, signal_smoothing: true}
        value: 6
      - name: Lesson2
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2, min_lesson_length: 100, signal_smoothing: true}
        value: 6
      - name: Lesson3
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.5, min_lesson_length: 100, signal_smoothing: true}
        value: 4
      - name: Lesson4
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.8, min_lesson_length: 100, signal_smoothing: true}
        value: 4
      - name: Lesson5
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3, min_lesson_length: 100, signal_smoothing: true}
        value: 3
      - name: Lesson6
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3.5, min_lesson_length: 100, signal_smoothing: true}
        value: 3
      - name: Lesson7
        value: 2
  scene_params.target_distance:
    curriculum:
      - name: Lesson1
        completion_criteria: {measure: reward, behavior: Explore, threshold: 1, min_lesson_length: 100, signal_smoothing: true}
        value: 25
      - name: Lesson2
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2, min_lesson_length: 100, signal_smoothing: true}
        value: 28
      - name: Lesson3
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.5, min_lesson_length: 100, signal_smoothing: true}
        value: 30
      - name: Lesson4
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.8, min_lesson_length: 100, signal_smoothing: true}
        value: 33
      - name: Lesson5
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3, min_lesson_length: 100, signal_smoothing: true}
        value: 35
      - name: Lesson6
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3.5, min_lesson_length: 100, signal_smoothing: true}
        value: 37
      - name: Lesson7
        value: 40
  reward_params.penalty_offset:
    curriculum:
      - name: Lesson1
        completion_criteria: {measure: reward, behavior: Explore, threshold: 1, min_lesson_length: 100, signal_smoothing: true}
        value: 0.5
      - name: Lesson2
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2, min_lesson_length: 100, signal_smoothing: true}
        value: 1.5
      - name: Lesson3
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.5, min_lesson_length: 100, signal_smoothing: true}
        value: 2
      - name: Lesson4
        completion_criteria: {measure: reward, behavior: Explore, threshold: 2.8, min_lesson_length: 100, signal_smoothing: true}
        value: 2.5
      - name: Lesson5
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3, min_lesson_length: 100, signal_smoothing: true}
        value: 2.5
      - name: Lesson6
        completion_criteria: {measure: reward, behavior: Explore, threshold: 3.5, min_lesson_length: 100, signal_smoothing: true}
        value: 2.5
      - name: Lesson7
        value: 2.5

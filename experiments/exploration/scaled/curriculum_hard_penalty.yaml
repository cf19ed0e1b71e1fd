# curriculum_hard_penalty.yaml with its distances scaled by 0.5; written by
#   python experiments/exploration/scale_curriculum.py experiments/exploration/curriculum_hard_penalty.yaml 0.5 --out experiments/exploration/scaled/curriculum_hard_penalty.yaml
environment_parameters:
  scene_params.n_obstacles:
    curriculum:
    - name: Lesson1
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 1
        min_lesson_length: 100
        signal_smoothing: true
      value: 8
    - name: Lesson2
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2
        min_lesson_length: 100
        signal_smoothing: true
      value: 10
    - name: Lesson3
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 13
    - name: Lesson4
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.8
        min_lesson_length: 100
        signal_smoothing: true
      value: 15
    - name: Lesson5
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3
        min_lesson_length: 100
        signal_smoothing: true
      value: 17
    - name: Lesson6
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 18
    - name: Lesson7
      value: 20
  scene_params.min_spawn_distance:
    curriculum:
    - name: Lesson1
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 1
        min_lesson_length: 100
        signal_smoothing: true
      value: 3.0
    - name: Lesson2
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2
        min_lesson_length: 100
        signal_smoothing: true
      value: 3.0
    - name: Lesson3
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 2.0
    - name: Lesson4
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.8
        min_lesson_length: 100
        signal_smoothing: true
      value: 2.0
    - name: Lesson5
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3
        min_lesson_length: 100
        signal_smoothing: true
      value: 1.5
    - name: Lesson6
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 1.5
    - name: Lesson7
      value: 1.0
  scene_params.target_distance:
    curriculum:
    - name: Lesson1
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 1
        min_lesson_length: 100
        signal_smoothing: true
      value: 12.5
    - name: Lesson2
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2
        min_lesson_length: 100
        signal_smoothing: true
      value: 14.0
    - name: Lesson3
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 15.0
    - name: Lesson4
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.8
        min_lesson_length: 100
        signal_smoothing: true
      value: 16.5
    - name: Lesson5
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3
        min_lesson_length: 100
        signal_smoothing: true
      value: 17.5
    - name: Lesson6
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 18.5
    - name: Lesson7
      value: 20.0
  reward_params.penalty_offset:
    curriculum:
    - name: Lesson1
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 1
        min_lesson_length: 100
        signal_smoothing: true
      value: 0.5
    - name: Lesson2
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2
        min_lesson_length: 100
        signal_smoothing: true
      value: 1.5
    - name: Lesson3
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 2
    - name: Lesson4
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 2.8
        min_lesson_length: 100
        signal_smoothing: true
      value: 2.5
    - name: Lesson5
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3
        min_lesson_length: 100
        signal_smoothing: true
      value: 2.5
    - name: Lesson6
      completion_criteria:
        measure: reward
        behavior: Explore
        threshold: 3.5
        min_lesson_length: 100
        signal_smoothing: true
      value: 2.5
    - name: Lesson7
      value: 2.5

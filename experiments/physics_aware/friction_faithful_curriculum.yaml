# A floor-width curriculum for the faithful friction task (friction_faithful.yaml), boxpush2d's
# choice (seed 000 trains without one): the push is short on a 9.5 m floor (the narrowest the bands
# and a 2.5 m region 1.5 m from the boundary allow), longer on 12 m, then the task's own 14 m. The
# bands, the region's distance from the boundary and the rewards are the same in every lesson; a
# lesson ends when the smoothed success rate of the last 200 episodes exceeds 0.7. The evaluation is
# on the full task (eval.follow_curriculum: false).
environment_parameters:
  scene_params.arena:
    curriculum:
      - name: Short
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [9.5, 8.0]
      - name: Middle
        completion_criteria: {measure: success_rate, threshold: 0.7, min_lesson_length: 200}
        value: [12.0, 8.0]
      - name: Full
        value: [14.0, 8.0]

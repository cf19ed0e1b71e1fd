# A pilot of the faithful reward-term study (faithful.yaml: the paper's four terms, no success
# bonus, orientation in success, the 6 x 3 box, continuous actions, the agent spawned to wander):
# does the full set of terms learn the task within 1M steps, with and without the Push-v0 recipe's
# distance and orientation curriculum (boxpush2d's choice; the evaluation is on the full task), and
# with that curriculum and the recipe's `approach` shaping (a fifth term, the agent's progress towards
# the box: boxpush2d's, not the paper's)?
# One seed each; the study proper drops each term in turn, 5 seeds.
# Second round (none of the three learned in 1M steps): full_curriculum_goal_in_agent adds the goal's
# place in the agent's frame to the observation (`goal_in_agent`: the policy need not compose the
# box's frame with its own, the change that let the physics study's faithful friction task learn,
# ../physics_aware/friction_faithful_probes.yaml) and runs 6M steps.
#   boxpush2d ablate experiments/box_manipulation/faithful_pilot.yaml --out experiments/box_manipulation/faithful_pilot --workers 2
#   boxpush2d report experiments/box_manipulation/faithful_pilot
name: box_faithful_pilot
base: faithful.yaml
seeds: [0]
baseline: full
variants:
  full: {}
  full_curriculum: {curriculum: configs/push_curriculum.yaml}
  full_curriculum_approach:
    curriculum: configs/push_curriculum.yaml
    rewards: {forward: 1.0, orientation: 0.05, collision: -1.0, time: -1.0, approach: 0.5}
  full_curriculum_goal_in_agent:
    curriculum: configs/push_curriculum.yaml
    env.kwargs.observation: [goal_in_box, orientation, box_in_agent, agent_velocity, agent_rays, box_rays, goal_in_agent]
    total_timesteps: 6000000
eval: {episodes: 50}
metrics: [success_rate, time_to_goal, collisions, final_orientation_error, final_position_error]

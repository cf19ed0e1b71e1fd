# Probes of the training recipe for the faithful friction task (friction_faithful.yaml), one seed
# each, 2M steps: the pilot (base) learned to 0.1-0.33 success on the 14 m floor and never passed
# its curriculum's first lesson (0.7 on 9.5 m). All variants are boxpush2d's choices:
#   scaled    the slides' rewards times 0.1 (the same optimum, smaller value targets);
#   approach  plus the agent's approach to the box (1 per m, times 0.5): it pays for reaching the
#             box, not for any way of the box to the region;
#   gamma_099 a shorter horizon;
#   wide_net  256 x 2 units instead of 64 x 2.
# Second round (all five of the first stayed at 0.0-0.33 on the 14 m floor, mostly an agent that never
# reaches the box):
#   goal_in_agent   the region's centre in the agent's frame added to the state (the policy need not
#                   compose the box's frame with the agent's);
#   goal_in_agent_long  the same, 6M steps.
#   boxpush2d ablate experiments/physics_aware/friction_faithful_probes.yaml --out experiments/physics_aware/friction_faithful/probes --workers 1
name: friction_faithful_probes
base: friction_faithful.yaml
seeds: [0]
baseline: base
variants:
  base: {}
  scaled:
    rewards: {success: 1.0, wall_collision: -1.0, pushing: -0.05, not_pushing: -0.1}
  approach:
    rewards: {preset: friction_basic, approach: 0.5}
  gamma_099: {hyperparameters.gamma: 0.99}
  wide_net: {network.hidden_units: 256}
  goal_in_agent:
    env.kwargs.observation: [goal_in_box, box_in_agent, box_position, agent_velocity, goal_in_agent]
  goal_in_agent_long:
    env.kwargs.observation: [goal_in_box, box_in_agent, box_position, agent_velocity, goal_in_agent]
    total_timesteps: 6000000
eval: {episodes: 50}
metrics: [success_rate, low_band_fraction, energy, time_to_goal, collisions]

# Friction bands: basic (a flat cost per pushing step) against energy-aware (the adaptive energy cost
# -0.5 c(t) in its place). Run, report, and the per-episode alpha(tau) and energy:
#   boxpush2d ablate experiments/physics_aware/friction_study.yaml --out experiments/physics_aware/friction
#   boxpush2d report experiments/physics_aware/friction
#   python experiments/eval_grid.py experiments/physics_aware/friction --cell 'own={}' --episodes 100 \
#     --metrics success_rate,low_band_fraction,energy --keep success,energy,low_band_fraction \
#     --out experiments/physics_aware/friction/episodes.json
#   python experiments/physics_aware/figures.py
name: friction_bands
base: friction.yaml
seeds: [0, 1, 2, 3, 4]
baseline: basic
variants:
  basic: {}
  energy_aware:
    rewards: {success: 10.0, wall_collision: -10.0, energy: -0.5, not_pushing: -1.0, forward: 1.0, approach: 1.0}
eval: {episodes: 100}
metrics: [success_rate, energy, low_band_fraction, time_to_goal, collisions]

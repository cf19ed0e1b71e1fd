# Variable mass: basic (100 on success) against energy-aware (100 (1 - c(tau)/2) on success), trained
# on configurations {0, 1, 2, 4, 5, 6, 8, 10, 13, 15}, evaluated on all 16:
#   boxpush2d ablate experiments/physics_aware/mass_study.yaml --out experiments/physics_aware/mass
#   boxpush2d report experiments/physics_aware/mass
#   python experiments/eval_grid.py experiments/physics_aware/mass \
#     --cell 'c0={"scene_params": {"configurations": null, "configuration": 0}}' \
#     --cell 'c1={"scene_params": {"configurations": null, "configuration": 1}}' \
#     --cell 'c2={"scene_params": {"configurations": null, "configuration": 2}}' \
#     --cell 'c3={"scene_params": {"configurations": null, "configuration": 3}}' \
#     --cell 'c4={"scene_params": {"configurations": null, "configuration": 4}}' \
#     --cell 'c5={"scene_params": {"configurations": null, "configuration": 5}}' \
#     --cell 'c6={"scene_params": {"configurations": null, "configuration": 6}}' \
#     --cell 'c7={"scene_params": {"configurations": null, "configuration": 7}}' \
#     --cell 'c8={"scene_params": {"configurations": null, "configuration": 8}}' \
#     --cell 'c9={"scene_params": {"configurations": null, "configuration": 9}}' \
#     --cell 'c10={"scene_params": {"configurations": null, "configuration": 10}}' \
#     --cell 'c11={"scene_params": {"configurations": null, "configuration": 11}}' \
#     --cell 'c12={"scene_params": {"configurations": null, "configuration": 12}}' \
#     --cell 'c13={"scene_params": {"configurations": null, "configuration": 13}}' \
#     --cell 'c14={"scene_params": {"configurations": null, "configuration": 14}}' \
#     --cell 'c15={"scene_params": {"configurations": null, "configuration": 15}}' \
#     --episodes 20 --metrics success_rate,heavy_pushed_rate --out experiments/physics_aware/mass/configurations.json
name: variable_mass
base: mass.yaml
seeds: [0, 1, 2, 3, 4]
baseline: basic
variants:
  basic: {}
  energy_aware: {rewards: {preset: mass_energy}}
eval: {episodes: 100}
metrics: [success_rate, heavy_pushed_rate, energy, time_to_goal]

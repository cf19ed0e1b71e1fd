#!/usr/bin/env bash
# Train configs/push_sparse.yaml (the Push-v0 recipe) for seeds 0-4, two runs at a time, resumable:
# rerun the same command after any interruption and each run continues from its last checkpoint
# (`boxpush2d train --resume`); finished runs are left alone. Then write the learning curve:
#
#   nohup bash experiments/benchmarks/push_sparse_seeds.sh > runs/push_sparse.log 2>&1 &
#   python experiments/benchmarks/learning_curve.py --runs runs/push_sparse/seed_* \
#       --keep experiments/benchmarks/push_sparse --target 0.9 \
#       --json experiments/benchmarks/push_sparse_curve.json --png experiments/benchmarks/push_sparse_curve.png
set -uo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-.venv/bin}
SEEDS=${SEEDS:-0 1 2 3 4}
PARALLEL=${PARALLEL:-2}
BUDGET=${BUDGET:-}  # timesteps per run, if not the config's total_timesteps
RUNS=${RUNS:-runs}  # where the run folders go; one outside the checkout survives a fresh clone
run() {
  local dir="$RUNS/push_sparse/seed_$1"
  local budget=()
  if [ -n "$BUDGET" ]; then budget=(--total-timesteps "$BUDGET"); fi
  if [ -f "$dir/summary.json" ]; then echo "seed $1: finished"; return; fi
  if [ -f "$dir/config.yaml" ]; then
    "$BIN/python" -m boxpush2d train configs/push_sparse.yaml --seed "$1" --run-dir "$dir" --resume --no-progress "${budget[@]}"
  else
    "$BIN/python" -m boxpush2d train configs/push_sparse.yaml --seed "$1" --run-dir "$dir" --no-progress "${budget[@]}"
  fi
}
running=0
for s in $SEEDS; do
  run "$s" &
  running=$((running + 1))
  if [ "$running" -ge "$PARALLEL" ]; then wait -n; running=$((running - 1)); fi
done
wait

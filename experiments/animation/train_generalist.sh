#!/usr/bin/env bash
# Train the generalist push and navigation policies (configs/{push,navigate}_generalist.yaml, millions of
# steps) in the background, resumable: every call continues each run from its last checkpoint
# (`boxpush2d train --resume`, a checkpoint every 100k steps), so after any interruption just run it again.
# When a run finishes, its model.zip, config.yaml and summary.json are copied to
# experiments/animation/policies/generalist_<role>/, where `boxpush2d animate` (style "generalist") finds them.
#
#   bash experiments/animation/train_generalist.sh            # both roles, one after the other, in the background
#   bash experiments/animation/train_generalist.sh push       # one role
#   tail -f runs/animation/generalist.log                     # follow it
#   kill -- -"$(cat runs/animation/generalist.pid)"           # stop it and its training (resume: run it again)
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-.venv/bin}
BUDGET=${BUDGET:-}  # timesteps per run, if not the config's total_timesteps (stop early: BUDGET=<last checkpoint>)
RUNS=${RUNS:-runs}  # where the run folders go; one outside the checkout survives a fresh clone
roles=("${@:-push navigate}")
mkdir -p "$RUNS/animation"
log=$RUNS/animation/generalist.log

run_role() {
  local role=$1 run="$RUNS/animation/${1}_generalist" dest="experiments/animation/policies/generalist_${1}"
  if [[ -f "$run/model.zip" && -f "$run/summary.json" ]]; then
    echo "$(date -u +%FT%TZ) $role: finished earlier ($run)"
  else
    echo "$(date -u +%FT%TZ) $role: training (resuming from the last checkpoint if there is one)"
    local budget=()
    if [ -n "$BUDGET" ]; then budget=(--total-timesteps "$BUDGET"); fi
    "$BIN/boxpush2d" train "experiments/animation/configs/${role}_generalist.yaml" --run-dir "$run" --resume --no-progress \
      "${budget[@]}"
  fi
  mkdir -p "$dest"
  cp "$run/model.zip" "$run/config.yaml" "$run/summary.json" "$dest/"
  echo "$(date -u +%FT%TZ) $role: copied to $dest"
}

if [[ "${FOREGROUND:-}" != 1 ]]; then  # relaunch under nohup: it survives the terminal closing
  FOREGROUND=1 setsid nohup bash "$0" "$@" >>"$log" 2>&1 &
  echo $! > "$RUNS/animation/generalist.pid"
  echo "training in the background (pid $(cat "$RUNS/animation/generalist.pid")); log: $log"
  exit 0
fi
for role in ${roles[@]}; do run_role "$role"; done
echo "$(date -u +%FT%TZ) done; measure them: see 'Delivery' in experiments/animation/README.md"

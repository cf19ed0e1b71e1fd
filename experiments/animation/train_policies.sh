#!/usr/bin/env bash
# Train the push and navigation policies of every animation style and copy each run's model.zip and
# config.yaml (what `boxpush2d animate --style NAME` loads) to experiments/animation/policies/<style>_<role>/.
# Two runs at a time; about 2 minutes per run on a 2-core machine.
#
#   bash experiments/animation/train_policies.sh            # all styles
#   bash experiments/animation/train_policies.sh default    # one style
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${BIN:-.venv/bin}
styles=("${@:-default careful hasty}")
for style in ${styles[@]}; do
  for role in push navigate; do
    (
      rm -rf "runs/animation/${role}_${style}"  # a fresh run each time
      "$BIN/boxpush2d" train "experiments/animation/configs/${role}_${style}.yaml" \
        --run-dir "runs/animation/${role}_${style}" --no-progress
      dest="experiments/animation/policies/${style}_${role}"
      mkdir -p "$dest"
      cp "runs/animation/${role}_${style}/model.zip" "runs/animation/${role}_${style}/config.yaml" \
        "runs/animation/${role}_${style}/summary.json" "$dest/"
    ) &
  done
  wait
done

"""Ship one checkpoint of a training run as an animation policy folder (model.zip, config.yaml,
summary.json), as `boxpush2d animate` and `fit` read it.

The summary holds the checkpoint's step count, the run it came from, the run's evaluation row at that
step (eval.csv, as `final_eval`) and this command, so the shipped figures are the run's own:

    python experiments/animation/ship_policy.py RUN_DIR 1000000 experiments/animation/policies/generalist_push
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", type=Path, help="the training run's folder")
    p.add_argument("timesteps", type=int, help="which checkpoint (its step count)")
    p.add_argument("dest", type=Path)
    args = p.parse_args(argv)

    from boxpush2d.files import RunDir, write_text_atomic

    run = RunDir(args.run)
    model = run.root / "checkpoints" / f"model_{args.timesteps:012d}.zip"
    if not model.is_file():
        sys.exit(f"{model}: no such checkpoint")
    with run.eval_csv.open() as f:
        rows = [r for r in csv.DictReader(f) if abs(int(r["timesteps"]) - args.timesteps) < 1024]
    if not rows:
        sys.exit(f"{run.eval_csv}: no evaluation at {args.timesteps} steps")
    args.dest.mkdir(parents=True, exist_ok=True)
    shutil.copy(model, args.dest / "model.zip")
    shutil.copy(run.config, args.dest / "config.yaml")
    summary = {
        "command": " ".join(["python", "experiments/animation/ship_policy.py", *sys.argv[1:]]),
        "timesteps": args.timesteps,
        "run": str(run.root),
        "wall_seconds": None,  # the run's clock covers its whole budget, not this checkpoint's
        # the shape of `boxpush2d train`'s summary: this checkpoint's evaluation is the policy's
        "final_eval": {k: float(v) for k, v in rows[-1].items()},
    }
    write_text_atomic(args.dest / "summary.json", json.dumps(summary, indent=2))
    print(f"{args.dest}: checkpoint {args.timesteps} of {run.root}")


if __name__ == "__main__":
    main()

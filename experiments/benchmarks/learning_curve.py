"""Learning curve of one run config over several seeds: success on the full task against steps.

Each run directory is one seed of `boxpush2d train CONFIG --seed S --run-dir DIR`; its eval.csv (the
trainer's deterministic evaluation on the shared evaluation scenes) gives the curve, its progress.csv
the training wall time at each step (evaluation time is not counted). The script copies what it reads
into --keep (small files only: config, eval.csv, progress.csv, summary.json), so that the figure can
be regenerated from the committed copies with --runs pointing there. Usage:

    python experiments/benchmarks/learning_curve.py --runs runs/push_sparse/seed_* \
        --keep experiments/benchmarks/push_sparse --target 0.9 \
        --json experiments/benchmarks/push_sparse_curve.json --png experiments/benchmarks/push_sparse_curve.png
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from boxpush2d.ablation.stats import aggregate_curves, iqm
from boxpush2d.files import RunDir

KEPT = ("config.yaml", "eval.csv", "progress.csv", "summary.json", "curriculum.csv")


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


def _train_seconds(run: Path) -> tuple[np.ndarray, np.ndarray]:
    """(timesteps, seconds of training) from SB3's progress CSVs, earlier parts of a resumed run first."""
    steps, secs = RunDir(run).training_seconds()
    return np.array(steps), np.array(secs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=Path, nargs="+", required=True)
    ap.add_argument("--keep", type=Path, help="copy each run's small files to KEEP/<run name>/")
    ap.add_argument("--target", type=float, default=0.9)
    ap.add_argument("--json", type=Path, required=True)
    ap.add_argument("--png", type=Path)
    ap.add_argument(
        "--metric", default="success_rate", help="the eval.csv column (e.g. delivered_fraction of a multi-agent run)"
    )
    args = ap.parse_args()

    seeds = {}
    run_dirs = {}
    curve_rows = []
    for run in sorted(args.runs):
        if args.keep is not None and args.keep.resolve() not in run.resolve().parents:
            dest = args.keep / run.name
            dest.mkdir(parents=True, exist_ok=True)
            for name in KEPT:
                if (run / name).exists():
                    shutil.copy2(run / name, dest / name)
            for part in run.glob("progress.until_*.csv"):
                shutil.copy2(part, dest / part.name)
        run_dirs[run.name] = run
        metric = args.metric
        evals = [r for r in _rows(run / "eval.csv") if r.get(metric) not in (None, "", "nan")]
        steps = [int(r["timesteps"]) for r in evals]
        success = [float(r[metric]) for r in evals]
        t_steps, t_secs = _train_seconds(run)
        reached = next((s for s, v in zip(steps, success, strict=True) if v >= args.target), None)
        seeds[run.name] = {
            "timesteps": steps,
            metric: success,
            "timesteps_to_target": reached,
            "train_seconds_to_target": float(np.interp(reached, t_steps, t_secs)) if reached and t_steps.size else None,
            "train_seconds": float(t_secs[-1]) if t_secs.size else None,
        }
        curve_rows += [("all", run.name, s, metric, v) for s, v in zip(steps, success, strict=True)]
    band = aggregate_curves(curve_rows)["all"][metric]
    grid = band["timesteps"]
    # IQM over the seeds at each evaluation step they share (the aggregate)
    by_step = {int(t): [seeds[k][metric][seeds[k]["timesteps"].index(int(t))]
                        for k in seeds if int(t) in seeds[k]["timesteps"]] for t in grid}  # fmt: skip
    iqms = {t: iqm(v) for t, v in by_step.items() if len(v) == len(seeds)}
    first = next((t for t in sorted(iqms) if iqms[t] >= args.target), None)
    # the same over the seeds that finished their budget (a summary.json), while others still run
    done = [k for k in seeds if (run_dirs[k] / "summary.json").exists()]
    done_iqms = {int(t): iqm([seeds[k][metric][seeds[k]["timesteps"].index(int(t))] for k in done])
                 for t in grid if done and all(int(t) in seeds[k]["timesteps"] for k in done)}  # fmt: skip
    result = {
        "metric": args.metric,
        "target": args.target,
        "n_seeds": len(seeds),
        "iqm_by_timesteps": iqms,
        "iqm_timesteps_to_target": first,
        "best_iqm": max(iqms.values()) if iqms else None,
        "finished_seeds": done,
        "finished_iqm_by_timesteps": done_iqms,
        "finished_iqm_timesteps_to_target": next((t for t in sorted(done_iqms) if done_iqms[t] >= args.target), None),
        "mean_band": {k: [float(x) for x in v] for k, v in band.items()},
        "seeds": seeds,
        "command": "python " + " ".join(sys.argv),
    }
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=2, default=float) + "\n")
    if args.png is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
        for s in seeds.values():
            ax.plot(s["timesteps"], s[metric], color="0.75", lw=0.8)
        ax.fill_between(grid, band["ci_low"], band["ci_high"], alpha=0.3, label="mean, 95% bootstrap CI")
        ax.plot(grid, band["mean"], lw=1.5)
        if iqms:
            ax.plot(sorted(iqms), [iqms[t] for t in sorted(iqms)], "k--", lw=1.2, label="IQM over all seeds")
        if done_iqms and len(done) < len(seeds):
            ax.plot(sorted(done_iqms), [done_iqms[t] for t in sorted(done_iqms)], "k:", lw=1.2,
                    label=f"IQM over the {len(done)} finished seeds")  # fmt: skip
        ax.axhline(args.target, color="r", lw=0.8, ls=":")
        ax.set(xlabel="timesteps", ylabel=f"{metric.replace('_', ' ')} (full task)", ylim=(-0.02, 1.02),
               title=f"{len(seeds)} seeds ({len(done)} finished); thin lines: each seed")  # fmt: skip
        ax.legend(loc="upper left", fontsize=8)
        fig.tight_layout()
        args.png.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.png)


if __name__ == "__main__":
    main()

"""Evaluate every finished run of a study on a grid of scene settings; per variant and cell, means with
95% bootstrap CIs across seeds. For findings the study's own evaluation does not cover: a policy tested
on box sizes or mass configurations it was (or was not) trained on, or on other scenes.

python experiments/eval_grid.py STUDY_DIR --cell NAME='{"scene_params": {...}}' ... --episodes N --out FILE.json

Each cell is merged into the run's env kwargs (`scene_params` key by key). The JSON holds, per variant
and cell, every metric's {mean, ci_low, ci_high, n} over seeds and the per-run values; a Markdown table
of the chosen metrics goes to FILE.md beside it.
"""

from __future__ import annotations

import argparse
import json
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from boxpush2d.ablation.stats import summarise
from boxpush2d.ablation.store import Store


def merge(kwargs: dict[str, Any], cell: dict[str, Any]) -> dict[str, Any]:
    out = {**kwargs, **{k: v for k, v in cell.items() if k != "scene_params"}}
    if "scene_params" in cell:
        out["scene_params"] = {**(kwargs.get("scene_params") or {}), **cell["scene_params"]}
    return out


def evaluate_run(
    run_dir: str, cells: dict[str, dict], episodes: int, seed: int, wall: float | None, keep: list[str]
) -> dict:
    import torch

    from boxpush2d.training.evaluate import evaluate, load_policy

    torch.set_num_threads(1)
    env_id, kwargs, policy = load_policy(Path(run_dir), None, None)
    out = {}
    for name, cell in cells.items():
        rows, agg, _ = evaluate(env_id, merge(kwargs, cell), policy, episodes, seed, wall)
        out[name] = {"aggregate": agg, "episodes": [{k: r.get(k) for k in keep} for r in rows] if keep else []}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_dir", type=Path)
    ap.add_argument("--cell", action="append", required=True, help="NAME=JSON of env kwargs to merge")
    ap.add_argument("--episodes", type=int, default=50)
    ap.add_argument("--seed", type=int, default=20_000)
    ap.add_argument("--wall", type=float, default=None)
    ap.add_argument("--metrics", default="success_rate")
    ap.add_argument("--keep", default="", help="per-episode metrics to store, comma-separated")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    cells = {}
    for item in args.cell:
        name, sep, text = item.partition("=")
        if not sep:
            raise SystemExit(f"--cell '{item}': expected NAME=JSON")
        cells[name] = json.loads(text)
    with Store(args.study_dir / "results.sqlite") as store:
        runs = store.runs("done")
    if not runs:
        raise SystemExit(f"{args.study_dir}: no finished runs")
    keep = [k for k in args.keep.split(",") if k]
    with ProcessPoolExecutor(args.workers) as pool:
        futures = [pool.submit(evaluate_run, r.run_dir, cells, args.episodes, args.seed, args.wall, keep) for r in runs]
        results = [f.result() for f in futures]
    per_run = [
        {"variant": r.variant, "seed": r.seed, "run": r.id, "cells": res} for r, res in zip(runs, results, strict=True)
    ]
    variants = sorted({r.variant for r in runs})
    # the study report's statistics (ratio metrics such as CPT as the ratio of the means over seeds)
    rows = [(p["variant"], p["seed"], cell, m, x if isinstance(x, int | float) else None)
            for p in per_run for cell in cells for m, x in p["cells"][cell]["aggregate"].items()]  # fmt: skip
    cells_of = summarise(rows, None)
    summary: dict[str, dict[str, dict[str, dict[str, float]]]] = {
        v: {
            cell: {m: {k: c[k] for k in ("mean", "ci_low", "ci_high", "n")} for m, c in sorted(by_m.items())}
            for cell, by_m in cells_of[v].items()
        }
        for v in variants
    }
    command = "python experiments/eval_grid.py " + " ".join(
        [str(args.study_dir)]
        + [f"--cell '{c}'" for c in args.cell]
        + [f"--episodes {args.episodes}", f"--seed {args.seed}", f"--metrics {args.metrics}"]
        + ([f"--keep {args.keep}"] if keep else [])
        + [f"--out {args.out}"]
        + ([f"--wall {args.wall}"] if args.wall else [])
    )
    doc = {"command": command, "cells": cells, "episodes": args.episodes, "summary": summary, "runs": per_run}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(doc, indent=1, default=lambda x: None))
    lines = [f"Written by `{command}`.", ""]
    for m in args.metrics.split(","):
        lines += [f"**{m}** (mean [95% CI] over seeds, {args.episodes} episodes each)", ""]
        lines += ["| variant | " + " | ".join(cells) + " |", "|---" * (len(cells) + 1) + "|"]
        for v in variants:
            cols = []
            for cell in cells:
                s = summary[v][cell].get(m)
                cols.append(
                    "–" if s is None else f"{s['mean']:.2f} [{s['ci_low']:.2f}, {s['ci_high']:.2f}] (n={s['n']})"
                )
            lines.append(f"| {v} | " + " | ".join(cols) + " |")
        lines.append("")
    args.out.with_suffix(".md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()

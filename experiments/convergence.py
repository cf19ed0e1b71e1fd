"""Convergence speed per variant of a study, from the learning curves in its results store.

python experiments/convergence.py STUDY_DIR [--metric success_rate] [--threshold 0.6] --out FILE.json

Per run: the first evaluated timestep at which the metric reaches the threshold (runs that never do
are counted apart, not given a number), and the area under the learning curve (the mean of the
metric over the evaluations, which needs no threshold). Per variant: means with 95% bootstrap CIs
over seeds. A Markdown table goes to FILE.md.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

from boxpush2d.ablation.stats import mean_ci
from boxpush2d.ablation.store import Store


def interval(e: dict, digits: int = 2) -> str:
    return f"{e['value']:.{digits}f} [{e['low']:.{digits}f}, {e['high']:.{digits}f}]"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_dir", type=Path)
    ap.add_argument("--metric", default="success_rate")
    ap.add_argument("--threshold", type=float, default=0.6)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    with Store(args.study_dir / "results.sqlite") as store:
        curves: dict[tuple[str, int], list[tuple[int, float]]] = defaultdict(list)
        for variant, seed, step, metric, value in store.curves():
            if metric == args.metric and value is not None:
                curves[(variant, seed)].append((step, value))
    per_variant: dict[str, list[dict]] = defaultdict(list)
    for (variant, seed), points in sorted(curves.items()):
        points.sort()
        reached = next((s for s, v in points if v >= args.threshold), None)
        per_variant[variant].append(
            {
                "seed": seed,
                "reached_at": reached,
                "auc": float(np.mean([v for _, v in points])),
                "final": points[-1][1],
                "budget": points[-1][0],
            }  # fmt: skip
        )
    command = (
        f"python experiments/convergence.py {args.study_dir} --metric {args.metric} "
        f"--threshold {args.threshold} --out {args.out}"
    )
    summary = {}
    lines = [
        f"Written by `{command}`.",
        "",
        f"| variant | runs reaching {args.metric} >= {args.threshold} | timesteps to reach it (those runs) "
        f"| area under the curve | final evaluation |",
        "|---|---|---|---|---|",
    ]
    for v in sorted(per_variant):
        rows = per_variant[v]
        hit = [r["reached_at"] for r in rows if r["reached_at"] is not None]
        s = {
            "reached": f"{len(hit)}/{len(rows)}",
            "timesteps_to_threshold": mean_ci(hit)._asdict(),
            "auc": mean_ci([r["auc"] for r in rows])._asdict(),
            "final": mean_ci([r["final"] for r in rows])._asdict(),
            "runs": rows,
        }
        summary[v] = s

        lines.append(
            f"| {v} | {s['reached']} | {interval(s['timesteps_to_threshold'], 0) if hit else '–'} | {interval(s['auc'])} "
            f"| {interval(s['final'])} |"
        )
    doc = {"command": command, "metric": args.metric, "threshold": args.threshold, "variants": summary}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(doc, indent=1, default=lambda x: None))
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

"""Write PROBES.md: one row per probe of the Push-v0 recipe search, from the committed runs.

Each probe is a run config in probes/ trained with

    boxpush2d train experiments/push_recipe/probes/NAME.yaml --run-dir runs/probes/NAME

and its small files (config.yaml, eval.csv, progress.csv, summary.json, curriculum.csv) copied to
results/NAME/ by `python experiments/push_recipe/summarize.py --collect runs/probes`. Every number in
PROBES.md comes from those files; every evaluation is on the full Push-v0 task at its defaults.

    python experiments/push_recipe/summarize.py [--collect runs/probes]
"""

from __future__ import annotations

import argparse
import csv
import shutil
from pathlib import Path

HERE = Path(__file__).parent
KEPT = ("config.yaml", "eval.csv", "progress.csv", "summary.json", "curriculum.csv")
# Why a probe stopped before its budget (the machine has two cores; probes made room for the seeds).
NOTES = {
    "p2_norm_approach": "stopped early to free a core: no success on the full task without the curriculum",
    "p3_curriculum": "continued as seed 0 of configs/push_sparse.yaml (the same recipe): "
    "experiments/benchmarks/push_sparse/seed_0",
    "p4_curriculum_no_norm": "stopped after its fourth evaluation to free a core",
}


def _rows(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with path.open() as f:
        return list(csv.DictReader(f))


def _what(probe: str) -> str:
    """The probe's own description: the comment at the top of its config, joined."""
    lines = []
    for line in (HERE / "probes" / f"{probe}.yaml").read_text().splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("# ").strip())
    return " ".join(lines)


def _fmt(x: str | float | None, digits: int = 2) -> str:
    try:
        return f"{float(x):.{digits}f}"
    except (TypeError, ValueError):
        return "-"


def collect(runs: Path) -> None:
    for run in sorted(p for p in runs.iterdir() if p.is_dir()):
        if not (HERE / "probes" / f"{run.name}.yaml").exists():
            continue
        dest = HERE / "results" / run.name
        dest.mkdir(parents=True, exist_ok=True)
        for name in KEPT:
            if (run / name).exists():
                shutil.copy2(run / name, dest / name)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--collect", type=Path, help="copy the probes' small files from this runs folder first")
    args = ap.parse_args()
    if args.collect is not None:
        collect(args.collect)
    lines = [
        "# Push-v0 recipe probes",
        "",
        "Written by `python experiments/push_recipe/summarize.py` from `results/*/eval.csv`; each probe's",
        "command is `boxpush2d train experiments/push_recipe/probes/NAME.yaml --run-dir runs/probes/NAME`.",
        "Success is the trainer's deterministic evaluation on the full task (30 shared scenes) at each",
        "evaluation step; errors are the final box position [m] and orientation [rad] errors.",
        "",
        "| probe | what it changes | timesteps | success at each eval | best | final pos. err. | final orient. err. "
        "| lesson reached | note |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for cfg in sorted((HERE / "probes").glob("p*.yaml")):
        probe = cfg.stem
        evals = _rows(HERE / "results" / probe / "eval.csv")
        if not evals:
            lines.append(f"| {probe} | {_what(probe)} | not run | | | | | | |")
            continue
        curve = " ".join(_fmt(r["success_rate"]) for r in evals)
        best = max(float(r["success_rate"]) for r in evals)
        last = evals[-1]
        lessons = _rows(HERE / "results" / probe / "curriculum.csv")
        lesson = f"{lessons[-1]['lesson_name']} at {int(lessons[-1]['timesteps']):,}" if lessons else "-"
        lines.append(
            f"| {probe} | {_what(probe)} | {int(last['timesteps']):,} | {curve} | {best:.2f} "
            f"| {_fmt(last['final_position_error'])} | {_fmt(last['final_orientation_error'])} | {lesson} "
            f"| {NOTES.get(probe, '')} |"
        )
    (HERE / "PROBES.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

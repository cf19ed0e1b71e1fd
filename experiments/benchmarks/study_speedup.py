"""Speed-up of a study on 2 local workers over 1: the same runs, fresh study directories.

python experiments/benchmarks/study_speedup.py --out experiments/benchmarks/study_speedup.json
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

import yaml

from boxpush2d.ablation.runner import run_study
from boxpush2d.ablation.store import Store

ROOT = Path(__file__).resolve().parents[2]


def write_study(path: Path, seeds: int, timesteps: int) -> Path:
    """The benchmark's study file: `seeds` runs of push_easy's full variant, `timesteps` each."""
    study = {
        "name": "speedup",
        "base": str(ROOT / "configs" / "push_easy.yaml"),
        "seeds": list(range(seeds)),
        "variants": {"full": {}},
        "overrides": {
            "total_timesteps": timesteps,
            "n_envs": 4,
            "eval.every": timesteps,
            "eval.episodes": 10,
            "checkpoint_every": timesteps,
        },  # fmt: skip
        "eval": {"episodes": 10},
    }
    path.write_text(yaml.safe_dump(study))
    return path


def timed_study(path: Path, out: Path, runs: int, **options: Any) -> tuple[float, Path]:
    """(wall seconds, study directory) of `run_study(path, out, **options)`, every one of its `runs` done."""
    t0 = time.perf_counter()
    out = run_study(path, out, progress=False, **options)
    seconds = time.perf_counter() - t0
    with Store(out / "results.sqlite") as store:
        assert store.counts()["done"] == runs, store.counts()
    return seconds, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--timesteps", type=int, default=16384)
    args = ap.parse_args()
    result = {"runs": args.seeds, "timesteps_per_run": args.timesteps, "cpus": os.cpu_count(), "workers": {}}
    with tempfile.TemporaryDirectory() as d:
        path = write_study(Path(d) / "study.yaml", args.seeds, args.timesteps)
        for workers in (1, 2):
            seconds, _ = timed_study(path, Path(d) / f"w{workers}", args.seeds, workers=workers)
            result["workers"][str(workers)] = round(seconds, 1)
            print(workers, "workers:", round(seconds, 1), "s", flush=True)
    result["speedup_2_over_1"] = round(result["workers"]["1"] / result["workers"]["2"], 2)
    result["command"] = "python experiments/benchmarks/study_speedup.py --out experiments/benchmarks/study_speedup.json"
    args.out.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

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

import yaml

from boxpush2d.ablation.runner import run_study
from boxpush2d.ablation.store import Store

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--timesteps", type=int, default=16384)
    args = ap.parse_args()
    study = {
        "name": "speedup",
        "base": str(ROOT / "configs" / "push_easy.yaml"),
        "seeds": list(range(args.seeds)),
        "variants": {"full": {}},
        "overrides": {
            "total_timesteps": args.timesteps,
            "n_envs": 4,
            "eval.every": args.timesteps,
            "eval.episodes": 10,
            "checkpoint_every": args.timesteps,
        },  # fmt: skip
        "eval": {"episodes": 10},
    }
    result = {"runs": args.seeds, "timesteps_per_run": args.timesteps, "cpus": os.cpu_count(), "workers": {}}
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "study.yaml"
        path.write_text(yaml.safe_dump(study))
        for workers in (1, 2):
            t0 = time.perf_counter()
            out = run_study(path, Path(d) / f"w{workers}", workers=workers, progress=False)
            seconds = time.perf_counter() - t0
            with Store(out / "results.sqlite") as store:
                assert store.counts()["done"] == args.seeds
            result["workers"][str(workers)] = round(seconds, 1)
            print(workers, "workers:", round(seconds, 1), "s", flush=True)
    result["speedup_2_over_1"] = round(result["workers"]["1"] / result["workers"]["2"], 2)
    result["command"] = "python experiments/benchmarks/study_speedup.py --out experiments/benchmarks/study_speedup.json"
    args.out.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

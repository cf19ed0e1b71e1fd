"""What one world's reset costs on the batched core, and how that grows with the number of worlds N.

    PYTHONPATH=. python experiments/benchmarks/reset_cost.py --json experiments/benchmarks/reset_cost.json

boxpush2d/Push-v0 at 12+12 rays on a core of N worlds (8, 64, 256): after a short random rollout,
worlds are reset one at a time (as autoreset does when one episode ends), `--resets` of them in
turn, and the wall time per reset is split into the core's `_refresh` (the fresh world's arrays
loaded, then the batch re-read) and the rest (the new scene drawn and validated, the world built in
the Space, its first observation).
Each figure is the median of `--repeats` rounds. A reset whose cost grows with N makes the reset
share of training grow with N (`boxpush2d bench`'s reset share).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.bench import env_kwargs
from boxpush2d.envs.core import Core
from boxpush2d.envs.vector import BatchedVectorEnv


def one_n(n: int, resets: int, repeats: int) -> dict[str, float]:
    venv = BatchedVectorEnv("boxpush2d/Push-v0", n, **env_kwargs(12))
    venv.reset(seed=0)
    venv.single_action_space.seed(0)
    for _ in range(20):
        venv.step(np.array([venv.single_action_space.sample() for _ in range(n)]))
    core = venv.core
    spent = {"refresh": 0.0}
    refresh = Core._refresh

    def timed(self):
        start = time.perf_counter()
        refresh(self)
        spent["refresh"] += time.perf_counter() - start

    Core._refresh = timed
    rounds = []
    try:
        for _ in range(repeats):
            spent["refresh"] = 0.0
            start = time.perf_counter()
            for k in range(resets):
                core.reset([k % n])
            wall = time.perf_counter() - start
            rounds.append((wall / resets, spent["refresh"] / resets))
    finally:
        Core._refresh = refresh
        venv.close()
    per_reset = statistics.median(r[0] for r in rounds)
    per_refresh = statistics.median(r[1] for r in rounds)
    return {"reset_ms": 1e3 * per_reset, "refresh_ms": 1e3 * per_refresh, "rest_ms": 1e3 * (per_reset - per_refresh)}


def _commit() -> str:
    """The commit of the boxpush2d package measured (PYTHONPATH may point at another checkout)."""
    where = Path(boxpush2d.__file__).parent
    out = subprocess.run(["git", "-C", str(where), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    return out.stdout.strip() or "unknown"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, nargs="+", default=[8, 64, 256])
    ap.add_argument("--resets", type=int, default=64)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    rows = {}
    for n in args.n:
        rows[str(n)] = one_n(n, args.resets, args.repeats)
        print(n, {k: round(v, 2) for k, v in rows[str(n)].items()}, flush=True)
    lo, hi = str(min(args.n)), str(max(args.n))
    result = {
        "env": "boxpush2d/Push-v0", "rays": "12+12", "rows": rows,
        f"reset_ms_{hi}_over_{lo}": rows[hi]["reset_ms"] / rows[lo]["reset_ms"],
        "commit": _commit(),
        "command": "python " + " ".join(sys.argv),
        "machine": {"python": platform.python_version()},
    }  # fmt: skip
    print(json.dumps({k: v for k, v in result.items() if k != "rows"}))
    if args.json:
        args.json.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()

"""Benchmark: the batched core's SB3 face at two commits, side by side in one run.

    PYTHONPATH=. python experiments/benchmarks/core_before_after.py --before REV [--after REV]
        [--measure steps|resets] [--envs 8 64] [--steps 2000] [--rounds 3]
        [--json experiments/benchmarks/core_before_after.json]

Checks out each commit into a temporary git worktree and, alternating between them round by round,
steps `boxpush2d/Push-v0` through `make_batched_vec_env` (the VecEnv PPO trains on) in a fresh
subprocess with seeded random discrete actions, resets included (each env's episode ends at its
`max_steps` or on success). Reports env steps per second per commit and N, the median over rounds,
and their ratio. Absolute speeds differ between machines and moments: only the ratio of one run
compares. `--measure resets` times resets instead: in a core of N worlds after a short rollout,
`--steps` single-world resets in turn with fixed seeds (as autoreset does them), as resets per second.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PROBE = """
import sys, time
import numpy as np
import torch
torch.set_num_threads(1)
import boxpush2d
from boxpush2d.envs.vector import make_batched_vec_env
n, steps = int(sys.argv[1]), int(sys.argv[2])
venv = make_batched_vec_env("boxpush2d/Push-v0", n, seed=0)
venv.reset()
acts = np.random.default_rng(0).integers(0, 6, (steps + 50, n))
for a in acts[:50]:
    venv.step(a)
start = time.perf_counter()
for a in acts[50:]:
    venv.step(a)
print(steps * n / (time.perf_counter() - start))
"""
RESET_PROBE = """
import sys, time
import numpy as np
import boxpush2d
from boxpush2d.bench import env_kwargs
from boxpush2d.envs.vector import BatchedVectorEnv
n, resets = int(sys.argv[1]), int(sys.argv[2])
venv = BatchedVectorEnv("boxpush2d/Push-v0", n, **env_kwargs(12))
venv.reset(seed=0)
for a in np.random.default_rng(0).integers(0, 6, (20, n)):
    venv.step(a)
start = time.perf_counter()
for k in range(resets):
    venv.core.reset([k % n], seeds=[1000 + k])
print(resets / (time.perf_counter() - start))
"""
PROBES = {"steps": PROBE, "resets": RESET_PROBE}


def rate(tree: Path, n: int, steps: int, measure: str = "steps") -> float:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    out = subprocess.run([sys.executable, "-c", PROBES[measure], str(n), str(steps)], cwd=tree, env=env,
                         capture_output=True, text=True, check=True)  # fmt: skip
    return float(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True)
    ap.add_argument("--after", default="HEAD")
    ap.add_argument("--measure", choices=sorted(PROBES), default="steps")
    ap.add_argument("--envs", type=int, nargs="+", default=[8, 64])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    revs = {name: subprocess.run(["git", "rev-parse", rev], cwd=ROOT, capture_output=True, text=True,
                                 check=True).stdout.strip() for name, rev in (("before", args.before),
                                                                                ("after", args.after))}  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        trees = {}
        for name, rev in revs.items():
            trees[name] = Path(tmp) / name
            subprocess.run(["git", "worktree", "add", "--detach", str(trees[name]), rev], cwd=ROOT, check=True,
                           capture_output=True)  # fmt: skip
        try:
            for tree in trees.values():
                rate(tree, 2, 20)  # compile and cache each commit's kernels
            rows = []
            for n in args.envs:
                runs: dict[str, list[float]] = {name: [] for name in trees}
                for r in range(args.rounds):
                    for name, tree in trees.items():
                        count = args.steps if args.measure == "resets" else max(50, args.steps // n * 8)
                        runs[name].append(rate(tree, n, count, args.measure))
                    print(f"N={n} round {r + 1}: " + ", ".join(f"{k} {v[-1]:.0f}" for k, v in runs.items()),
                          file=sys.stderr)  # fmt: skip
                med = {k: statistics.median(v) for k, v in runs.items()}
                unit = f"{args.measure}_per_s"
                rows.append({"num_envs": n, f"before_{unit}": med["before"], f"after_{unit}": med["after"],
                             "after_vs_before": med["after"] / med["before"], "rounds": runs})  # fmt: skip
                print(f"N={n}: before {med['before']:.0f}, after {med['after']:.0f} {args.measure}/s: "
                      f"{med['after'] / med['before']:.2f}x")  # fmt: skip
        finally:
            for tree in trees.values():
                subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT, capture_output=True)
    if args.json:
        out = {
            "env_id": "boxpush2d/Push-v0",
            "face": "make_batched_vec_env (SB3)" if args.measure == "steps" else "BatchedVectorEnv core resets",
            "measure": args.measure,
            "commits": revs,
            "rows": rows,
            "command": "PYTHONPATH=. python experiments/benchmarks/core_before_after.py " + " ".join(sys.argv[1:]),
        }
        args.json.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()

"""Where the batched core's step time goes: wall time per phase, per vector step.

    PYTHONPATH=. python experiments/benchmarks/core_profile.py [--n 64] [--steps 100]

Wraps the core's kernels (the compiled physics steps of a decision among them, which time
Chipmunk's step inside), its pymunk.batch reads and its array helpers with timers (the wrappers
add a little time of their own) and steps boxpush2d/Push-v0 with random discrete
actions after a warm-up. Prints milliseconds per vector step for each phase, the share of the
step, and the rest (the step's own Python/numpy lines and the vector face).
"""

from __future__ import annotations

import argparse
import collections
import time

import numpy as np
import pymunk.batch as pb

import boxpush2d  # noqa: F401  (registers the ids)
import boxpush2d.envs.core as core_mod
from boxpush2d.envs.vector import BatchedVectorEnv

KERNELS = ("physics_decision", "goal_tests", "assemble", "weighted_terms", "zones_of")
BATCH = ("get_space_bodies",)
METHODS = ("_read", "_local_state", "_snapshot", "_measure", "_observe", "_reward", "_nearest", "capture",
           "info_arrays", "_checked", "reset")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=64)
    ap.add_argument("--steps", type=int, default=100)
    args = ap.parse_args()
    spent: collections.Counter = collections.Counter()

    def timed(name, fn):
        def run(*a, **k):
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                spent[name] += time.perf_counter() - t0

        return run

    for name in KERNELS:
        setattr(core_mod, name, timed(name, getattr(core_mod, name)))
    for name in BATCH:
        setattr(pb, name, timed(f"pymunk.batch.{name}", getattr(pb, name)))
    for name in METHODS:
        setattr(core_mod.Core, name, timed(f"Core.{name}", getattr(core_mod.Core, name)))
    venv = BatchedVectorEnv("boxpush2d/Push-v0", args.n)
    venv.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 6, (args.steps + 10, args.n))
    for a in actions[:10]:
        venv.step(a)
    spent.clear()
    chipmunk = venv.core.physics_seconds[0]
    start = time.perf_counter()
    for a in actions[10:]:
        venv.step(a)
    wall = time.perf_counter() - start
    spent["Chipmunk's step"] = venv.core.physics_seconds[0] - chipmunk
    per = 1000 * wall / args.steps
    print(f"N={args.n}: {per:.2f} ms per vector step, {args.n * args.steps / wall:,.0f} env steps/s")
    nested = {"Core._read": ("pymunk.batch.get_space_bodies",), "Core._reward": ("weighted_terms",),
              "Core._observe": ("assemble",), "Core._measure": ("goal_tests",),
              "Core.capture": ("zones_of",), "physics_decision": ("Chipmunk's step",)}  # fmt: skip
    inner = {k for v in nested.values() for k in v}
    top = sum(v for k, v in spent.items() if k not in inner)
    for name, secs in spent.most_common():
        mark = "  (inside " + next(p for p, c in nested.items() if name in c) + ")" if name in inner else ""
        print(f"{name:34s} {1000 * secs / args.steps:8.3f} ms  {100 * secs / wall:5.1f}%{mark}")
    print(f"{'the rest (step lines, vector face)':34s} {1000 * (wall - top) / args.steps:8.3f} ms  "
          f"{100 * (wall - top) / wall:5.1f}%")  # fmt: skip


if __name__ == "__main__":
    main()

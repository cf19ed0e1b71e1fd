"""Benchmark: agent-steps per second of PushCollab-v0 on the batched multi-agent core against the
per-env implementation it replaced, side by side in one process.

    PYTHONPATH=. python experiments/benchmarks/multi_core_speed.py [--envs 8 32] [--decisions 200]
        [--json experiments/benchmarks/multi_core_speed.json]

For each number of envs E: the SB3 VecEnv of today (boxpush2d.multi.vec.MultiAgentVecEnv: E worlds in
one core, every agent a slot) and E per-env envs (tests/multi/oracle.py, the implementation before the
core) stepped one after the other as the VecEnv of that time did. Both take the same cycling discrete6
actions and reset an env when its episode ends; blocks alternate, and the median of `--rounds` is
reported. Absolute speeds differ between machines and moments: compare the ratio of one run.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from boxpush2d.multi import _task_kwargs
from boxpush2d.multi.vec import MultiAgentVecEnv
from tests.multi.oracle import MultiPushOracle

TASK = "boxpush2d/PushCollab-v0"


def core_rate(n_envs: int, decisions: int) -> float:
    venv = MultiAgentVecEnv(TASK, n_envs, seed=0)
    venv.reset()
    start = time.perf_counter()
    for t in range(decisions):
        venv.step(np.full(venv.num_envs, t % 6))
    rate = decisions * venv.num_envs / (time.perf_counter() - start)
    venv.close()
    return rate


def per_env_rate(n_envs: int, decisions: int) -> float:
    envs = [MultiPushOracle(**_task_kwargs(TASK, {})) for _ in range(n_envs)]
    for e, env in enumerate(envs):
        env.reset(seed=e)
    k = len(envs[0].possible_agents)
    start = time.perf_counter()
    for t in range(decisions):
        for env in envs:
            env.step({a: t % 6 for a in env.agents})
            if not env.agents:
                env.reset()
    return decisions * n_envs * k / (time.perf_counter() - start)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=int, nargs="+", default=[8, 32])
    ap.add_argument("--decisions", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    core_rate(2, 10), per_env_rate(1, 10)  # compile the kernels, warm the caches
    rows = []
    for n in args.envs:
        core, per_env = [], []
        for r in range(args.rounds):
            core.append(core_rate(n, args.decisions))
            per_env.append(per_env_rate(n, args.decisions))
            print(f"E={n} round {r + 1}: core {core[-1]:.0f}, per-env {per_env[-1]:.0f} agent-steps/s", file=sys.stderr)
        c, p = statistics.median(core), statistics.median(per_env)
        rows.append({"n_envs": n, "core_agent_steps_per_s": c, "per_env_agent_steps_per_s": p, "core_vs_per_env": c / p,
                     "core_rounds": core, "per_env_rounds": per_env})  # fmt: skip
        print(f"E={n}: core {c:.0f} agent-steps/s, per-env {p:.0f}: {c / p:.2f}x")
    if args.json:
        out = {"task": TASK, "decisions": args.decisions, "rounds": args.rounds, "rows": rows,
               "command": "PYTHONPATH=. python experiments/benchmarks/multi_core_speed.py --json " + str(args.json),
               "machine": platform.machine()}  # fmt: skip
        args.json.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()

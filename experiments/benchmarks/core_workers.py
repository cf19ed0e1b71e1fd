"""PPO training throughput on the batched core in this process (workers: 1) against two worker processes.

    PYTHONPATH=. python experiments/benchmarks/core_workers.py --out experiments/benchmarks/core_workers.json

The run config is configs/push_sparse.yaml (its env, rewards, PPO hyperparameters and network, one torch
thread), without its curriculum and evaluation, with `vec_env: batched`, `n_envs` N and `workers` K,
built as the trainer builds it (boxpush2d.training.train.make_env and its model). For each round, each
N (8, 64) and each K (1, 2), alternated (the order of K flips every round, so that a machine loaded by
other work slows both alike): one rollout of warm-up (the ray kernels loaded, the first reset, torch
warm), then `--rollouts` rollouts and their PPO updates timed, in env steps per wall second; then the
vec env alone (random actions, no learner) for `--env-steps` decisions, the same way. The JSON
holds every measurement, the per-round ratios K=2 / K=1 and their medians, the command, the machine
and the load average before and after each measurement.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "configs" / "push_sparse.yaml"


def throughput(n_envs: int, workers: int, rollouts: int) -> dict:
    import torch
    from stable_baselines3.common.logger import Logger

    from boxpush2d.config import parse_model, read_yaml
    from boxpush2d.training.config import RunConfig
    from boxpush2d.training.train import _new_model, make_env

    raw = {**read_yaml(CONFIG), "n_envs": n_envs, "workers": workers, "torch_threads": 1}
    raw.pop("curriculum")  # the task as configured, every rollout alike
    cfg = parse_model(RunConfig, raw, str(CONFIG))
    torch.set_num_threads(cfg.torch_threads)
    per_rollout = cfg.hyperparameters["n_steps"] * n_envs
    venv = make_env(cfg)
    try:
        model = _new_model(cfg, venv)
        model.set_logger(Logger(None, []))
        model.learn(per_rollout)  # warm-up: not timed
        load = os.getloadavg()
        start = time.perf_counter()
        model.learn(rollouts * per_rollout, reset_num_timesteps=False)
        seconds = time.perf_counter() - start
    finally:
        venv.close()
    return {"n_envs": n_envs, "workers": workers, "steps": rollouts * per_rollout, "seconds": round(seconds, 3),
            "steps_per_s": round(rollouts * per_rollout / seconds, 1), "load_before": load,
            "load_after": os.getloadavg()}  # fmt: skip


def env_rate(n_envs: int, workers: int, steps: int) -> dict:
    """The vec env alone (no learner): env steps per wall second of `steps` random decisions after 20."""
    import numpy as np

    from boxpush2d.config import parse_model, read_yaml
    from boxpush2d.training.config import RunConfig
    from boxpush2d.training.train import make_env

    raw = {**read_yaml(CONFIG), "n_envs": n_envs, "workers": workers}
    raw.pop("curriculum")
    venv = make_env(parse_model(RunConfig, raw, str(CONFIG)))
    try:
        venv.action_space.seed(0)
        actions = [np.stack([venv.action_space.sample() for _ in range(n_envs)]) for _ in range(steps + 20)]
        venv.reset()
        for a in actions[:20]:
            venv.step(a)
        start = time.perf_counter()
        for a in actions[20:]:
            venv.step(a)
        seconds = time.perf_counter() - start
    finally:
        venv.close()
    return {"n_envs": n_envs, "workers": workers, "env_steps_per_s": round(steps * n_envs / seconds, 1)}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--rollouts", type=int, default=2, help="timed rollouts (n_steps x n_envs steps each)")
    parser.add_argument("--n-envs", type=int, nargs="+", default=[8, 64])
    parser.add_argument("--env-steps", type=int, default=300, help="decisions of the env-alone rate")
    args = parser.parse_args(argv)
    rows = []
    for r in range(args.rounds):
        for n in args.n_envs:
            order = (1, 2) if r % 2 == 0 else (2, 1)
            for k in order:
                row = {"round": r, **throughput(n, k, args.rollouts)}
                row["env_steps_per_s"] = env_rate(n, k, args.env_steps)["env_steps_per_s"]
                print(json.dumps(row), flush=True)
                rows.append(row)
    summary = {}
    for n in args.n_envs:
        rate = {(row["round"], row["workers"]): row["steps_per_s"] for row in rows if row["n_envs"] == n}
        ratios = [rate[(r, 2)] / rate[(r, 1)] for r in range(args.rounds)]
        env = {(row["round"], row["workers"]): row["env_steps_per_s"] for row in rows if row["n_envs"] == n}
        env_ratios = [env[(r, 2)] / env[(r, 1)] for r in range(args.rounds)]
        summary[str(n)] = {
            "k1_steps_per_s_median": statistics.median(rate[(r, 1)] for r in range(args.rounds)),
            "k2_steps_per_s_median": statistics.median(rate[(r, 2)] for r in range(args.rounds)),
            "ratio_k2_over_k1_per_round": [round(x, 3) for x in ratios],
            "ratio_k2_over_k1_median": round(statistics.median(ratios), 3),
            "env_alone_ratio_k2_over_k1_per_round": [round(x, 3) for x in env_ratios],
            "env_alone_ratio_k2_over_k1_median": round(statistics.median(env_ratios), 3),
        }
    out = {
        "command": "PYTHONPATH=. python experiments/benchmarks/core_workers.py " + " ".join(sys.argv[1:]),
        "config": str(CONFIG.relative_to(ROOT)),
        "machine": {
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
            "python": platform.python_version(),
            "processor": platform.processor(),
        },  # fmt: skip
        "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "summary": summary,
        "rows": rows,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".tmp")
    tmp.write_text(json.dumps(out, indent=2) + "\n")
    tmp.replace(args.out)  # never a half-written result
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()

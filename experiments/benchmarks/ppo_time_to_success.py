"""Wall-clock time for PPO to reach a success rate on boxpush2d/Push-v0 on this machine.

Trains the run config in chunks; after each chunk the policy is evaluated (deterministically) on the
same 100 scenes; training stops at the first evaluation at or above the target. Training time and
evaluation time are reported apart. Usage:

    python experiments/benchmarks/ppo_time_to_success.py CONFIG.yaml --target 0.9 --budget 300000 --out OUT.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import torch

from boxpush2d.training.config import load_run_config
from boxpush2d.training.evaluate import evaluate, model_policy
from boxpush2d.training.train import _new_model, make_env


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", type=Path)
    ap.add_argument("--target", type=float, default=0.9)
    ap.add_argument("--budget", type=int, default=300_000, help="timesteps at most")
    ap.add_argument("--chunk", type=int, default=10_000, help="timesteps between evaluations")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()

    cfg = load_run_config(args.config)
    if cfg.curriculum is not None:  # model.learn here trains without the curriculum's callback
        raise SystemExit(
            f"{args.config}: curriculum: {cfg.curriculum}: this script trains without a curriculum, so it would "
            "not measure this config; train it with `boxpush2d train` and write its curve and time to the target "
            "with experiments/benchmarks/learning_curve.py (as push_sparse_seeds.sh does)"
        )
    torch.set_num_threads(cfg.torch_threads)
    venv = make_env(cfg)
    model = _new_model(cfg, venv)
    train_s = eval_s = 0.0
    curve = []
    reached = None
    while model.num_timesteps < args.budget:
        t0 = time.perf_counter()
        model.learn(args.chunk, reset_num_timesteps=False)
        train_s += time.perf_counter() - t0
        t0 = time.perf_counter()
        _, agg, _ = evaluate(cfg.env.id, cfg.env_kwargs(), model_policy(model), args.episodes, cfg.eval.seed)
        eval_s += time.perf_counter() - t0
        curve.append(
            {
                "timesteps": int(model.num_timesteps),
                "train_seconds": round(train_s, 1),
                "success_rate": agg["success_rate"],
            }
        )
        print(json.dumps(curve[-1]), flush=True)
        if agg["success_rate"] >= args.target:
            reached = curve[-1]
            break
    venv.close()
    result = {
        "config": str(args.config),
        "target": args.target,
        "reached": reached is not None,
        "timesteps_to_target": reached["timesteps"] if reached else None,
        "train_seconds_to_target": reached["train_seconds"] if reached else None,
        "eval_seconds": round(eval_s, 1),
        "budget_timesteps": args.budget,
        "curve": curve,
        "machine": {
            "cpus": os.cpu_count(),
            "torch_threads": torch.get_num_threads(),
            "python": platform.python_version(),
            "torch": torch.__version__,
        },
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

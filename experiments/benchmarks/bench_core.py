"""`boxpush2d bench` at a reduced size, for a machine shared with training runs:

    PYTHONPATH=. python experiments/benchmarks/bench_core.py --out experiments/benchmarks/bench.json

The measurements of `boxpush2d bench --json FILE` (boxpush2d/bench.py) with the batch sizes 8 and
64, the 12+12 ray budget only, one round per method, shorter blocks and PPO runs, eight evaluation
episodes and no subprocess memory probe; the JSON records this config and command.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from boxpush2d.bench import BenchConfig, _command, _machine, print_table, run_bench

REDUCED = BenchConfig(
    num_envs=(8, 64),
    rays=(12,),
    env_steps=1024,
    rounds=1,
    ppo_envs=(8, 64),
    ppo_timesteps=4096,
    ppo={"n_steps": 64, "batch_size": 512, "n_epochs": 5, "learning_rate": 3e-4},
    eval_episodes=8,
    memory_subprocess=False,
)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    load = list(os.getloadavg())
    started = time.perf_counter()
    result = run_bench(REDUCED, progress=lambda msg: print(msg, flush=True))
    result.update(quick=False, wall_s=time.perf_counter() - started, command=_command())
    result["machine"] = {**_machine(), "load_average_at_start": load}
    print_table(result)
    args.out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

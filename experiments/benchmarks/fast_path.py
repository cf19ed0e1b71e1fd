"""The fast path's benchmark: reference vs batched vector env, physics-only limit, PPO, memory.

Runs `boxpush2d.bench.bench_main` (what `boxpush2d bench --json OUT` runs) and writes its JSON:

    python experiments/benchmarks/fast_path.py --out experiments/benchmarks/fast_path.json

`--quick` runs the ~20 s smoke version instead (not for publishing).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from boxpush2d.bench import bench_main

DEFAULT_OUT = Path(__file__).with_name("fast_path.json")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    ap.add_argument("--quick", action="store_true", help="the short smoke run")
    args = ap.parse_args()
    bench_main(args.out, args.quick)


if __name__ == "__main__":
    main()

"""Boxes delivered in one scene by the shipped generalist policies with the controller's settings
changed (a JSON object of ControllerConfig fields, `planner` for PlannerConfig's), over seeds, with
the same variant of the scene per seed as measure_delivery.py. For trying a controller change on
one room before measuring every group with it:

    python experiments/animation/probes/controller_variants.py library '{"drift_distance": 0.4}' \\
        [--seeds 0-29] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from multiprocessing import Pool
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from measure_waypoints import roles, variant  # noqa: E402  (one implementation)


def one(job: tuple[str, int, dict]) -> tuple[int, int, int, str]:
    """(seed, boxes delivered, boxes, summary) of one run."""
    import torch

    torch.set_num_threads(1)
    from boxpush2d.animate import Animator, ControllerConfig
    from boxpush2d.animate.planner import PlannerConfig

    scene, seed, changes = job
    changes = dict(changes)
    config = ControllerConfig(planner=PlannerConfig(**changes.pop("planner", {})), **changes)
    push, navigate = roles("generalist")
    result = Animator(variant(scene, seed), push, navigate, config, seed=seed).run()
    return seed, len(result.delivered), len(result.boxes), result.summary()


def seed_range(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", help="a catalog name, a family or a YAML scene file")
    ap.add_argument("changes", help="JSON object of ControllerConfig fields ('{}': the defaults)")
    ap.add_argument("--seeds", default="0-29", help="first-last")
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args()
    changes = json.loads(args.changes)
    start = time.perf_counter()
    with Pool(args.workers) as pool:
        runs = pool.map(one, [(args.scene, s, changes) for s in seed_range(args.seeds)])
    delivered, boxes = sum(r[1] for r in runs), sum(r[2] for r in runs)
    missed = [r[0] for r in runs if r[1] < r[2]]
    print(f"{args.scene} {json.dumps(changes)} seeds {args.seeds}: {delivered}/{boxes} boxes delivered; "
          f"missed in seeds {missed}; {time.perf_counter() - start:.0f} s")  # fmt: skip
    for r in runs:
        if r[1] < r[2]:
            print("  ", r[3].split(", push:")[0])


if __name__ == "__main__":
    main()

"""The generalist push policy acting on its mean action against sampling from its distribution.

PPO's evaluations use the mean action (`eval.deterministic: true`). This probe evaluates one checkpoint
of the generalist push run both ways, on the same seeds: on the furnished_room family (the run's own
evaluation, 60 episodes) and in the animation process on the catalog rooms (learned navigation, the
checkpoint pushing, waypoints on, a few varied seeds per room as in measure_delivery.py). Sampled
actions come from torch's generator, seeded per episode, so a rerun gives the same numbers.

    python experiments/animation/probes/sampled_push.py RUN_DIR/checkpoints/model_000002000000.zip \\
        --config RUN_DIR/config.yaml --out experiments/animation/probes/sampled_push_2M.json
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from measure_waypoints import variant  # noqa: E402  (one implementation of the varied catalog rooms)

CATALOG = ("living_room", "library", "storeroom")


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("checkpoint", type=Path)
    p.add_argument("--config", type=Path, required=True, help="the run's config.yaml")
    p.add_argument("--episodes", type=int, default=60, help="family evaluation episodes per mode")
    p.add_argument("--seeds", type=int, default=5, help="varied seeds per catalog room")
    p.add_argument("--modes", default="mean,sampled", help="mean and/or sampled")
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args(argv)

    import torch

    torch.set_num_threads(1)
    from boxpush2d.animate import Animator, ControllerConfig
    from boxpush2d.animate.run import resolve_roles, trained_role
    from boxpush2d.files import write_text_atomic
    from boxpush2d.training.config import load_run_config
    from boxpush2d.training.evaluate import evaluate, model_policy

    cfg = load_run_config(args.config)
    with tempfile.TemporaryDirectory() as tmp:  # a run folder of one model, as trained_role reads it
        shutil.copy(args.checkpoint, Path(tmp) / "model.zip")
        shutil.copy(args.config, Path(tmp) / "config.yaml")
        push = trained_role("push", Path(tmp) / "model.zip")
    model = push.act.model
    _, navigate = resolve_roles(None, None, "generalist-navigate")
    out: dict = {"command": " ".join(["python", "experiments/animation/probes/sampled_push.py", *sys.argv[1:]]),
                 "checkpoint": args.checkpoint.name, "modes": {}}  # fmt: skip
    for mode, deterministic in (("mean", True), ("sampled", False)):
        if mode not in args.modes.split(","):
            continue
        torch.manual_seed(cfg.eval.seed)
        _, agg, _ = evaluate(cfg.env.id, cfg.env_kwargs(), model_policy(model, deterministic), args.episodes,
                             cfg.eval.seed)  # fmt: skip
        push.act = model_policy(model, deterministic)
        delivery = {}
        for scene in CATALOG:
            boxes = delivered = 0
            for seed in range(args.seeds):
                torch.manual_seed(seed)
                t = time.perf_counter()
                r = Animator(variant(scene, seed), push, navigate, ControllerConfig(waypoints=True), seed=seed).run()
                d = r.to_dict()
                boxes += len(d["boxes"])
                delivered += len(d["delivered"])
                print(mode, scene, seed, d["delivered"], f"{time.perf_counter() - t:.0f}s", flush=True)
            delivery[scene] = {"delivered": delivered, "boxes": boxes}
        out["modes"][mode] = {"family_success_rate": agg["success_rate"], "family_episodes": args.episodes,
                              "catalog_delivery": delivery}  # fmt: skip
        print(mode, json.dumps(out["modes"][mode]), flush=True)
    write_text_atomic(args.out, json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()

"""Success of the animation process with waypoints against without, over many seeds.

Scenes: the box study's dense family (one generated scene per seed) and the catalog's library and
living room (per seed: the box's angle drawn uniformly, its position moved by up to 0.3 m, the agent
placed anywhere free). Each scene is animated twice, with `--waypoints on` and `off`, by the same
policies. Writes a JSON file of every run and the aggregate; `report.py` turns it into the README table.

    python experiments/animation/measure_waypoints.py --policies scripted --seeds 30 \
        --out experiments/animation/results/waypoints_scripted.json
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

SCENES = ("dense", "library", "living_room")
JITTER = 0.3  # [m] of the box's start position (catalog scenes)


def variant(scene: str, seed: int):
    """The scene of one seed: a generated dense scene, or a catalog scene with the box turned and moved
    and the agent placed anywhere free (validated like every scene)."""
    from boxpush2d.scenes import FAMILIES, catalog, catalog_names, check_scene, generate, load

    if scene in FAMILIES:
        return generate(scene, seed)
    base = catalog(scene) if scene in catalog_names() else load(scene)  # a catalog name or a YAML file
    rng = np.random.default_rng(seed)
    box, agent = base.boxes[0], base.agents[0]
    for _ in range(1000):
        pos = tuple(float(v) for v in np.asarray(box.position) + rng.uniform(-JITTER, JITTER, 2))
        moved = box.model_copy(update={"position": pos, "angle": float(rng.uniform(-math.pi, math.pi))})
        spot = (float(rng.uniform(1, base.arena.width - 1)), float(rng.uniform(1, base.arena.height - 1)))
        placed = agent.model_copy(update={"position": spot, "angle": float(rng.uniform(-math.pi, math.pi))})
        spec = base.replace(boxes=(moved, *base.boxes[1:]), agents=(placed,), meta={"variant_of": scene, "seed": seed})
        if not check_scene(spec):
            return spec
    raise RuntimeError(f"no valid variant of {scene} for seed {seed}")


def style_of(policies: str) -> tuple[str, Path | None]:
    """A --policies value as (style, push run folder): `STYLE:push=RUN_DIR` is the style with the push
    policy of RUN_DIR instead (a candidate's probe); a plain style name has no push of its own."""
    style, _, push = policies.partition(":push=")
    return style, Path(push) if push else None


def roles(policies: str):
    """(push, navigate) of a style (see style_of); a role the style leaves to the scripted stand-in gets it."""
    from boxpush2d.animate.run import resolve_roles

    style, push = style_of(policies)
    return resolve_roles(push, None, style)


def run_one(job: tuple[str, int, bool, str]) -> dict:
    import torch

    torch.set_num_threads(1)
    from boxpush2d.animate import Animator, ControllerConfig

    scene, seed, waypoints, policies = job
    spec = variant(scene, seed)
    push, navigate = roles(policies)
    t = time.perf_counter()
    result = Animator(spec, push, navigate, ControllerConfig(waypoints=waypoints), seed=seed).run()
    row = {"scene": scene, "seed": seed, **result.to_dict(), "wall_s": time.perf_counter() - t}
    row["scene"] = scene
    return row


def wilson(k: int, n: int) -> list[float]:
    """The Wilson 95% interval of k successes in n trials."""
    from scipy import stats

    ci = stats.binomtest(k, n).proportion_ci(0.95, method="wilson")
    return [float(ci.low), float(ci.high)]


def aggregate(rows: list[dict]) -> dict:
    out = {}
    for scene in dict.fromkeys(r["scene"] for r in rows):
        for wp in (True, False):
            sel = [r for r in rows if r["scene"] == scene and r["waypoints"] == wp]
            if not sel:
                continue
            k, n = sum(r["success"] for r in sel), len(sel)
            ok = [r for r in sel if r["success"]]
            out[f"{scene}/{'on' if wp else 'off'}"] = {
                "scene": scene,
                "waypoints": wp,
                "runs": n,
                "successes": k,
                "success_rate": k / n,
                "ci95": wilson(k, n),
                "mean_time_success": float(np.mean([r["time"] for r in ok])) if ok else None,
                "mean_collisions": float(np.mean([r["collisions"] for r in sel])),
            }
    return out


def run_all(fn, jobs: list, workers: int) -> list[dict]:
    """fn over the jobs, in `workers` processes (one job at a time each), in order."""
    return list(run_each(fn, jobs, workers))


def run_each(fn, jobs: list, workers: int):
    """fn over the jobs in `workers` processes, yielding each result in order as soon as it is done."""
    if workers <= 1:
        yield from (fn(j) for j in jobs)
        return
    with ProcessPoolExecutor(workers) as pool:
        yield from pool.map(fn, jobs, chunksize=1)


def write_results(out: Path, argv, policies, seeds: list[int], started: float, agg: dict, rows: list[dict]) -> dict:
    """The results file: the command that made it, its wall time, the aggregates and every run,
    written whole (a reader never sees half of one)."""
    command = "python " + " ".join([sys.argv[0], *(argv if argv is not None else sys.argv[1:])])
    result = {
        "command": command,
        "policies": policies,
        "seeds": seeds,
        "wall_s": time.perf_counter() - started,
        "machine": platform.platform(),
        "aggregate": agg,
        "runs": rows,
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(result, indent=2) + "\n")
    tmp.replace(out)
    return result


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policies", default="scripted", help="scripted, or a style name (default, careful, hasty)")
    p.add_argument("--scenes", default=",".join(SCENES))
    p.add_argument("--seeds", type=int, default=30)
    p.add_argument("--first-seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--out", type=Path, required=True)
    a = p.parse_args(argv)
    jobs = [(s, seed, wp, a.policies) for s in a.scenes.split(",")
            for seed in range(a.first_seed, a.first_seed + a.seeds) for wp in (True, False)]  # fmt: skip
    t = time.perf_counter()
    rows = run_all(run_one, jobs, a.workers)
    result = write_results(
        a.out, argv, a.policies, [a.first_seed, a.first_seed + a.seeds - 1], t, aggregate(rows), rows
    )
    for key, v in result["aggregate"].items():
        print(f"{key:22s} {v['successes']:3d}/{v['runs']:<3d} success {v['success_rate']:.2f}")
    print(f"wrote {a.out} in {result['wall_s']:.0f} s")


if __name__ == "__main__":
    main()

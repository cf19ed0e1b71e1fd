"""Boxes delivered by the animation process, and why the others were not.

Scenes, in groups: the catalog's authored rooms (living_room, library, storeroom), the box study's
generated `dense` scenes (one per seed), the twenty held-out rooms of `heldout/` (written after the
family and the planner, never used for training or tuning) and the two-aisle warehouse of
`scenes/warehouse.yaml` (the planner and controller were changed to handle it: not held out), and the
development rooms of `dev/` (an office corridor, a shop's aisles, a server hall: written after the
held-out rooms to find what still fails; tuned on, not held out). Per
seed an authored room is varied as in measure_waypoints.py (the box turned at random and moved by up
to 0.3 m, the agent placed anywhere free). Each scene is animated by each set of policies (the
scripted stand-ins, or a style of trained policies: default, generalist, ...) with waypoints on and
off. A run ends with every box delivered, or with a named reason per box that was not (no path,
jammed at (x, y), timed out at (x, y)); each delivered box is then settled on its pose within the
animation tolerance (0.05 m / 0.05 rad) and the run records, per box, the final position and angle
errors and the speed at the end of the clip. Writes a JSON file of every run and the aggregates;
`report.py` turns the files into the README's delivery table. Each finished run is appended to
OUT's `.runs.jsonl` at once, so an interrupted measurement resumes where it stopped when run again.

    python experiments/animation/measure_delivery.py --policies scripted,default --seeds 30 --workers 2 \\
        --out experiments/animation/results/delivery.json
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
from measure_waypoints import (  # noqa: E402  (one implementation)
    roles,
    run_each,
    style_of,
    variant,
    wilson,
    write_results,
)

CATALOG = ("living_room", "library", "storeroom")
GROUPS = ("catalog", "dense", "heldout", "warehouse", "dev")
REASONS = ("no path", "jammed", "timed out")


def scenes_of(group: str) -> list[str]:
    """The scenes of a group: catalog names, the family name, or YAML paths relative to the repository."""
    if group == "catalog":
        return list(CATALOG)
    if group == "dense":
        return ["dense"]
    if group == "heldout":
        return [str(p.relative_to(HERE.parents[1])) for p in sorted((HERE / "heldout").glob("*.yaml"))]
    if group == "warehouse":
        return [str((HERE / "scenes" / "warehouse.yaml").relative_to(HERE.parents[1]))]
    if group == "dev":  # rooms written to find what still fails, after the held-out ones; tuned on
        return [str(p.relative_to(HERE.parents[1])) for p in sorted((HERE / "dev").glob("*.yaml"))]
    raise SystemExit(f"unknown group '{group}'; groups: {', '.join(GROUPS)}")


def scene_name(scene: str) -> str:
    return Path(scene).stem


def reason_kind(reason: str) -> str:
    """'jammed at (1.00, 2.00)' -> 'jammed'."""
    return next((k for k in REASONS if reason.startswith(k)), "other")


def available(policies: str) -> bool:
    from boxpush2d.animate import get_style
    from boxpush2d.errors import BoxPushError

    if policies == "scripted":
        return True
    try:
        get_style(style_of(policies)[0])
    except BoxPushError as err:
        print(f"skipping --policies {policies}: {err}")
        return False
    return True


# The controller's switches a run is measured with, in the order of a job's last fields: a row's key
# -> (its ControllerConfig field, its value in rows measured before the switch existed, whether it
# needs waypoints on: a run without waypoints is keyed and recorded with it off)
SWITCHES = {
    "walk": ("walk", False, True),  # walk waypoints for a learned navigator
    "pursuit": ("pursuit", 0.0, True),  # the push goal slid along a leg
    "replan": ("replan_distance", 0.0, True),  # a box carried past a waypoint, off its path, planned again
    "sampling": ("stall_sampling", False, False),  # pushes after a stall draw their actions
    "drift": ("drift_distance", 0.0, True),  # a box pushed this far off its way planned again
    "rewalks": ("rewalks", 0, True),  # a walk waypoint not reached: the walk planned again, so many times
}


# What is changed in each scene, after the controller's switches in a job: row key -> its value in
# rows measured before it existed
SCENE_CHANGES = {
    "box_scale": 1.0,  # every box's sides times this (its mass kept): 6.1's smaller box
}


def run_one(job: tuple) -> dict:
    """One run of a job (group, scene, seed, waypoints, policies, *the SWITCHES' values, *the
    SCENE_CHANGES' values)."""
    import torch

    torch.set_num_threads(1)
    from boxpush2d.animate import Animator, ControllerConfig

    group, scene, seed, waypoints, policies, *values = job
    switches = dict(zip(SWITCHES, values[: len(SWITCHES)], strict=True))
    changes = dict(zip(SCENE_CHANGES, values[len(SWITCHES) :], strict=True))
    spec = scaled(variant(scene, seed), changes["box_scale"])
    push, navigate = roles(policies)
    t = time.perf_counter()
    config = ControllerConfig(waypoints=waypoints, **{SWITCHES[k][0]: v for k, v in switches.items()})
    result = Animator(spec, push, navigate, config, seed=seed).run()
    return {
        "group": group,
        "scene": scene_name(scene),
        "seed": seed,
        "waypoints": waypoints,
        **switches,
        **changes,
        "policies": policies,
        "boxes": len(result.boxes),
        "delivered": len(result.delivered),
        "success": result.success,
        "failures": result.failures,
        "time": result.time,
        "collisions": result.collisions,
        "final": result.final,
        "wall_s": time.perf_counter() - t,
    }


def summarise(rows: list[dict]) -> dict:
    """Boxes delivered (Wilson CI over boxes), runs fully delivered, and the failures by kind."""
    k, n = sum(r["delivered"] for r in rows), sum(r["boxes"] for r in rows)
    kinds = [reason_kind(reason) for r in rows for reason in r["failures"].values()]
    ok = [r["time"] for r in rows if r["success"]]
    return {
        "runs": len(rows),
        "scenes": len({r["scene"] for r in rows}),
        "boxes": n,
        "delivered": k,
        "delivery_rate": k / n if n else float("nan"),
        "ci95": wilson(k, n) if n else [float("nan")] * 2,
        "runs_delivered": sum(r["success"] for r in rows),
        **switches_of(rows),
        "failures": {kind: kinds.count(kind) for kind in (*REASONS, "other") if kinds.count(kind)},
        "mean_time_success": float(np.mean(ok)) if ok else None,
        "mean_collisions": float(np.mean([r["collisions"] for r in rows])),
        **settling(rows),
    }


def scaled(spec, box_scale: float):
    """`spec` with every box's sides times `box_scale` (1: unchanged)."""
    if box_scale == 1.0:
        return spec
    boxes = tuple(b.model_copy(update={"size": tuple(box_scale * v for v in b.size)}) for b in spec.boxes)
    return spec.replace(boxes=boxes)


def switches_of(rows: list[dict]) -> dict:
    """Each switch as the rows ran it: on if any run had it on, a distance the largest of theirs."""
    out = {}
    for k, (_, old, _) in SWITCHES.items():
        values = [r.get(k, old) for r in rows]
        out[k] = any(values) if isinstance(old, bool) else max(values, default=old)
    for k, old in SCENE_CHANGES.items():
        out[k] = max((r.get(k, old) for r in rows), default=old)
    return out


def settling(rows: list[dict]) -> dict:
    """Runs whose every box ends at rest within the animation tolerance (Wilson CI over runs), and the
    median and 90th percentile over boxes of the final position and angle errors and the end speed.
    Empty for runs measured before the animator settled boxes (no `final` in them)."""
    mine = [r for r in rows if r.get("final")]
    if not mine:
        return {}
    k = sum(all(f["settled"] for f in r["final"].values()) for r in mine)
    boxes = [f for r in mine for f in r["final"].values()]
    spread = {
        key: [float(np.median([f[key] for f in boxes])), float(np.quantile([f[key] for f in boxes], 0.9))]
        for key in ("position_error", "angle_error", "speed")
    }
    return {"settled_runs": k, "settled_of": len(mine), "settled_ci95": wilson(k, len(mine)), "final": spread,
            "unsettled": unsettled(mine)}  # fmt: skip


def unsettled(rows: list[dict]) -> dict[str, int]:
    """The boxes of `rows` that do not end at rest on their poses, counted by why (the animator's
    `why`: not delivered, settle time spent, no face in reach, ...; 'unknown' in runs measured before
    it named one), most frequent first."""
    whys = [f.get("why") or "unknown" for r in rows for f in r.get("final", {}).values() if not f["settled"]]
    return {w: whys.count(w) for w in sorted(set(whys), key=lambda w: (-whys.count(w), w))}


def aggregate(rows: list[dict]) -> dict:
    """Per (policies, waypoints): each catalog scene, dense, the held-out rooms pooled and one by one,
    and the warehouse."""
    out = {}
    for pol in dict.fromkeys(r["policies"] for r in rows):
        for wp in (True, False):
            sel = [r for r in rows if r["policies"] == pol and r["waypoints"] == wp]
            for group in GROUPS:
                mine = [r for r in sel if r["group"] == group]
                if not mine:
                    continue
                if group == "heldout":
                    out[f"{pol}/{'on' if wp else 'off'}/heldout"] = {"policies": pol, "waypoints": wp, "group": group,
                                                                     "scene": "heldout", **summarise(mine)}  # fmt: skip
                for scene in dict.fromkeys(r["scene"] for r in mine):
                    key = f"{pol}/{'on' if wp else 'off'}/{group}/{scene}"
                    out[key] = {"policies": pol, "waypoints": wp, "group": group, "scene": scene,
                                **summarise([r for r in mine if r["scene"] == scene])}  # fmt: skip
    return out


def _key(row: dict) -> tuple:
    """A row's job (a row measured before a switch existed has the switch's old value)."""
    return (row["group"], row["scene"], row["seed"], row["waypoints"], row["policies"],
            *(row.get(k, old) for k, (_, old, _) in SWITCHES.items()),
            *(row.get(k, old) for k, old in SCENE_CHANGES.items()))  # fmt: skip


def main(argv: list[str] | None = None) -> None:
    from boxpush2d.animate import ControllerConfig

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policies", default="scripted", help="comma-separated: scripted and/or style names")
    p.add_argument("--groups", default=",".join(GROUPS), help=f"comma-separated, of {', '.join(GROUPS)}")
    p.add_argument("--waypoints", default="on,off", help="on, off or on,off")
    p.add_argument("--walk", default="on", choices=("on", "off"), help="walk waypoints for a learned navigator")
    p.add_argument("--pursuit", type=float, default=ControllerConfig().pursuit,
                   help="[m] the push goal runs this far ahead of the box on a leg (0: the waypoint itself)")  # fmt: skip
    p.add_argument("--replan", type=float, default=ControllerConfig().replan_distance,
                   help="[m] a box passing a waypoint farther than this is planned again (0: never)")  # fmt: skip
    p.add_argument("--sampling", default="on" if ControllerConfig().stall_sampling else "off", choices=("on", "off"),
                   help="pushes after a stall draw their actions from the policy's distribution")  # fmt: skip
    p.add_argument("--drift", type=float, default=ControllerConfig().drift_distance,
                   help="[m] a box pushed this far to the side of its way is planned again (0: never)")  # fmt: skip
    p.add_argument("--rewalks", type=int, default=ControllerConfig().rewalks,
                   help="times a walk is planned again from where the agent stands after a walk waypoint timed out")  # fmt: skip
    p.add_argument("--box-scale", type=float, default=1.0, help="every box's sides times this (its mass kept)")
    p.add_argument("--seeds", type=int, default=30)
    p.add_argument("--first-seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--no-run", action="store_true", help="only aggregate the runs already in OUT's .runs.jsonl")
    a = p.parse_args(argv)
    policies = [x for x in a.policies.split(",") if available(x)]
    waypoints = [{"on": True, "off": False}[w] for w in a.waypoints.split(",")]
    chosen = {"walk": a.walk == "on", "pursuit": a.pursuit, "replan": a.replan, "sampling": a.sampling == "on",
              "drift": a.drift, "rewalks": a.rewalks}  # fmt: skip

    def switched(wp: bool) -> tuple:
        return tuple(chosen[k] if wp or not needs else old for k, (_, old, needs) in SWITCHES.items())

    if not a.box_scale > 0:
        p.error(f"--box-scale {a.box_scale}: must be > 0")
    jobs = [(g, s, seed, wp, pol, *switched(wp), a.box_scale) for pol in policies for g in a.groups.split(",") for s in scenes_of(g)
            for seed in range(a.first_seed, a.first_seed + a.seeds) for wp in waypoints]  # fmt: skip
    t = time.perf_counter()
    log = a.out.with_suffix(".runs.jsonl")  # every finished run, at once: a rerun skips what is done
    done = [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []
    have = {_key(r) for r in done}
    todo = [j for j in jobs if (j[0], scene_name(j[1]), *j[2:]) not in have]
    print(f"{len(jobs)} runs, {len(jobs) - len(todo)} done before (in {log}), {len(todo)} to go", flush=True)
    log.parent.mkdir(parents=True, exist_ok=True)
    with log.open("a") as f:
        for row in run_each(run_one, [] if a.no_run else todo, a.workers):
            f.write(json.dumps(row) + "\n")
            f.flush()
    wanted = {(j[0], scene_name(j[1]), *j[2:]) for j in jobs}
    rows = [
        r for r in [*done, *(json.loads(x) for x in log.read_text().splitlines()[len(done) :])] if _key(r) in wanted
    ]
    result = write_results(a.out, argv, policies, [a.first_seed, a.first_seed + a.seeds - 1], t, aggregate(rows), rows)
    for key, v in result["aggregate"].items():
        settled = f" settled {v['settled_runs']}/{v['settled_of']} runs" if "settled_runs" in v else ""
        print(
            f"{key:48s} {v['delivered']:4d}/{v['boxes']:<4d} delivered {v['delivery_rate']:.2f} {v['failures']}{settled}"
        )
    print(f"wrote {a.out} in {result['wall_s']:.0f} s")


if __name__ == "__main__":
    main()

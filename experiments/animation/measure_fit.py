"""`boxpush2d fit` measured on authored rooms: the animation's success before and after fitting, and the
training steps it took.

Per room, `fit` runs as the command does (`boxpush2d.animate.fit.fit`): the shipped generalist
policies (navigate today; push once `policies/generalist_push/` exists, or `--push-from`), the
animation evaluated on `--episodes` jittered variants (seeds 0, 1, ...) before fitting and every
`--eval-every` training steps, until a success rate of 0.9 or `--budget` steps. The fitted policies go
to a scratch folder (`--work`, not committed); each room's report (fit.json) is appended to OUT's
`.runs.jsonl` at once, so an interrupted measurement resumes with the next room. Writes OUT (JSON: the
command, every room's report) and OUT with the suffix .md (the table, naming the command).

    python experiments/animation/measure_fit.py --rooms attic,bedroom,classroom,conference_room,dining_room \\
        --budget 60000 --out experiments/animation/results/fit_heldout.json
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
from measure_waypoints import write_results  # noqa: E402  (one implementation)


def room_path(name: str) -> str:
    """A held-out room by name, a catalog name, or a YAML path (relative to the repository)."""
    held = HERE / "heldout" / f"{name}.yaml"
    return str(held.relative_to(ROOT)) if held.is_file() else name


def table(result: dict) -> str:
    rows = [
        "| room | policies fitted | episodes | success before | success after | target reached | steps to best"
        " | steps used | budget | wall [s] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in result["runs"]:
        rows.append(
            f"| {r['scene']} | {', '.join(r['fitted'])}{'' if 'push' in r['fitted'] else ' (push: scripted stand-in)'}"
            f" | {r['episodes']} | {r['success_before']:.2f} | {r['success_after']:.2f} | {'yes' if r['reached'] else 'no'}"
            f" | {r['steps_at_best']:,} | {r['steps_used']:,} | {r['budget']:,} | {r['wall_seconds']:.0f} |"
        )
    j = {(json.dumps(r["config"]["jitter"], sort_keys=True), r["config"]["box_time"]) for r in result["runs"]}
    notes = []
    for text, box_time in sorted(j):
        jit = json.loads(text)
        notes.append(
            f"boxes moved by up to {jit['box_shift']:g} m along x and y and turned by up to {jit['box_turn']:g} rad,"
            f" the agent moved by up to {jit['agent_shift']:g} m; {box_time:g} s of simulated time per box"
        )
    missing = result["aggregate"].get("not_measured") or []
    stopped = f" Not measured (the measurement stopped before them): {', '.join(missing)}." if missing else ""
    return (
        "\n".join(rows)
        + "\n\nSuccess: every box delivered (at its goal pose within its tolerances) in the jittered variants of the"
        f" room ({'; '.join(notes)}), on seeds 0 to episodes - 1, the same before and after. After: the best"
        " evaluation during the fit (the policies written). Steps: training timesteps, all fitted roles together, spent"
        " in whole rollouts (so the last chunk can pass the budget by less than a rollout per role)." + stopped + "\n"
        f"\nMade by `{result['command']}` (the fits took {sum(r['wall_seconds'] for r in result['runs']):.0f} s in all"
        f" on {result['machine']}; a rerun resumes from the rooms in its .runs.jsonl).\n"
    )


def main(argv: list[str] | None = None) -> None:
    from boxpush2d.animate.fit import FitConfig, fit

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rooms", required=True, help="comma-separated held-out room names, catalog names or YAML paths")
    p.add_argument("--budget", type=int, default=60_000)
    p.add_argument("--eval-every", type=int, default=20_000)
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--push-from", default=None)
    p.add_argument("--navigate-from", default=None)
    p.add_argument("--work", type=Path, default=Path("out/measure_fit"), help="scratch folder for the fitted policies")
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--no-run", action="store_true", help="only tabulate the rooms already in OUT's .runs.jsonl")
    a = p.parse_args(argv)
    t = time.perf_counter()
    log = a.out.with_suffix(".runs.jsonl")
    done = [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []
    have = {r["scene_source"] for r in done}
    rooms = [room_path(n) for n in a.rooms.split(",") if n]
    cfg = FitConfig(budget=a.budget, eval_every=a.eval_every, episodes=a.episodes)
    log.parent.mkdir(parents=True, exist_ok=True)
    for room in rooms:
        if room in have or a.no_run:
            continue
        work = a.work / Path(room).stem
        if work.exists():
            import shutil

            shutil.rmtree(work)
        report = fit(room, work, cfg, a.push_from, a.navigate_from, progress=False)
        print(f"{report['scene']}: {report['success_before']:.2f} -> {report['success_after']:.2f} in "
              f"{report['steps_used']:,} steps ({report['wall_seconds']:.0f} s)", flush=True)  # fmt: skip
        with log.open("a") as f:
            f.write(json.dumps(report) + "\n")
        done.append(report)
    runs = [r for r in done if r["scene_source"] in rooms]
    if len(runs) < len(rooms):
        print(f"{len(rooms) - len(runs)} of {len(rooms)} rooms not measured yet (the table lists the others)")
    missing = [Path(r).stem for r in rooms if r not in {x["scene_source"] for x in runs}]
    agg = {"rooms": len(runs), "not_measured": missing}
    result = write_results(a.out, argv, "generalist", [0, a.episodes - 1], t, agg, runs)
    from boxpush2d.files import write_text_atomic

    md = write_text_atomic(a.out.with_suffix(".md"), table(result))
    print(f"wrote {a.out} and {md}")


if __name__ == "__main__":
    main()

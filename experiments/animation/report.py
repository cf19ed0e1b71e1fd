"""Write the results tables of README.md from the JSON files that measure_waypoints.py and
measure_delivery.py wrote.

    python experiments/animation/report.py            # --check: exit 1 if README.md is not current

Replaces what lies between the `results:begin` / `results:end` and `policies:begin` / `policies:end`
markers of README.md (and `fit:begin` / `fit:end`, from the tables measure_fit.py writes); every number comes
from results/*.json or results/fit_*.md (each names the command that made it)
or from the summary.json that `boxpush2d train` wrote beside each committed policy.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
from measure_delivery import unsettled  # noqa: E402  (one implementation)

BEGIN, END = "<!-- results:begin -->", "<!-- results:end -->"
POLICIES_BEGIN, POLICIES_END = "<!-- policies:begin -->", "<!-- policies:end -->"
DELIVERY_BEGIN, DELIVERY_END = "<!-- delivery:begin -->", "<!-- delivery:end -->"
HELDOUT_BEGIN, HELDOUT_END = "<!-- heldout:begin -->", "<!-- heldout:end -->"
GEN_BEGIN, GEN_END = "<!-- generation:begin -->", "<!-- generation:end -->"
ROOMS_BEGIN, ROOMS_END = "<!-- heldout-rooms:begin -->", "<!-- heldout-rooms:end -->"
FIT_BEGIN, FIT_END = "<!-- fit:begin -->", "<!-- fit:end -->"
TODAY_BEGIN, TODAY_END = "<!-- today:begin -->", "<!-- today:end -->"
# The measurements of today's shipped policies, planner and controller, learned and scripted on the
# same seeds: the files the headline table reads (a scene measured in two files is read from the first)
TODAY = {
    "generalist": ("delivery_s18_generalist.json",),
    "scripted": ("delivery_s18_scripted.json",),
}
# ...and the files of the same policies with the controller before the last change (cc2069a and
# 64a8e9d: no stand place beyond a wall from the box; a plan whose first leg leaves the agent no place
# behind the box is refused as pinned, and followed on the last try), on the same seeds
BEFORE = {
    "generalist": ("delivery_s17_generalist.json",),
    "scripted": ("delivery_s17_scripted.json",),
}
CHANGE_BEGIN, CHANGE_END = "<!-- change:begin -->", "<!-- change:end -->"


def _rate(a: dict) -> str:
    lo, hi = a["ci95"]
    return f"{a['successes']}/{a['runs']} = {a['success_rate']:.2f} [{lo:.2f}, {hi:.2f}]"


def _variant(a: dict) -> str:
    """The controller's switches a measurement ran with, after waypoints on or off."""
    names = {"walk": "walk", "pursuit": "pursuit", "replan": "re-plan", "drift": "drift re-plan",
             "sampling": "sampled retries", "rewalks": "re-walks"}  # fmt: skip
    return "".join(f" + {label}" for key, label in names.items() if a.get(key))


def _num(v, fmt: str = "{:.1f}") -> str:
    return "-" if v is None else fmt.format(v)


def table(files: list[Path]) -> str:
    lines = [
        "| scene | policies | seeds | success, waypoints on [95% CI] | success, waypoints off [95% CI] "
        "| time on / off [s] | collisions on / off |",
        "|---|---|---|---|---|---|---|",
    ]
    commands = []
    for f in files:
        d = json.loads(f.read_text())
        agg = d["aggregate"]
        for scene in dict.fromkeys(v["scene"] for v in agg.values()):
            on, off = agg.get(f"{scene}/on"), agg.get(f"{scene}/off")
            if on is None or off is None:
                continue
            lines.append(
                f"| {scene} | {d['policies']} | {d['seeds'][0]}-{d['seeds'][1]} | {_rate(on)} | {_rate(off)} "
                f"| {_num(on['mean_time_success'])} / {_num(off['mean_time_success'])} "
                f"| {_num(on['mean_collisions'])} / {_num(off['mean_collisions'])} |"
            )
        commands.append(f"- `{f.relative_to(HERE.parent.parent)}`: `{d['command']}` ({d['wall_s']:.0f} s)")
    notes = (
        "\nSuccess: every box at its goal pose within its tolerances inside 240 s of simulated time per box. "
        "Time: mean simulated seconds of the successful runs. Collisions: agent-obstacle and agent-wall "
        "contacts begun, mean over all runs. CI: Wilson 95% interval.\n"
    )
    return "\n".join(lines) + "\n" + notes + "\nMade by:\n\n" + "\n".join(commands) + "\n"


def boxes_cell(a: dict) -> str:
    lo, hi = a["ci95"]
    return f"{a['delivered']}/{a['boxes']} = {a['delivery_rate']:.2f} [{lo:.2f}, {hi:.2f}]"


def why_cell(a: dict) -> str:
    return ", ".join(f"{kind} {n}" for kind, n in a["failures"].items()) or "-"


def _settled(a: dict, runs: list[dict]) -> str:
    if "settled_runs" not in a:
        return "- | - | - | - | -"
    lo, hi = a["settled_ci95"]
    k, n = a["settled_runs"], a["settled_of"]
    f = a["final"]
    spread = " | ".join(f"{f[key][0]:.3f} / {f[key][1]:.3f}" for key in ("position_error", "angle_error", "speed"))
    pooled = a["group"] == "heldout" and a["scene"] == "heldout"
    mine = [r for r in runs if (r["policies"], r["waypoints"], r["group"]) == (a["policies"], a["waypoints"], a["group"])
            and (pooled or r["scene"] == a["scene"])]  # fmt: skip
    why = ", ".join(f"{w} {c}" for w, c in a.get("unsettled", unsettled(mine)).items()) or "-"
    return f"{k}/{n} = {k / n:.2f} [{lo:.2f}, {hi:.2f}] | {why} | {spread}"


def delivery_table(files: list[Path], heldout_rooms: bool = False) -> str:
    """One row per scene (or the held-out rooms pooled), policies and waypoint switch; with
    `heldout_rooms`, one row per held-out room instead."""
    lines = [
        "| file | group | scene | policies | waypoints | seeds | boxes delivered [95% CI] | runs with every box "
        "| not delivered: why | time [s] | collisions | runs settled [95% CI] | not settled: why "
        "| final position error [m] | final angle error [rad] | end speed [m/s] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    commands = []
    for f in files:
        d = json.loads(f.read_text())
        for a in d["aggregate"].values():
            pooled = a["group"] == "heldout" and a["scene"] == "heldout"
            if heldout_rooms != (a["group"] == "heldout" and not pooled):
                continue
            scene = f"{a['scenes']} rooms" if pooled else a["scene"]
            lines.append(
                f"| {f.stem.removeprefix('delivery_')} | {a['group']} | {scene} | {a['policies']} "
                f"| {'on' if a['waypoints'] else 'off'}"
                f"{_variant(a)} "
                f"| {d['seeds'][0]}-{d['seeds'][1]} | {boxes_cell(a)} | {a['runs_delivered']}/{a['runs']} | {why_cell(a)} "
                f"| {_num(a['mean_time_success'])} | {_num(a['mean_collisions'])} | {_settled(a, d['runs'])} |"
            )
        commands.append(f"- `{f.relative_to(HERE.parent.parent)}`: `{d['command']}` ({d['wall_s']:.0f} s)")
    notes = (
        "\nDelivered: a box at its goal pose within its tolerances inside 240 s of simulated time per box. "
        "Why: the named reason of each box not delivered (no path, jammed at (x, y), timed out at (x, y)), "
        "counted. Time: mean simulated seconds of the runs with every box delivered. Collisions: agent-obstacle "
        "and agent-wall contacts begun, mean over the runs. CI: Wilson 95% interval over boxes. Settled: runs "
        "whose every box ends the clip within the animation tolerance (0.05 m / 0.05 rad, either end leading at a "
        "symmetric goal) and slower than 0.02 m/s (Wilson 95% interval over runs); not settled, why: the boxes "
        "that do not, counted by the animator's reason (not delivered; settle time spent; no face in reach: "
        "every face whose push would help is out of the agent's reach; moved after settling; moved off its "
        "pose, not delivered again; unknown: measured before reasons were kept); final errors and end speed: "
        "median / 90th percentile over boxes, delivered or not; '-' for files measured before the animator "
        "settled boxes. Waypoints: on or off, and the controller's switches: walk (walk waypoints for a learned "
        "navigator), pursuit (the push goal slid along a leg), re-plan (a box passing a waypoint 0.6 m or more "
        "from it), drift re-plan (a box pushed 0.6 m to the side of its way), sampled retries (a learned push "
        "that stalled draws its actions on its next tries). Seconds: the wall time of the command's last "
        "attempt (a resumed measurement counts only what it ran).\n"
    )
    return "\n".join(lines) + "\n" + notes + "\nMade by:\n\n" + "\n".join(commands) + "\n"


def heldout_rooms() -> str:
    """What the held-out rooms hold, read from their files."""
    from boxpush2d.scenes import load

    specs = [load(p) for p in sorted((HERE / "heldout").glob("*.yaml"))]
    agents, boxes = [s.agent() for s in specs], [b for s in specs for b in s.boxes]

    def span(values, unit: str) -> str:
        return f"{min(values):g}-{max(values):g} {unit}"

    return (
        f"{len(specs)} rooms ({', '.join(s.name for s in specs)}); agents of radius "
        f"{span([a.radius for a in agents], 'm')}, {span([a.mass for a in agents], 'kg')}, "
        f"{span([a.max_force for a in agents], 'N')}, {span([a.max_speed for a in agents], 'm/s')}; boxes of "
        f"{span([v for b in boxes for v in b.size], 'm')} a side and {span([b.mass for b in boxes], 'kg')}; "
        f"{sum(s.goal.angle is not None for s in specs)} of {len(specs)} goals with an orientation.\n"
    )


def generation_line() -> str:
    """Generation + validation time per scene, from results/generation.json."""
    path = HERE / "results" / "generation.json"
    if not path.exists():
        return "(not measured: run `python experiments/animation/bench_generation.py`)\n"
    d = json.loads(path.read_text())
    ms, ratio = d["median_ms"], d["ratio_to_sparse"]
    others = ", ".join(f"`{f}` {ms[f]:.0f} ms" for f in ms if f != "furnished_room")
    return (
        f"Generating and validating one room takes {ms['furnished_room']:.0f} ms (median of {d['scenes']}; "
        f"{others}, interleaved in the same run: x{ratio['furnished_room']:.2f} of `sparse`), made by "
        f"`{d['command']}`; the validator's clearance grids are most of it. Absolute times follow the machine's "
        "load (compare the ratio).\n"
    )


def policies_table() -> str:
    """Each committed policy: its training budget and its success in the env it was trained in."""
    lines = [
        "| policy | env | timesteps | train wall [s] | success in its training env | time to goal [s] | collisions |",
        "|---|---|---|---|---|---|---|",
    ]
    for d in sorted((HERE / "policies").glob("*_*")):
        summary = d / "summary.json"
        if not summary.exists():
            continue
        s = json.loads(summary.read_text().replace("NaN", "null"))
        f = s["final_eval"]
        env = next((ln.split(":", 1)[1].strip() for ln in (d / "config.yaml").read_text().splitlines()
                    if ln.strip().startswith("id:")), "?")  # fmt: skip
        lines.append(
            f"| `{d.relative_to(HERE)}` | {env} | {s['timesteps']:,} | {_num(s.get('wall_seconds'), '{:.0f}')} | "
            f"{f['success_rate']:.2f} | {_num(f.get('time_to_goal'))} | {_num(f.get('collisions'), '{:.2f}')} |"
        )
    return "\n".join(lines) + "\n"


def _per_scene(pol: str, names: tuple[str, ...], made: list[str]) -> dict[tuple[str, str], dict]:
    """(group, scene) -> the aggregate of `pol`, waypoints on, from the result files `names` (a scene
    measured in two files is read from the first); each file's command is added to `made`."""
    found: dict[tuple[str, str], dict] = {}
    for name in names:
        path = HERE / "results" / name
        if not path.exists():
            continue
        d = json.loads(path.read_text())
        made.append(f"- `{path.relative_to(HERE.parent.parent)}`: `{d['command']}`")
        for a in d["aggregate"].values():
            rooms = a["group"] == "heldout" and a["scene"] != "heldout"
            if a["waypoints"] and a["policies"] == pol and not rooms:
                found.setdefault((a["group"], a["scene"]), a)
    return found


def _scene_label(key: tuple[str, str], a: dict | None) -> str:
    return f"{a['scenes']} rooms, pooled" if key == ("heldout", "heldout") and a else key[1]


def _diff(a: dict | None, b: dict | None) -> str:
    return f"{a['delivered'] - b['delivered']:+d}" if a and b and a["boxes"] == b["boxes"] else "-"


def _order(keys) -> list[tuple[str, str]]:
    return sorted(keys, key=lambda k: (k[0] == "heldout", k))


def today_table() -> str:
    """Learned against scripted per scene, waypoints on, from the files of TODAY."""
    made: list[str] = []
    learned = _per_scene("generalist", TODAY["generalist"], made)
    scripted = _per_scene("scripted", TODAY["scripted"], made)
    lines = [
        "| group | scene | learned (generalist): boxes delivered [95% CI] | scripted [95% CI] | learned - scripted |",
        "|---|---|---|---|---|",
    ]
    for key in _order(learned.keys() | scripted.keys()):
        a, b = learned.get(key), scripted.get(key)
        lines.append(f"| {key[0]} | {_scene_label(key, a)} | {boxes_cell(a) if a else '-'} | {boxes_cell(b) if b else '-'} "
                     f"| {_diff(a, b)} |")  # fmt: skip
    return "\n".join(lines) + "\n\nMade by:\n\n" + "\n".join(made) + "\n"


def change_table() -> str:
    """Today's files against the ones before the last controller change (BEFORE), per policy and scene."""
    made: list[str] = []
    lines = [
        "| policies | group | scene | before: boxes delivered [95% CI] | today [95% CI] | today - before |",
        "|---|---|---|---|---|---|",
    ]
    for pol, names in TODAY.items():
        before, now = _per_scene(pol, BEFORE[pol], made), _per_scene(pol, names, made)
        for key in _order(before.keys() & now.keys()):
            a, b = now[key], before[key]
            lines.append(
                f"| {pol} | {key[0]} | {_scene_label(key, a)} | {boxes_cell(b)} | {boxes_cell(a)} | {_diff(a, b)} |"
            )
    return "\n".join(lines) + "\n\nMade by:\n\n" + "\n".join(made) + "\n"


def _replace(text: str, begin: str, end: str, body: str) -> str:
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return head + begin + "\n" + body + end + tail


def main(argv: list[str] | None = None) -> None:
    check = "--check" in (sys.argv[1:] if argv is None else argv)  # exit 1 when README.md is not what it writes
    files = sorted((HERE / "results").glob("waypoints_*.json"))
    delivery = sorted((HERE / "results").glob("delivery*.json"))
    readme = HERE / "README.md"
    text = _replace(readme.read_text(), BEGIN, END, table(files))
    if DELIVERY_BEGIN in text and delivery:
        text = _replace(text, DELIVERY_BEGIN, DELIVERY_END, delivery_table(delivery))
        text = _replace(text, HELDOUT_BEGIN, HELDOUT_END, delivery_table(delivery, heldout_rooms=True))
        files = files + delivery
    if TODAY_BEGIN in text:
        text = _replace(text, TODAY_BEGIN, TODAY_END, today_table())
    if CHANGE_BEGIN in text:
        text = _replace(text, CHANGE_BEGIN, CHANGE_END, change_table())
    if GEN_BEGIN in text:
        text = _replace(text, GEN_BEGIN, GEN_END, generation_line())
    if ROOMS_BEGIN in text:
        text = _replace(text, ROOMS_BEGIN, ROOMS_END, heldout_rooms())
    fits = sorted((HERE / "results").glob("fit_*.md"))  # measure_fit.py's tables, each naming its command
    if FIT_BEGIN in text and fits:
        text = _replace(text, FIT_BEGIN, FIT_END, "\n".join(f.read_text() for f in fits))
    text = _replace(text, POLICIES_BEGIN, POLICIES_END, policies_table())
    if check:
        if text != readme.read_text():
            raise SystemExit(f"{readme} is stale: run python experiments/animation/report.py")
        return
    readme.write_text(text)
    print(f"wrote {readme} from {len(files)} result files")


if __name__ == "__main__":
    main()

"""The result tables of the three reproductions' READMEs, from the committed stores and summaries.

python experiments/readme_tables.py            # rewrite the blocks
python experiments/readme_tables.py --check    # exit 1 if a README's block differs from what this writes

Each table sits in its README between `<!-- NAME:begin -->` and `<!-- NAME:end -->`; only those blocks
are rewritten, and each names this command and the files it read. Study statistics come from the
study's `results.sqlite` through `boxpush2d.ablation.report.summarise_study` (the numbers of its
`report.md`); the per-size, per-configuration and per-episode tables from the eval_grid and
convergence files named in each block. The study's own numbers (its tables and text) are quoted with
their section. Whether a finding agrees is the README's judgement, written here beside the numbers it
rests on; a comparison marked "CIs disjoint" or "CIs overlap" is computed, not typed.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import statistics
import sys
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path

import numpy as np
import yaml

from boxpush2d.ablation.report import read_study, summarise_study
from boxpush2d.ablation.stats import mean_ci, summarise
from boxpush2d.ablation.store import Store

sys.path.insert(0, str(Path(__file__).parent / "animation"))
from report import boxes_cell, why_cell  # noqa: E402  (the animation tables' cells, one implementation)

HERE = Path(__file__).parent
COMMAND = "python experiments/readme_tables.py"
BOX, PHYS, EXPL = HERE / "box_manipulation", HERE / "physics_aware", HERE / "exploration"


# --- formatting ---------------------------------------------------------------------------------
def num(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, float) and math.isinf(v):
        return "∞" if v > 0 else "-∞"
    return f"{v:.3g}"


def ci(c: dict | None) -> str:
    """mean [low, high] of a summary cell (or an Estimate as a dict); (n=k) when k < 5 seeds."""
    if not c:
        return "–"
    m, lo, hi = (c.get(k, c.get(alt)) for k, alt in (("mean", "value"), ("ci_low", "low"), ("ci_high", "high")))
    if m is None or (isinstance(m, float) and math.isnan(m)):
        return "–"
    short = f" (n={c['n']})" if c.get("n", 5) < 5 else ""
    return f"{num(m)} [{num(lo)}, {num(hi)}]{short}"


def overlap(a: dict, b: dict) -> str:
    """Whether two cells' CIs overlap, and which mean is higher."""
    keys = ("ci_low", "ci_high") if "ci_low" in a else ("low", "high")
    lo_a, hi_a, lo_b, hi_b = (x.get(k) for x in (a, b) for k in keys)
    if any(v is None or (isinstance(v, float) and math.isnan(v)) for v in (lo_a, hi_a, lo_b, hi_b)):
        return "CI undefined"
    return "CIs overlap" if lo_a <= hi_b and lo_b <= hi_a else "CIs disjoint"


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + ["| " + " | ".join(r) + " |" for r in rows]


def source(*files: Path) -> str:
    names = ", ".join(f"`{f.relative_to(HERE.parent)}`" for f in files)
    return f"Written by `{COMMAND}` from {names}; mean [95% bootstrap CI] over seeds."


# --- data ---------------------------------------------------------------------------------------
_SUMMARIES: dict[Path, dict] = {}


def study_cells(study_dir: Path) -> dict:
    """variant -> scene -> metric -> cell, as the study's report.md has them (from its store)."""
    if study_dir not in _SUMMARIES:
        _SUMMARIES[study_dir] = summarise_study(read_study(study_dir))
    return _SUMMARIES[study_dir]


def cell(study_dir: Path, variant: str, metric: str, scene: str = "") -> dict | None:
    return study_cells(study_dir).get(variant, {}).get(scene, {}).get(metric)


def extra_cells(study_dir: Path, metric: str, baseline: str) -> dict:
    """A metric the store holds that the study's report does not list: variant -> cell (own scene)."""
    with Store(study_dir / "results.sqlite") as store:
        rows = store.metrics()
    return {v: by[""][metric] for v, by in summarise(rows, baseline, metrics=[metric]).items() if "" in by}


def last_curve_point(study_dir: Path, metric: str) -> dict[str, dict]:
    """variant -> mean_ci over seeds of each seed's last learning-curve value of `metric`."""
    with Store(study_dir / "results.sqlite") as store:
        rows = store.curves()
    last: dict[str, dict[int, tuple[int, float]]] = defaultdict(dict)
    for variant, seed, t, m, v in rows:
        if m == metric and v is not None and (seed not in last[variant] or t > last[variant][seed][0]):
            last[variant][seed] = (t, v)
    return {v: mean_ci([x for _, x in by.values()])._asdict() for v, by in last.items()}


def per_seed(study_dir: Path, variant: str, metric: str) -> list[float]:
    with Store(study_dir / "results.sqlite") as store:
        rows = store.metrics("")
    return [v for var, _s, _sc, m, v in sorted(rows, key=lambda r: r[1]) if var == variant and m == metric]


def load(path: Path) -> dict:
    return json.loads(path.read_text())


# --- box manipulation ---------------------------------------------------------------------------
def box_reward_terms() -> list[str]:
    d = BOX / "reward_terms"
    train_return = last_curve_point(d, "return")
    eval_return = extra_cells(d, "return", "full")

    def row(finding, metric_label, base, other, verdict):
        return [finding, metric_label, ci(base), ci(other), verdict + (f" ({overlap(base, other)})" if other else "")]

    full = lambda m: cell(d, "full", m)  # noqa: E731
    rows = [
        row("with all four terms the agent delivers the box (6.1)", "success rate", full("success_rate"), None,
            "yes, in part of the episodes"),
        row("without forward progress the box is not pushed to the goal; the agent wanders near it (6.1, 1)",
            "success rate", full("success_rate"), cell(d, "no_forward", "success_rate"),
            "**no** on this task (the 6 m check below: yes)"),
        row("", "final box-goal distance [m]", full("final_position_error"),
            cell(d, "no_forward", "final_position_error"), "**no** on this task"),
        row("without orientation progress the goal orientation is not met (6.1, 2)", "final orientation error [rad]",
            full("final_orientation_error"), cell(d, "no_orientation", "final_orientation_error"),
            "**untestable here**: orientation is not part of success; both are near a random orientation's π/4"
            " (tested on the full task above)"),
        row("without the collision term the agent pushes the box into obstacles (6.1, 3)", "collisions per episode",
            full("collisions"), cell(d, "no_collision", "collisions"),
            "**no**: collisions are rare in both (the clutter check below: direction only)"),
        row("without the finish-time term the cumulative reward in the learning session is higher (6.1, 4)",
            "return at the last in-training evaluation (the learning curve)", train_return["full"], train_return["no_time"],
            "direction " + ("yes" if train_return["no_time"]["value"] > train_return["full"]["value"] else "no")),
        row("", "return in the final evaluation", eval_return["full"], eval_return["no_time"],
            "direction " + ("yes" if eval_return["no_time"]["mean"] > eval_return["full"]["mean"] else "no")),
        row("... and the orientation is sometimes not adjusted near the goal (6.1, 4)", "final orientation error [rad]",
            full("final_orientation_error"), cell(d, "no_time", "final_orientation_error"),
            "**untestable here** (as for 6.1, 2)"),
    ]  # fmt: skip
    return [source(d / "results.sqlite"), ""] + table(
        ["finding of the study (section, item)", "measured", "all terms", "term dropped", "agrees?"], rows
    )


WEIGHT_NOTES = {
    "forward_x0.5": "6.2, 1: may push the box away from the goal at first",
    "forward_x2": "6.2, 2: like dropping orientation; unwilling to turn the box once in position",
    "orientation_x0.5": "6.2, 3: like the standard weights, slower and with less reward",
    "orientation_x2": "6.2, 4: adjusts the orientation earlier",
    "collision_x0.5": "6.2, 5: hits obstacles two or more times",
    "collision_x2": "6.2, 6: keeps the box off obstacles before delivering it",
    "time_x0.5": "6.2, 7: slower to adjust the orientation, not the fastest rotation",
    "time_x2": "6.2, 8: shorter transport, does not avoid obstacles",
}


def box_weights() -> list[str]:
    d = BOX / "reward_terms"
    metrics = ("success_rate", "collisions", "final_orientation_error", "time_to_goal")
    rows = [["full (boxpush2d's weights)", "–"] + [ci(cell(d, "full", m)) for m in metrics]]
    for v, note in WEIGHT_NOTES.items():
        rows.append([v, note] + [f"{ci(cell(d, v, m))}, {overlap(cell(d, 'full', m), cell(d, v, m))}" for m in metrics])
    return [source(d / "results.sqlite"), "CI comparisons are against `full`.", ""] + table(
        ["variant", "what the study saw (section, item)", "success rate", "collisions per episode",
         "final orientation error [rad]", "time to goal [s]"], rows)  # fmt: skip


def box_checks() -> list[str]:
    fd, cc, ow = BOX / "forward_distance", BOX / "collision_clutter", BOX / "orientation_weight"
    rows = []
    for metric, label in (("success_rate", "success rate"), ("final_position_error", "final box-goal distance [m]")):
        a, b = cell(fd, "full", metric), cell(fd, "no_forward", metric)
        rows.append(["6 m push, agent spawned anywhere: no forward progress", label, ci(a), ci(b), overlap(a, b)])
    for metric, label in (("collisions", "collisions per episode"), ("success_rate", "success rate")):
        a, b = cell(cc, "full", metric), cell(cc, "no_collision", metric)
        rows.append(["cluttered floor (six obstacles, CB 1-2.5x): no collision term", label, ci(a), ci(b),
                     overlap(a, b)])  # fmt: skip
    for w in ("w1", "w3"):
        for metric, label in (("final_orientation_error", "final orientation error [rad]"),
                              ("success_rate", "success rate")):  # fmt: skip
            a, b = cell(ow, "w0.1", metric), cell(ow, w, metric)
            rows.append([f"orientation weight {w[1:]} against boxpush2d's 0.1", label, ci(a), ci(b), overlap(a, b)])
    return [source(fd / "results.sqlite", cc / "results.sqlite", ow / "results.sqlite"), ""] + table(
        ["check", "measured", "full reward / weight 0.1", "variant", "comparison"], rows
    )


def box_rays(folder: str = "rays", findings: bool = False) -> Callable[[], list[str]]:
    """The agent-ray sweep of a study (4, 8, 12, 30 rays), from its convergence.json and store; with
    `findings`, 6.3.1's findings against it."""

    def make() -> list[str]:
        d = BOX / folder
        if not (d / "convergence.json").exists():
            return [f"Written by `{COMMAND}`: `{folder}.yaml` has no convergence.json yet (no finished run)."]
        conv = load(d / "convergence.json")
        with Store(d / "results.sqlite") as store:
            seconds = defaultdict(list)
            for r in store.runs("done"):
                seconds[r.variant].append(r.seconds)
        rows = []
        for v, c in conv["variants"].items():
            rows.append([v.removeprefix("n_rays_"), c["reached"], ci(c["auc"]), ci(cell(d, v, "success_rate")),
                         num(float(np.mean(seconds[v])))])  # fmt: skip
        rows.sort(key=lambda r: int(r[0]))
        lines = [
            source(d / "convergence.json", d / "results.sqlite"),
            f"Convergence: `{conv['command']}`.",
            "",
        ] + table(
            ["agent rays", f"runs reaching {conv['threshold']} success", "area under the success curve",
             "final success (50 episodes)", "wall s per run (mean)"], rows)  # fmt: skip
        return lines + ([""] + _ray_findings(d, conv) if findings else [])

    return make


def _ray_findings(d: Path, conv: dict) -> list[str]:
    """6.3.1's findings (Fig. 7, 10) against a ray sweep: converging in fewer episodes read as a larger
    area under the success curve, the reward as the final evaluation's return, push-and-adjust as the
    agent's mean heading change per decision (`smoothness`)."""
    auc = {int(v.removeprefix("n_rays_")): c["auc"] for v, c in conv["variants"].items()}
    ret = {int(v.removeprefix("n_rays_")): c for v, c in extra_cells(d, "return", "n_rays_8").items()}
    turn = {int(v.removeprefix("n_rays_")): c for v, c in extra_cells(d, "smoothness", "n_rays_8").items()}

    def both(cells, n, others, higher):
        return "; ".join(f"{n} against {o}: {_claim(cells[n], cells[o], higher)}" for o in others)

    rows = [
        ["12 rays converge in fewer episodes than 4 or 8 (Fig. 7a)", "area under the success curve: "
         + ", ".join(f"{n}: {ci(auc[n])}" for n in (4, 8, 12)), both(auc, 12, (4, 8), True)],
        ["with few rays more samples are needed: 4 rays the slowest of 4, 8, 12 (125k against 100k and 102k episodes)",
         "the same areas", both(auc, 4, (8, 12), False)],
        ["the reward received is less for fewer rays (Fig. 7a: 4 and 8 rays 4, 12 rays 4.5)",
         "return of the final evaluation: " + ", ".join(f"{n}: {ci(ret[n])}" for n in (4, 8, 12)),
         both(ret, 12, (4, 8), True)],
        ["more rays need more samples to converge (6.3.1's reasoning; 30 rays, Fig. 7b)",
         f"area under the success curve: 30: {ci(auc[30])}, 12: {ci(auc[12])}", both(auc, 30, (12,), False)],
        ["with 30 rays the agent pushes and adjusts, with 12 it pushes along a smooth curve (Fig. 10b)",
         "mean heading change per decision [rad], final evaluation: "
         + ", ".join(f"{n}: {ci(turn[n])}" for n in (12, 30)), both(turn, 30, (12,), True)],
    ]  # fmt: skip
    return table(["finding of the study (6.3.1)", "here", "agrees?"], rows)


def box_obstacle_scale(folder: str = "obstacle_scale") -> Callable[[], list[str]]:
    """CA against CB (6.3.2, Fig. 11: CA converges in fewer episodes), from a study's convergence.json."""

    def make() -> list[str]:
        d = BOX / folder
        if not (d / "convergence.json").exists():
            return [f"Written by `{COMMAND}`: `{folder}.yaml` has no finished run yet."]
        conv = load(d / "convergence.json")
        cv = conv["variants"]
        if not {"CA", "CB"} <= cv.keys():
            return [f"Written by `{COMMAND}` from `{(d / 'convergence.json').relative_to(HERE.parent)}`: "
                    f"finished runs of {', '.join(sorted(cv)) or 'neither condition'} only."]  # fmt: skip
        rows = [
            [v, c["reached"], ci(c["timesteps_to_threshold"]), ci(c["auc"]), ci(cell(d, v, "success_rate"))]
            for v, c in cv.items()
        ]
        p = cell(d, "CB", "success_rate")["p_improvement"]
        return [source(d / "convergence.json", d / "results.sqlite"), f"Convergence: `{conv['command']}`.", ""] + (
            table(
                [
                    "condition",
                    f"runs reaching {conv['threshold']} success",
                    "timesteps to reach it (those runs)",
                    "area under the success curve",
                    "final success (50 episodes)",
                ],
                rows,
            )  # fmt: skip
            + [
                "",
                f"P(CB's final success above CA's) = {num(p)}. CA converges faster than CB (6.3.2, Fig. 11), "
                f"read as a larger area under the success curve: {_claim(cv['CA']['auc'], cv['CB']['auc'], True)}.",
            ]
        )

    return make


def pilot_table(d: Path, study: str, metrics: dict[str, str]) -> Callable[[], list[str]]:
    """A one-seed probe study's table (`metrics`: store name -> column title): each variant's final
    evaluation and its best in-training success."""

    def make() -> list[str]:
        if not (d / "results.sqlite").exists():
            return [f"Written by `{COMMAND}`: `{study}` has not been run."]
        with Store(d / "results.sqlite") as store:
            runs, curves = store.runs(), store.curves()
        best: dict[str, tuple[float, int]] = {}
        for variant, _seed, t, m, v in curves:
            if m == "success_rate" and v is not None and v > best.get(variant, (-1.0, 0))[0]:
                best[variant] = (v, t)
        rows = []
        for r in runs:
            v = r.variant
            if r.status != "done":
                rows.append([v, str(r.seed), r.status] + ["–"] * (len(metrics) + 1))
                continue
            b, t = best.get(v, (math.nan, 0))
            rows.append(
                [v, str(r.seed)] + [ci(cell(d, v, m)) for m in metrics] + [f"{num(b)} at {t:,}", f"{r.seconds:.0f}"]
            )
        return [source(d / "results.sqlite") + " One seed per variant: no interval.", ""] + table(
            ["variant", "seed", *metrics.values(), "best in-training success, at step", "train wall [s]"], rows
        )

    return make


def box_dense_trained() -> list[str]:
    """6.1's "trained agents fail on the dense scene": the Push-v0 recipe trained on PushDense-v0,
    beside the same recipe's sparse-scene curve at the same step."""
    d = BOX / "dense_trained"
    if not (d / "results.sqlite").exists():
        return [f"Written by `{COMMAND}`: `dense_trained.yaml` has not been run."]
    with Store(d / "results.sqlite") as store:
        runs = store.runs()
    done = [r for r in runs if r.status == "done"]
    if not done:
        return [f"Written by `{COMMAND}` from `{(d / 'results.sqlite').relative_to(HERE.parent)}`: "
                f"0 of {len(runs)} runs finished."]  # fmt: skip
    steps = max(r.config["total_timesteps"] for r in done)
    band = json.loads(PUSH_CURVE.read_text())["mean_band"]
    at = band["timesteps"].index(float(steps))
    sparse = {"value": band["mean"][at], "low": band["ci_low"][at], "high": band["ci_high"][at], "n": band["n"][at]}
    dense_curve = last_curve_point(d, "success_rate")["dense"]
    final = cell(d, "dense", "success_rate")
    rows = [
        ["sparse (Push-v0)", str(int(band["n"][at])), ci(sparse), "–"],
        ["dense (PushDense-v0)", str(len(done)), ci(dense_curve), ci(final)],
    ]
    if final["ci_high"] < 0.5:
        verdict = "**agrees**: the dense runs fail in most episodes (the interval below one half)"
    elif final["ci_low"] > 0.5:
        verdict = "**disagrees**: the dense runs succeed in most episodes (the interval above one half)"
    else:
        verdict = "**not shown**: the interval spans one half"
    return [
        source(d / "results.sqlite", PUSH_CURVE)
        + f" {len(done)} of {len(runs)} dense runs finished; the sparse row is the recipe's curve at the same step.",
        "",
        *table(
            [
                "scene",
                "seeds",
                f"success at the end of {steps:,} steps (the last in-training evaluation)",
                "final evaluation (50 episodes)",
            ],
            rows,
        ),  # fmt: skip
        "",
        f"Trained agents fail on the dense scene most of the time (6.1): {verdict}; "
        f"dense against sparse at {steps:,} steps: {overlap(dense_curve, sparse)}.",
    ]


def box_reward_terms_full_task() -> list[str]:
    """Section 6.1's ablation on the full task (the orientation part of success): each finding against
    the Push-v0 recipe with all terms, as far as the study has run."""
    d = BOX / "reward_terms_full_task"
    if not (d / "results.sqlite").exists():
        return [f"Written by `{COMMAND}`: `reward_terms_full_task.yaml` has not been run."]
    with Store(d / "results.sqlite") as store:
        runs = store.runs()
    done = {v: sum(r.status == "done" for r in runs if r.variant == v) for v in dict.fromkeys(r.variant for r in runs)}
    if not done.get("full"):
        return [f"Written by `{COMMAND}` from `{(d / 'results.sqlite').relative_to(HERE.parent)}`: "
                f"{sum(done.values())} of {len(runs)} runs finished, none of the full reward yet."]  # fmt: skip
    train_return = last_curve_point(d, "return")  # (finished runs only, as the cells are)
    full = lambda m: cell(d, "full", m)  # noqa: E731

    def row(finding, label, other, metric, higher):
        base = train_return.get("full") if metric == "return" else full(metric)
        return [finding, label, ci(base), ci(other), _claim(other, base, higher)]

    delivers = full("success_rate")
    if delivers["n"] < 2:
        delivers_verdict = f"direction {'agrees' if delivers['mean'] > 0.5 else 'disagrees'} (one seed)"
    else:
        delivers_verdict = "**agrees**" if delivers["ci_low"] > 0.5 else "**not shown**: the interval reaches one half"
    rows = [
        ["with all four terms the agent delivers the box (6.1)", "success rate (above one half?)", ci(delivers), "–",
         delivers_verdict],
        row("without forward progress the box is not pushed to the goal (6.1, 1)", "success rate",
            cell(d, "no_forward", "success_rate"), "success_rate", False),
        row("", "final box-goal distance [m]", cell(d, "no_forward", "final_position_error"),
            "final_position_error", True),
        row("without orientation progress the goal orientation is not met (6.1, 2)", "final orientation error [rad]",
            cell(d, "no_orientation", "final_orientation_error"), "final_orientation_error", True),
        row("", "success rate (the orientation is part of it)", cell(d, "no_orientation", "success_rate"),
            "success_rate", False),
        row("without the collision term the agent pushes the box into obstacles (6.1, 3)", "collisions per episode",
            cell(d, "no_collision", "collisions"), "collisions", True),
        row("without the finish-time term the cumulative reward in the learning session is higher (6.1, 4)",
            "return at the last in-training evaluation", train_return.get("no_time"), "return", True),
        row("... and the orientation is sometimes not adjusted near the goal (6.1, 4)", "final orientation error [rad]",
            cell(d, "no_time", "final_orientation_error"), "final_orientation_error", True),
    ]  # fmt: skip
    finished = ", ".join(f"{v} {n}/{sum(r.variant == v for r in runs)}" for v, n in done.items())
    return [
        source(d / "results.sqlite") + f' Runs finished: {finished}. A claim reads "agrees" when the dropped'
        " term's interval lies on the finding's side of the full reward's, \"direction\" when they overlap.",
        "",
    ] + table(["finding of the study (section, item)", "measured", "all terms", "term dropped", "agrees?"], rows)


def box_sizes(folder: str = "box_size", findings: bool = False) -> Callable[[], list[str]]:
    """Every box-size policy's success on every size (eval_grid's sizes.json); with `findings`, 6.4's
    findings against it."""

    def make() -> list[str]:
        d = BOX / folder
        if not (d / "sizes.json").exists():
            return [f"Written by `{COMMAND}`: `{folder}.yaml` has no sizes.json yet (no finished run evaluated)."]
        doc = load(d / "sizes.json")
        cells = list(doc["cells"])
        order = sorted(
            doc["summary"], key=lambda v: (v[:2], int(v.split("LV")[1]) if "LV" in v else 0)
        )  # DA_LV1, _LV6, _LV11
        rows = [[v] + [ci(doc["summary"][v][c]["success_rate"]) for c in cells] for v in order]
        lines = [source(d / "sizes.json"), f"Evaluation: `{doc['command']}`."]
        if findings:  # a study still running: how much of it the table holds
            evaluated = len({(r["variant"], r["seed"]) for r in doc["runs"]})
            with Store(d / "results.sqlite") as store:
                runs = store.runs()
            lines.append(f"{evaluated} of {len(runs)} runs evaluated.")  # not the live store's count of finished
        lines += [""] + table(["condition", *cells], rows)
        return lines + ([""] + _size_findings(doc["summary"]) if findings else [])

    return make


def _above_half(cell: dict | None) -> str:
    """Whether a success cell is above one half: agrees / disagrees when its CI lies on one side, else
    the direction of its mean."""
    if not cell or math.isnan(cell.get("mean", math.nan)):
        return "–"
    lo, hi = cell.get("ci_low", math.nan), cell.get("ci_high", math.nan)
    if math.isnan(lo) or math.isnan(hi):
        return f"direction {'agrees' if cell['mean'] > 0.5 else 'disagrees'} (CI undefined)"
    if lo > 0.5 or hi < 0.5:
        return "**agrees**" if lo > 0.5 else "**disagrees**"
    return f"direction {'agrees' if cell['mean'] > 0.5 else 'disagrees'} (the CI holds one half)"


def _size_findings(summary: dict) -> list[str]:
    """6.4's findings (Fig. 13) against the success of each condition's policies on each size."""

    def c(v, size):
        return summary.get(v, {}).get(size, {}).get("success_rate")

    def pairs(items, higher):
        return "; ".join(f"{a} against {b}: {_claim(c(*a.split(' on ')), c(*b.split(' on ')), higher)}"
                         for a, b in items)  # fmt: skip

    rows = [
        ["DA: LV6 is the worst size, each policy on its own size (6.4, Fig. 13a)",
         ", ".join(f"DA_{z} on {z}: {ci(c('DA_' + z, z))}" for z in ("LV1", "LV6", "LV11")),
         pairs([("DA_LV6 on LV6", "DA_LV1 on LV1"), ("DA_LV6 on LV6", "DA_LV11 on LV11")], False)],
        ["DB, trained LV1 -> LV6 -> LV11, pushes properly in LV6 and LV11 (6.4; here: on LV11, its last size)",
         f"DB on LV11 (its last size): {ci(c('DB', 'LV11'))}",
         _above_half(c("DB", "LV11"))],
        ["... but after training fails on LV1 and LV6 (6.4: it forgets)",
         ", ".join(f"DB on {z}: {ci(c('DB', z))}" for z in ("LV1", "LV6")),
         pairs([("DB on LV1", "DA_LV1 on LV1"), ("DB on LV6", "DA_LV6 on LV6"),
                ("DB on LV1", "DC on LV1"), ("DB on LV6", "DC on LV6")], False)],
        ["DC, then trained on random sizes, handles every size (6.4)",
         ", ".join(f"DC on {z}: {ci(c('DC', z))}" for z in ("LV1", "LV6", "LV11")),
         "; ".join(f"{z}: {_above_half(c('DC', z))}" for z in ("LV1", "LV6", "LV11"))],
    ]  # fmt: skip
    return table(["finding of the study (6.4)", "here", "agrees?"], rows)


DENSE_WAYPOINTS = HERE / "animation" / "results" / "delivery_s16_dense_waypoints.json"
DENSE_SMALL_BOX = HERE / "animation" / "results" / "delivery_s16_dense_small_box.json"


def _dense_cells(path: Path) -> tuple[dict, dict[bool, dict]]:
    """A measure_delivery.py file of the generalist pair on the dense scenes: (the file, waypoints -> cell)."""
    doc = load(path)
    return doc, {a["waypoints"]: a for a in doc["aggregate"].values() if a["policies"] == "generalist"}


def _verdict(better: dict, worse: dict) -> tuple[str, str]:
    """(agrees / disagrees / not shown, CIs overlap or disjoint) for "`better` delivers more than `worse`"."""
    apart = overlap(*({"low": a["ci95"][0], "high": a["ci95"][1]} for a in (better, worse)))
    if apart != "CIs disjoint":
        return "**not shown** (CIs overlap)", apart
    return ("**agrees**" if better["delivery_rate"] > worse["delivery_rate"] else "**disagrees**"), apart


def box_dense_waypoints() -> list[str]:
    """6.1's intermediate points in the dense scene, with learned policies: the generalist pair on the
    generated dense scenes, waypoints on against off, from one measure_delivery.py file."""
    doc, cells = _dense_cells(DENSE_WAYPOINTS)
    on, off = cells[True], cells[False]
    verdict, apart = _verdict(on, off)
    rows = [[label, boxes_cell(a), why_cell(a)] for label, a in (("on", on), ("off", off))]
    return [
        f"Written by `{COMMAND}` from `{DENSE_WAYPOINTS.relative_to(HERE.parent)}` (`{doc['command']}`);",
        "boxes delivered with Wilson 95% intervals, one generated dense scene per seed.",
        "",
        *table(["waypoints", "boxes delivered [95% CI]", "not delivered: why"], rows),
        "",
        f"Intermediate points rescue the dense scene (6.1), with learned policies: {verdict}; on against off, {apart}.",
    ]


def box_dense_small_box() -> list[str]:
    """6.1's smaller box in the dense scene: the same scenes and seeds with every box's sides scaled
    (measure_delivery.py --box-scale), against the scenes as generated, waypoints off and on."""
    _, full = _dense_cells(DENSE_WAYPOINTS)
    doc, small = _dense_cells(DENSE_SMALL_BOX)
    scale = small[False]["box_scale"]
    rows = [[f"x {s:g}", label, boxes_cell(c[wp]), why_cell(c[wp])]
            for wp, label in ((False, "off"), (True, "on")) for s, c in ((1.0, full), (scale, small))]  # fmt: skip
    lines = [
        f"Written by `{COMMAND}` from `{DENSE_WAYPOINTS.relative_to(HERE.parent)}` and "
        f"`{DENSE_SMALL_BOX.relative_to(HERE.parent)}` (`{doc['command']}`); boxes delivered with Wilson 95% "
        "intervals, the same generated dense scenes and seeds.",
        "",
        *table(["box sides", "waypoints", "boxes delivered [95% CI]", "not delivered: why"], rows),
        "",
    ]
    for wp, label in ((False, "without waypoints"), (True, "with waypoints")):
        verdict, apart = _verdict(small[wp], full[wp])
        lines.append(f"A smaller box sticks less (6.1), {label}: {verdict}; x {scale:g} against x 1, {apart}.")
    return lines


# --- physics-aware ------------------------------------------------------------------------------
def phys_friction(key: str = "friction", folder: str = "friction") -> Callable[[], list[str]]:
    """Basic against energy-aware on a friction floor: findings.json's re-evaluation (`key`) and the
    study's own store (`folder`)."""

    def make() -> list[str]:
        found = load(PHYS / "findings.json").get(key)
        if found is None:
            return [f"Written by `{COMMAND}`: `findings.json` has no `{key}` yet (its study has not finished)."]
        return _friction_rows(found, PHYS / folder)

    return make


def _friction_rows(f: dict, d: Path) -> list[str]:
    rows = [[v, ci(c["success_rate"]), ci(c["energy_per_success"]), ci(c["alpha_success"]),
             ci(cell(d, v, "energy")), ", ".join(num(x) for x in per_seed(d, v, "energy"))]
            for v, c in f.items()]  # fmt: skip
    e = {v: c["energy_per_success"] for v, c in f.items()}
    s = {v: cell(d, v, "energy") for v in f}
    a = {v: c["alpha_success"] for v, c in f.items()}
    return (
        [
            source(PHYS / "findings.json", d / "results.sqlite"),
            f"Re-evaluation: 100 episodes per run (`findings.json`); the study's own evaluation: "
            f"`{(d / 'report.md').relative_to(PHYS)}`.",
            "",
        ]
        + table(
            [
                "variant",
                "success rate",
                "energy per successful episode [J]",
                "alpha(tau) of successful episodes",
                "energy per episode, study evaluation [J]",
                "... per seed 0-4",
            ],
            rows,
        )
        + [  # fmt: skip
            "",
            f"Energy per success, basic against energy-aware: {overlap(e['basic'], e['energy_aware'])}; "
            f"in the study's own evaluation: {overlap(s['basic'], s['energy_aware'])}. "
            f"alpha(tau): {overlap(a['basic'], a['energy_aware'])}.",
        ]
    )


def phys_mass() -> list[str]:
    m = load(PHYS / "findings.json")["mass"]
    rows = [[v, ci(c["heavy_trained"]), ci(c["heavy_held_out"]), ci(c["success_all"])] for v, c in m.items()]
    return [source(PHYS / "findings.json"), ""] + table(
        ["variant", "heavy-box rate, 10 training configurations", "heavy-box rate, 6 others", "success, all 16"],
        rows,
    )


MASS_TRIALS = PHYS / "mass_per_configuration"


def _not_settled(n: int) -> str:
    return "" if n >= 10 else f"not settled ({n} of the 10 trials run): "


def run_times(runs) -> tuple[list, float, int]:
    """A store's finished runs, the mean wall time of a run and how many are left. A resumed run's
    seconds are its last attempt's only, so the mean is over the runs done in one attempt (NaN if none)."""
    done = [r for r in runs if r.status == "done"]
    whole = [r.seconds for r in done if r.attempts == 1]
    return done, float(np.mean(whole)) if whole else math.nan, len(runs) - len(done)


def phys_mass_per_configuration() -> list[str]:
    """The one-trial-per-configuration study: the seed's two Figure 7 statements and the energy per
    successful episode, from findings.json and the study's store (finished runs and their wall time)."""
    m = load(PHYS / "findings.json")["mass_per_configuration"]
    with Store(MASS_TRIALS / "results.sqlite") as store:
        runs = store.runs()
    done, per_run, left = run_times(runs)
    b, e = m["basic"], m["energy_aware"]

    def trials_text(r: dict) -> str:
        return f"{r['trials']} trials" + (
            f" (configurations {', '.join(r['by_configuration'])})" if r["trials"] else ""
        )

    heavy_e = e["trials_with_success"] - e["always_light"]
    # one configuration whose trial pushes the heavy box contradicts "always ... in all 10", however many are run
    verdict_e = (f"**no**: the heavy box pushed in {heavy_e} of {e['trials_with_success']} configurations "
                 f"({e['trials']} of the 10 trials run)" if heavy_e
                 else "yes" if e["trials_with_success"] else "untested: no trial succeeded")  # fmt: skip
    hb = b["heavy_rate"]
    if not b["trials_with_success"]:
        verdict_b = "untested: no trial succeeded"
    elif not all(isinstance(x, float) and math.isfinite(x) for x in (hb["ci_low"], hb["ci_high"])):
        verdict_b = f"CI undefined with {b['trials_with_success']} trial"
    elif hb["ci_low"] <= 0.5 <= hb["ci_high"]:
        verdict_b = "yes (the CI holds 0.5)"
    else:
        verdict_b = "**no** (the CI excludes 0.5)"
    rows = [
        ["the energy-aware agent always pushes the lighter box, in all 10 configurations (Trajectory Distribution, "
         "Figure 7)", "heavy box in 0 of 10 configurations",
         f"only the light box in {e['always_light']} of {e['trials_with_success']} trials that succeeded "
         f"(of {trials_text(e)}); heavy-box rate {ci(e['heavy_rate'])}, {e['heavy_episodes']} of "
         f"{e['successful_episodes']} successful episodes", verdict_e if heavy_e else _not_settled(e["trials"]) + verdict_e],
        ["the baseline agent pushes the light or the heavy box with nearly equal probabilities (Trajectory "
         "Distribution, Figure 7)", "about 0.5", f"heavy-box rate {ci(hb)} over {b['trials_with_success']} "
         f"trials that succeeded (of {trials_text(b)}); {b['heavy_episodes']} of {b['successful_episodes']} "
         "successful episodes", _not_settled(b["trials"]) + verdict_b],
        ["successful-episode energy cost of both rewards is plotted over training (Figure 5, left)",
         "a plot; the slides state no result", f"energy per successful episode [J]: basic {ci(b['energy_per_success'])}, "
         f"energy-aware {ci(e['energy_per_success'])}",
         "no statement to test; " + overlap(b["energy_per_success"], e["energy_per_success"])],
        ["success rate of both rewards is plotted over training (Figure 5, right)", "a plot; the slides state no result",
         f"basic {ci(b['success_rate'])}, energy-aware {ci(e['success_rate'])}",
         "no statement to test; " + overlap(b["success_rate"], e["success_rate"])],
    ]  # fmt: skip
    return [
        f"Written by `{COMMAND}` from `{(PHYS / 'findings.json').relative_to(HERE.parent)}` and "
        f"`{(MASS_TRIALS / 'results.sqlite').relative_to(HERE.parent)}`; mean [95% bootstrap CI] over trials "
        "(one trial per configuration; the heavy-box rate over the trials with a success).",
        f"Evaluation: `{m['command']}`.",
        f"{len(done)} of {len(runs)} runs finished; a run done in one attempt took {per_run:.0f} s on average (on the 2 cores, "
        "shared with other work)"
        + (f", so the {left} left need about {num(left * per_run / 3600)} h more at that rate." if left else "."),
        "",
    ] + table(["finding of the study (slide, figure)", "the study", "boxpush2d", "agrees?"], rows)


# --- exploration --------------------------------------------------------------------------------
# The study's Table 1 and Table 2 (CPM, TPM, CPT; the paper's decimal commas as points).
TABLE_1 = {"baseline": (4.984, 3.96, 1.25), "curriculum": (10.568, 9.616, 1.09),
           "curriculum_hard_penalty": (4.592, 3.896, 1.18)}  # fmt: skip
TABLE_2 = {"rooms": (7.2, 1.8, 4), "corridor": (4.8, 14.2, 0.34), "corridor_tight": (29.6, 2.2, 13.45),
           "turn": (10.4, 10.4, 1), "crossroad": (23.4, 9.6, 2.44)}  # fmt: skip
EXPL_METRICS = ("targets_per_minute", "collisions_per_minute", "collisions_per_target", "success_rate")


def expl_shared() -> list[str]:
    d = EXPL / "study"
    rows = []
    for v, (cpm, tpm, cpt) in TABLE_1.items():
        rows.append([v] + [ci(cell(d, v, m)) for m in EXPL_METRICS] + [f"{tpm} / {cpm} / {cpt}"])
    return [source(d / "results.sqlite"), "CPT is CPM / TPM of the means over seeds, as the study's tables are.",
            ""] + table(["training", "TPM", "CPM", "CPT", "success rate",
                         "TPM / CPM / CPT in the study (Table 1)"], rows)  # fmt: skip


EXPL_FULL = EXPL / "study_full"


def expl_full() -> list[str]:
    """The study as seed 002 sets it up (study_full.yaml): how far it has run, and the shared-env
    numbers and lessons of the runs that finished."""
    path = EXPL_FULL / "results.sqlite"
    if not path.exists():
        return [f"Written by `{COMMAND}`: `study_full.yaml` has not been run."]
    with Store(path) as store:
        runs = store.runs()
    done, per_run, left = run_times(runs)
    lines = [
        source(path) + " (n = the seeds finished).",
        f"{len(done)} of {len(runs)} runs finished"
        + (f" (a run done in one attempt took {per_run:.0f} s on average, on the 2 cores shared with other work, "
           f"so the {left} left "
           f"need about {num(left * per_run / 3600)} h more at that rate)" if math.isfinite(per_run) and left else "")
        + ".",
    ]  # fmt: skip
    if not done:
        return lines
    last = extra_cells(EXPL_FULL, "last_lesson_reached", "baseline")
    rows = [[v] + [ci(cell(EXPL_FULL, v, m)) for m in EXPL_METRICS] + [ci(last.get(v)), f"{tpm} / {cpm} / {cpt}"]
            for v, (cpm, tpm, cpt) in TABLE_1.items()]  # fmt: skip
    return lines + [""] + table(["training", "TPM", "CPM", "CPT", "success rate", "share of runs in the last lesson",
                                 "TPM / CPM / CPT in the study (Table 1)"], rows)  # fmt: skip


def _claim(a: dict | None, b: dict | None, higher: bool) -> str:
    """Whether "a is above b" (higher) or "a is below b" holds between two cells: agrees / disagrees
    when the CIs are disjoint, else the direction, with "CIs overlap"."""
    if not a or not b:
        return "–"
    apart = overlap(a, b)
    mean = lambda c: c.get("mean", c.get("value"))  # noqa: E731  (a summary cell or an Estimate)
    holds = (mean(a) > mean(b)) == higher
    if apart == "CIs disjoint":
        return "**agrees**" if holds else "**disagrees**"
    return f"direction {'agrees' if holds else 'disagrees'} ({apart})"


def _alike(a: dict, b: dict) -> str:
    """Whether "a is like b" holds between two cells: agrees when their CIs overlap."""
    return "**agrees** (CIs overlap)" if overlap(a, b) == "CIs overlap" else "**disagrees** (CIs disjoint)"


def expl_full_findings() -> list[str]:
    """Seed 002's findings of 6.1-6.3 and 6.6, each against the faithful study's cells."""
    d = EXPL_FULL
    if not (d / "results.sqlite").exists():
        return [f"Written by `{COMMAND}`: `study_full.yaml` has not been run."]
    tpm, cpt, cpm = "targets_per_minute", "collisions_per_target", "collisions_per_minute"
    base, cur, hard = "baseline", "curriculum", "curriculum_hard_penalty"
    last = extra_cells(d, "last_lesson_reached", base)

    def c(v, m):
        return cell(d, v, m)

    def pair(v, w, m):
        return f"{ci(c(v, m))} against {ci(c(w, m))}"

    ratio = c(cur, tpm)["mean"] / c(base, tpm)["mean"]
    rows = [
        ["the baseline learns to reach the target, about 4 per minute (6.1, Table 1: 3.96)",
         f"TPM {ci(c(base, tpm))}, success {ci(c(base, 'success_rate'))}",
         "**agrees**" if c(base, "success_rate")["ci_low"] > 0.5 else "**disagrees**"],
        ["the curriculum reaches 2.6 times the baseline's targets (6.2)",
         f"TPM {pair(cur, base, tpm)} (ratio {num(ratio)})", _claim(c(cur, tpm), c(base, tpm), True)],
        ["... with fewer collisions (6.2; CPT 1.09 against 1.25 in Table 1)",
         f"CPT {pair(cur, base, cpt)}", _claim(c(cur, cpt), c(base, cpt), False)],
        ["the harder penalty does about as well as the baseline (6.3)", f"TPM {pair(hard, base, tpm)}",
         _alike(c(hard, tpm), c(base, tpm))],
        ["... and stays below the curriculum (6.3)", f"TPM {pair(hard, cur, tpm)}",
         _claim(c(hard, tpm), c(cur, tpm), False)],
        ["... with collisions per minute like the baseline's (6.3, Table 1: 4.592 against 4.984)",
         f"CPM {pair(hard, base, cpm)}", _alike(c(hard, cpm), c(base, cpm))],
        ["only the curriculum model reaches the last difficulty level (6.6)",
         f"share of runs in the last lesson: curriculum {ci(last.get(cur))}, harder penalty {ci(last.get(hard))}",
         "**agrees**" if last.get(hard) and last[hard]["mean"] < 1 and last.get(cur, {}).get("mean", 0) > 0
         else "**disagrees**: the harder-penalty curriculum reaches its last lesson too"],
    ]  # fmt: skip
    return [source(d / "results.sqlite"), "CPT is CPM / TPM of the means over seeds, as the study's tables are.",
            ""] + table(["finding of the study", "here", "agrees?"], rows)  # fmt: skip


def expl_full_transfer() -> list[str]:
    """Seed 002's 6.5 (Table 2) with the faithful study's curriculum policies on the structured scenes."""
    d = EXPL_FULL
    if not (d / "results.sqlite").exists():
        return [f"Written by `{COMMAND}`: `study_full.yaml` has not been run."]
    tpm, cpm = "targets_per_minute", "collisions_per_minute"
    rows = []
    for scene, (t2_cpm, t2_tpm, t2_cpt) in TABLE_2.items():
        rows.append([scene] + [ci(cell(d, "curriculum", m, scene)) for m in EXPL_METRICS]
                    + [f"{t2_tpm} / {t2_cpm} / {t2_cpt}"])  # fmt: skip

    def c(scene, m):
        return cell(d, "curriculum", m, scene)

    best = max(TABLE_2, key=lambda sc: c(sc, tpm)["mean"])
    lowest = min(TABLE_2, key=lambda sc: c(sc, tpm)["mean"])
    findings = [
        ["the tight corridor gives fewer targets than the wide one", _claim(c("corridor_tight", tpm), c("corridor", tpm), False)],
        ["... and more collisions per minute", _claim(c("corridor_tight", cpm), c("corridor", cpm), True)],
        ["the corridor gives the most targets per minute (Table 2)",
         "**agrees**" if best == "corridor" else f"**disagrees**: the most here is {best}"],
        ["turn and crossroad perform alike (TPM)", _alike(c("turn", tpm), c("crossroad", tpm))],
        ["the crossroad has more collisions than the turn", _claim(c("crossroad", cpm), c("turn", cpm), True)],
        ["rooms: low TPM, the agent staying in its spawn room (Table 2: the lowest of the five)",
         "**agrees**" if lowest == "rooms" else f"**disagrees**: the lowest here is {lowest}"],
        ["... and low CPM (Table 2: the second lowest; here: at most the median of the five)",
         "**agrees**" if c("rooms", cpm)["mean"] <= statistics.median(c(sc, cpm)["mean"] for sc in TABLE_2)
         else "**disagrees**: above the median of the five"],
    ]  # fmt: skip
    return ([source(d / "results.sqlite"), "The faithful study's curriculum policies (700k steps with curiosity in "
             "the 50 x 50 world); the study's Table 2 is its curriculum model.", ""]
            + table(["scene", "TPM", "CPM", "CPT", "success rate", "TPM / CPM / CPT in the study (Table 2)"], rows)
            + [""] + table(["finding of the study (6.5)", "agrees?"], findings))  # fmt: skip


CAMERA_FULL = EXPL / "camera_full"
TABLE_1_CAMERA = (7.264, 3.048, 2.38)  # seed 002, Table 1: CPM, TPM, CPT of the camera model


def expl_camera_full() -> list[str]:
    """Seed 002's camera model (6.4, 6.6) as it sets it up (camera_full_study.yaml, 74k steps)
    against the faithful study's LIDAR models (study_full.yaml, 700k steps)."""
    path = CAMERA_FULL / "results.sqlite"
    if not path.exists():
        return [f"Written by `{COMMAND}`: `camera_full_study.yaml` has not been run."]
    with Store(path) as store:
        runs = store.runs()
    done = [r for r in runs if r.status == "done"]
    lines = [source(path, EXPL_FULL / "results.sqlite") + f" {len(done)} of {len(runs)} camera runs finished.",
             "CPT is CPM / TPM of the means over seeds, as the study's tables are."]  # fmt: skip
    if not done:
        return lines
    tpm, cpt = "targets_per_minute", "collisions_per_target"
    cam = lambda m: cell(CAMERA_FULL, "camera", m)  # noqa: E731
    lidar = lambda v, m: cell(EXPL_FULL, v, m)  # noqa: E731
    last = extra_cells(CAMERA_FULL, "last_lesson_reached", "camera")
    last_lidar = extra_cells(EXPL_FULL, "last_lesson_reached", "baseline")
    rows = [
        ["camera (74k steps)"]
        + [ci(cam(m)) for m in EXPL_METRICS]
        + [ci(last.get("camera"))]
        + [" / ".join(str(v) for v in (TABLE_1_CAMERA[1], TABLE_1_CAMERA[0], TABLE_1_CAMERA[2]))]
    ]
    for v, (t_cpm, t_tpm, t_cpt) in TABLE_1.items():
        rows.append([f"{v} (LIDAR, 700k steps)"] + [ci(lidar(v, m)) for m in EXPL_METRICS]
                    + [ci(last_lidar.get(v)), f"{t_tpm} / {t_cpm} / {t_cpt}"])  # fmt: skip
    ret_cam = last_curve_point(CAMERA_FULL, "return").get("camera")
    ret_lidar = last_curve_point(EXPL_FULL, "return")
    value = lambda c: c.get("mean", c.get("value"))  # noqa: E731  (a summary cell or an Estimate)
    order = sorted([("camera", ret_cam), ("curriculum", ret_lidar.get("curriculum")),
                    ("curriculum_hard_penalty", ret_lidar.get("curriculum_hard_penalty"))],
                   key=lambda kv: -value(kv[1]) if kv[1] else math.inf)  # fmt: skip
    worse = {v: _claim(cam(tpm), lidar(v, tpm), False) for v in TABLE_1}
    targets = cam(tpm)["mean"] > 0
    ratio = lidar("curriculum", tpm)["mean"] / cam(tpm)["mean"] if targets else math.inf
    findings = [
        ["the camera model performs significantly worse than the others (6.4; Table 1: TPM 3.048)",
         f"TPM {ci(cam(tpm))} against " + ", ".join(f"{v} {ci(lidar(v, tpm))}" for v in TABLE_1),
         "; ".join(f"{v}: {w}" for v, w in worse.items())],
        ["... with about 2.5 obstacle hits per target (6.4; Table 1: CPT 2.38 against the curriculum's 1.09)",
         f"CPT {ci(cam(cpt))} against {ci(lidar('curriculum', cpt))}",
         _claim(cam(cpt), lidar("curriculum", cpt), True) if targets
         else "**disagrees**: the camera models reach no target (CPT undefined), the study's about 3 a minute"],
        ["... taking about 3 times as long per target as the curriculum model (6.4; Table 1: 9.616 / 3.048 = 3.2)",
         f"curriculum TPM / camera TPM = {num(ratio)}",
         "**agrees**" if 2.0 <= ratio <= 4.5 else ("**disagrees**: " + ("less" if ratio < 2.0 else "more")
                                                   + " than 2-4.5" + ("" if targets else " (no target reached)"))],
        ["the cumulative reward ends highest for the camera, then the curriculum, then the harder penalty (6.6)",
         "return at each run's last in-training evaluation (its own lesson): "
         + ", ".join(f"{k} {ci(c)}" for k, c in order),
         "**agrees**" if [k for k, _ in order] == ["camera", "curriculum", "curriculum_hard_penalty"]
         else "**disagrees**: the order is " + " > ".join(k for k, _ in order)],
    ]  # fmt: skip
    return (lines + [""] + table(["training", "TPM", "CPM", "CPT", "success rate", "share of runs in the last lesson",
                                  "TPM / CPM / CPT in the study (Table 1)"], rows)
            + [""] + table(["finding of the study", "here", "agrees?"], findings))  # fmt: skip


def expl_transfer() -> list[str]:
    d = EXPL / "study"
    rows = []
    for scene, (cpm, tpm, cpt) in TABLE_2.items():
        rows.append([scene] + [ci(cell(d, "curriculum", m, scene)) for m in EXPL_METRICS[:3]]
                    + [f"{tpm} / {cpm} / {cpt}"])  # fmt: skip
    return [source(d / "results.sqlite"), "The curriculum policies; the study's Table 2 is its curriculum model.",
            ""] + table(["scene", "TPM", "CPM", "CPT", "TPM / CPM / CPT in the study (Table 2)"], rows)  # fmt: skip


# --- settings -------------------------------------------------------------------------------------
def compact(value) -> str:
    return json.dumps(value, separators=(", ", ": ")).replace("|", "\\|")


def settings(folder: Path) -> Callable[[], list[str]]:
    """The base run configs and the study files of a reproduction, as their YAML files set them."""

    def make() -> list[str]:
        studies = sorted(f for f in folder.glob("*.yaml") if "base" in (yaml.safe_load(f.read_text()) or {}))
        bases = sorted({(folder / yaml.safe_load(f.read_text())["base"]).resolve() for f in studies})
        base_rows = []
        for b in bases:
            c = yaml.safe_load(b.read_text())
            kw = c["env"].get("kwargs", {})
            base_rows.append([f"`{b.name}`", c["env"]["id"], compact(kw), compact(c.get("rewards")),
                              compact(c.get("network")), str(c.get("n_envs")), str(c.get("total_timesteps"))])  # fmt: skip
        study_rows = []
        for f in studies:
            c = yaml.safe_load(f.read_text())
            variants = c.get("variants", {})
            study_rows.append([f"`{f.name}`", f"`{c['base']}`", compact(c.get("seeds")),
                               ", ".join([f"`{v}`" for v in variants]
                                         + ([f"generated: {compact(c['generate'])}"] if "generate" in c else [])),
                               compact(c.get("overrides", {})),
                               compact(c.get("eval"))])  # fmt: skip
        files = ", ".join(f"`{f.relative_to(HERE.parent)}`" for f in [*bases, *studies])
        return (
            [f"Written by `{COMMAND}` from {files}; the variants' own overrides are in the study files.", ""]
            + table(["base config", "env", "env kwargs", "rewards", "network", "envs", "steps"], base_rows)
            + [""]
            + table(["study file", "base", "seeds", "variants", "overrides", "evaluation"], study_rows)
        )

    return make


PUSH_CURVE = HERE / "benchmarks" / "push_sparse_curve.json"


def push_curve() -> list[str]:
    """Push-v0 at its defaults: success on the full task against steps, per seed and the IQM over seeds."""
    d = json.loads(PUSH_CURVE.read_text())
    names = sorted(d["seeds"])
    steps = sorted(int(t) for t in d["iqm_by_timesteps"])
    head = "| steps | " + " | ".join(names) + " | IQM |"
    rows = [head, "|" + "---|" * (len(names) + 2)]
    for t in steps:
        vals = [d["seeds"][k]["success_rate"][d["seeds"][k]["timesteps"].index(t)] for k in names]
        rows.append(f"| {t:,} | " + " | ".join(f"{v:.2f}" for v in vals) + f" | {d['iqm_by_timesteps'][str(t)]:.2f} |")
    reached = d["iqm_timesteps_to_target"]
    episodes = {yaml.safe_load((PUSH_CURVE.parent / "push_sparse" / k / "config.yaml").read_text())["eval"]["episodes"]
                for k in names}  # fmt: skip
    first = {k: d["seeds"][k]["timesteps_to_target"] for k in names}
    return [
        f"Written by `{COMMAND}` from `{PUSH_CURVE.relative_to(HERE.parent)}` (made by `{d['command']}`): the",
        f"success rate on the full task ({'/'.join(map(str, sorted(episodes)))} episodes per evaluation) of {d['n_seeds']} seeds. The IQM over the seeds",
        f"first reaches {d['target']} at {reached:,} steps" if reached else f"never reaches {d['target']}",
        f"(the aim: within 2,000,000); its best is {d['best_iqm']:.2f}. Each seed's first evaluation at or above",
        f"{d['target']}: " + ", ".join(f"{k} {v:,}" if v else f"{k} not reached" for k, v in first.items()) + ".",
        "",
        *rows,
    ]


# --- the top README's env tables, from the registries --------------------------------------------
def env_table() -> list[str]:
    from boxpush2d.envs.tasks import TASKS

    def sensors(t) -> str:
        """The default sensors, as the env builds them (its config with the task's defaults)."""
        s = t().config.sensors
        out = [f"{k} rays {getattr(s, k).count}" for k in ("agent", "box") if getattr(s, k) is not None]
        if s.camera is not None:
            c = s.camera
            out.append(f"camera {c.size[0]}x{c.size[1]} {c.channels}, {c.fov:g} m")
        return ", ".join(out)

    rows = [[f"`{t.ENV_ID}`", (t.__doc__ or "").strip().splitlines()[0].rstrip(".").lower(),
             f"`{t.DEFAULTS['scene']}`", f"`{t.DEFAULT_PRESET}`", sensors(t)] for t in TASKS]  # fmt: skip
    header = ["id", "task (the class docstring's first line)", "default scene", "default reward preset", "sensors"]
    return [f"Written by `{COMMAND}` from the registry (`boxpush2d.envs.tasks.TASKS`).", "", *table(header, rows)]


def multi_env_table() -> list[str]:
    from boxpush2d.multi import MULTI_ENV_SPECS, MULTI_ENV_SUMMARIES
    from boxpush2d.multi.parallel import MultiConfig

    cfg = MultiConfig()

    def weights(w: dict[str, float]) -> str:
        return ", ".join(f"{k} {v:g}" for k, v in w.items())

    rows = [[f"`{i}`", MULTI_ENV_SUMMARIES[i], f"`{spec['scene']}` {compact(spec['scene_params'])}",
             weights(cfg.group_rewards), weights(cfg.agent_rewards)] for i, spec in MULTI_ENV_SPECS.items()]  # fmt: skip
    header = ["id", "task", "default scene", "group reward terms", "per-agent reward terms"]
    return [f"Written by `{COMMAND}` from the registry (`boxpush2d.multi.MULTI_ENV_SPECS`).", "",
            *table(header, rows)]  # fmt: skip


BLOCKS: dict[Path, dict[str, Callable[[], list[str]]]] = {
    HERE.parent / "README.md": {"envs": env_table, "multi-envs": multi_env_table},
    HERE / "push_recipe" / "README.md": {"push-curve": push_curve},
    BOX / "README.md": {
        "settings": settings(BOX),
        "reward-terms": box_reward_terms,
        "reward-terms-full-task": box_reward_terms_full_task,
        "reward-weights": box_weights,
        "reward-checks": box_checks,
        "rays": box_rays(),
        "rays-full-task": box_rays("rays_full_task", findings=True),
        "obstacle-scale": box_obstacle_scale(),
        "obstacle-scale-fixed": box_obstacle_scale("obstacle_scale_fixed"),
        "obstacle-scale-fixed-long": box_obstacle_scale("obstacle_scale_fixed_long"),
        "box-size": box_sizes(),
        "box-size-full-task": box_sizes("box_size_full_task", findings=True),
        "faithful-pilot": pilot_table(
            BOX / "faithful_pilot",
            "faithful_pilot.yaml",
            {
                "success_rate": "success (50 episodes)",
                "final_position_error": "final box-goal distance [m]",
                "final_orientation_error": "final angle error [rad]",
            },
        ),
        "dense-trained": box_dense_trained,
        "dense-waypoints": box_dense_waypoints,
        "dense-small-box": box_dense_small_box,
    },
    PHYS / "README.md": {
        "settings": settings(PHYS),
        "friction": phys_friction(),
        "friction-faithful": phys_friction("friction_faithful", "friction_faithful/study"),
        "friction-faithful-probes": pilot_table(
            PHYS / "friction_faithful" / "probes",
            "friction_faithful_probes.yaml",
            {
                "success_rate": "success on the 14 m floor (50 episodes)",
                "low_band_fraction": "alpha(tau)",
                "energy": "energy [J]",
            },
        ),
        "mass": phys_mass,
        "mass-per-configuration": phys_mass_per_configuration,
    },
    EXPL / "README.md": {
        "settings": settings(EXPL),
        "full": expl_full,
        "full-findings": expl_full_findings,
        "full-transfer": expl_full_transfer,
        "camera-full": expl_camera_full,
        "shared": expl_shared,
        "transfer": expl_transfer,
    },
}


def rewrite(text: str, name: str, lines: list[str]) -> str:
    pattern = re.compile(rf"(<!-- {re.escape(name)}:begin -->\n).*?(<!-- {re.escape(name)}:end -->)", re.S)
    if not pattern.search(text):
        raise SystemExit(f"no <!-- {name}:begin --> ... <!-- {name}:end --> block")
    return pattern.sub(lambda m: m.group(1) + "\n".join(lines) + "\n" + m.group(2), text, count=1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 when a README is not what this would write")
    args = ap.parse_args()
    stale = []
    for readme, blocks in BLOCKS.items():
        text = old = readme.read_text()
        for name, make in blocks.items():
            try:
                text = rewrite(text, name, make())
            except SystemExit as err:
                raise SystemExit(f"{readme}: {err}") from None
        if text != old:
            stale.append(readme)
            if not args.check:
                readme.write_text(text)
                print(f"wrote {readme}")
    if args.check and stale:
        sys.exit("out of date: " + ", ".join(map(str, stale)) + f" (run {COMMAND})")


if __name__ == "__main__":
    main()

"""Tables of the studies' findings, read from the summary.json files that `boxpush2d report` wrote.

python experiments/findings.py

Each finding of an original study names a metric and the variants to compare; this writes
`<study>/findings.md` beside each study directory's report with the values (mean [95% bootstrap CI]
over seeds) and the probability that the variant improves on the baseline, as `boxpush2d report`
computed them. Whether a finding agrees is judged in the README beside it, not here.
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).parent
COMMAND = "python experiments/findings.py"

# (study directory, output file, [(finding, metric, scene or "", baseline variant, other variant)])
FINDINGS = [
    (
        "box_manipulation/reward_terms",
        "box_manipulation/findings_reward_terms.md",
        [
            ("all terms deliver the box", "success_rate", "", "full", "full"),
            ("without forward progress the box is not delivered", "success_rate", "", "full", "no_forward"),
            ("... and is left further from the goal", "final_position_error", "", "full", "no_forward"),
            ("without collision the agent hits obstacles more", "collisions", "", "full", "no_collision"),
            ("without orientation the orientation is left unmatched", "final_orientation_error", "", "full",
             "no_orientation"),
            ("without finish time the orientation is sometimes not adjusted (the return: readme_tables.py)",
             "final_orientation_error", "", "full", "no_time"),
        ],
    ),
    (
        "box_manipulation/forward_distance",
        "box_manipulation/findings_forward_distance.md",
        [
            ("6 m push, spawn anywhere: without forward progress the box is not delivered", "success_rate", "",
             "full", "no_forward"),
            ("... and is left further from the goal", "final_position_error", "", "full", "no_forward"),
        ],
    ),
    (
        "box_manipulation/collision_clutter",
        "box_manipulation/findings_collision_clutter.md",
        [
            ("cluttered floor: without collision the agent hits obstacles more", "collisions", "", "full",
             "no_collision"),
            ("... and delivers the box as often", "success_rate", "", "full", "no_collision"),
        ],
    ),
    (
        "box_manipulation/orientation_weight",
        "box_manipulation/findings_orientation_weight.md",
        [
            (f"orientation weight {w} (study: 0.1)", m, "", "w0.1", f"w{w}")
            for m in ("final_orientation_error", "success_rate")
            for w in ("1", "3")
        ],
    ),
    (
        "exploration/study",
        "exploration/findings.md",
        [
            (f"{label}: {m}", m, scene, "baseline", v)
            for scene, label in (("", "shared environment"),)
            for m in ("targets_per_minute", "collisions_per_minute", "collisions_per_target", "success_rate")
            for v in ("curriculum", "curriculum_hard_penalty")
        ]
        + [
            (f"transfer to {scene}: {m}", m, scene, "baseline", v)
            for scene in ("rooms", "corridor", "corridor_tight", "turn", "crossroad")
            for m in ("targets_per_minute", "collisions_per_target")
            for v in ("curriculum", "curriculum_hard_penalty")
        ],
    ),
]  # fmt: skip


def cell(summary: dict, variant: str, scene: str, metric: str) -> dict | None:
    """summary.json is variant -> metric -> cell for a study evaluated on its own scene only, else
    variant -> scene -> metric -> cell (own scene: "")."""
    by = summary.get(variant, {})
    if not scene and metric in by:
        return by[metric]
    return by.get(scene, {}).get(metric)


def fmt(c: dict | None) -> str:
    if not c or c.get("mean") is None:
        return "–"
    low, high = (("–" if c[k] is None else f"{c[k]:.3g}") for k in ("ci_low", "ci_high"))
    return f"{c['mean']:.3g} [{low}, {high}] (n={c['n']})"


def main() -> None:
    for study, out, rows in FINDINGS:
        path = HERE / study / "summary.json"
        if not path.exists():
            print(f"skipped {study}: no summary.json (run boxpush2d report {HERE / study})")
            continue
        summary = json.loads(path.read_text())
        lines = [
            f"# Findings: {study}",
            "",
            f"Written by `{COMMAND}` from `experiments/{study}/summary.json`. Mean [95% bootstrap CI] over seeds;",
            "P(improvement): the probability that a run of the variant beats a run of the baseline (higher",
            "or lower is better as the metric says).",
            "",
            "| finding | metric | scene | baseline | value | variant | value | P(improvement) |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for finding, metric, scene, base, other in rows:
            a, b = cell(summary, base, scene, metric), cell(summary, other, scene, metric)
            p = (b or {}).get("p_improvement")
            p_text = "–" if p is None or base == other else f"{p:.2f}"
            lines.append(
                f"| {finding} | {metric} | {scene or 'own'} | {base} | {fmt(a)} | {other} | {fmt(b)} | {p_text} |"
            )
        (HERE / out).write_text("\n".join(lines) + "\n")
        print(f"wrote {HERE / out}")


if __name__ == "__main__":
    main()

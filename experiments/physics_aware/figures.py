"""Figures and tables of the physics-aware reproduction from the eval_grid files of its two studies.

python experiments/physics_aware/figures.py

Reads friction/episodes.json and friction_faithful/study/episodes.json (per-episode success, energy
and alpha), mass/configurations.json
(per-configuration success and heavy-box rate) and mass_per_configuration/episodes.json (per-episode
success, energy and box pushed of the one-trial-per-configuration study), all written by
experiments/eval_grid.py with the commands in friction_study.yaml, friction_faithful_study.yaml, mass_study.yaml and
mass_per_configuration_study.yaml; writes alpha_histogram.png, heavy_by_configuration.png,
heavy_per_trial.png (and alpha_histogram_faithful.png) and findings.json / findings.md here. Intervals are 95% bootstrap CIs over seeds
(over trials for the per-configuration study: one trial per configuration).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from boxpush2d.ablation.stats import mean_ci  # noqa: E402

HERE = Path(__file__).parent
COMMAND = "python experiments/physics_aware/figures.py"
TRAINED = (0, 1, 2, 4, 5, 6, 8, 10, 13, 15)  # mass.yaml's configurations


def est(values) -> dict:
    e = mean_ci([v for v in values if v is not None and np.isfinite(v)])
    return {"mean": e.value, "ci_low": e.low, "ci_high": e.high, "n": e.n}


def fmt(e: dict) -> str:
    return f"{e['mean']:.3f} [{e['ci_low']:.3f}, {e['ci_high']:.3f}] (n={e['n']})"


# the friction studies: (key in findings.json, folder of episodes.json, title, histogram file)
FRICTION = (
    ("friction", "friction", "Friction bands", "alpha_histogram.png"),
    ("friction_faithful", "friction_faithful/study", "Friction bands, the faithful floor",
     "alpha_histogram_faithful.png"),
)  # fmt: skip


def friction(findings: dict, lines: list[str], key: str, folder: str, title: str, histogram: str) -> None:
    doc = json.loads((HERE / folder / "episodes.json").read_text())
    variants = sorted({r["variant"] for r in doc["runs"]})
    fig, ax = plt.subplots(figsize=(6, 3.5))
    bins = np.linspace(0, 1, 11)
    lines += [
        f"## {title}",
        "",
        f"From `{doc['command']}`; per run the mean over its episodes, then the mean over seeds.",
        "",
        "| variant | success rate | energy per successful episode [J] | alpha(tau) of successful episodes |",
        "|---|---|---|---|",
    ]
    for v in variants:
        runs = [r for r in doc["runs"] if r["variant"] == v]
        eps = [r["cells"]["own"]["episodes"] for r in runs]
        success = [np.mean([e["success"] for e in run]) for run in eps]
        energy = [np.mean([e["energy"] for e in run if e["success"]]) if any(e["success"] for e in run) else None
                  for run in eps]  # fmt: skip
        alphas_per_run = [[e["low_band_fraction"] for e in run if e["success"]] for run in eps]
        alpha = [np.mean(a) if a else None for a in alphas_per_run]
        pooled = [a for run in alphas_per_run for a in run]
        ax.hist(pooled, bins=bins, alpha=0.55, label=f"{v} ({len(pooled)} successful episodes)", density=True)
        findings.setdefault(key, {})[v] = {
            "success_rate": est(success),
            "energy_per_success": est(energy),
            "alpha_success": est(alpha),
            "alpha_histogram": np.histogram(pooled, bins=bins)[0].tolist(),
        }
        f = findings[key][v]
        lines.append(f"| {v} | {fmt(f['success_rate'])} | {fmt(f['energy_per_success'])} | {fmt(f['alpha_success'])} |")
    ax.set_xlabel("alpha(tau): fraction of the box's path on the low-friction band")
    ax.set_ylabel("density")
    ax.legend(fontsize=8)
    ax.set_title("Successful episodes, all seeds", fontsize=9)
    fig.tight_layout()
    fig.savefig(HERE / histogram, dpi=120)
    plt.close(fig)
    lines += ["", f"![alpha histogram]({histogram})", ""]


def rate(run: dict, names: list[str], key: str) -> float | None:
    """A run's mean of one metric over the given cells (configurations)."""
    vals = [run["cells"][c]["aggregate"].get(key) for c in names]
    vals = [x for x in vals if x is not None and np.isfinite(x)]
    return float(np.mean(vals)) if vals else None


def mass(findings: dict, lines: list[str]) -> None:
    doc = json.loads((HERE / "mass" / "configurations.json").read_text())
    variants = sorted({r["variant"] for r in doc["runs"]})
    cells = list(doc["cells"])
    fig, ax = plt.subplots(figsize=(8, 3.5))
    width = 0.8 / len(variants)
    lines += [
        "## Variable mass",
        "",
        f"From `{doc['command']}` (trained on configurations {list(TRAINED)}).",
        "",
        "| variant | heavy-box rate, trained configurations | heavy-box rate, held-out | success, all 16 |",
        "|---|---|---|---|",
    ]
    for i, v in enumerate(variants):
        runs = [r for r in doc["runs"] if r["variant"] == v]

        trained = [c for c in cells if int(c[1:]) in TRAINED]
        held = [c for c in cells if int(c[1:]) not in TRAINED]
        f = {
            "heavy_trained": est([rate(r, trained, "heavy_pushed_rate") for r in runs]),
            "heavy_held_out": est([rate(r, held, "heavy_pushed_rate") for r in runs]),
            "success_all": est([rate(r, cells, "success_rate") for r in runs]),
            "heavy_by_configuration": {c: doc["summary"][v][c].get("heavy_pushed_rate") for c in cells},
        }
        findings.setdefault("mass", {})[v] = f
        lines.append(f"| {v} | {fmt(f['heavy_trained'])} | {fmt(f['heavy_held_out'])} | {fmt(f['success_all'])} |")
        means = [(doc["summary"][v][c].get("heavy_pushed_rate") or {}).get("mean", np.nan) for c in cells]
        ax.bar(np.arange(len(cells)) + i * width, means, width, label=v)
    ax.set_xticks(np.arange(len(cells)) + width * (len(variants) - 1) / 2)
    ax.set_xticklabels([c[1:] + ("" if int(c[1:]) in TRAINED else "*") for c in cells])
    _save_rate_bars(fig, ax, lines, "configuration (* held out in training)",
                    "fraction of episodes pushing the heavy box", "heavy_by_configuration.png",
                    "heavy box by configuration")  # fmt: skip


def _save_rate_bars(fig, ax, lines: list[str], xlabel: str, ylabel: str, name: str, alt: str) -> None:
    """Label a bar chart of rates in [0, 1], save it beside this script and link it from `lines`."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_ylim(0, 1)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / name, dpi=120)
    plt.close(fig)
    lines += ["", f"![{alt}]({name})", ""]


def trial(variant: str, episodes: list[dict]) -> dict:
    """One per-configuration trial (variant `<reward>_c<K>`): its configuration and, over its evaluation
    episodes, the success rate, the heavy boxes pushed among the successful ones, and the mean energy of
    the successful ones (None without a success)."""
    reward, _, k = variant.rpartition("_c")
    won = [e for e in episodes if e["success"]]
    heavy = sum(bool(e["pushed_heavy"]) for e in won)
    return {
        "reward": reward,
        "configuration": int(k),
        "episodes": len(episodes),
        "successes": len(won),
        "heavy": heavy,
        "success_rate": len(won) / len(episodes),
        "heavy_rate": heavy / len(won) if won else None,
        "energy_per_success": float(np.mean([e["energy"] for e in won])) if won else None,
    }


def per_reward(trials: list[dict]) -> dict:
    """A reward's trials: bootstrap CIs over trials, and how many trials never pushed the heavy box."""
    learned = [t for t in trials if t["successes"]]
    return {
        "trials": len(trials),
        "trials_with_success": len(learned),
        "always_light": sum(t["heavy"] == 0 for t in learned),
        "heavy_episodes": sum(t["heavy"] for t in trials),
        "successful_episodes": sum(t["successes"] for t in trials),
        "success_rate": est([t["success_rate"] for t in trials]),
        "heavy_rate": est([t["heavy_rate"] for t in learned]),
        "energy_per_success": est([t["energy_per_success"] for t in learned]),
        "by_configuration": {t["configuration"]: t for t in sorted(trials, key=lambda t: t["configuration"])},
    }


def mass_per_configuration(findings: dict, lines: list[str]) -> None:
    doc = json.loads((HERE / "mass_per_configuration" / "episodes.json").read_text())
    trials = [trial(r["variant"], r["cells"]["own"]["episodes"]) for r in doc["runs"]]
    rewards = ("basic", "energy_aware")  # the study's two rewards, listed before their trials finish
    out = findings.setdefault("mass_per_configuration", {"command": doc["command"]})
    lines += [
        "## Variable mass, one trial per configuration",
        "",
        f"From `{doc['command']}`; per trial (one per configuration) the mean over its episodes, then the mean",
        "over trials. Heavy-box rate: heavy boxes pushed / successful episodes.",
        "",
        "| reward | trials | trials with a success | always the light box | heavy-box rate | success rate | "
        "energy per successful episode [J] |",
        "|---|---|---|---|---|---|---|",
    ]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    width = 0.8 / max(1, len(rewards))
    configurations = sorted({t["configuration"] for t in trials})
    for i, reward in enumerate(rewards):
        r = out[reward] = per_reward([t for t in trials if t["reward"] == reward])
        lines.append(f"| {reward} | {r['trials']} | {r['trials_with_success']} | {r['always_light']} | "
                     f"{fmt(r['heavy_rate'])} | {fmt(r['success_rate'])} | {fmt(r['energy_per_success'])} |")  # fmt: skip
        by = r["by_configuration"]
        heights = [
            (by[k]["heavy_rate"] if k in by and by[k]["heavy_rate"] is not None else np.nan) for k in configurations
        ]
        ax.bar(np.arange(len(configurations)) + i * width, heights, width, label=reward)
    lines += ["", "| configuration | " + " | ".join(f"{w}: heavy / successes of episodes" for w in rewards) + " |",
              "|---" * (len(rewards) + 1) + "|"]  # fmt: skip
    for k in configurations:
        cols = []
        for w in rewards:
            t = out[w]["by_configuration"].get(k)
            cols.append("–" if t is None else f"{t['heavy']} / {t['successes']} of {t['episodes']}")
        lines.append(f"| {k} | " + " | ".join(cols) + " |")
    ax.set_xticks(np.arange(len(configurations)) + width * (len(rewards) - 1) / 2)
    ax.set_xticklabels([str(k) for k in configurations])
    _save_rate_bars(fig, ax, lines, "configuration (one trial each, trained and evaluated on it)",
                    "heavy boxes / successful episodes", "heavy_per_trial.png", "heavy box per trial")  # fmt: skip


def main() -> None:
    findings: dict = {"command": COMMAND}
    lines = ["# Physics-aware findings", "", f"Written by `{COMMAND}`.", ""]
    for key, folder, title, histogram in FRICTION:
        if (HERE / folder / "episodes.json").exists():
            friction(findings, lines, key, folder, title, histogram)
    if (HERE / "mass" / "configurations.json").exists():
        mass(findings, lines)
    if (HERE / "mass_per_configuration" / "episodes.json").exists():
        mass_per_configuration(findings, lines)
    (HERE / "findings.json").write_text(json.dumps(findings, indent=1, default=lambda x: None))
    (HERE / "findings.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

"""Figures and tables of the physics-aware reproduction from the eval_grid files of its two studies.

python experiments/physics_aware/figures.py

Reads friction/episodes.json (per-episode success, energy and alpha) and mass/configurations.json
(per-configuration success and heavy-box rate), both written by experiments/eval_grid.py with the
commands in friction_study.yaml and mass_study.yaml; writes alpha_histogram.png, heavy_by_configuration.png
and findings.json / findings.md here. Intervals are 95% bootstrap CIs over seeds.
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


def friction(findings: dict, lines: list[str]) -> None:
    doc = json.loads((HERE / "friction" / "episodes.json").read_text())
    variants = sorted({r["variant"] for r in doc["runs"]})
    fig, ax = plt.subplots(figsize=(6, 3.5))
    bins = np.linspace(0, 1, 11)
    lines += [
        "## Friction bands",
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
        findings.setdefault("friction", {})[v] = {
            "success_rate": est(success),
            "energy_per_success": est(energy),
            "alpha_success": est(alpha),
            "alpha_histogram": np.histogram(pooled, bins=bins)[0].tolist(),
        }
        f = findings["friction"][v]
        lines.append(f"| {v} | {fmt(f['success_rate'])} | {fmt(f['energy_per_success'])} | {fmt(f['alpha_success'])} |")
    ax.set_xlabel("alpha(tau): fraction of the box's path on the low-friction band")
    ax.set_ylabel("density")
    ax.legend(fontsize=8)
    ax.set_title("Successful episodes, all seeds", fontsize=9)
    fig.tight_layout()
    fig.savefig(HERE / "alpha_histogram.png", dpi=120)
    plt.close(fig)
    lines += ["", "![alpha histogram](alpha_histogram.png)", ""]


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
    ax.set_xlabel("configuration (* held out in training)")
    ax.set_ylabel("fraction of episodes pushing the heavy box")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "heavy_by_configuration.png", dpi=120)
    plt.close(fig)
    lines += ["", "![heavy box by configuration](heavy_by_configuration.png)", ""]


def main() -> None:
    findings: dict = {"command": COMMAND}
    lines = ["# Physics-aware findings", "", f"Written by `{COMMAND}`.", ""]
    if (HERE / "friction" / "episodes.json").exists():
        friction(findings, lines)
    if (HERE / "mass" / "configurations.json").exists():
        mass(findings, lines)
    (HERE / "findings.json").write_text(json.dumps(findings, indent=1, default=lambda x: None))
    (HERE / "findings.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

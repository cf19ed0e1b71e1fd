"""The report of an ablation study, written from its results store and run directories alone.

`boxpush2d report STUDY_DIR` (`report_main`) reads `STUDY_DIR/results.sqlite` and writes:

    report.md            the study name, the command that made the report, one table per evaluation
                         scene (rows: variants; per metric: mean [95% CI], IQM, P(improvement over the
                         baseline); n seeds), links to everything below
    summary.json         the numbers of the tables (see `summary_json`)
    figures/curves_<metric>.png   learning curves: mean over seeds with a 95% CI band, per variant
    figures/bars_<metric>.png     final metrics: mean with 95% CI error bars, per variant (and scene)
    figures/paths_<variant>.png   every final-evaluation path of the agent and the box, all seeds,
                                  drawn over the scene of the variant's first episode
    videos/<variant>.mp4          the first seed's run: up to 4 of its final episodes side by side
    viewer.html                   the browser viewer's offline export of the baseline's first run

Every number comes from the store (through `boxpush2d.ablation.stats`); nothing is typed by hand.
A run directory without trajectories, or a viewer that cannot export, leaves a note in the report
instead of failing it.
"""

from __future__ import annotations

import json
import math
import re
import shlex
import sqlite3
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from boxpush2d.ablation import stats
from boxpush2d.ablation.store import RunRow, Store
from boxpush2d.episodes import TRAJECTORY_FILE, Episode, load_trajectory
from boxpush2d.errors import BoxPushError
from boxpush2d.files import atomic_path, write_text_atomic
from boxpush2d.render.frames import TRAIL_COLORS, View, render_scene
from boxpush2d.render.video import episode_frames, grid_frames, write_video

STORE_FILE = "results.sqlite"
REPORT_FILE = "report.md"
SUMMARY_FILE = "summary.json"
VIEWER_FILE = "viewer.html"
FIGURES = "figures"
VIDEOS = "videos"
OWN_SCENE = ""  # the scene label of a run's own evaluation scene
SUMMARY_KEYS = ("mean", "ci_low", "ci_high", "iqm", "iqm_ci_low", "iqm_ci_high", "n", "p_improvement")
VIDEO_EPISODES = 4
VIDEO_TILE = (256, 256)  # [px] per episode; 2x2 tiles for 3-4 episodes
VIDEO_MAX_FPS = 30.0
OVERLAY_WIDTH = 640  # [px] the scene drawn under the paths
DPI = 100


class ReportError(BoxPushError):
    """A study directory that cannot be reported on: no results store, or no finished runs."""


@dataclass
class Study:
    """What the report needs from a study directory, read once."""

    dir: Path
    name: str
    baseline: str | None
    variants: list[str]
    metrics: list[str]
    scenes: list[str]
    directions: dict[str, bool]
    runs: list[RunRow]  # finished ones, by variant then seed
    counts: dict[str, int]
    failed: list[RunRow]
    metric_rows: list[tuple]
    curve_rows: list[tuple]

    def runs_of(self, variant: str) -> list[RunRow]:
        return sorted((r for r in self.runs if r.variant == variant), key=lambda r: r.seed)

    def run_dir(self, run: RunRow) -> Path:
        """The run's directory: as recorded (relative paths from the study directory), else runs/<id>."""
        if run.run_dir:
            p = Path(run.run_dir)
            p = p if p.is_absolute() else self.dir / p
            if p.exists():
                return p
        return self.dir / "runs" / run.id


def read_study(study_dir: str | Path) -> Study:
    """Read the store; ReportError when there is none or it holds no finished run."""
    study_dir = Path(study_dir)
    db = study_dir / STORE_FILE
    if not db.is_file():  # Store() would create an empty one
        where = "no such directory" if not study_dir.is_dir() else f"no {STORE_FILE} in it"
        raise ReportError(f"{study_dir}: not a study directory ({where}); give the folder a study wrote")
    try:
        return _read_store(study_dir, db)
    except sqlite3.DatabaseError as err:
        raise ReportError(f"{db}: cannot read the results store ({err})") from None


def _read_store(study_dir: Path, db: Path) -> Study:
    with Store(db, create=False) as store:
        counts = store.counts()
        done = store.runs("done")
        if not done:
            total = sum(counts.values())
            states = ", ".join(f"{k} {v}" for k, v in counts.items() if v) or "no runs registered"
            raise ReportError(f"{db}: no finished runs to report on ({total} runs: {states})")
        metric_rows = store.metrics()
        curve_rows = store.curves()
        found_variants = list(dict.fromkeys(r.variant for r in done))
        variants = list(store.info("variants") or [])
        variants += [v for v in found_variants if v not in variants]
        found_metrics = list(dict.fromkeys(r[3] for r in metric_rows))
        found_scenes = sorted({r[2] for r in metric_rows}, key=lambda s: (s != OWN_SCENE, s))
        overrides = store.info("higher_is_better") or {}
        metrics = list(store.info("metrics") or found_metrics)
        return Study(
            dir=study_dir,
            name=str(store.info("name") or study_dir.name),
            baseline=store.info("baseline") or (variants[0] if variants else None),
            variants=variants,
            metrics=metrics,
            scenes=list(store.info("eval_scenes") or found_scenes or [OWN_SCENE]),
            directions={m: stats.better_is_higher(m, overrides) for m in metrics},
            runs=done,
            counts=counts,
            failed=store.runs("failed"),
            metric_rows=metric_rows,
            curve_rows=curve_rows,
        )


# --- numbers --------------------------------------------------------------------------------------
def summarise_study(study: Study) -> dict[str, dict[str, dict[str, dict[str, float | int]]]]:
    """variant -> scene -> metric -> cell (see `stats.summarise`), over the study's variants and metrics."""
    return stats.summarise(
        [r for r in study.metric_rows if r[2] in study.scenes],
        study.baseline,
        study.directions,
        variants=study.variants,
        metrics=study.metrics,
    )


def summary_json(study: Study, summary: Mapping[str, Any]) -> dict[str, Any]:
    """The structure of summary.json: variant -> metric -> cell for a study evaluated on its own scenes
    only (eval_scenes == ['']), else variant -> scene -> metric -> cell. A cell holds mean, ci_low,
    ci_high (of the mean), iqm, iqm_ci_low, iqm_ci_high, n (seeds with a value) and, except for the
    baseline, p_improvement; undefined values (NaN) are null."""
    flat = study.scenes == [OWN_SCENE]
    out: dict[str, Any] = {}
    for variant, by_scene in summary.items():
        nested = {
            scene: {m: {k: _json_num(c[k]) for k in SUMMARY_KEYS if k in c} for m, c in by_metric.items()}
            for scene, by_metric in by_scene.items()
        }
        out[variant] = nested.get(OWN_SCENE, {}) if flat else nested
    return out


def _json_num(v: float | int) -> float | int | None:
    if isinstance(v, int | np.integer):
        return int(v)
    return float(v) if math.isfinite(v) else None


def fmt(v: float | int | None) -> str:
    """How the report prints a number: 4 significant digits, '—' for an undefined one, ∞ for an
    unbounded one (a ratio's CI when resampled runs reached no target)."""
    if isinstance(v, float) and math.isinf(v):
        return "∞" if v > 0 else "-∞"
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    if isinstance(v, int | np.integer):
        return str(int(v))
    return f"{v:.4g}"


def fmt_mean_ci(cell: Mapping[str, float | int]) -> str:
    return f"{fmt(cell['mean'])} [{fmt(cell['ci_low'])}, {fmt(cell['ci_high'])}]"


def scene_label(scene: str) -> str:
    return "own scene" if scene == OWN_SCENE else scene


def slug(name: str) -> str:
    """A file-name-safe form of a variant or metric name."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("_") or "_"


# --- figures --------------------------------------------------------------------------------------
def _figure(width: float = 6.4, height: float = 4.0) -> Figure:
    fig = Figure(figsize=(width, height), dpi=DPI)
    FigureCanvasAgg(fig)  # the Agg backend, without pyplot's global state
    return fig


def _save(fig: Figure, path: Path) -> Path:
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".") or "png")
    return path


def _colors(variants: Sequence[str]) -> dict[str, str]:
    return {v: f"C{i % 10}" for i, v in enumerate(variants)}


def curve_metrics(study: Study) -> list[str]:
    """The curves to draw: those of the study's metrics (a curve named m or '<prefix>/m'), else all."""
    names = list(dict.fromkeys(r[3] for r in study.curve_rows))
    chosen = [c for m in study.metrics for c in names if c == m or c.endswith("/" + m)]
    return list(dict.fromkeys(chosen)) or names


def plot_curves(study: Study, out_dir: Path) -> dict[str, Path]:
    curves = stats.aggregate_curves(study.curve_rows)
    colors = _colors(study.variants)
    out: dict[str, Path] = {}
    for metric in curve_metrics(study):
        fig = _figure()
        ax = fig.add_subplot()
        for variant in study.variants:
            c = curves.get(variant, {}).get(metric)
            if c is None:
                continue
            n = int(c["n"].max()) if c["n"].size else 0
            ax.plot(c["timesteps"], c["mean"], color=colors[variant], label=f"{variant} (n={n})")
            ok = np.isfinite(c["ci_low"]) & np.isfinite(c["ci_high"])
            ax.fill_between(c["timesteps"], c["ci_low"], c["ci_high"], where=ok, color=colors[variant], alpha=0.2,
                            linewidth=0)  # fmt: skip
        ax.set_xlabel("timesteps")
        ax.set_ylabel(metric)
        ax.set_title(f"{study.name}: {metric} (mean, 95% CI over seeds)", fontsize=10)
        ax.grid(alpha=0.3)
        if not ax.lines:  # no run logged this metric's curve: no empty figure
            continue
        ax.legend(fontsize=8)
        out[metric] = _save(fig, out_dir / f"curves_{slug(metric)}.png")
    return out


def plot_bars(study: Study, summary: Mapping[str, Any], out_dir: Path) -> dict[str, Path]:
    colors = _colors(study.variants)
    nv, ns = len(study.variants), len(study.scenes)
    width = 0.8 / nv
    out: dict[str, Path] = {}
    for metric in study.metrics:
        fig = _figure(max(5.0, 1.5 + 0.6 * nv * ns), 4.0)
        ax = fig.add_subplot()
        for i, variant in enumerate(study.variants):
            xs, heights, errs = [], [], [[], []]
            for g, scene in enumerate(study.scenes):
                cell = summary.get(variant, {}).get(scene, {}).get(metric)
                if cell is None or not math.isfinite(cell["mean"]):
                    continue
                xs.append(g + (i - (nv - 1) / 2) * width)
                heights.append(cell["mean"])
                lo, hi = cell["ci_low"], cell["ci_high"]
                errs[0].append(cell["mean"] - lo if math.isfinite(lo) else 0.0)
                errs[1].append(hi - cell["mean"] if math.isfinite(hi) else 0.0)
                if math.isinf(hi):  # an unbounded CI (a ratio whose resamples reached no target): say so
                    ax.text(xs[-1], cell["mean"], "CI to ∞", ha="center", va="bottom", fontsize=7)
            if xs:
                ax.bar(xs, heights, width * 0.9, yerr=errs, capsize=3, color=colors[variant], label=variant)
        if ns > 1:
            ax.set_xticks(range(ns), [scene_label(s) for s in study.scenes], rotation=20, ha="right")
            ax.legend(fontsize=8)
        else:
            ax.set_xticks([(i - (nv - 1) / 2) * width for i in range(nv)], study.variants, rotation=20, ha="right")
        arrow = "higher is better" if study.directions[metric] else "lower is better"
        ax.set_ylabel(metric)
        ax.set_title(f"{study.name}: {metric}\n{arrow}; mean, 95% CI over seeds", fontsize=10)
        ax.grid(axis="y", alpha=0.3)
        out[metric] = _save(fig, out_dir / f"bars_{slug(metric)}.png")
    return out


def _names(ep: Episode) -> tuple[str, str | None]:
    agent = ep.meta.get("agent") or (ep.scene.agents[0].name if ep.scene.agents else ep.bodies[0])
    box = ep.meta.get("box") or (ep.scene.boxes[0].name if ep.scene.boxes else None)
    return agent, (box if box in ep.bodies else None)


def plot_paths(variant: str, episodes: list[tuple[int, Episode]], path: Path) -> Path:
    """Every episode's agent and box path over the first episode's scene (drawn by render_scene)."""
    first = episodes[0][1]
    a = first.scene.arena
    size = (OVERLAY_WIDTH, max(64, round(OVERLAY_WIDTH * (a.height + 2 * a.wall_thickness)
                                         / (a.width + 2 * a.wall_thickness))))  # fmt: skip
    poses = {n: tuple(first.pose[0, i]) for i, n in enumerate(first.bodies)}
    image = render_scene(first.scene, poses, size=size)
    view = View.fit(first.scene, size)
    extent = (-view.ox / view.scale, (view.width - view.ox) / view.scale,
              -view.oy / view.scale, (view.height - view.oy) / view.scale)  # fmt: skip
    fig = _figure(7.0, 7.0 * size[1] / size[0] + 0.6)
    ax = fig.add_subplot()
    ax.imshow(image, extent=extent, origin="upper", interpolation="bilinear")
    alpha = max(0.25, min(0.9, 4.0 / len(episodes)))
    colors = {k: tuple(c / 255 for c in rgb) for k, rgb in TRAIL_COLORS.items()}
    for _seed, ep in episodes:
        agent, box = _names(ep)
        for name, kind in ((agent, "agent"), (box, "box")):
            if name is None:
                continue
            xy = ep.path(name)[:, :2]
            ax.plot(xy[:, 0], xy[:, 1], color=colors[kind], alpha=alpha, linewidth=1.2)
            ax.plot(*xy[-1], marker="x", color=colors[kind], markersize=5, alpha=alpha)
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    seeds = len({s for s, _ in episodes})
    ax.set_title(f"{variant}: {len(episodes)} final-evaluation episodes, {seeds} seeds", fontsize=10)
    ax.legend(handles=[Line2D([], [], color=colors["agent"], label="agent"),
                       Line2D([], [], color=colors["box"], label="box"),
                       Line2D([], [], color="k", marker="x", linestyle="", label="end")],
              fontsize=8, loc="upper right")  # fmt: skip
    return _save(fig, path)


# --- trajectories, videos, viewer -----------------------------------------------------------------
def load_runs_episodes(study: Study, variant: str) -> tuple[list[tuple[RunRow, list[Episode]]], list[str]]:
    """(run, its final-evaluation episodes) per finished run that has them, by seed; and notes for the rest."""
    found, notes = [], []
    for run in study.runs_of(variant):
        f = study.run_dir(run) / TRAJECTORY_FILE
        if not f.is_file():
            notes.append(f"run `{run.id}` (seed {run.seed}) has no {TRAJECTORY_FILE}")
            continue
        try:
            episodes, _ = load_trajectory(f)
        except BoxPushError as err:
            notes.append(f"run `{run.id}` (seed {run.seed}): {err}")
            continue
        if episodes:
            found.append((run, episodes))
        else:
            notes.append(f"run `{run.id}` (seed {run.seed}): {TRAJECTORY_FILE} holds no episodes")
    return found, notes


def write_variant_video(run: RunRow, episodes: list[Episode], path: Path) -> dict:
    """The run's first VIDEO_EPISODES episodes side by side (2 columns from 2 on), at the episodes' pace."""
    eps = episodes[:VIDEO_EPISODES]
    streams = [episode_frames(ep, size=VIDEO_TILE, hud=False, title=f"seed {run.seed} ep {i}")
               for i, ep in enumerate(eps)]  # fmt: skip
    dt = float(np.mean(np.diff(eps[0].time))) if len(eps[0].time) > 1 else 0.1
    fps = min(VIDEO_MAX_FPS, max(1.0, 1.0 / dt)) if dt > 0 else 10.0
    frames = grid_frames(streams, cols=min(2, len(streams)))
    return write_video(frames, path, fps=fps, total=max(len(ep.time) for ep in eps))


def export_viewer(run_dir: Path, path: Path) -> tuple[Path | None, str | None]:
    """The viewer's offline HTML of one run, or (None, why it is unavailable)."""
    try:
        from boxpush2d.render.viewer import export_html

        return Path(export_html(run_dir, path)), None
    except Exception as err:  # noqa: BLE001 - an optional artefact: any failure becomes a note
        return None, f"{type(err).__name__}: {err}"


# --- the report -----------------------------------------------------------------------------------
def _rel(study: Study, p: Path) -> str:
    return p.relative_to(study.dir).as_posix()


def scene_table(study: Study, summary: Mapping[str, Any], scene: str) -> list[str]:
    base = study.baseline
    head = ["variant", "n seeds"]
    for m in study.metrics:
        arrow = "↑" if study.directions[m] else "↓"
        head += [f"{m} {arrow} mean [95% CI]", f"{m} IQM", f"{m} P(better than {base})"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for variant in study.variants:
        seeds = len(study.runs_of(variant))
        label = f"**{variant}** (baseline)" if variant == base else variant
        row = [label, str(seeds)]
        cells = summary.get(variant, {}).get(scene, {})
        for m in study.metrics:
            c = cells.get(m)
            if c is None:
                row += ["—", "—", "—"]
                continue
            short = f" (n={c['n']})" if c["n"] != seeds else ""
            row += [fmt_mean_ci(c) + short, fmt(c["iqm"]), "baseline" if variant == base else fmt(c["p_improvement"])]
        lines.append("| " + " | ".join(row) + " |")
    return lines


def write_report(study_dir: str | Path) -> Path:
    """Write report.md, summary.json, figures/, videos/ and viewer.html into STUDY_DIR; returns report.md."""
    study = read_study(study_dir)
    figures, videos = study.dir / FIGURES, study.dir / VIDEOS
    summary = summarise_study(study)
    _write_text(study.dir / SUMMARY_FILE, json.dumps(summary_json(study, summary), indent=2) + "\n")

    curve_figs = plot_curves(study, figures)
    bar_figs = plot_bars(study, summary, figures)
    path_figs: dict[str, Path] = {}
    video_files: dict[str, Path] = {}
    notes: list[str] = []
    first_runs: dict[str, RunRow] = {}
    for variant in study.variants:
        found, missing = load_runs_episodes(study, variant)
        if not found:
            # A report regenerated from the store alone (run directories are not committed) keeps the
            # overlay and video that an earlier report drew from these same runs.
            kept_fig, kept_video = figures / f"paths_{slug(variant)}.png", videos / f"{slug(variant)}.mp4"
            if kept_fig.is_file() and kept_video.is_file():
                path_figs[variant], video_files[variant] = kept_fig, kept_video
                notes.append(f"{variant}: no run directory here; path overlay and video kept from an earlier report")
                continue
            notes += [f"{variant}: {n}" for n in missing]
            notes.append(f"{variant}: no final-evaluation trajectories; no path overlay or video")
            continue
        notes += [f"{variant}: {n}" for n in missing]
        episodes = [(run.seed, ep) for run, eps in found for ep in eps]
        path_figs[variant] = plot_paths(variant, episodes, figures / f"paths_{slug(variant)}.png")
        run, eps = found[0]
        try:
            write_variant_video(run, eps, videos / f"{slug(variant)}.mp4")
            video_files[variant] = videos / f"{slug(variant)}.mp4"
        except (BoxPushError, OSError) as err:
            notes.append(f"{variant}: video of run `{run.id}` failed ({err})")
        first_runs[variant] = run
    # The viewer shows one run: the baseline's first seed, else the first variant's with trajectories.
    viewer_run = first_runs.get(study.baseline) or next(iter(first_runs.values()), None)
    viewer, viewer_error = None, "no run has trajectories"
    if viewer_run is not None:
        viewer, viewer_error = export_viewer(study.run_dir(viewer_run), study.dir / VIEWER_FILE)

    md = [f"# {study.name}", "", "Written by", "", f"    boxpush2d report {shlex.quote(str(study_dir))}", ""]
    c = study.counts
    md += [
        f"Runs: {c['done']} finished of {sum(c.values())} ({c['failed']} failed, {c['pending']} pending, "
        f"{c['running']} running). Baseline: `{study.baseline}`.",
        "",
        f"Statistics over seeds (one value per run): mean and IQM (25% trimmed mean) with {stats.CONFIDENCE:.0%} "
        f"percentile bootstrap CIs ({stats.N_RESAMPLES} resamples, seed 0); P(better than baseline) = "
        "P(X > Y) + ½·P(X = Y) over all pairs of seeds, in the metric's better direction (↑ higher, ↓ lower). "
        "Undefined values (NaN) are dropped per metric; (n=k) marks a cell with fewer values than seeds; "
        "— is undefined (a CI needs two seeds).",
        "",
    ]
    for scene in study.scenes:
        md += [f"## Scene: {scene_label(scene)}", "", *scene_table(study, summary, scene), ""]
    md += ["## Figures", ""]
    if curve_figs:
        md += ["### Learning curves", ""] + [f"![{m}]({_rel(study, p)})" for m, p in curve_figs.items()] + [""]
    else:
        md += ["No learning curves in the store.", ""]
    md += ["### Final metrics", ""] + [f"![{m}]({_rel(study, p)})" for m, p in bar_figs.items()] + [""]
    if path_figs:
        md += ["### Final-evaluation paths (all seeds, over the first episode's scene)", ""]
        md += [f"![{v}]({_rel(study, p)})" for v, p in path_figs.items()] + [""]
    md += ["## Videos", ""]
    md += [f"- [{v}]({_rel(study, p)})" for v, p in video_files.items()] or ["No videos."]
    md += ["", "## Viewer", ""]
    if viewer is not None:
        run = viewer_run
        md += [f"[{VIEWER_FILE}]({_rel(study, viewer)}): run `{run.id}` ({run.variant}, seed {run.seed}), offline."]
    else:
        md += [f"Viewer export unavailable: {viewer_error}"]
    if study.failed:
        md += ["", "## Failed runs", ""]
        md += [f"- `{r.id}` ({r.variant}, seed {r.seed}): {_last_line(r.error)}" for r in study.failed]
    if notes:
        md += ["", "## Notes", ""] + [f"- {n}" for n in notes]
    return _write_text(study.dir / REPORT_FILE, "\n".join(md) + "\n")


def report_main(study_dir: Path) -> Path:
    """The CLI entry point of `boxpush2d report STUDY_DIR`; a ReportError (BoxPushError) names what is missing."""
    return write_report(study_dir)


def _last_line(text: str | None) -> str:
    lines = [line for line in (text or "").strip().splitlines() if line.strip()]
    return lines[-1].strip() if lines else "(no message)"


def _write_text(path: Path, text: str) -> Path:
    return write_text_atomic(path, text)

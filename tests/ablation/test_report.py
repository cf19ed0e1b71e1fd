"""The study report: built from a synthetic study (a store, run directories with recorded episodes);
its tables hold what `summarise` computes, summary.json has the documented shape, figures and videos
exist and are not blank, and a folder that is no finished study is a named error."""

import json
import math

import gymnasium as gym
import imageio_ffmpeg
import numpy as np
import pytest
from matplotlib.image import imread

import boxpush2d  # noqa: F401 - registers the envs
from boxpush2d.ablation import report as report_mod
from boxpush2d.ablation.report import fmt, fmt_mean_ci, report_main, write_report
from boxpush2d.ablation.stats import summarise
from boxpush2d.ablation.store import Store
from boxpush2d.episodes import RecordEpisodes, save_trajectory
from boxpush2d.errors import BoxPushError

VARIANTS = ("full", "no_orientation")
SEEDS = (0, 1, 2)
METRICS = ["success_rate", "collisions_per_minute", "time_to_goal"]
# (variant, seed) -> metric -> value; one time_to_goal is undefined (no success in that run)
VALUES = {
    ("full", 0): {"success_rate": 0.5, "collisions_per_minute": 3.0, "time_to_goal": 12.0},
    ("full", 1): {"success_rate": 0.6, "collisions_per_minute": 2.0, "time_to_goal": 10.0},
    ("full", 2): {"success_rate": 0.7, "collisions_per_minute": 4.0, "time_to_goal": 11.0},
    ("no_orientation", 0): {"success_rate": 0.8, "collisions_per_minute": 1.0, "time_to_goal": 9.0},
    ("no_orientation", 1): {"success_rate": 0.9, "collisions_per_minute": 1.0, "time_to_goal": math.nan},
    ("no_orientation", 2): {"success_rate": 1.0, "collisions_per_minute": 1.0, "time_to_goal": 14.0},
}


def record_episodes(seeds):
    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=10))
    env.action_space.seed(seeds[0])
    for seed in seeds:
        env.reset(seed=seed)
        done = False
        while not done:
            *_, te, tr, _ = env.step(env.action_space.sample())
            done = te or tr
    env.close()
    return env.episodes


def make_study(root, scenes=("",), trajectories=True, info=True):
    root.mkdir(parents=True, exist_ok=True)
    with Store(root / "results.sqlite") as store:
        if info:
            store.set_info("name", "synthetic push ablation")
            store.set_info("baseline", "full")
            store.set_info("variants", list(VARIANTS))
            store.set_info("metrics", METRICS)
            store.set_info("eval_scenes", list(scenes))
        store.add_runs([(f"{v}-s{s}", v, s, {"variant": v, "seed": s}) for v in VARIANTS for s in SEEDS])
        for k, (v, s) in enumerate(VALUES):
            run_id = f"{v}-s{s}"
            run_dir = root / "runs" / run_id
            run_dir.mkdir(parents=True, exist_ok=True)
            store.mark_running(run_id, str(run_dir))
            if trajectories:
                save_trajectory(run_dir / "trajectories.npz", record_episodes([10 * k, 10 * k + 1]))
            metrics = {sc: {m: x + 0.1 * i for m, x in VALUES[v, s].items()} for i, sc in enumerate(scenes)}
            curves = [(t, m, VALUES[v, s][m] * t / 200 + 0.01 * s) for t in (0, 100, 200) for m in METRICS[:2]]
            store.finish(run_id, 1.0, metrics, curves)
    return root


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = make_study(tmp_path_factory.mktemp("studies") / "push")
    return root, write_report(root)


def expected_summary(root):
    with Store(root / "results.sqlite") as store:
        return summarise(store.metrics(), "full", {})


def test_report_tables_hold_the_computed_values(study):
    root, md_path = study
    assert md_path == root / "report.md"
    md = md_path.read_text()
    assert md.startswith("# synthetic push ablation")
    assert f"boxpush2d report {root}" in md
    assert md.count("## Scene: own scene") == 1
    summary = expected_summary(root)
    rows = {line.split(" | ")[0].strip("| *"): line for line in md.splitlines() if line.startswith("| ")}
    for variant in VARIANTS:
        key = f"{variant}** (baseline)" if variant == "full" else variant
        line = rows[key]
        assert " | 3 | " in line  # n seeds
        for metric in METRICS:
            cell = summary[variant][""][metric]
            assert fmt_mean_ci(cell) in line and fmt(cell["iqm"]) in line
            if variant != "full":
                assert fmt(cell["p_improvement"]) in line
    # hand checks of a few cells: variant wins on success (higher) and collisions (lower) in every pair
    new = summary["no_orientation"][""]
    assert new["success_rate"]["mean"] == pytest.approx(0.9) and new["success_rate"]["p_improvement"] == 1.0
    assert new["collisions_per_minute"]["p_improvement"] == 1.0 and new["collisions_per_minute"]["ci_low"] == 1.0
    assert new["time_to_goal"]["n"] == 2 and "(n=2)" in rows["no_orientation"]
    assert "success_rate ↑" in md and "collisions_per_minute ↓" in md


def test_summary_json_is_variant_metric_for_an_own_scene_study(study):
    root, _ = study
    data = json.loads((root / "summary.json").read_text())
    summary = expected_summary(root)
    assert list(data) == list(VARIANTS)
    assert list(data["full"]) == METRICS  # flat: no scene level
    for variant in VARIANTS:
        for metric in METRICS:
            cell, ref = data[variant][metric], summary[variant][""][metric]
            assert {"mean", "iqm", "ci_low", "ci_high", "n"} <= set(cell)
            for k in ("mean", "iqm", "ci_low", "ci_high", "n"):
                assert cell[k] == pytest.approx(ref[k])
    assert "p_improvement" not in data["full"]["success_rate"]
    assert data["no_orientation"]["success_rate"]["p_improvement"] == 1.0
    assert data["full"]["success_rate"]["mean"] == pytest.approx(0.6)


def test_figures_videos_and_links(study):
    root, md_path = study
    md = md_path.read_text()
    figures = root / "figures"
    expected = [f"curves_{m}.png" for m in METRICS[:2]] + [f"bars_{m}.png" for m in METRICS]
    expected += [f"paths_{v}.png" for v in VARIANTS]
    for name in expected:
        img = imread(figures / name)
        assert img.ndim == 3 and img.shape[0] > 100 and img[..., :3].std() > 0.02, name
        assert f"](figures/{name})" in md
    assert not (figures / "curves_time_to_goal.png").exists()  # no such curve in the store
    for variant in VARIANTS:
        video = root / "videos" / f"{variant}.mp4"
        frames = imageio_ffmpeg.read_frames(str(video))
        meta = next(frames)
        assert meta["codec"] == "h264" and meta["size"][0] > 256
        assert sum(1 for _ in frames) == 11  # 10 decisions + the start; two episodes side by side
        assert f"](videos/{variant}.mp4)" in md
    if (root / "viewer.html").exists():
        assert "](viewer.html)" in md
    else:
        assert "Viewer export unavailable" in md


def test_overlay_draws_every_path(study):
    root, _ = study
    img = imread(root / "figures" / "paths_full.png")[..., :3]
    blue = (np.abs(img - np.array([40, 110, 220]) / 255).sum(axis=-1) < 0.15).sum()
    assert blue > 20  # the agent's paths, in the trail colour


def test_multi_scene_study_nests_scenes_and_notes_what_is_missing(tmp_path):
    root = make_study(tmp_path / "transfer", scenes=("", "rooms"), trajectories=False)
    md = write_report(root).read_text()
    assert "## Scene: own scene" in md and "## Scene: rooms" in md
    data = json.loads((root / "summary.json").read_text())
    assert set(data["full"]) == {"", "rooms"}
    assert data["full"]["rooms"]["success_rate"]["mean"] == pytest.approx(0.7)  # 0.6 + 0.1 offset
    assert "Viewer export unavailable" in md and "has no trajectories.npz" in md
    assert not (root / "videos").exists()


def test_a_report_from_the_store_alone_keeps_the_earlier_overlay_and_video(tmp_path):
    """Run directories are not committed: regenerating from results.sqlite keeps the path overlay and
    video that an earlier report drew from the same runs, says so, and drops what was never drawn."""
    root = make_study(tmp_path / "bare", trajectories=False)
    (root / "figures").mkdir()
    (root / "videos").mkdir()
    (root / "figures" / "paths_full.png").write_bytes(b"png")
    (root / "videos" / "full.mp4").write_bytes(b"mp4")
    md = write_report(root).read_text()
    assert "![full](figures/paths_full.png)" in md and "- [full](videos/full.mp4)" in md
    assert "full: no run directory here; path overlay and video kept from an earlier report" in md
    assert "no_orientation: no final-evaluation trajectories; no path overlay or video" in md
    assert "videos/no_orientation.mp4" not in md


def test_defaults_without_study_info(tmp_path):
    root = make_study(tmp_path / "bare", trajectories=False, info=False)
    md = write_report(root).read_text()
    assert md.startswith("# bare") and "Baseline: `full`" in md
    assert all(f"{m} IQM" in md for m in METRICS)


def test_viewer_failure_becomes_a_note(tmp_path, monkeypatch):
    import boxpush2d.render.viewer as viewer

    def broken(*_a, **_k):
        raise RuntimeError("no viser here")

    monkeypatch.setattr(viewer, "export_html", broken)
    path, why = report_mod.export_viewer(tmp_path, tmp_path / "viewer.html")
    assert path is None and "RuntimeError: no viser here" in why


def test_not_a_study_or_nothing_finished_is_a_named_error(tmp_path):
    with pytest.raises(BoxPushError, match="not a study directory"):
        report_main(tmp_path)
    assert not (tmp_path / "results.sqlite").exists()  # the check does not create a store
    with pytest.raises(BoxPushError, match="no such directory"):
        report_main(tmp_path / "missing")
    with Store(tmp_path / "results.sqlite") as store:
        store.add_runs([("a-s0", "a", 0, {}), ("a-s1", "a", 1, {})])
        store.fail("a-s1", 1.0, "Traceback ...\nValueError: boom")
    with pytest.raises(BoxPushError, match=r"no finished runs.*2 runs: pending 1, failed 1"):
        report_main(tmp_path)
    assert not (tmp_path / "report.md").exists()


def test_fmt_tells_unbounded_from_undefined():
    assert fmt(math.inf) == "∞" and fmt(-math.inf) == "-∞" and fmt(math.nan) == "—" and fmt(None) == "—"
    assert fmt(1.23456) == "1.235" and fmt(3) == "3"

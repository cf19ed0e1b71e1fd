"""`animate_main` (the `boxpush2d animate` command): its outputs, its summary and its errors."""

import json

import imageio.v2 as imageio
import pygltflib
import pytest

from boxpush2d.animate import STYLES, animate_main, get_style
from boxpush2d.episodes import load_trajectory, trajectory_path
from boxpush2d.errors import BoxPushError, ConfigError
from boxpush2d.scenes import save
from tests.animate.conftest import open_scene


def test_animate_writes_trajectory_video_viewer_and_prints_one_summary_line(tmp_path):
    scene = save(open_scene(angle=None), tmp_path / "room.yaml")
    lines: list[str] = []
    result = animate_main(str(scene), style="scripted", out=tmp_path / "out", echo=lines.append)
    out = tmp_path / "out"
    assert result.success
    assert lines[0].startswith("policies: push scripted, navigate scripted (built-in scripted stand-ins")
    summary = [line for line in lines if line.startswith("open: ")]
    assert len(summary) == 1 and "success" in summary[0] and "1/1 boxes delivered (crate)" in summary[0]
    assert "collisions" in summary[0] and "time" in summary[0]
    episodes, meta = load_trajectory(trajectory_path(out))  # what `boxpush2d video OUT` / `view OUT` read
    assert len(episodes) == 1 and episodes[0].succeeded and meta["animate"]["success"] is True
    video = imageio.get_reader(out / "animation.mp4")
    assert video.count_frames() == episodes[0].steps + 1
    video.close()
    html = (out / "viewer.html").read_text(encoding="utf-8")
    assert html.lstrip().lower().startswith("<!doctype html") and len(html) > 10_000
    assert json.loads((out / "summary.json").read_text())["delivered"] == ["crate"]
    gltf = pygltflib.GLTF2().load(str(out / "animation.glb"))  # tests/export check its keyframes
    assert {"agent", "crate"} <= {n.name for n in gltf.nodes} and len(gltf.animations) == 1
    assert gltf.animations[0].extras["success"] is True


def test_without_waypoints_the_summary_says_so(tmp_path):
    lines: list[str] = []
    animate_main(open_scene(), waypoints="off", out=tmp_path, video=False, html=False, echo=lines.append)
    assert "waypoints off" in next(line for line in lines if line.startswith("open: "))


def test_the_default_style_is_the_generalist_and_falls_back_to_scripted_with_a_note(tmp_path, monkeypatch):
    from boxpush2d.animate import styles

    missing = styles.Style("generalist", "", tmp_path / "no_push", tmp_path / "no_navigate")
    monkeypatch.setitem(styles.STYLES, "generalist", missing)
    lines: list[str] = []
    result = animate_main(open_scene(), out=tmp_path / "a", video=False, html=False, echo=lines.append)
    assert lines[0].startswith("note: the generalist policies are not trained yet") and "no_push" in lines[0]
    assert result.policies == {"push": "scripted", "navigate": "scripted"}
    # once they exist, they are what animate uses (here: the default style's files stand in for them)
    monkeypatch.setitem(
        styles.STYLES,
        "generalist",
        styles.Style("generalist", "", styles.STYLES["default"].push, styles.STYLES["default"].navigate),
    )
    assert styles.default_style() == ("generalist", None)
    from boxpush2d.animate.run import resolve_roles

    notes: list[str] = []
    push, navigate = resolve_roles(None, None, None, notes.append)
    assert notes == [] and push.label == str(styles.STYLES["default"].push) and push.env_id == "boxpush2d/Push-v0"


def test_an_unknown_style_names_the_known_ones(tmp_path):
    with pytest.raises(BoxPushError) as err:
        animate_main(open_scene(), style="sloppy", out=tmp_path)
    assert "unknown style 'sloppy'" in str(err.value)
    for name in STYLES:
        assert name in str(err.value)


def test_a_style_without_its_policy_files_says_how_to_train_them(tmp_path, monkeypatch):
    from boxpush2d.animate import styles

    missing = styles.Style("default", "", tmp_path / "nope_push", tmp_path / "nope_navigate")
    monkeypatch.setitem(styles.STYLES, "default", missing)
    with pytest.raises(BoxPushError, match="no trained policy at .*nope_push.*experiments/animation/README.md"):
        get_style("default")


def test_an_unknown_scene_bad_switch_or_order_is_a_clear_error(tmp_path):
    with pytest.raises(ConfigError, match="unknown scene 'libary' \\(did you mean 'library'\\?\\)"):
        animate_main("libary", out=tmp_path)
    with pytest.raises(BoxPushError, match="--waypoints 'maybe': expected on or off"):
        animate_main(open_scene(), waypoints="maybe", out=tmp_path)
    with pytest.raises(BoxPushError, match="--order: box 'cart' has no goal in scene 'open'; boxes with goals: crate"):
        animate_main(open_scene(), order="cart", out=tmp_path)


def test_the_command_line_runs_a_scene_and_names_a_bad_style(tmp_path):
    from typer.testing import CliRunner

    from boxpush2d.cli import app

    scene = save(open_scene(angle=None), tmp_path / "room.yaml")
    runner = CliRunner()
    ok = runner.invoke(app, ["animate", str(scene), "--style", "scripted", "--out", str(tmp_path / "o")])
    assert ok.exit_code == 0, ok.output
    assert "1/1 boxes delivered (crate)" in ok.output and (tmp_path / "o" / "animation.mp4").exists()
    bad = runner.invoke(app, ["animate", str(scene), "--style", "carefull", "--out", str(tmp_path / "b")])
    assert bad.exit_code == 2 and "carefull" in bad.output and "Traceback" not in bad.output

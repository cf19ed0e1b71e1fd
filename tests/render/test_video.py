"""Video export: decodes to the expected frames and size, H.264 yuv420p, GIFs decode, errors are named."""

import shutil

import gymnasium as gym
import imageio.v2 as imageio
import imageio_ffmpeg
import numpy as np
import pytest
from typer.testing import CliRunner

import boxpush2d  # noqa: F401
from boxpush2d.cli import app
from boxpush2d.episodes import RecordEpisodes, save_trajectory

runner = CliRunner()


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory):
    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=12), rays=True)
    env.action_space.seed(0)
    for seed in (0, 1, 2):
        env.reset(seed=seed)
        done = False
        while not done:
            *_, te, tr, _ = env.step(env.action_space.sample())
            done = te or tr
    return save_trajectory(tmp_path_factory.mktemp("traj") / "t.npz", env.episodes)


def probe(path):
    frames = imageio_ffmpeg.read_frames(str(path))
    meta = next(frames)
    return meta, sum(1 for _ in frames)


def test_mp4_is_h264_with_one_frame_per_state(tmp_path, trajectory):
    out = tmp_path / "v.mp4"
    result = runner.invoke(app, ["video", str(trajectory), "--out", str(out), "--size", "320x240", "--no-progress"])
    assert result.exit_code == 0, result.output
    meta, count = probe(out)
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
    assert meta["size"] == (320, 240) and count == 3 * 13  # 12 decisions + the start, per episode
    first = imageio.get_reader(out).get_data(0)
    assert first.shape == (240, 320, 3) and first.std() > 10


def test_odd_sizes_are_padded_not_resampled(tmp_path, trajectory):
    out = tmp_path / "odd.mp4"
    result = runner.invoke(app, ["video", str(trajectory), "--episodes", "0", "--out", str(out), "--size", "321x241",
                                 "--no-progress"])  # fmt: skip
    assert result.exit_code == 0 and "padded by one pixel" in result.output
    meta, count = probe(out)
    assert meta["size"] == (322, 242) and count == 13


def test_grid_gif_lays_episodes_side_by_side(tmp_path, trajectory):
    out = tmp_path / "g.gif"
    result = runner.invoke(app, ["video", str(trajectory), "--episodes", "0,2", "--grid", "--out", str(out),
                                 "--size", "100x80", "--fps", "5", "--no-progress"])  # fmt: skip
    assert result.exit_code == 0, result.output
    frames = imageio.mimread(out)
    # 12 decisions of 0.1 s resampled at 5 fps: frames at 0, 0.2, ..., 1.2 s
    assert len(frames) == 7 and frames[0].shape[:2] == (80 + 4, 2 * 100 + 6)
    assert not np.array_equal(frames[0], frames[-1])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--out", "v.avi"], "unknown video format '.avi'; allowed: .mp4, .gif"),
        (["--out", "v.mp4", "--size", "big"], "expected WIDTHxHEIGHT"),
        (["--out", "v.mp4", "--episodes", "7"], "no episode 7"),
    ],
)
def test_bad_arguments_are_named(tmp_path, trajectory, args, message):
    args = [a if not a.startswith("v.") else str(tmp_path / a) for a in args]
    result = runner.invoke(app, ["video", str(trajectory), *args, "--no-progress"])
    assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output
    assert not list(tmp_path.glob("*.mp4")) and not list(tmp_path.glob("*.avi"))


def test_missing_and_corrupt_inputs_are_named(tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"\x00" * 100)
    for path, message in ((tmp_path / "none.npz", "file not found"), (bad, "truncated or corrupt")):
        result = runner.invoke(app, ["video", str(path), "--out", str(tmp_path / "v.mp4")])
        assert result.exit_code == 2 and message in result.output


CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


@pytest.mark.skipif(not shutil.which("chromium"), reason="Debian's chromium is not installed (.ci/run installs it)")
def test_mp4_plays_in_headless_chromium(tmp_path, trajectory):
    from playwright.sync_api import sync_playwright

    out = tmp_path / "v.mp4"
    assert runner.invoke(app, ["video", str(trajectory), "--out", str(out), "--size", "320x240",
                               "--no-progress"]).exit_code == 0  # fmt: skip
    page_file = tmp_path / "page.html"
    page_file.write_text('<html><body><video id="v" src="v.mp4" muted preload="auto"></video></body></html>')
    args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=args)
        try:
            page = browser.new_page()
            page.goto(page_file.as_uri())
            page.wait_for_function("document.getElementById('v').readyState >= 3", timeout=20_000)
            width, height, error = page.evaluate(
                "() => { const v = document.getElementById('v'); return [v.videoWidth, v.videoHeight, v.error]; }"
            )
            played = page.evaluate("() => document.getElementById('v').play().then(() => true)")
        finally:
            browser.close()
    assert (width, height, error) == (320, 240, None) and played

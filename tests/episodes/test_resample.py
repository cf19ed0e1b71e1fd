"""SE(2) resampling: a known motion (constant velocity, constant turn rate across ±pi) resampled at 30 fps
matches the analytic poses; a video at 30 fps has the frames its duration needs, at real speed."""

from __future__ import annotations

import imageio_ffmpeg
import numpy as np
import pytest
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.episodes import CONTACT_KINDS, Episode, save_trajectory
from boxpush2d.episodes.resample import interpolate_poses, sample_times, wrap
from boxpush2d.export.keyframes import keyframes
from boxpush2d.scenes.spec import SceneSpec

DT = 0.1  # [s] between decisions
DURATION = 2.0  # [s]
# per body: start pose, velocity (vx, vy) [m/s], turn rate [rad/s]; both cross the ±pi wrap
MOTION = {
    "agent": ((2.0, 3.0, 2.9), (1.2, 0.5), 1.5),  # 2.9 -> 5.9 rad: across +pi, recorded as -pi..
    "crate": ((8.0, 6.0, -2.8), (-0.8, 0.3), -2.0),  # -2.8 -> -6.8 rad: across -pi, twice round half
}


def analytic(t: np.ndarray) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    out = np.empty((len(t), len(MOTION), 3))
    for b, ((x, y, a), (vx, vy), w) in enumerate(MOTION.values()):
        out[:, b] = np.stack([x + vx * t, y + vy * t, wrap(a + w * t)], axis=1)
    return out


def known_episode() -> Episode:
    scene = SceneSpec.model_validate(
        {
            "name": "probe",
            "arena": {"width": 12.0, "height": 10.0},
            "agents": [{"name": "agent", "position": (2.0, 3.0), "angle": 2.9}],
            "boxes": [{"name": "crate", "position": (8.0, 6.0), "size": (1.0, 0.8), "angle": -2.8}],
        }
    )
    time = np.arange(round(DURATION / DT) + 1) * DT
    steps = len(time) - 1
    vel = np.array([[vx, vy, w] for _, (vx, vy), w in MOTION.values()])
    return Episode(
        scene=scene, bodies=list(MOTION), terms=[], time=time, pose=analytic(time),
        velocity=np.repeat(vel[None], steps + 1, axis=0), action=np.zeros((steps, 1)), reward=np.zeros(steps),
        term_values=np.zeros((steps, 0)), began=np.zeros((steps, len(CONTACT_KINDS)), dtype=np.int16),
        touching=np.zeros((steps, len(CONTACT_KINDS)), dtype=np.int8), energy=np.zeros(steps),
        success=np.zeros(steps, dtype=bool), collisions=np.zeros(steps, dtype=np.int32),
        targets=np.zeros(steps, dtype=np.int32), meta={"agent": "agent", "box": "crate"},
    )  # fmt: skip


def test_the_recorded_angles_do_wrap():
    ep = known_episode()
    assert np.abs(np.diff(ep.pose[:, :, 2], axis=0)).max() > 6.0  # a jump of nearly 2 pi in the record


def test_resampled_at_30_fps_equals_the_analytic_poses():
    ep = known_episode()
    at = sample_times(DURATION, 1 / 30)
    assert len(at) == 61 and at[-1] == pytest.approx(DURATION)
    got = interpolate_poses(ep.time, ep.pose, at)
    want = analytic(at)
    np.testing.assert_allclose(got[..., :2], want[..., :2], atol=1e-9)
    np.testing.assert_allclose(wrap(got[..., 2] - want[..., 2]), 0.0, atol=1e-9)  # the short way, not the long
    assert np.all((got[..., 2] >= -np.pi) & (got[..., 2] < np.pi))


def test_keyframes_at_30_fps_run_on_across_the_wrap():
    t, pose = keyframes(known_episode(), fps=30)
    for b, ((_, _, a), _, w) in enumerate(MOTION.values()):
        np.testing.assert_allclose(pose[:, b, 2], a + w * t, atol=1e-9)  # continuous, as keyframe tools want


@pytest.mark.parametrize(("fps", "speed"), [(30, 1.0), (24, 1.0), (30, 2.0)])
def test_mp4_has_the_frames_its_duration_needs(tmp_path, fps, speed):
    path = save_trajectory(tmp_path / "t.npz", [known_episode()])
    out = tmp_path / "v.mp4"
    args = ["video", str(path), "--out", str(out), "--fps", str(fps), "--speed", str(speed), "--look", "clean"]
    result = CliRunner().invoke(app, [*args, "--size", "240x200", "--no-progress"])
    assert result.exit_code == 0, result.output
    frames = imageio_ffmpeg.read_frames(str(out))
    meta = next(frames)
    count = sum(1 for _ in frames)
    assert count == round(DURATION * fps / speed) + 1  # every 1/fps s of playback shows speed/fps s of time
    assert meta["fps"] == pytest.approx(fps) and meta["duration"] == pytest.approx(count / fps, abs=0.05)


def test_bad_rates_are_named(tmp_path):
    path = save_trajectory(tmp_path / "t.npz", [known_episode()])
    for args, message in ((["--fps", "0"], "--fps 0.0: expected a positive number"),
                          (["--speed", "-1"], "--speed -1.0: expected a positive number")):  # fmt: skip
        result = CliRunner().invoke(app, ["video", str(path), "--out", str(tmp_path / "v.mp4"), *args])
        assert result.exit_code == 2 and message in result.output and not (tmp_path / "v.mp4").exists()

"""The clean look: no ray pixels (against the same frame drawn without rays), the frame has the arena's
aspect ratio with its walls fully inside, names and a scale bar only when asked; `scenes show --png`."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from typer.testing import CliRunner

import boxpush2d  # noqa: F401
from boxpush2d.cli import app
from boxpush2d.render.frames import WALL, FrameRenderer, get_look
from boxpush2d.render.video import episode_frames
from boxpush2d.scenes import catalog
from tests.recording import random_episode


@pytest.fixture(scope="module")
def episode():
    _, ep = random_episode(seed=4, steps=6)
    assert ep.has_rays
    return ep


def poses(ep, t):
    return {n: tuple(ep.pose[t, i]) for i, n in enumerate(ep.bodies)}


def test_clean_frames_have_no_ray_pixels(episode):
    size = (400, 400)
    debug = FrameRenderer(episode.scene, size, get_look("debug").but(hud=False, trails=False))
    segs = [(tuple(s), tuple(e), tag) for s, e, tag in zip(*episode.ray_segments(3), strict=True)]
    with_rays, without = debug.draw(poses(episode, 3), segs), debug.draw(poses(episode, 3))
    assert (np.abs(with_rays.astype(int) - without).sum(axis=2) > 30).sum() > 200  # rays are visible ink
    clean = list(episode_frames(episode, size, look="clean"))
    assert len(clean) == episode.steps + 1
    plain = FrameRenderer(episode.scene, size, "clean")
    for t in (0, 3, episode.steps):
        np.testing.assert_array_equal(clean[t], plain.draw(poses(episode, t)))  # no rays, no HUD, no trails


def wall_band(line: np.ndarray) -> int:
    """How many pixels from the start of a row or column are wall-coloured (after at most one pixel of
    the frame's rounding)."""
    is_wall = np.all(np.abs(line.astype(int) - WALL) <= 12, axis=1)
    start = 1 if not is_wall[0] else 0
    rest = is_wall[start:]
    return int(np.argmin(rest)) if not rest.all() else len(rest)


@pytest.mark.parametrize(("name", "size"), [("living_room", (640, 640)), ("corridor_0", (640, 480)),
                                            ("explore_0", (300, 500))])  # fmt: skip
def test_clean_frame_is_the_arena_with_its_walls_at_its_aspect_ratio(name, size):
    spec = catalog(name)
    r = FrameRenderer(spec, size, "clean")
    img = r.draw()
    h, w = img.shape[:2]
    t = spec.arena.wall_thickness
    aw, ah = spec.arena.width + 2 * t, spec.arena.height + 2 * t
    assert (w, h) == r.frame_size and w <= size[0] and h <= size[1] and w % 2 == 0 and h % 2 == 0
    assert abs(h - w * ah / aw) <= 1.0  # true aspect ratio, within a pixel
    assert max(w / size[0], h / size[1]) > 0.98  # as large as the asked box allows
    band = t * r.view.scale  # [px] the wall's thickness on screen
    rows, cols = [img[int(f * h)] for f in (0.3, 0.5, 0.7)], [img[:, int(f * w)] for f in (0.3, 0.5, 0.7)]
    for lines in (rows, [r[::-1] for r in rows], cols, [c[::-1] for c in cols]):  # from each edge in turn
        # the whole wall from the frame's edge in (an object against the wall may end a line's band early)
        assert abs(max(wall_band(line) for line in lines) - band) <= 2.5  # antialiased edges


def test_debug_frames_keep_the_walls_inside_too():
    spec = catalog("living_room")
    img = FrameRenderer(spec, (512, 512)).draw()
    assert np.all(img[0] == 255) and np.all(img[:, 0] == 255)  # a white margin, no wall cut at the edge


def test_names_and_scale_bar_are_optional_overlays():
    spec = catalog("living_room")
    plain = FrameRenderer(spec, (640, 640), "clean").draw()
    named = FrameRenderer(spec, (640, 640), get_look("clean").but(names=True)).draw()
    barred = FrameRenderer(spec, (640, 640), get_look("clean").but(scale_bar=True)).draw()
    r = FrameRenderer(spec, (640, 640), "clean")
    box = spec.boxes[0]
    x, y = r.view.pt(box.position)
    assert (
        np.abs(named[y - 8 : y + 8, x - 30 : x + 30].astype(int) - plain[y - 8 : y + 8, x - 30 : x + 30]) > 60
    ).any()
    lower_right = (slice(int(0.8 * r.view.height), None), slice(int(0.5 * r.view.width), None))
    assert not np.array_equal(barred[lower_right], plain[lower_right])
    assert np.array_equal(barred[: r.view.height // 2], plain[: r.view.height // 2])  # only down there


def test_scenes_show_png_is_clean_with_names(tmp_path):
    out = tmp_path / "room.png"
    result = CliRunner().invoke(app, ["scenes", "show", "living_room", "--png", str(out), "--size", "500"])
    assert result.exit_code == 0, result.output
    img = cv2.cvtColor(cv2.imread(str(out)), cv2.COLOR_BGR2RGB)
    spec = catalog("living_room")
    want = get_look("clean").but(names=True)
    np.testing.assert_array_equal(img, FrameRenderer(spec, (500, 500), want).draw())
    bad = CliRunner().invoke(app, ["scenes", "show", "living_room", "--png", str(out), "--look", "shiny"])
    assert bad.exit_code == 2 and "--look 'shiny': expected one of debug, clean" in bad.output

"""Headless video export of trajectories: H.264 MP4 (yuv420p, plays in browsers) or GIF."""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path

import imageio.v2 as imageio
import numpy as np

from boxpush2d.config import MAX_IMAGE_SIDE
from boxpush2d.episodes import Episode
from boxpush2d.errors import BoxPushError
from boxpush2d.files import atomic_path
from boxpush2d.render.frames import FrameRenderer, sheet

FORMATS = (".mp4", ".gif")
MAX_FPS = 240.0
GRID_COLS = 4


def episode_frames(
    ep: Episode,
    size: tuple[int, int] = (512, 512),
    rays: bool = True,
    trails: bool = True,
    hud: bool = True,
    title: str | None = None,
) -> Iterator[np.ndarray]:
    """One frame per recorded state (T + 1 of them): the start, then after each decision."""
    renderer = FrameRenderer(ep.scene, size)
    tracked = [n for n in (ep.meta.get("agent"), ep.meta.get("box")) if n]
    for t in range(len(ep.time)):
        poses = {n: tuple(ep.pose[t, i]) for i, n in enumerate(ep.bodies)}
        segs = _ray_segments(ep, t) if rays else []
        tr = {n: ep.path(n)[: t + 1, :2] for n in tracked} if trails else None
        lines = _hud(ep, t) if hud else []
        yield renderer.draw(poses, segs, tr, lines, title)


def _ray_segments(ep: Episode, t: int):
    if not ep.has_rays:
        return []
    start, end, tags = ep.ray_segments(t)
    return [(tuple(s), tuple(e), tag) for s, e, tag in zip(start, end, tags, strict=True)]


def _hud(ep: Episode, t: int) -> list[str]:
    lines = [f"t {ep.time[t]:5.1f} s   step {t}/{ep.steps}"]
    if t > 0:
        lines.append(f"reward {ep.reward[t - 1]:+.3f}   return {ep.reward[:t].sum():+.2f}")
        terms = "  ".join(f"{n} {v:+.2f}" for n, v in zip(ep.terms, ep.term_values[t - 1], strict=True) if v)
        if terms:
            lines.append(terms)
        if ep.success[:t].any():
            lines.append("SUCCESS")
    return lines


def grid_frames(streams: Sequence[Iterator[np.ndarray]], cols: int | None = None) -> Iterator[np.ndarray]:
    """Tile several frame streams side by side; a stream that ends holds its last frame."""
    cols = cols or min(len(streams), GRID_COLS)
    last: list[np.ndarray | None] = [None] * len(streams)
    live = [True] * len(streams)
    while True:
        for i, s in enumerate(streams):
            if live[i]:
                try:
                    last[i] = next(s)
                except StopIteration:
                    live[i] = False
        if not any(live) and all(f is not None for f in last):
            return
        yield sheet([f for f in last if f is not None], cols=cols, pad=2)


def even_frame(frame: np.ndarray) -> np.ndarray:
    """yuv420p needs even sides: pad an odd side by one white pixel (never resample)."""
    h, w = frame.shape[:2]
    if h % 2 == 0 and w % 2 == 0:
        return frame
    return np.pad(frame, ((0, h % 2), (0, w % 2), (0, 0)), constant_values=255)


def write_video(frames: Iterable[np.ndarray], out: str | Path, fps: float = 10.0, total: int | None = None,
                progress: bool = False) -> dict:  # fmt: skip
    """Encode frames; returns {'frames', 'size': (w, h), 'padded': bool}."""
    out = Path(out)
    if out.suffix.lower() not in FORMATS:
        raise BoxPushError(f"{out}: unknown video format '{out.suffix}'; allowed: {', '.join(FORMATS)}")
    if not (math.isfinite(fps) and 0 < fps <= MAX_FPS):
        raise BoxPushError(f"--fps must be a number in (0, {MAX_FPS}], got {fps}")
    with atomic_path(out) as tmp:
        if out.suffix.lower() == ".mp4":
            # macro_block_size=1: imageio would otherwise resize to multiples of 16
            writer = imageio.get_writer(tmp, format="FFMPEG", fps=fps, codec="libx264", pixelformat="yuv420p",
                                        macro_block_size=1, ffmpeg_log_level="error")  # fmt: skip
        else:
            writer = imageio.get_writer(tmp, format="GIF", duration=1000.0 / fps, loop=0)
        count, size, padded = 0, None, False
        bar = _bar(total) if progress else None
        try:
            for frame in frames:
                if out.suffix.lower() == ".mp4":
                    even = even_frame(frame)
                    padded |= even.shape != frame.shape
                    frame = even
                writer.append_data(frame)
                size = (frame.shape[1], frame.shape[0])
                count += 1
                if bar is not None:
                    bar[0].update(bar[1], advance=1)
        finally:
            writer.close()
            if bar is not None:
                bar[0].stop()
        if count == 0:
            raise BoxPushError("no frames to write (the episodes are empty)")
    return {"frames": count, "size": size, "padded": padded}


def _bar(total: int | None):
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeRemainingColumn,
    )

    p = Progress(TextColumn("[bold]video"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    task = p.add_task("video", total=total)
    p.start()
    return p, task


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise BoxPushError(f"--size '{text}': expected WIDTHxHEIGHT, e.g. 512x512") from None
    if not (16 <= w <= MAX_IMAGE_SIDE and 16 <= h <= MAX_IMAGE_SIDE):
        raise BoxPushError(f"--size '{text}': width and height must be 16 to {MAX_IMAGE_SIDE} pixels")
    return w, h


def check_grid_size(size: tuple[int, int], tiles: int) -> None:
    """A grid of `tiles` frames of `size` must itself fit MAX_IMAGE_SIDE (checked before drawing)."""
    cols = min(tiles, GRID_COLS)
    rows = math.ceil(tiles / max(cols, 1))
    w, h = cols * (size[0] + 2) + 2, rows * (size[1] + 2) + 2
    if max(w, h) > MAX_IMAGE_SIDE:
        raise BoxPushError(
            f"--grid: {tiles} episodes of {size[0]}x{size[1]} make a {w}x{h} frame, over the "
            f"{MAX_IMAGE_SIDE} px limit; choose fewer --episodes or a smaller --size"
        )

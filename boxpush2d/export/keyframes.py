"""Plain keyframes per body, (t, x, y, theta), for tools without glTF; the glTF export samples the same.

Times start at 0 at the episode's first state [s]; x, y [m] and theta [rad] are the world frame's (theta
counter-clockwise from +x, unwrapped so that it runs on across ±pi). Without `fps` the keyframes are the
recorded states, one per decision; with `fps` they are resampled evenly (linear in x, y and theta),
the last state included.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from boxpush2d.episodes import Episode
from boxpush2d.errors import BoxPushError
from boxpush2d.scenes.io import write_text_atomic

COLUMNS = ("t", "x", "y", "theta")


def check_fps(fps: float | None) -> float | None:
    if fps is not None and not (math.isfinite(fps) and fps > 0):
        raise BoxPushError(f"--fps {fps}: expected a positive number of keyframes per second")
    return fps


def keyframes(ep: Episode, fps: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Times (K,) [s] from 0 and poses (K, B, 3) of every body in `ep.bodies`, theta unwrapped."""
    t = np.asarray(ep.time, dtype=float) - float(ep.time[0])
    pose = np.array(ep.pose, dtype=float)
    pose[:, :, 2] = np.unwrap(pose[:, :, 2], axis=0)
    if check_fps(fps) is None or len(t) < 2:
        return t, pose
    times = np.arange(0.0, t[-1], 1.0 / fps)
    times = np.append(times, t[-1]) if t[-1] - times[-1] > 1e-9 else times
    out = np.empty((len(times), pose.shape[1], 3))
    for b in range(pose.shape[1]):
        for k in range(3):
            out[:, b, k] = np.interp(times, t, pose[:, b, k])
    return times, out


def episode_keyframes(ep: Episode, fps: float | None = None) -> dict[str, dict[str, list[float]]]:
    """{body: {"t": [...], "x": [...], "y": [...], "theta": [...]}}."""
    t, pose = keyframes(ep, fps)
    return {name: {"t": t.tolist(), "x": pose[:, b, 0].tolist(), "y": pose[:, b, 1].tolist(),
                   "theta": pose[:, b, 2].tolist()} for b, name in enumerate(ep.bodies)}  # fmt: skip


def episode_summary(i: int, ep: Episode) -> dict[str, Any]:
    """What an animator wants to know about an episode beside its keyframes (also the glTF extras)."""
    return {
        "episode": i,
        "scene": ep.scene.name,
        "seed": ep.seed,
        "env_id": ep.env_id,
        "success": ep.succeeded,
        "steps": ep.steps,
        "duration": float(ep.time[-1] - ep.time[0]),  # [s]
        "return": float(np.sum(ep.reward)),
        "reward_terms": {name: float(np.sum(ep.term_values[:, k])) for k, name in enumerate(ep.terms)},
    }


def write_json(episodes: dict[int, Episode], path: Path, fps: float | None = None) -> Path:
    """One JSON file: units, columns and, per episode, its summary and keyframes per body."""
    doc = {
        "format": "boxpush2d-keyframes",
        "version": 1,
        "units": {"t": "s", "x": "m", "y": "m", "theta": "rad"},
        "frame": "world: x, y on the floor, theta counter-clockwise from +x (unwrapped)",
        "episodes": [{**episode_summary(i, ep), "bodies": episode_keyframes(ep, fps)} for i, ep in episodes.items()],
    }
    return write_text_atomic(Path(path), json.dumps(doc, indent=1) + "\n")


def write_csv(episodes: dict[int, Episode], out_dir: Path, fps: float | None = None) -> list[Path]:
    """One CSV per episode and body, `episode<i>_<body>.csv` with the columns t, x, y, theta."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise BoxPushError(f"--csv {out_dir}: exists and is not a directory")
    written = []
    for i, ep in episodes.items():
        t, pose = keyframes(ep, fps)
        for b, name in enumerate(ep.bodies):
            buf = io.StringIO()
            w = csv.writer(buf, lineterminator="\n")
            w.writerow(COLUMNS)
            w.writerows(zip(t.tolist(), *(pose[:, b, k].tolist() for k in range(3)), strict=True))
            written.append(write_text_atomic(out_dir / f"episode{i}_{_file_safe(name)}.csv", buf.getvalue()))
    return written


def _file_safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)

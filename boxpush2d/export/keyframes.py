"""Plain keyframes per body, (t, x, y, theta), for tools without glTF; the glTF export samples the same.

Times start at 0 at the episode's first state [s]; x, y [m] and theta [rad] are the world frame's (theta
counter-clockwise from +x, unwrapped so that it runs on across ±pi). Without `fps` the keyframes are the
recorded states, one per decision; with `fps` they are resampled evenly on SE(2) (`episodes.resample`:
x, y linear, theta the shortest way), the last state included.

The agent's keyframes carry what a character rig chooses its clips by (`RIG_COLUMNS`): the phase
(navigate, push, settle, rest), the direction of travel and the speed apart from the facing (theta),
and the contact with a box: which box, which face (+x, +y, -x, -y in the box's frame) and where along it
[m] (see `episodes.labels`). A column is empty (CSV) or null (JSON) where it has no value: no travel
while the agent stands still, no face without contact.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from boxpush2d.episodes import Episode, labels
from boxpush2d.episodes.resample import (
    check_rate,
    held_index,
    interpolate_linear,
    interpolate_poses,
    sample_times,
    unwrap_angles,
)
from boxpush2d.errors import BoxPushError
from boxpush2d.scenes.io import write_text_atomic

COLUMNS = ("t", "x", "y", "theta")
RIG_COLUMNS = ("phase", "travel", "speed", "contact_box", "contact_face", "contact_offset")
RIG_UNITS = {"travel": "rad", "speed": "m/s", "contact_offset": "m"}


def check_fps(fps: float | None) -> float | None:
    return check_rate(fps, what="keyframes per second")


def keyframes(ep: Episode, fps: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Times (K,) [s] from 0 and poses (K, B, 3) of every body in `ep.bodies`, theta unwrapped."""
    t = np.asarray(ep.time, dtype=float) - float(ep.time[0])
    if check_fps(fps) is None or len(t) < 2:
        return t, unwrap_angles(ep.pose)
    times = sample_times(float(t[-1]), 1.0 / fps)
    return times, interpolate_poses(t, ep.pose, times, wrapped=False)


def rig_labels(ep: Episode, times: np.ndarray, pose: np.ndarray) -> dict[str, list]:
    """The agent's RIG_COLUMNS at keyframe times (from 0) with the keyframes' poses: the phase of the
    decision under way, travel and speed from the velocity (linear between states), the contact from
    the poses. Missing values are None."""
    t = np.asarray(ep.time, dtype=float) - float(ep.time[0])
    k = np.minimum(held_index(t, times), max(ep.steps - 1, 0))
    phases = [labels.PHASES[int(ep.phase[i])] for i in k] if ep.steps else ["rest"] * len(times)
    velocity = interpolate_linear(t, ep.velocity[:, ep.body_index(ep.agent)], times)
    speed, direction = labels.travel(velocity)
    box, face, offset = labels.box_contacts(ep.scene, ep.bodies, pose, ep.agent)
    return {
        "phase": phases,
        "travel": [None if math.isnan(d) else d for d in direction.tolist()],
        "speed": speed.tolist(),
        "contact_box": [ep.bodies[b] if b >= 0 else None for b in box.tolist()],
        "contact_face": [labels.FACES[f] if f >= 0 else None for f in face.tolist()],
        "contact_offset": [o if f >= 0 else None for o, f in zip(offset.tolist(), face.tolist(), strict=True)],
    }


def episode_keyframes(ep: Episode, fps: float | None = None) -> dict[str, dict[str, list]]:
    """{body: {"t": [...], "x": [...], "y": [...], "theta": [...]}}; the agent's also has RIG_COLUMNS."""
    t, pose = keyframes(ep, fps)
    out = {name: {"t": t.tolist(), "x": pose[:, b, 0].tolist(), "y": pose[:, b, 1].tolist(),
                  "theta": pose[:, b, 2].tolist()} for b, name in enumerate(ep.bodies)}  # fmt: skip
    if ep.agent in out:
        out[ep.agent].update(rig_labels(ep, t, pose))
    return out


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
        "version": 2,
        "units": {"t": "s", "x": "m", "y": "m", "theta": "rad", **RIG_UNITS},
        "frame": "world: x, y on the floor, theta counter-clockwise from +x (unwrapped)",
        "rig": {
            "agent_columns": list(RIG_COLUMNS),
            "phases": list(labels.PHASES),
            "faces": "outward normal of the touched face in the box's frame: " + ", ".join(labels.FACES),
            "theta": "the agent's facing; travel is the direction it moves in (null while it stands still)",
            "contact_offset": "along the face from its middle, along the box's y axis (±x faces) or x axis (±y)",
        },
        "episodes": [{**episode_summary(i, ep), "bodies": episode_keyframes(ep, fps)} for i, ep in episodes.items()],
    }
    return write_text_atomic(Path(path), json.dumps(doc, indent=1) + "\n")


def write_csv(episodes: dict[int, Episode], out_dir: Path, fps: float | None = None) -> list[Path]:
    """One CSV per episode and body, `episode<i>_<body>.csv` with the columns t, x, y, theta (the agent's
    also RIG_COLUMNS; an empty cell where a value is missing)."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise BoxPushError(f"--csv {out_dir}: exists and is not a directory")
    written = []
    for i, ep in episodes.items():
        t, pose = keyframes(ep, fps)
        rig = rig_labels(ep, t, pose)
        for b, name in enumerate(ep.bodies):
            buf = io.StringIO()
            w = csv.writer(buf, lineterminator="\n")
            extra = [rig[c] for c in RIG_COLUMNS] if name == ep.agent else []
            w.writerow(COLUMNS + (RIG_COLUMNS if extra else ()))
            w.writerows(zip(t.tolist(), *(pose[:, b, k].tolist() for k in range(3)), *extra, strict=True))
            written.append(write_text_atomic(out_dir / f"episode{i}_{_file_safe(name)}.csv", buf.getvalue()))
    return written


def _file_safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)

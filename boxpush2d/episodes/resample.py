"""Time resampling of recorded poses on SE(2): the one implementation that videos and keyframe exports use.

Between two recorded states a body's position moves linearly and its angle turns the shortest way round
the circle (never the long way across ±pi). Per-decision labels (phase, rays, HUD) are held from the
last recorded state at or before a sample time.
"""

from __future__ import annotations

import math

import numpy as np

from boxpush2d.errors import BoxPushError


def check_rate(value: float | None, option: str = "--fps", what: str = "frames per second") -> float | None:
    """None, or a positive finite number; anything else is the user's mistake."""
    if value is not None and not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise BoxPushError(f"{option} {value}: expected a positive number of {what}")
    return value


def sample_times(duration: float, step: float) -> np.ndarray:
    """0, step, 2 step, ... up to `duration` [s], and `duration` itself when it is off that grid, so the
    last recorded state is always shown. floor(duration / step) + 1 samples, + 1 when off the grid."""
    if duration <= 0:
        return np.zeros(1)
    k = math.floor(duration / step + 1e-9)
    times = np.arange(k + 1) * step
    if duration - times[-1] > 1e-9 * max(1.0, duration):
        times = np.append(times, duration)
    return times


def unwrap_angles(pose: np.ndarray) -> np.ndarray:
    """A copy of poses (..., 3) along axis 0 with the angles unwrapped: each step the shortest way round."""
    out = np.array(pose, dtype=float)
    out[..., 2] = np.unwrap(out[..., 2], axis=0)
    return out


def wrap(angle):
    """Angles into [-pi, pi)."""
    return (np.asarray(angle, dtype=float) + np.pi) % (2 * np.pi) - np.pi


def interpolate_poses(time: np.ndarray, pose: np.ndarray, at: np.ndarray, wrapped: bool = True) -> np.ndarray:
    """Poses (len(at), B, 3) at times `at` from recorded `time` (T+1,) and `pose` (T+1, B, 3): x, y linear,
    the angle linear after unwrapping (the shortest way), wrapped into [-pi, pi) unless `wrapped` is False
    (then it runs on continuously, as keyframe tools want). Times outside the record are clamped."""
    time = np.asarray(time, dtype=float)
    at = np.asarray(at, dtype=float)
    src = unwrap_angles(pose)
    out = np.empty((len(at), *src.shape[1:]))
    flat_src = src.reshape(len(time), -1)
    flat_out = out.reshape(len(at), -1)
    for j in range(flat_src.shape[1]):
        flat_out[:, j] = np.interp(at, time, flat_src[:, j])
    if wrapped:
        out[..., 2] = wrap(out[..., 2])
    return out


def interpolate_linear(time: np.ndarray, values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Values (T+1, ...) linear in time, e.g. velocities, at times `at`."""
    values = np.asarray(values, dtype=float)
    flat = values.reshape(len(time), -1)
    out = np.stack([np.interp(at, time, flat[:, j]) for j in range(flat.shape[1])], axis=1)
    return out.reshape(len(at), *values.shape[1:])


def held_index(time: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Per sample time, the index of the last recorded state at or before it (0 before the first)."""
    idx = np.searchsorted(np.asarray(time, dtype=float), np.asarray(at, dtype=float) + 1e-9, side="right") - 1
    return np.clip(idx, 0, len(time) - 1)

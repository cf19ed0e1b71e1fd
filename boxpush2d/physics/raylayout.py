"""The layout of one body's rays: what the ray kernel casts and what renderers and recordings draw.

A `RayLayout` is plain, frozen data: per ray its angle [rad] from the owner's heading and its offset
[m] from the owner's centre to the owner's edge, where the ray starts; the length [m] and cast radius
[m]; the detectable tags (the one-hot order of the encoding); the stack; and the pymunk filter that
keeps the rays off their owner and off sensor shapes whose tag is not detectable. `RaySensor` builds
one per body (`sensor.layout`), `RayBatch.load` casts it, and `ray_segments(pose, fractions)` gives
the rays' world-frame starts and ends for the frame renderer, the viewer and recorded episodes (a
recorded layout, read back from a trajectory header, has no filter: it is drawn, not cast).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pymunk

from boxpush2d.physics import categories as cat


def tag_columns(tags: Sequence[str], names: Sequence[str]) -> np.ndarray:
    """The one-hot column of each tag in `names` for a layout detecting `tags`; -1 where not detected."""
    return np.array([tags.index(t) if t in tags else -1 for t in names], dtype=np.int64)


def ray_mask(tags: Sequence[str]) -> int:
    """The category mask of rays detecting `tags`: solid shapes always, sensor shapes only when asked."""
    mask = cat.SOLID
    for tag, bit in cat.SENSOR_CATEGORIES.items():
        if tag in tags:
            mask |= bit
    return mask


def _frozen(values) -> np.ndarray:
    a = np.array(values, dtype=np.float64).reshape(-1)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class RayLayout:
    owner: str  # the body the rays start from
    angles: np.ndarray  # (R,) [rad] from the owner's heading
    offsets: np.ndarray  # (R,) [m] from the owner's centre to where each ray starts
    length: float  # [m] from the start
    tags: tuple[str, ...]  # detectable tags, in one-hot order
    cast_radius: float = 0.0  # [m] 0: thin rays; > 0: circle casts
    stack: int = 1  # frames in the observation
    filter: pymunk.ShapeFilter | None = None  # None: a recorded layout, drawn but not cast

    def __post_init__(self) -> None:
        object.__setattr__(self, "angles", _frozen(self.angles))
        object.__setattr__(self, "offsets", _frozen(self.offsets))
        object.__setattr__(self, "tags", tuple(self.tags))
        if len(self.angles) != len(self.offsets):
            raise ValueError(f"{len(self.angles)} ray angles but {len(self.offsets)} ray offsets")

    @property
    def count(self) -> int:
        return len(self.angles)

    @property
    def ray_width(self) -> int:
        """Floats per ray: one per tag, the miss flag and the hit fraction."""
        return len(self.tags) + 2

    def tag_columns(self, names: Sequence[str]) -> np.ndarray:
        """The one-hot column of each tag in `names` (-1: not detected)."""
        return tag_columns(self.tags, names)

    def ray_segments(self, pose: Sequence[float], fractions: Sequence[float] | None = None):
        """World-frame starts (R, 2) and ends (R, 2) of the rays of an owner at pose (x, y, heading),
        each `fractions` [0, 1] of the length long (default: the whole length)."""
        x, y, heading = pose
        ang = heading + self.angles
        d = np.c_[np.cos(ang), np.sin(ang)]
        start = np.array([x, y]) + self.offsets[:, None] * d
        reach = self.length * (np.ones(self.count) if fractions is None else np.asarray(fractions, dtype=float))
        return start, start + reach[:, None] * d

    def to_dict(self) -> dict[str, Any]:
        """Plain data for recordings and exported policies (the filter stays out: it is the world's)."""
        return {
            "owner": self.owner,
            "angles": [float(a) for a in self.angles],
            "offsets": [float(o) for o in self.offsets],
            "length": float(self.length),
            "cast_radius": float(self.cast_radius),
            "tags": list(self.tags),
            "ray_width": self.ray_width,
            "stack": self.stack,
        }

"""Ray sensors in the manner of ML-Agents' RayPerceptionSensor.

Per ray the encoding is: a one-hot over the detectable tags (the tag of the first shape hit, when
it is detectable), a miss flag (1 when the ray hit nothing), and the hit fraction (1.0 on a miss).
Rays start at the owner's edge, never hit the owner, and pass through sensor shapes (targets,
goal markers) unless their tag is detectable. Observation stacks concatenate oldest to newest.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Annotated

import numpy as np
import pymunk
from pydantic import Field, model_validator

from boxpush2d.config import Closed
from boxpush2d.physics.raylayout import RayLayout, ray_mask
from boxpush2d.physics.world import World


class RaySensorConfig(Closed):
    """One layout: `n_rays` evenly over 360 degrees; a fan of 2·rays_per_direction + 1 as in
    ML-Agents; or `fan_rays` spread evenly from -max_ray_degrees to +max_ray_degrees."""

    n_rays: Annotated[int, Field(ge=1, le=360)] | None = None
    rays_per_direction: Annotated[int, Field(ge=0, le=180)] | None = None
    fan_rays: Annotated[int, Field(ge=2, le=360)] | None = None
    max_ray_degrees: Annotated[float, Field(gt=0, le=180)] = 90.0  # half-angle of the fan
    ray_length: Annotated[float, Field(gt=0)] = 10.0  # [m] from the owner's edge
    cast_radius: Annotated[float, Field(ge=0)] = 0.0  # [m] 0: thin rays; >0: circle casts
    detectable_tags: tuple[str, ...] = ("obstacle", "wall", "box")
    stack: Annotated[int, Field(ge=1, le=16)] = 1

    @model_validator(mode="after")
    def _one_layout(self) -> RaySensorConfig:
        layouts = (self.n_rays, self.rays_per_direction, self.fan_rays)
        if sum(v is not None for v in layouts) != 1:
            raise ValueError(
                "give exactly one of 'n_rays' (around 360°), 'rays_per_direction' (an ML-Agents fan) "
                "or 'fan_rays' (evenly over ±max_ray_degrees)"
            )
        if len(set(self.detectable_tags)) != len(self.detectable_tags):
            raise ValueError(f"detectable_tags has duplicates: {list(self.detectable_tags)}")
        return self

    @property
    def count(self) -> int:
        if self.n_rays is not None:
            return self.n_rays
        if self.fan_rays is not None:
            return self.fan_rays
        return 2 * self.rays_per_direction + 1

    @property
    def ray_width(self) -> int:
        """Floats per ray: one per tag, the miss flag and the hit fraction."""
        return len(self.detectable_tags) + 2

    @property
    def size(self) -> int:
        return self.count * self.ray_width * self.stack

    def angles(self) -> np.ndarray:
        """Ray angles [rad] relative to the owner's heading.

        A fan follows ML-Agents' order: centre, then alternately right and left, outwards.
        """
        if self.n_rays is not None:
            return np.arange(self.n_rays) * (2 * math.pi / self.n_rays)
        if self.fan_rays is not None:
            half = math.radians(self.max_ray_degrees)
            return np.linspace(-half, half, self.fan_rays)
        n = self.rays_per_direction
        if n == 0:
            return np.zeros(1)
        delta = math.radians(self.max_ray_degrees) / n
        out = [0.0]
        for i in range(1, n + 1):
            out += [-i * delta, i * delta]
        return np.array(out)


def body_layout(config: RaySensorConfig, world: World, owner: str) -> RayLayout:
    """The layout of `config`'s rays on body `owner` of `world`: edge offsets and the ray filter."""
    angles = config.angles()
    spec = world.spec
    if owner in [a.name for a in spec.agents]:
        offsets = np.full(len(angles), spec.agent(owner).radius)
    else:  # a box: from its centre to its edge along each ray
        hx, hy = (0.5 * s for s in spec.box(owner).size)
        c, s = np.abs(np.cos(angles)), np.abs(np.sin(angles))
        with np.errstate(divide="ignore"):
            offsets = np.minimum(np.where(c > 1e-12, hx / c, np.inf), np.where(s > 1e-12, hy / s, np.inf))
    # One filter, built once: the owner's group keeps rays off the owner's own shape.
    ray_filter = pymunk.ShapeFilter(group=world.group_of(owner), mask=ray_mask(config.detectable_tags))
    return RayLayout(owner=owner, angles=angles, offsets=offsets, length=config.ray_length,
                     tags=config.detectable_tags, cast_radius=config.cast_radius, stack=config.stack,
                     filter=ray_filter)  # fmt: skip


class RaySensor:
    """A config's rays on one body of a world: `layout` (what the ray kernel casts and renderers
    draw), the last cast's hit fractions and tags, and `observe()`, the stacked encoding.

    `cast()` casts with pymunk's own segment queries, one ray at a time: the reference the compiled
    kernel (boxpush2d.physics.raycast) is tested against, used only by the per-env reference task
    (tests.envs.oracle). Envs cast through the kernel and write `last_fractions` / `last_tags`."""

    def __init__(self, config: RaySensorConfig, world: World, owner: str):
        self.config = config
        self.world = world
        self.owner = owner
        self.layout = body_layout(config, world, owner)
        self._tag_index = {t: i for i, t in enumerate(config.detectable_tags)}
        self._history: deque[np.ndarray] = deque(maxlen=config.stack)
        self.last_fractions = np.ones(self.layout.count)
        self.last_tags: list[str | None] = [None] * self.layout.count

    def cast(self) -> np.ndarray:
        """One frame of encodings, shape (n_rays, n_tags + 2)."""
        x, y, heading = self.world.pose(self.owner)
        cfg = self.config
        out = np.zeros((self.layout.count, cfg.ray_width))
        query = self.world.space.segment_query_first
        info = self.world.shape_info
        ray_filter = self.layout.filter
        for i, (a, off) in enumerate(zip(self.layout.angles, self.layout.offsets, strict=True)):
            dx, dy = math.cos(heading + a), math.sin(heading + a)
            start = (x + off * dx, y + off * dy)
            end = (start[0] + cfg.ray_length * dx, start[1] + cfg.ray_length * dy)
            hit = query(start, end, cfg.cast_radius, ray_filter)
            if hit is None:
                out[i, -2] = 1.0
                out[i, -1] = 1.0
                self.last_fractions[i] = 1.0
                self.last_tags[i] = None
                continue
            tag = info(hit.shape)[2]
            j = self._tag_index.get(tag)
            if j is not None:
                out[i, j] = 1.0
            out[i, -1] = hit.alpha
            self.last_fractions[i] = hit.alpha
            self.last_tags[i] = tag
        return out

    def segments(self) -> list[tuple[tuple[float, float], tuple[float, float], str | None]]:
        """(start, end, tag) of each ray as last cast, for drawing."""
        start, end = self.layout.ray_segments(self.world.pose(self.owner), self.last_fractions)
        return [(tuple(s), tuple(e), tag) for s, e, tag in zip(start, end, self.last_tags, strict=True)]

    def reset(self) -> None:
        self._history.clear()

    def observe(self) -> np.ndarray:
        """The flat stacked observation; before a full history the first frame is repeated."""
        frame = self.cast().ravel()
        if not self._history:
            for _ in range(self.config.stack - 1):
                self._history.append(frame)
        self._history.append(frame)
        return np.concatenate(self._history)

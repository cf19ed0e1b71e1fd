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
from boxpush2d.physics import categories as cat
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


class RaySensor:
    """Casts a config's rays from one body of a world; `observe()` returns the stacked encoding."""

    def __init__(self, config: RaySensorConfig, world: World, owner: str):
        self.config = config
        self.world = world
        self.owner = owner
        self.angles = config.angles()
        self._offsets = self._edge_offsets()
        mask = cat.SOLID
        for tag, bit in cat.SENSOR_CATEGORIES.items():
            if tag in config.detectable_tags:
                mask |= bit
        # One filter, built once: the owner's group keeps rays off the owner's own shape.
        self._filter = pymunk.ShapeFilter(group=world.group_of(owner), mask=mask)
        self._tag_index = {t: i for i, t in enumerate(config.detectable_tags)}
        self._history: deque[np.ndarray] = deque(maxlen=config.stack)
        self.last_fractions = np.ones(len(self.angles))
        self.last_tags: list[str | None] = [None] * len(self.angles)

    def _edge_offsets(self) -> np.ndarray:
        """Distance from the owner's centre to its edge along each ray."""
        spec = self.world.spec
        names = [a.name for a in spec.agents]
        if self.owner in names:
            return np.full(len(self.angles), spec.agent(self.owner).radius)
        hx, hy = (0.5 * s for s in spec.box(self.owner).size)
        c, s = np.abs(np.cos(self.angles)), np.abs(np.sin(self.angles))
        with np.errstate(divide="ignore"):
            return np.minimum(np.where(c > 1e-12, hx / c, np.inf), np.where(s > 1e-12, hy / s, np.inf))

    def layout(self) -> dict:
        """The ray layout as plain data, for recordings and exported policies: the owner, per ray its
        angle [rad] from the heading and the offset [m] from the owner's centre where it starts, the
        length [m], the cast radius [m], the detectable tags (one-hot order), floats per ray and stack."""
        cfg = self.config
        return {
            "owner": self.owner,
            "angles": [float(a) for a in self.angles],
            "offsets": [float(o) for o in self._offsets],
            "length": float(cfg.ray_length),
            "cast_radius": float(cfg.cast_radius),
            "tags": list(cfg.detectable_tags),
            "ray_width": cfg.ray_width,
            "stack": cfg.stack,
        }

    def cast(self) -> np.ndarray:
        """One frame of encodings, shape (n_rays, n_tags + 2)."""
        x, y, heading = self.world.pose(self.owner)
        cfg = self.config
        out = np.zeros((len(self.angles), cfg.ray_width))
        query = self.world.space.segment_query_first
        info = self.world.shape_info
        for i, (a, off) in enumerate(zip(self.angles, self._offsets, strict=True)):
            dx, dy = math.cos(heading + a), math.sin(heading + a)
            start = (x + off * dx, y + off * dy)
            end = (start[0] + cfg.ray_length * dx, start[1] + cfg.ray_length * dy)
            hit = query(start, end, cfg.cast_radius, self._filter)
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
        x, y, heading = self.world.pose(self.owner)
        out = []
        for a, off, f, tag in zip(self.angles, self._offsets, self.last_fractions, self.last_tags, strict=True):
            dx, dy = math.cos(heading + a), math.sin(heading + a)
            start = (x + off * dx, y + off * dy)
            reach = f * self.config.ray_length
            out.append((start, (start[0] + reach * dx, start[1] + reach * dy), tag))
        return out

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

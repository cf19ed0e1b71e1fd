"""Placement primitives for scene generators (in the manner of MiniGrid's `place_obj`)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from boxpush2d.scenes.geometry import (
    box_polygon,
    circle_polygon_overlap,
    obstacle_polygon,
    polygons_overlap,
    rect_polygon,
    target_polygon,
)
from boxpush2d.scenes.spec import Agent, Arena, Box, Floor, Goal, Obstacle, SceneSpec, Target, Zone, make_goal


class SceneBuilder:
    """Collects objects, answers 'is this spot free?', and produces a validated-by-schema spec."""

    def __init__(self, name: str, width: float, height: float, friction: float = 0.5):
        self.name = name
        self.arena = Arena(width=width, height=height)
        self.friction = friction
        self.zones: list[Zone] = []
        self.agents: list[Agent] = []
        self.boxes: list[Box] = []
        self.obstacles: list[Obstacle] = []
        self.goal: Goal | None = None
        self._target: Target | None = None

    # --- adding objects ---------------------------------------------------------------------
    def zone(self, name: str, polygon, friction: float) -> None:
        self.zones.append(Zone(name=name, polygon=[tuple(map(float, p)) for p in polygon], friction=friction))

    def wall(
        self,
        x0: float,
        y0: float,
        x1: float,
        y1: float,
        name: str | None = None,
        tag: str = "obstacle",
    ) -> None:
        """An axis-aligned static block spanning [x0, x1] x [y0, y1]."""
        self.obstacle(
            name or f"wall_{len(self.obstacles)}",
            ((x0 + x1) / 2, (y0 + y1) / 2),
            (abs(x1 - x0), abs(y1 - y0)),
            tag=tag,
        )

    def obstacle(self, name: str, position, size, angle: float = 0.0, tag: str = "obstacle") -> None:
        self.obstacles.append(Obstacle(name=name, position=_v(position), size=_v(size), angle=float(angle), tag=tag))

    def agent(self, position, angle: float = 0.0, **props: Any) -> None:
        self.agents.append(Agent(position=_v(position), angle=float(angle), **props))

    def box(self, position, size, angle: float = 0.0, **props: Any) -> None:
        self.boxes.append(Box(position=_v(position), size=_v(size), angle=float(angle), **props))

    def set_goal(self, **fields: Any) -> None:
        self.goal = make_goal(fields)
        self._target = self.goal.target_square()

    # --- free space -------------------------------------------------------------------------
    def _footprints(self) -> list[np.ndarray]:
        polys = [obstacle_polygon(o) for o in self.obstacles] + [box_polygon(b) for b in self.boxes]
        if self._target is not None:
            polys.append(target_polygon(self._target))
        return polys

    def _near(self, lo, hi, gap: float) -> list[np.ndarray]:
        """The footprints whose bounding boxes come within `gap` of the box [lo, hi]: only these can
        overlap, so the exact tests (slow in numpy) skip the rest. Cached until an object is added."""
        key = (len(self.obstacles), len(self.boxes), self._target)
        if getattr(self, "_cache_key", None) != key:
            polys = self._footprints()
            self._cache = (polys, np.array([p.min(axis=0) for p in polys]).reshape(-1, 2),
                           np.array([p.max(axis=0) for p in polys]).reshape(-1, 2))  # fmt: skip
            self._cache_key = key
        polys, plo, phi = self._cache
        near = np.all((plo <= np.asarray(hi) + gap) & (phi >= np.asarray(lo) - gap), axis=1)
        return [polys[i] for i in np.flatnonzero(near)]

    def circle_free(self, center, radius: float, gap: float = 0.0) -> bool:
        if any(math.dist(center, a.position) < radius + a.radius + gap for a in self.agents):
            return False
        c = np.asarray(center, dtype=float)
        near = self._near(c - radius, c + radius, gap)
        return not any(circle_polygon_overlap(center, radius, p, gap) for p in near)

    def rect_free(self, center, size, angle: float = 0.0, gap: float = 0.0) -> bool:
        poly = rect_polygon(center, size, angle)
        if any(circle_polygon_overlap(a.position, a.radius, poly, gap) for a in self.agents):
            return False
        return not any(polygons_overlap(poly, p, gap) for p in self._near(poly.min(axis=0), poly.max(axis=0), gap))

    def sample_point(
        self,
        rng: np.random.Generator,
        region,
        margin: float = 0.0,
        free_radius: float | None = None,
        gap: float = 0.0,
        tries: int = 200,
    ) -> tuple[float, float] | None:
        """A uniform point in region (x0, y0, x1, y1) shrunk by margin, optionally free of objects."""
        x0, y0, x1, y1 = region
        lo = np.array([x0 + margin, y0 + margin])
        hi = np.array([x1 - margin, y1 - margin])
        if np.any(hi < lo):
            return None
        for _ in range(tries):
            p = tuple(float(v) for v in rng.uniform(lo, hi))
            if free_radius is None or self.circle_free(p, free_radius, gap):
                return p
        return None

    def spawn_point(
        self,
        rng: np.random.Generator,
        box_at,
        goal_at,
        radius: float,
        spawn_radius: tuple[float, float],
        arc: float,
        tries: int = 200,
    ) -> tuple[float, float] | None:
        """A free place (to the millimetre) for an agent of `radius` at spawn_radius [m] from the box,
        within `arc` [rad] of the side of the box away from its goal; None when none is found."""
        lo, hi = spawn_radius
        back = math.atan2(box_at[1] - goal_at[1], box_at[0] - goal_at[0])
        w, h = self.arena.width, self.arena.height
        for _ in range(tries):
            r, a = float(rng.uniform(lo, hi)), back + float(rng.uniform(-arc, arc))
            pos = (round(box_at[0] + r * math.cos(a), 3), round(box_at[1] + r * math.sin(a), 3))
            if radius <= pos[0] <= w - radius and radius <= pos[1] <= h - radius and self.circle_free(pos, radius, 0.1):
                return pos
        return None

    @classmethod
    def around(cls, spec: SceneSpec, keep_boxes=()) -> SceneBuilder:
        """A builder holding `spec`'s arena, floor and obstacles and the boxes named in `keep_boxes`
        (to place the others, and the agents, again)."""
        b = cls(spec.name, spec.arena.width, spec.arena.height, friction=spec.floor.friction)
        b.arena = spec.arena
        b.zones = list(spec.floor.zones)
        b.obstacles = list(spec.obstacles)
        b.boxes = [x for x in spec.boxes if x.name in keep_boxes]
        return b

    def build(self, meta: dict[str, Any] | None = None) -> SceneSpec:
        return SceneSpec(
            name=self.name,
            arena=self.arena,
            floor=Floor(friction=self.friction, zones=tuple(self.zones)),
            agents=tuple(self.agents),
            boxes=tuple(self.boxes),
            obstacles=tuple(self.obstacles),
            goal=self.goal,
            meta=meta or {},
        )


def _v(p) -> tuple[float, float]:
    return (float(p[0]), float(p[1]))

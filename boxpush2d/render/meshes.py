"""2D footprints to 3D meshes, shared by the browser viewer and the glTF export.

The world's plane is x, y [m] with z up; every object stands on the floor (z = 0) and is extruded to
the height below. The heights are for looks only: the simulation is planar.
"""

from __future__ import annotations

import math

import numpy as np

from boxpush2d.scenes.geometry import ccw, rect_polygon
from boxpush2d.scenes.spec import SceneSpec

WALL_HEIGHT = 0.6  # [m]
OBSTACLE_HEIGHT = 1.0  # [m]
BOX_HEIGHT = 0.7  # [m]
AGENT_HEIGHT = 0.6  # [m]
TARGET_HEIGHT = 0.05  # [m] a flat tile: the agent drives over it


def triangulate(poly) -> tuple[np.ndarray, np.ndarray]:
    """Ear clipping of a simple polygon (concave allowed): ccw (n, 2) points and (n-2, 3) faces."""
    p = ccw(poly)
    idx, tris = list(range(len(p))), []
    while len(idx) > 3:
        for k in range(len(idx)):
            a, b, c = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            if _cross(p[a], p[b], p[c]) <= 1e-12:
                continue  # reflex or flat corner: not an ear
            if any(_in_triangle(p[i], p[a], p[b], p[c]) for i in idx if i not in (a, b, c)):
                continue
            tris.append((a, b, c))
            idx.pop(k)
            break
        else:
            break  # degenerate polygon: keep the triangles found so far
    if len(idx) == 3:
        tris.append(tuple(idx))
    return p, np.array(tris, dtype=np.uint32).reshape(-1, 3)


def _cross(o, a, b) -> float:
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def _in_triangle(q, a, b, c) -> bool:
    return min(_cross(a, b, q), _cross(b, c, q), _cross(c, a, q)) >= 0.0


def prism(poly, z0: float, z1: float) -> tuple[np.ndarray, np.ndarray]:
    """A polygon extruded from z0 to z1: vertices and outward-facing triangles."""
    p, cap = triangulate(poly)
    n = len(p)
    verts = np.vstack([np.c_[p, np.full(n, z0)], np.c_[p, np.full(n, z1)]]).astype(np.float32)
    i = np.arange(n)
    j = (i + 1) % n
    sides = np.vstack([np.c_[i, j, j + n], np.c_[i, j + n, i + n]])
    faces = np.vstack([cap[:, ::-1], cap + n, sides]).astype(np.uint32)
    return verts, faces


def flat(poly, z: float) -> tuple[np.ndarray, np.ndarray]:
    p, faces = triangulate(poly)
    return np.c_[p, np.full(len(p), z)].astype(np.float32), faces


def circle(center, radius: float, n: int = 48) -> np.ndarray:
    t = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    return np.c_[center[0] + radius * np.cos(t), center[1] + radius * np.sin(t)]


def arena_walls(spec: SceneSpec) -> list[tuple[str, np.ndarray]]:
    """The four walls around the arena (outside [0, width] x [0, height]) as named footprints."""
    w, h, t = spec.arena.width, spec.arena.height, spec.arena.wall_thickness
    walls = [("wall_south", (w / 2, -t / 2), (w + 2 * t, t)), ("wall_north", (w / 2, h + t / 2), (w + 2 * t, t)),
             ("wall_west", (-t / 2, h / 2), (t, h)), ("wall_east", (w + t / 2, h / 2), (t, h))]  # fmt: skip
    return [(name, rect_polygon(c, size)) for name, c, size in walls]


def agent_marker(radius: float) -> np.ndarray:
    """The footprint of an agent's facing marker in its own frame: a bar from near the centre to the rim, along +x."""
    return rect_polygon((0.55 * radius, 0), (0.8 * radius, 0.25 * radius))

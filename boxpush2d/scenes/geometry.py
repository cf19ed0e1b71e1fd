"""Plane geometry on numpy arrays: footprints of scene objects and overlap tests.

Polygons are (n, 2) float arrays, counter-clockwise. Obstacle and box footprints are convex, so
overlap uses the separating-axis theorem; floor zones may be concave (point tests only).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # the goal kinds in the schema use this module's geometry
    from boxpush2d.scenes.spec import Box, Obstacle, SceneSpec, Target


def following(a: np.ndarray, axis: int = 0) -> np.ndarray:
    """Each vertex's successor along axis 0 or 1 (the last's is the first): np.roll(a, -1, axis),
    without its general-purpose overhead (these run at every scene validation)."""
    a = np.asarray(a)
    if axis == 0:
        return np.concatenate([a[1:], a[:1]], axis=0)
    return np.concatenate([a[:, 1:], a[:, :1]], axis=1)


def preceding(a: np.ndarray) -> np.ndarray:
    """Each vertex's predecessor along axis 0 (the first's is the last): np.roll(a, 1, axis=0)."""
    a = np.asarray(a)
    return np.concatenate([a[-1:], a[:-1]], axis=0)


def rect_polygon(center, size, angle: float = 0.0) -> np.ndarray:
    hx, hy = 0.5 * size[0], 0.5 * size[1]
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    c, s = math.cos(angle), math.sin(angle)
    return local @ np.array([[c, s], [-s, c]]) + np.asarray(center, dtype=float)


def signed_area(poly) -> float:
    p = np.asarray(poly, dtype=float)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, following(y)) - np.dot(y, following(x)))


def ccw(poly) -> np.ndarray:
    p = np.asarray(poly, dtype=float)
    return p if signed_area(p) >= 0 else p[::-1].copy()


def is_convex(poly) -> bool:
    p = ccw(poly)
    edges = following(p) - p
    nxt = following(edges)
    cross = edges[:, 0] * nxt[:, 1] - edges[:, 1] * nxt[:, 0]
    # Turning always left is not enough: a pentagram does, but winds twice (turns 4*pi in all).
    turning = np.arctan2(cross, np.einsum("ij,ij->i", edges, nxt)).sum()
    simple = abs(turning - 2 * np.pi) < 1e-6
    return bool(np.all(cross >= -1e-12)) and simple and abs(signed_area(p)) > 1e-12


def centroid(poly) -> np.ndarray:
    p = ccw(poly)
    x, y = p[:, 0], p[:, 1]
    xn, yn = following(x), following(y)
    cross = x * yn - xn * y
    a = cross.sum() / 2.0
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6.0 * a)


def obstacle_polygon(ob: Obstacle) -> np.ndarray:
    if ob.polygon is not None:
        return ccw(ob.polygon)
    return rect_polygon(ob.position, ob.size, ob.angle)


def box_polygon(box: Box, pose=None) -> np.ndarray:
    x, y, a = pose if pose is not None else (*box.position, box.angle)
    return rect_polygon((x, y), box.size, a)


def target_polygon(target: Target) -> np.ndarray:
    return rect_polygon(target.position, target.size, 0.0)


def _project(poly: np.ndarray, axis: np.ndarray) -> tuple[float, float]:
    d = poly @ axis
    return float(d.min()), float(d.max())


_SLACK = 1e-9  # [m] beyond rounding: a bounding-box test never decides a case the exact test would not


def _boxes_apart(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether the bounding boxes of `a` and `b` are apart on x or y (by more than _SLACK)."""
    return bool(np.any(a.min(axis=0) > b.max(axis=0) + _SLACK) or np.any(b.min(axis=0) > a.max(axis=0) + _SLACK))


def polygons_overlap(a: np.ndarray, b: np.ndarray, margin: float = 0.0) -> bool:
    """True when convex polygons `a` and `b` come closer than `margin` (SAT, edge normals)."""
    # Apart bounding boxes: apart polygons, which SAT separates too. Only without a margin: SAT's
    # projected gap along edge normals can be smaller than the boxes' gap.
    if margin == 0.0 and _boxes_apart(a, b):
        return False
    for poly in (a, b):
        edges = following(poly) - poly
        normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        for n in normals:
            amin, amax = _project(a, n)
            bmin, bmax = _project(b, n)
            if amax + margin <= bmin or bmax + margin <= amin:
                return False
    return True


def point_polygon_distance(point, poly: np.ndarray) -> float:
    """Distance from a point to a polygon's boundary, negative inside (any simple polygon)."""
    p = np.asarray(point, dtype=float)
    a = poly
    b = following(poly)
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    closest = a + t[:, None] * ab
    d = float(np.min(np.linalg.norm(closest - p, axis=1)))
    return -d if points_in_polygon(p[None, :], poly)[0] else d


def circle_polygon_overlap(center, radius: float, poly: np.ndarray, margin: float = 0.0) -> bool:
    reach = radius + margin + _SLACK  # a centre this far outside the polygon's bounding box is farther from it
    c = np.asarray(center, dtype=float)
    if np.any(c < poly.min(axis=0) - reach) or np.any(c > poly.max(axis=0) + reach):
        return False
    return point_polygon_distance(center, poly) < radius + margin


def points_in_polygon(points: np.ndarray, poly) -> np.ndarray:
    """Even-odd test for many points against one simple polygon (concave allowed)."""
    pts = np.asarray(points, dtype=float)
    poly = np.asarray(poly, dtype=float)
    x, y = pts[:, 0:1], pts[:, 1:2]
    x1, y1 = poly[:, 0], poly[:, 1]
    x2, y2 = following(x1), following(y1)
    straddles = (y1 > y) != (y2 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
    return np.count_nonzero(straddles & (x < x_cross), axis=1) % 2 == 1


def point_in_polygon(x: float, y: float, poly) -> bool:
    """Even-odd test of one point (the scalar twin of `points_in_polygon`, kept for its exact floats)."""
    inside = False
    n = len(poly)
    for i in range(n):
        x1, y1 = poly[i]
        x2, y2 = poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def inside_arena(poly: np.ndarray, spec: SceneSpec, margin: float = 0.0) -> bool:
    w, h = spec.arena.width, spec.arena.height
    return bool(
        np.all(poly[:, 0] >= margin - 1e-9)
        and np.all(poly[:, 0] <= w - margin + 1e-9)
        and np.all(poly[:, 1] >= margin - 1e-9)
        and np.all(poly[:, 1] <= h - margin + 1e-9)
    )


def wrap_angle(a: float) -> float:
    """Angle in (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))

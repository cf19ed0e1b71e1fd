"""The overlap tests' bounding-box shortcut decides nothing the exact test would decide otherwise."""

import numpy as np
import pytest

from boxpush2d.scenes.geometry import circle_polygon_overlap, point_polygon_distance, polygons_overlap, rect_polygon


def _sat(a, b, margin):
    """polygons_overlap without its shortcut: SAT over both polygons' edge normals."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        for n in normals / np.linalg.norm(normals, axis=1, keepdims=True):
            da, db = a @ n, b @ n
            if da.max() + margin <= db.min() or db.max() + margin <= da.min():
                return False
    return True


@pytest.mark.parametrize("margin", [0.0, 0.3])
def test_the_shortcut_agrees_with_the_exact_tests(margin):
    rng = np.random.default_rng(0)
    hits = {True: 0, False: 0}
    for _ in range(3000):
        a = rect_polygon(rng.uniform(0, 4, 2), rng.uniform(0.2, 2, 2), rng.uniform(-np.pi, np.pi))
        b = rect_polygon(rng.uniform(0, 4, 2), rng.uniform(0.2, 2, 2), rng.choice([0.0, rng.uniform(-np.pi, np.pi)]))
        overlap = polygons_overlap(a, b, margin)
        assert overlap == _sat(a, b, margin)
        hits[overlap] += 1
        c, r = rng.uniform(-1, 5, 2), rng.uniform(0.1, 1)
        assert circle_polygon_overlap(c, r, a, margin) == (point_polygon_distance(c, a) < r + margin)
    assert min(hits.values()) > 300  # both outcomes well represented
    # touching boxes (a shared edge) overlap without a margin, as SAT says: the shortcut leaves them alone
    a, b = rect_polygon((0, 0), (1, 1)), rect_polygon((1, 0), (1, 1))
    assert polygons_overlap(a, b) == _sat(a, b, 0.0)

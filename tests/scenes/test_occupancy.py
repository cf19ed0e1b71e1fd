"""The occupancy grid's distance transform: the fast one gives scipy's distances bit for bit."""

import numpy as np
import pytest
from scipy import ndimage

from boxpush2d.scenes.occupancy import exact_edt


def _grid(rng, shape, n_blocks):
    free = np.ones(shape, dtype=bool)
    for _ in range(n_blocks):
        i, j = rng.integers(0, shape[0]), rng.integers(0, shape[1])
        h, w = rng.integers(1, 60, 2)
        free[i : i + h, j : j + w] = False
    yy, xx = np.mgrid[: shape[0], : shape[1]]
    free &= np.abs(xx - 2 * yy - int(rng.integers(0, shape[1]))) > 2  # a slanted wall: irrational distances
    return np.pad(free, 1, constant_values=False)


@pytest.mark.parametrize("shape, n_blocks", [((7, 9), 0), ((120, 80), 4), ((400, 600), 15), ((1015, 1200), 1)])
def test_exact_edt_is_scipys_bit_for_bit(shape, n_blocks):
    rng = np.random.default_rng(shape[0])
    free = _grid(rng, shape, n_blocks)
    np.testing.assert_array_equal(exact_edt(free), ndimage.distance_transform_edt(free))


def test_grids_too_large_for_float32_go_to_scipy():
    free = np.pad(np.ones((1100, 1100), dtype=bool), 1, constant_values=False)
    free[3, 3] = False  # distances up to about 550 cells, past where float32 keeps d * d exact
    np.testing.assert_array_equal(exact_edt(free), ndimage.distance_transform_edt(free))

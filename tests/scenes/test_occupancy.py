"""The occupancy grid's distance transform and labelling: the fast ones give scipy's bit for bit."""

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


@pytest.mark.parametrize("shape, n_blocks, seed", [((7, 9), 0, 0), ((120, 80), 30, 1), ((400, 600), 80, 2),
                                                   ((250, 250), 0, 3)])  # fmt: skip
def test_components_are_scipys_labels(shape, n_blocks, seed):
    """The regions where a disc fits, numbered as scipy.ndimage.label numbers them (which region a
    validation picks on a tie depends on the numbering)."""
    from boxpush2d.scenes.occupancy import OccupancyGrid

    rng = np.random.default_rng(seed)
    free = _grid(rng, shape, n_blocks)
    noisy = free & (rng.random(free.shape) < 0.7)  # many small regions
    for occupied in (~free, ~noisy):
        grid = OccupancyGrid(occupied=occupied, cell=0.05)
        cmap = grid.clearance()
        for clearance in (0.0, 0.05, 0.2):
            np.testing.assert_array_equal(grid.components(clearance, cmap), ndimage.label(cmap >= clearance)[0])

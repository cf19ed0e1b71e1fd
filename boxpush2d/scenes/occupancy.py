"""Occupancy grids of a scene, their clearance (distance transform) and connected free space.

Used to reject dead ends at validation time, and by planners that need clearance-aware paths.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from scipy import ndimage

from boxpush2d.scenes.geometry import box_polygon, obstacle_polygon, points_in_polygon
from boxpush2d.scenes.spec import SceneSpec

_SHIFT = 4  # sub-pixel bits for cv2.fillPoly


@dataclass(frozen=True)
class OccupancyGrid:
    """Row i, column j is the cell centred at ((j + 0.5)·cell, (i + 0.5)·cell) in the world frame."""

    occupied: np.ndarray  # bool (rows, cols)
    cell: float  # [m]

    @classmethod
    def of(cls, spec: SceneSpec, cell: float, boxes: bool = False) -> OccupancyGrid:
        """The grid at `cell` [m], coarsened where needed so that no side exceeds MAX_GRID_SIDE
        cells (a 1000 m arena at 4 cm would be 25,000 x 25,000): callers read `grid.cell`."""
        cell = max(cell, max(spec.arena.width, spec.arena.height) / MAX_GRID_SIDE)
        cols = max(1, int(np.ceil(spec.arena.width / cell)))
        rows = max(1, int(np.ceil(spec.arena.height / cell)))
        img = np.zeros((rows, cols), dtype=np.uint8)
        polys = [obstacle_polygon(o) for o in spec.obstacles]
        if boxes:
            polys += [box_polygon(b) for b in spec.boxes]
        for poly in polys:
            pts = np.round((poly / cell - 0.5) * (1 << _SHIFT)).astype(np.int32)
            cv2.fillPoly(img, [pts], 1, lineType=cv2.LINE_8, shift=_SHIFT)
        return cls(occupied=img.astype(bool), cell=cell)

    @property
    def shape(self) -> tuple[int, int]:
        return self.occupied.shape

    def clearance(self) -> np.ndarray:
        """Distance [m] from each free cell to the nearest obstacle or wall (0 on obstacles)."""
        padded = np.pad(~self.occupied, 1, constant_values=False)
        dist = exact_edt(padded)[1:-1, 1:-1] * self.cell
        # Cell centres lie half a cell inside a free cell: subtract it so that a gap is never
        # judged wider than it is.
        return np.maximum(dist - 0.5 * self.cell, 0.0)

    def components(self, clearance: float, clearance_map: np.ndarray | None = None) -> np.ndarray:
        """Labels of the 4-connected regions where a disc of radius `clearance` fits (0: none)."""
        cmap = self.clearance() if clearance_map is None else clearance_map
        # OpenCV's labelling numbers the regions as scipy.ndimage.label does (raster order of their
        # first cell; tests/scenes/test_occupancy.py holds them equal) in about half the time
        _, labels = cv2.connectedComponents((cmap >= clearance).astype(np.uint8), connectivity=4, ltype=cv2.CV_32S)
        return labels

    def centres(self) -> np.ndarray:
        rows, cols = self.shape
        jj, ii = np.meshgrid(np.arange(cols), np.arange(rows))
        return np.stack([(jj + 0.5) * self.cell, (ii + 0.5) * self.cell], axis=-1)

    def index(self, point) -> tuple[int, int]:
        rows, cols = self.shape
        j = int(np.clip(np.floor(point[0] / self.cell), 0, cols - 1))
        i = int(np.clip(np.floor(point[1] / self.cell), 0, rows - 1))
        return i, j

    def near(self, point, radius: float) -> np.ndarray:
        """Mask of cells whose centre is within `radius` of `point` (at least its own cell)."""
        rows, cols = self.shape
        mask = np.zeros((rows, cols), dtype=bool)
        # only the disc's bounding window, a cell wider each side (no cell beyond it is within radius)
        j0, j1 = (int(np.clip(np.floor((point[0] + s * radius) / self.cell) + s, 0, cols - 1)) for s in (-1, 1))
        i0, i1 = (int(np.clip(np.floor((point[1] + s * radius) / self.cell) + s, 0, rows - 1)) for s in (-1, 1))
        ii, jj = np.ix_(np.arange(i0, i1 + 1), np.arange(j0, j1 + 1))
        mask[i0 : i1 + 1, j0 : j1 + 1] = (
            np.hypot((jj + 0.5) * self.cell - point[0], (ii + 0.5) * self.cell - point[1]) <= radius
        )
        mask[self.index(point)] = True
        return mask

    def inside(self, polygon) -> np.ndarray:
        c = self.centres()
        return points_in_polygon(c.reshape(-1, 2), polygon).reshape(self.shape)

    def outside_circle(self, center, radius: float) -> np.ndarray:
        c = self.centres()
        return np.hypot(c[..., 0] - center[0], c[..., 1] - center[1]) > radius


def exact_edt(free: np.ndarray) -> np.ndarray:
    """Euclidean distance [cells] from each True cell to the nearest False one (the border counts as
    False), bit for bit scipy.ndimage.distance_transform_edt's. OpenCV's exact transform is about
    20 times faster but works in float32; while distances stay below _EXACT_CELLS, its value is
    within 0.1 of the square root of an integer squared, so the integer is recovered and its root
    taken in float64, as scipy does. Larger grids go to scipy."""
    if min(free.shape) // 2 + 2 >= _EXACT_CELLS:
        return ndimage.distance_transform_edt(free)
    d = cv2.distanceTransform(free.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE).astype(np.float64)
    return np.sqrt(np.round(d * d))


_EXACT_CELLS = 512  # float32 keeps d * d within 0.25 of an integer below this distance


MAX_GRID_SIDE = 2048  # cells; reached only by arenas over about 80 m at the finest cell


def grid_cell(spec: SceneSpec) -> float:
    """A cell small enough to resolve the narrowest clearance in the scene."""
    sizes = [a.radius for a in spec.agents] + [0.5 * min(b.size) for b in spec.boxes]
    return float(np.clip(min(sizes) / 5.0, 0.04, 0.2))

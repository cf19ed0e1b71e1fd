"""Shortest feasible paths on the clearance-aware occupancy grid (scipy's Dijkstra)."""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from boxpush2d.scenes.occupancy import OccupancyGrid

# 8-connected moves: (di, dj, length in cells)
_MOVES = [(0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2)), (1, -1, math.sqrt(2))]


def free_graph(free: np.ndarray, cell: float):
    """Sparse graph over free cells, edges between 8-neighbours that are both free."""
    rows, cols = free.shape
    idx = np.arange(rows * cols).reshape(rows, cols)
    src, dst, w = [], [], []
    for di, dj, length in _MOVES:
        i0, i1 = max(0, -di), rows - max(0, di)
        j0, j1 = max(0, -dj), cols - max(0, dj)
        a = free[i0:i1, j0:j1]
        b = free[i0 + di : i1 + di, j0 + dj : j1 + dj]
        both = a & b
        s = idx[i0:i1, j0:j1][both]
        d = idx[i0 + di : i1 + di, j0 + dj : j1 + dj][both]
        src.append(s)
        dst.append(d)
        w.append(np.full(s.size, length * cell))
    src, dst, w = np.concatenate(src), np.concatenate(dst), np.concatenate(w)
    n = rows * cols
    return coo_matrix((w, (src, dst)), shape=(n, n)).tocsr()


def shortest_path_length(
    grid: OccupancyGrid, clearance: float, start, goal_mask: np.ndarray
) -> float:
    """Length [m] of the shortest path for a disc of radius `clearance` from `start` to any cell of
    `goal_mask`; inf when none exists. Start and goal cells count as free (they may lie near walls)."""
    free = grid.clearance() >= clearance
    si = grid.index(start)
    free[si] = True
    free |= goal_mask
    graph = free_graph(free, grid.cell)
    dist = dijkstra(graph, directed=False, indices=si[0] * grid.shape[1] + si[1])
    reach = dist.reshape(grid.shape)[goal_mask]
    return float(reach.min()) if reach.size else math.inf

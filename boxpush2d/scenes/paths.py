"""Shortest feasible paths on the clearance-aware occupancy grid (scipy's Dijkstra)."""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from boxpush2d.scenes.occupancy import OccupancyGrid

# 16-connected moves (the knight's moves too): an 8-connected path overestimates a straight line
# by up to 8 %, a 16-connected one by under 3 %. Each move lists the cells it sweeps through.
_MOVES = [
    (0, 1, ()), (1, 0, ()), (1, 1, ()), (1, -1, ()),
    (1, 2, ((0, 1), (1, 1))), (2, 1, ((1, 0), (1, 1))),
    (1, -2, ((0, -1), (1, -1))), (2, -1, ((1, 0), (1, -1))),
]  # fmt: skip


def free_graph(free: np.ndarray, cell: float, cost: np.ndarray | None = None):
    """Sparse graph over free cells, edges between 16-neighbours that are both free (and the cells
    a knight's move sweeps). With `cost` (per cell, >= 1) an edge weighs its length times the mean
    cost of its two ends, so that shortest paths keep away from where the cost is high."""
    rows, cols = free.shape
    idx = np.arange(rows * cols).reshape(rows, cols)
    src, dst, w = [], [], []
    for di, dj, swept in _MOVES:
        i0, i1 = max(0, -di), rows - max(0, di)
        j0, j1 = max(0, -dj), cols - max(0, dj)
        if i1 <= i0 or j1 <= j0:
            continue
        ok = free[i0:i1, j0:j1] & free[i0 + di : i1 + di, j0 + dj : j1 + dj]
        for si, sj in swept:
            ok &= free[i0 + si : i1 + si, j0 + sj : j1 + sj]
        src.append(idx[i0:i1, j0:j1][ok])
        dst.append(idx[i0 + di : i1 + di, j0 + dj : j1 + dj][ok])
        length = math.hypot(di, dj) * cell
        if cost is None:
            w.append(np.full(int(ok.sum()), length))
        else:
            w.append(length * 0.5 * (cost[i0:i1, j0:j1][ok] + cost[i0 + di : i1 + di, j0 + dj : j1 + dj][ok]))
    src, dst, w = np.concatenate(src), np.concatenate(dst), np.concatenate(w)
    n = rows * cols
    return coo_matrix((w, (src, dst)), shape=(n, n)).tocsr()


def shortest_path_length(grid: OccupancyGrid, clearance: float, start, goal_mask: np.ndarray) -> float:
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


def shortest_path(
    grid: OccupancyGrid,
    clearance: float,
    start,
    goal_mask: np.ndarray,
    cost: np.ndarray | None = None,
    clearance_map: np.ndarray | None = None,
) -> tuple[float, np.ndarray]:
    """The shortest path for a disc of radius `clearance` from `start` to the nearest cell of
    `goal_mask`: (its weighted length, (n, 2) cell centres [m] from start to goal). (inf, empty)
    when none exists. Start and goal cells count as free, as in :func:`shortest_path_length`."""
    cmap = grid.clearance() if clearance_map is None else clearance_map
    free = cmap >= clearance
    si = grid.index(start)
    free[si] = True
    free |= goal_mask
    graph = free_graph(free, grid.cell, cost)
    source = si[0] * grid.shape[1] + si[1]
    dist, pred = dijkstra(graph, directed=False, indices=source, return_predecessors=True)
    targets = np.flatnonzero(goal_mask.ravel())
    if targets.size == 0 or not np.isfinite(dist[targets]).any():
        return math.inf, np.zeros((0, 2))
    node = int(targets[np.argmin(dist[targets])])
    length = float(dist[node])
    cells = [node]
    while node != source:
        node = int(pred[node])
        cells.append(node)
    cells = np.array(cells[::-1])
    rows, cols = np.divmod(cells, grid.shape[1])
    return length, np.c_[(cols + 0.5) * grid.cell, (rows + 0.5) * grid.cell]

"""Task metrics over recorded episodes: pure functions of plain arrays and the scene spec."""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field

import numpy as np

from boxpush2d.scenes.occupancy import OccupancyGrid
from boxpush2d.scenes.paths import shortest_path_length
from boxpush2d.scenes.spec import SceneSpec
from boxpush2d.scenes.validation import box_clearance

PLAN_CELL = 0.1  # [m] grid cell for optimal paths (coarser in large arenas, see _plan_cell)


@dataclass
class EpisodeRecord:
    """What one episode did, decision by decision (arrays have steps + 1 rows: the start first)."""

    scene: SceneSpec
    time: np.ndarray  # [s] simulated time at each row
    agent: np.ndarray  # (n, 3) x, y, angle
    box: np.ndarray | None  # (n, 3) the goal box, if any
    collisions: np.ndarray  # (n - 1,) agent collisions that began in each decision
    targets: np.ndarray  # (n - 1,) targets touched in each decision
    energy: np.ndarray  # (n - 1,) [J] work against floor friction per decision
    success: bool
    goal_distance: float  # [m] at the end
    orientation_error: float  # [rad] at the end
    episode_return: float = 0.0
    box_outside: str | None = None  # variable mass: the box that left the circle
    extra: dict = field(default_factory=dict)

    @classmethod
    def from_episode(cls, ep) -> EpisodeRecord:
        """From a recorded trajectory episode (boxpush2d.episodes.Episode)."""
        m = ep.meta
        box = ep.path(m["box"]) if m.get("box") else None
        return cls(
            scene=ep.scene,
            time=ep.time,
            agent=ep.path(m["agent"]),
            box=box,
            collisions=np.diff(np.concatenate([[0], ep.collisions])),
            targets=np.diff(np.concatenate([[0], ep.targets])),
            energy=ep.energy,
            success=ep.succeeded,
            goal_distance=m["goal_distance"],
            orientation_error=m["orientation_error"],
            episode_return=m["return"],
            box_outside=m.get("box_outside"),
        )

    @property
    def duration(self) -> float:
        return float(self.time[-1] - self.time[0])


def path_length(xy: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(np.asarray(xy)[:, :2], axis=0), axis=1)))


def smoothness(angles: np.ndarray) -> float:
    """S = mean |delta heading| per decision [rad] (0 for a straight walk)."""
    a = np.asarray(angles, dtype=float)
    if a.size < 2:
        return 0.0
    d = np.diff(a)
    return float(np.mean(np.abs(np.arctan2(np.sin(d), np.cos(d)))))


def low_band_fraction(scene: SceneSpec, xy: np.ndarray) -> float:
    """alpha(tau): length of the path on the lowest-friction floor over the whole path length."""
    xy = np.asarray(xy)[:, :2]
    if len(xy) < 2 or not scene.floor.zones:
        return math.nan
    lowest = min([z.friction for z in scene.floor.zones] + [scene.floor.friction])
    seg = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    total = seg.sum()
    if total <= 0:
        return math.nan
    mids = 0.5 * (xy[1:] + xy[:-1])
    on_low = np.array([scene.friction_at(x, y) == lowest for x, y in mids])
    return float(seg[on_low].sum() / total)


def events_per_minute(records: list[EpisodeRecord], wall: float | None = None) -> dict[str, float]:
    """CPM, TPM and CPT over a fixed wall of simulated time [s] played episode after episode
    (the exploration study's protocol); without a wall, over all the recorded time."""
    collisions = targets = 0
    elapsed = 0.0
    for r in records:
        t = r.time[1:] - r.time[0] + elapsed
        keep = t <= wall + 1e-9 if wall is not None else np.ones(t.shape, dtype=bool)
        collisions += int(np.sum(r.collisions[keep]))
        targets += int(np.sum(r.targets[keep]))
        elapsed += r.duration
        if wall is not None and elapsed >= wall:
            break
    minutes = (min(elapsed, wall) if wall is not None else elapsed) / 60.0
    return {
        "collisions_per_minute": collisions / minutes if minutes > 0 else math.nan,
        "targets_per_minute": targets / minutes if minutes > 0 else math.nan,
        "collisions_per_target": collisions / targets if targets else math.nan,
    }


def _plan_cell(scene: SceneSpec) -> float:
    return max(PLAN_CELL, max(scene.arena.width, scene.arena.height) / 250.0)


# L_optimal by scene content: evaluation meets the same scenes (the same seeds) at every round, and
# the grid search is over half of an evaluation's time. Bounded, so a long run cannot grow it for ever.
_OPTIMAL: dict[bytes, float] = {}
_OPTIMAL_MAX = 20_000


def optimal_length(scene: SceneSpec) -> float:
    """L_optimal [m]: the shortest feasible path of the goal box (or the agent) to its goal."""
    key = hashlib.blake2b(scene.model_dump_json().encode(), digest_size=16).digest()
    best = _OPTIMAL.get(key)
    if best is None:
        best = _optimal_length(scene)
        if len(_OPTIMAL) < _OPTIMAL_MAX:
            _OPTIMAL[key] = best
    return best


def _optimal_length(scene: SceneSpec) -> float:
    g = scene.goal
    grid = OccupancyGrid.of(scene, _plan_cell(scene))
    agent = scene.agent(g.agent_name(scene))
    goal = g.planning_cells(grid, agent.radius)
    if goal is None:
        return math.inf  # no single optimum (any of several boxes may go); reported as NaN
    if g.moves_agent:
        return shortest_path_length(grid, agent.radius, agent.position, goal)
    box = scene.box(g.box_name(scene))
    return shortest_path_length(grid, 0.98 * box_clearance(scene, box.name, agent.name), box.position, goal)


def path_optimality(record: EpisodeRecord) -> float:
    """eta = L_optimal / L_actual for a successful episode (NaN otherwise)."""
    if not record.success:
        return math.nan
    moving = record.agent if record.scene.goal.moves_agent else record.box
    actual = path_length(moving)
    best = optimal_length(record.scene)
    if not math.isfinite(best) or actual <= 0:
        return math.nan
    return min(1.0, best / actual)  # grid paths can be a little longer than straight ones


def min_clearance(record: EpisodeRecord) -> float:
    """Smallest gap [m] between the agent's edge and any obstacle or wall along the episode."""
    scene = record.scene
    grid = OccupancyGrid.of(scene, _plan_cell(scene))
    cmap = grid.clearance()
    radius = scene.agent().radius
    values = [cmap[grid.index(p)] - radius for p in record.agent[:, :2]]
    return float(max(0.0, min(values)))


# Every metric a study may report: per-episode means (episode_metrics) and the aggregates.
METRIC_NAMES = (
    "episodes", "success_rate", "return", "time_to_goal", "duration", "collisions", "targets", "energy",
    "path_optimality", "smoothness", "final_position_error", "final_orientation_error", "min_clearance",
    "low_band_fraction", "heavy_pushed_rate", "collisions_per_minute", "targets_per_minute",
    "collisions_per_target",
)  # fmt: skip


def episode_metrics(record: EpisodeRecord) -> dict[str, float | str | bool | None]:
    scene = record.scene
    out: dict[str, float | str | bool | None] = {
        "success": bool(record.success),
        "return": float(record.episode_return),
        "time_to_goal": record.duration if record.success else math.nan,
        "duration": record.duration,
        "collisions": int(np.sum(record.collisions)),
        "targets": int(np.sum(record.targets)),
        "energy": float(np.sum(record.energy)),
        "path_optimality": path_optimality(record),
        "smoothness": smoothness(record.agent[:, 2]),
        "final_position_error": float(record.goal_distance),
        "final_orientation_error": abs(float(record.orientation_error)),
        "min_clearance": min_clearance(record),
    }
    if record.box is not None and scene.floor.zones:
        out["low_band_fraction"] = low_band_fraction(scene, record.box)
    out.update(scene.goal.episode_extras(scene, {"box_outside": record.box_outside}))
    return out


def aggregate(rows: list[dict], records: list[EpisodeRecord], wall: float | None = None) -> dict[str, float]:
    """Means over episodes (time to goal and eta over successes), plus CPM/TPM/CPT."""
    out: dict[str, float] = {"episodes": float(len(rows))}
    numeric = dict.fromkeys(  # over every row: a generated family may give some episodes a metric, not all
        k
        for r in rows
        for k, v in r.items()
        if isinstance(v, int | float) and not isinstance(v, bool) and k not in ("episode", "seed")
    )
    for key in numeric:
        vals = np.array([r.get(key, math.nan) for r in rows], dtype=float)
        vals = vals[np.isfinite(vals)]
        out[key] = float(vals.mean()) if vals.size else math.nan
    out["success_rate"] = float(np.mean([r["success"] for r in rows]))
    if "pushed_heavy" in {k for r in rows for k in r}:
        pushed = [r["pushed_heavy"] for r in rows if "pushed_heavy" in r]
        out["heavy_pushed_rate"] = float(np.mean(pushed)) if pushed else math.nan
    out.update(events_per_minute(records, wall))
    return out

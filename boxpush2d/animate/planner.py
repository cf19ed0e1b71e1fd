"""Box paths and waypoints for the animation process.

A box's path is the shortest path on the clearance-aware occupancy grid of the scene
(:func:`boxpush2d.scenes.paths.shortest_path`, scipy's Dijkstra): cells where the box with its agent
behind it does not fit are left out, and an edge costs more where the clearance is below a
comfortable one, so that the path keeps to open space. Waypoints cut the path into straight, free legs:
each leg ends where the straight line from its start stops being as open as the path itself (or at
`max_leg`), at the most open place near that point. With an oriented goal the last leg is a
straight approach along one of the goal pose's axes. Waypoints are fed to the push policy as
intermediate goals (a box_pose goal without an orientation); the last leg's goal is the box's own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Annotated

import numpy as np
from pydantic import Field

from boxpush2d.config import Closed
from boxpush2d.errors import BoxPushError
from boxpush2d.scenes.occupancy import OccupancyGrid, grid_cell
from boxpush2d.scenes.paths import shortest_path
from boxpush2d.scenes.spec import BoxPoseGoal, Goal, SceneSpec
from boxpush2d.scenes.validation import box_clearance

_GRID_SLACK = 0.98  # as in validation: a gap of exactly the clearance stays passable
WALK_MARGIN = 0.12  # [m] an agent's grid walk keeps this from what it walks round (scripted or planned)


class NoPathError(BoxPushError):
    """No path exists on the grid for a box to its goal. `pinned`: the box stands closer to something
    than any path may go (pushed against a wall or a shelf), so pushing it free first may open one.
    `plan`: the plan refused because its first leg leaves the agent no room behind the box (to be
    followed as it is when nothing pushes the box free)."""

    def __init__(self, message: str, pinned: bool = False, plan: BoxPlan | None = None):
        super().__init__(message)
        self.pinned = pinned
        self.plan = plan


class PlannerConfig(Closed):
    cell: Annotated[float, Field(gt=0)] | None = None  # [m] grid cell; default: grid_cell(scene)
    open_weight: Annotated[float, Field(ge=0)] = 4.0  # extra cost per metre where clearance is 0
    # extra cost per metre of a pinned box's slide (see plan_box): it leaves the wall as soon as it can
    slide_weight: Annotated[float, Field(ge=0)] = 10.0
    max_leg: Annotated[float, Field(gt=0)] = 4.0  # [m] longest straight leg between waypoints
    min_leg: Annotated[float, Field(ge=0)] = 1.0  # [m] waypoints closer than this are dropped
    window: Annotated[float, Field(ge=0)] = 1.0  # [m] a waypoint moves back this far to a more open place
    margin: Annotated[float, Field(ge=0)] = 0.3  # [m] a leg keeps this much beyond the box's half diagonal
    tolerance: Annotated[float, Field(gt=0)] = 0.6  # [m] a waypoint counts as reached this close
    approach: Annotated[float, Field(ge=0)] = 2.0  # [m] straight final approach of oriented goals (0: none)
    max_walk: Annotated[float, Field(gt=0)] = 5.0  # [m] longest straight leg of the agent's walk
    walk_margin: Annotated[float, Field(ge=0)] = WALK_MARGIN  # [m] the agent's walk keeps from what it walks round
    # a plan whose first leg leaves the agent no place behind the box (the box pressed against a wall
    # that way) is refused as pinned: the box is pushed free by another face first
    first_room: bool = True


@dataclass(frozen=True)
class BoxPlan:
    """The plan for one box: its grid path, the waypoints on it and the goals of its legs."""

    box: str
    goal: Goal  # the final pose
    path: np.ndarray  # (n, 2) [m] from the box's position to the goal
    waypoints: tuple[tuple[float, float], ...]  # intermediate points, in order
    length: float  # [m] of the path
    tolerance: float = 0.6  # [m] of the waypoints
    clearance: np.ndarray | None = field(default=None, repr=False)  # [m] along `path`
    # [rad] per waypoint: the box's orientation there when the leg after it is too narrow to turn the
    # box in (a corridor), else None; symmetric (either end may lead)
    angles: tuple[float | None, ...] = ()
    turn_tolerance: float = 0.35  # [rad] of the oriented waypoints

    def legs(self) -> list[Goal]:
        """The goal of each leg: the waypoints (position, and an orientation before a corridor), then
        the final pose."""
        mids = []
        for i, p in enumerate(self.waypoints):
            angle = self.angles[i] if i < len(self.angles) else None
            tol = {"position": self.tolerance, "angle": self.turn_tolerance if angle is not None else 0.26}
            extra = {"angle": angle, "symmetric": True} if angle is not None else {}
            mids.append(BoxPoseGoal(box=self.box, position=p, tolerance=tol, **extra))
        return [*mids, self.goal]

    def oriented(self, i: int) -> bool:
        """Whether waypoint i carries an orientation (it must be reached, not only passed)."""
        return i < len(self.angles) and self.angles[i] is not None

    def to_dict(self) -> dict:
        return {
            "box": self.box,
            "goal": self.goal.model_dump(mode="json", exclude_none=True),
            "path": np.round(self.path, 3).tolist(),
            "waypoints": [list(p) for p in self.waypoints],
            "angles": list(self.angles),
            "length": self.length,
        }


def direct_plan(spec: SceneSpec, box: str, goal: Goal) -> BoxPlan:
    """No waypoints: one leg straight to the goal (`--waypoints off`)."""
    start = spec.box(box).position
    path = np.array([start, goal.position], dtype=float)
    return BoxPlan(box, goal, path, (), float(math.dist(start, goal.position)))


def plan_box(spec: SceneSpec, box: str, goal: Goal, config: PlannerConfig | None = None) -> BoxPlan:
    """The path and waypoints of box `box` from where it is in `spec` to `goal`; the other boxes are
    obstacles where they stand. Raises NoPathError, naming the box and the goal, when none exists."""
    cfg = config or PlannerConfig()
    b = spec.box(box)
    agent = spec.agent()
    others = tuple(o for o in spec.boxes if o.name != b.name)
    fixed = spec.replace(boxes=others, goal=None, goals=())
    grid = OccupancyGrid.of(fixed, cfg.cell or grid_cell(spec), boxes=True)
    cmap = grid.clearance()
    need = box_clearance(spec, b.name, agent.name) * _GRID_SLACK
    comfort = 0.5 * math.hypot(*b.size) + 2.0 * agent.radius  # room to walk round the box
    cost = 1.0 + cfg.open_weight * np.clip((comfort - cmap) / comfort, 0.0, 1.0) ** 2
    gx, gy = goal.position
    radius = min(goal.tolerance.position, 2.0 * grid.cell)

    here = float(cmap[grid.index(b.position)])
    low = max(here - 0.5 * grid.cell, 0.0)

    def route(to) -> tuple[float, np.ndarray, bool]:
        """The path to `to`; for a box pinned against a wall or a shelf (closer to it than any path
        may start) the slide: it goes with the clearance it has, each metre below `need` costing
        `slide_weight` more, along what it touches (the agent behind its end) until it is free."""
        length, path = shortest_path(grid, need, b.position, grid.near(to, radius), cost, cmap)
        if math.isfinite(length) or here >= need:
            return length, path, False
        slide = cost + cfg.slide_weight * (cmap < need)
        length, path = shortest_path(grid, low, b.position, grid.near(to, radius), slide, cmap)
        return length, path, math.isfinite(length)

    pre, to_goal = None, None
    if goal.angle is not None and cfg.approach > 0:
        # the approach lines up with the way the box comes in at the end, not with the straight line
        # from where it starts: round a rack, the two differ
        to_goal = route((gx, gy))
        pre = _approach_point(grid, cmap, spec, b, goal, need, cfg, _arriving_from(to_goal[1], cfg.approach + 1.0))
    if pre is not None:
        length, path, slid = route(pre)
    if pre is None or not math.isfinite(length):
        pre = None
        length, path, slid = to_goal if to_goal is not None else route((gx, gy))  # searched once
    target = pre if pre is not None else (gx, gy)
    need_path = low if slid else need  # the legs and the room behind are judged with the path's clearance
    if not math.isfinite(length):
        raise NoPathError(
            f"no path for box '{b.name}' from {fmt_point(b.position)} to its goal at {fmt_point(goal.position)}: no "
            f"gap at least {2 * need / _GRID_SLACK:.2f} m wide joins them (box {b.size[0]} x {b.size[1]} m, "
            f"agent radius {agent.radius} m{', other boxes count as obstacles' if others else ''})",
            pinned=here < need,
        )
    path = np.vstack([np.asarray(b.position, dtype=float), path[1:-1], np.asarray(target, dtype=float)])
    if pre is not None:
        path = np.vstack([path, [[gx, gy]]])
    length = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())  # [m], not the weighted cost
    clear = _sample(grid, cmap, path)
    stop = len(path) - (2 if pre is not None else 1)  # the approach point is a waypoint of its own
    open_enough = 0.5 * math.hypot(*b.size) + cfg.margin  # [m] the box can turn on the way, and stray
    behind = (0.5 * math.hypot(*b.size) + agent.radius + 0.1, agent.radius + 0.05)
    points = _waypoints(grid, cmap, path[: stop + 1], clear[: stop + 1], open_enough, behind, cfg)
    points = _spaced(points, b.position, target, cfg.min_leg)
    points = _turn_points(path[: stop + 1], clear[: stop + 1], points, 0.5 * math.hypot(*b.size) * _GRID_SLACK)
    points = _with_room_behind(grid, cmap, [tuple(b.position), *points, tuple(target)], need_path, behind)[1:-1]
    first = points[0] if points else target
    if pre is not None:
        points.append(tuple(pre))  # chosen with room behind it already
    angles = list(_corridor_angles(grid, cmap, path, [tuple(b.position), *points, (gx, gy)], b.size))
    if pre is not None and angles[-1] is not None:
        angles[-1] = goal.angle  # into a narrow final approach the box goes as it will stand
    plan = BoxPlan(b.name, goal, path, tuple(points), length, cfg.tolerance, clear, tuple(angles))
    if cfg.first_room and not _pushable(grid, cmap, b, first, agent.radius):
        # pushed free by another face first, as a box pinned with no path is
        raise NoPathError(
            f"no room for the agent behind box '{b.name}' at {fmt_point(b.position)} to push it towards"
            f" {fmt_point(first)}",
            pinned=True,
            plan=plan,
        )
    return plan


def fmt_point(p) -> str:
    """(x, y) to the centimetre, as messages and failure reasons give places."""
    return f"({p[0]:.2f}, {p[1]:.2f})"


def _sample(grid: OccupancyGrid, cmap: np.ndarray, pts: np.ndarray) -> np.ndarray:
    return np.array([cmap[grid.index(p)] for p in pts])


def _segment_clearance(grid: OccupancyGrid, cmap: np.ndarray, a, b) -> float:
    """The least clearance [m] along the straight segment from a to b (sampled every half cell)."""
    n = max(2, int(math.dist(a, b) / (0.5 * grid.cell)) + 1)
    t = np.linspace(0.0, 1.0, n)[:, None]
    pts = (1 - t) * np.asarray(a, dtype=float) + t * np.asarray(b, dtype=float)
    rows, cols = grid.shape
    j = np.clip((pts[:, 0] / grid.cell).astype(int), 0, cols - 1)
    i = np.clip((pts[:, 1] / grid.cell).astype(int), 0, rows - 1)
    return float(cmap[i, j].min())


def _waypoints(grid, cmap, path, clear, open_enough: float, behind, cfg: PlannerConfig) -> list[tuple[float, float]]:
    """Greedy cuts: from each waypoint, the farthest path point that the straight line reaches while
    staying as open as the path between them (or `open_enough`, if the path is more open than that),
    within `max_leg`; then back along the path by up to `window` to the most open point there where the
    agent fits behind the box to push it on."""
    n = len(path)
    if n <= 2:
        return []
    steps = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))]
    out: list[tuple[float, float]] = []
    anchor = 0
    while True:
        far = anchor + 1
        tight = math.inf
        for k in range(anchor + 1, n):
            tight = min(tight, clear[k])
            if steps[k] - steps[anchor] > cfg.max_leg:
                break
            if _segment_clearance(grid, cmap, path[anchor], path[k]) >= min(tight, open_enough) * _GRID_SLACK:
                far = k
            elif k - anchor > 3:  # a line that has left the open space does not come back
                break
        if far >= n - 1:
            return out
        window = [k for k in range(anchor + 1, far + 1) if steps[far] - steps[k] <= cfg.window]
        best = max(
            window, key=lambda k: (_room_behind(grid, cmap, path, steps, k, behind), round(clear[k] / grid.cell), k)
        )
        out.append((float(path[best][0]), float(path[best][1])))
        anchor = best


def _room_behind(grid, cmap, path, steps, k: int, behind: tuple[float, float]) -> bool:
    """Whether an agent fits behind a box at path point k, pushing it on along the path: `behind` is
    (distance behind the box's centre, the agent's radius) [m]."""
    ahead = np.searchsorted(steps, steps[k] + 0.5)
    u = path[min(ahead, len(path) - 1)] - path[k]
    if np.linalg.norm(u) < 1e-9:
        return True
    p = path[k] - u / np.linalg.norm(u) * behind[0]
    rows, cols = grid.shape
    i, j = int(p[1] / grid.cell), int(p[0] / grid.cell)
    return 0 <= i < rows and 0 <= j < cols and bool(cmap[i, j] >= behind[1])


def _stand_room(grid, cmap, p, toward, behind: tuple[float, float], across: float = 0.0) -> float:
    """The clearance [m] where the agent stands to push a box at p towards `toward` (0 outside):
    behind its centre, or, with `across` [m], the most open place up to that far to either side
    (the agent pushes the face off its centre). A place on the other side of a wall or a shelf from
    the box counts as none: open as it may be, the agent there cannot touch the box."""
    p = np.asarray(p, dtype=float)
    u = np.asarray(toward, dtype=float) - p
    if np.linalg.norm(u) < 1e-9:
        return math.inf
    u /= np.linalg.norm(u)
    q = p - u * behind[0]
    rows, cols = grid.shape
    room = 0.0
    for s in np.linspace(-across, across, 2 * int(across / grid.cell) + 1) if across > 0 else (0.0,):
        x, y = q + s * np.array([-u[1], u[0]])
        i, j = int(y // grid.cell), int(x // grid.cell)
        if 0 <= i < rows and 0 <= j < cols and cmap[i, j] > room and _segment_clearance(grid, cmap, p, (x, y)) > 0:
            room = float(cmap[i, j])
    return room


def _face_room(grid, cmap, b, p, toward, radius: float, inset: float = 0.1) -> float:
    """The room [m] for an agent of `radius` to push box `b` (its size and angle), standing at p, towards
    `toward`: behind the face that way, anywhere along the face but `inset` [m] from its ends
    (:func:`_stand_room`)."""
    a = math.atan2(toward[1] - p[1], toward[0] - p[0]) - b.angle
    ext = abs(0.5 * b.size[0] * math.cos(a)) + abs(0.5 * b.size[1] * math.sin(a))  # the box's extent along the push
    # the agent may push the face off its centre (a box pressed against a corridor's side, the agent
    # wider than half the box: behind its centre the agent would be in the wall)
    across = max(0.0, abs(0.5 * b.size[0] * math.sin(a)) + abs(0.5 * b.size[1] * math.cos(a)) - inset)
    return _stand_room(grid, cmap, p, toward, (ext + radius + 0.05, radius), across)


def _pushable(grid, cmap, b, toward, radius: float) -> bool:
    """Whether an agent of `radius` has a place behind box `b` (where it stands) to push it towards
    `toward`: not when every place behind the face that way is in or beyond a wall (the box pressed
    against it, to be pushed away from it). Lenient (half the agent's radius, the whole face): a box
    slid along a wall is pushed by the agent beside the wall, closer to it than a path would go."""
    return _face_room(grid, cmap, b, b.position, toward, radius, 0.0) >= 0.5 * radius


def _room_enough(grid, radius: float) -> float:
    """The least stand room that lets the agent push: flush against a wall is enough (the grid rounds it down)."""
    return radius * _GRID_SLACK - 0.5 * grid.cell


def _with_room_behind(grid, cmap, points, need: float, behind: tuple[float, float]) -> list[tuple[float, float]]:
    """Moves each inner point whose next leg leaves no room for the agent behind the box (a box
    against a wall, to be pushed along or away from it) to the nearest place within 1 m where the
    agent fits behind it and both legs stay free; a point with no such place stays."""
    out = list(points)
    angles = np.linspace(-math.pi, math.pi, 16, endpoint=False)
    for k in [*range(1, len(out) - 1), *range(len(out) - 2, 0, -1)]:  # a moved point turns the leg before it
        p, prev, nxt = np.asarray(out[k], dtype=float), out[k - 1], out[k + 1]
        if _stand_room(grid, cmap, p, nxt, behind) >= behind[1]:
            continue
        for d in np.arange(0.2, 1.01, 0.2):
            fits = []
            for a in angles:
                q = p + d * np.array([math.cos(a), math.sin(a)])
                if not (0 < q[0] < grid.shape[1] * grid.cell and 0 < q[1] < grid.shape[0] * grid.cell):
                    continue
                if _stand_room(grid, cmap, q, nxt, behind) < behind[1]:
                    continue
                free = min(_segment_clearance(grid, cmap, prev, q), _segment_clearance(grid, cmap, q, nxt))
                if free >= need * _GRID_SLACK:
                    fits.append((free, (round(float(q[0]), 3), round(float(q[1]), 3))))
            if fits:
                out[k] = max(fits)[1]
                break
    return out


def _turn_points(path, clear, points, turn: float, before: float = 0.8) -> list[tuple[float, float]]:
    """Adds a waypoint `before` m ahead of each place where the path enters a passage too narrow to
    turn the box in (clearance below `turn`, half its diagonal), at the last point where it can still
    turn, unless a waypoint is already near there: the box is turned there to go through lengthwise."""
    steps = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))]
    at = [int(np.argmin(np.linalg.norm(path - np.asarray(p), axis=1))) for p in points]
    for k in range(1, len(path)):
        if not (clear[k - 1] >= turn > clear[k]):
            continue
        room = [j for j in range(k) if clear[j] >= turn and steps[k] - steps[j] >= before]
        if not room or steps[room[-1]] < before:  # the box starts at the passage: turned where it is
            continue
        j = room[-1]
        if all(abs(steps[j] - steps[i]) > 0.5 for i in at):
            at.append(j)
    return _merge(path, points, sorted(set(at)))


def _merge(path, points, at) -> list[tuple[float, float]]:
    """The waypoints in path order: the given ones where they are, the added ones on the path."""
    near = {int(np.argmin(np.linalg.norm(path - np.asarray(p), axis=1))): tuple(p) for p in points}
    return [near.get(i, (float(path[i][0]), float(path[i][1]))) for i in at]


def _corridor_angles(grid, cmap, path, points, size) -> tuple[float | None, ...]:
    """For each inner point: the box's orientation there when the way after it is too narrow to turn
    the box in (clearance below half the box's diagonal), with the box's long side along the way (the
    path's direction over 1.5 m from where it enters the narrow part, else from the point), and the
    point itself open enough to turn the box; else None."""
    turn = 0.5 * math.hypot(*size) * _GRID_SLACK
    steps = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))]
    clear = _sample(grid, cmap, path)
    out: list[float | None] = []
    for k in range(1, len(points) - 1):
        p, nxt = points[k], points[k + 1]
        narrow = _segment_clearance(grid, cmap, p, nxt) < turn
        room = cmap[grid.index(p)] >= turn
        i = int(np.argmin(np.linalg.norm(path - np.asarray(p), axis=1)))
        inside = np.flatnonzero(clear[i:] < turn)
        j = i + int(inside[0]) if inside.size else i  # the passage's direction, not the way into it
        ahead = path[min(int(np.searchsorted(steps, steps[j] + 1.5)), len(path) - 1)]
        start = path[j] if inside.size and np.linalg.norm(ahead - path[j]) > 0.3 else np.asarray(p)
        way = ahead if np.linalg.norm(ahead - start) > 0.3 else np.asarray(nxt)
        heading = math.atan2(way[1] - start[1], way[0] - start[0])
        along = heading if size[0] >= size[1] else heading + math.pi / 2  # the long axis along the leg
        out.append(round(math.atan2(math.sin(along), math.cos(along)), 4) if narrow and room else None)
    return tuple(out)


def recovery_point(
    spec: SceneSpec, box: str, goal: Goal, tried=(), config: PlannerConfig | None = None
) -> tuple[float, float] | None:
    """Where to push a jammed box first: a point 0.6-1.5 m from it, open (the box clears everything
    on the straight way there and at least as much there as here) and with room for the agent behind
    the box to push it there: that is another face than the one that jammed. Points near the
    directions in `tried` (earlier recoveries from here, [rad]) score less, and points towards the
    goal more. None when there is none: the box is jammed."""
    cfg = config or PlannerConfig()
    b = spec.box(box)
    agent = spec.agent()
    others = tuple(o for o in spec.boxes if o.name != b.name)
    grid = OccupancyGrid.of(spec.replace(boxes=others, goal=None, goals=()), cfg.cell or grid_cell(spec), boxes=True)
    cmap = grid.clearance()
    need = box_clearance(spec, b.name, agent.name) * _GRID_SLACK
    here = np.asarray(b.position, dtype=float)
    h = cmap[grid.index(here)]
    to_goal = np.asarray(goal.position, dtype=float) - here
    to_goal /= max(float(np.linalg.norm(to_goal)), 1e-9)
    comfort = 0.5 * math.hypot(*b.size) + agent.radius
    best, score = None, -math.inf
    w, hgt = spec.arena.width, spec.arena.height
    for a in np.linspace(-math.pi, math.pi, 24, endpoint=False):
        u = np.array([math.cos(a), math.sin(a)])
        for d in (0.6, 1.0, 1.5):
            q = here + d * u
            if not (0 < q[0] < w and 0 < q[1] < hgt):
                continue
            room = cmap[grid.index(q)]
            low = min(need, h) - 0.5 * grid.cell  # a jammed box may stand closer to an obstacle than a path goes
            if room < low or _segment_clearance(grid, cmap, here, q) < low:
                continue
            if _face_room(grid, cmap, b, here, q, agent.radius) < _room_enough(grid, agent.radius):
                continue
            near_tried = max((math.cos(a - t) for t in tried), default=-1.0)
            s = min(room, comfort) - min(h, comfort) + 0.3 * float(u @ to_goal) - max(near_tried, 0.0) ** 4 + 0.05 * d
            if s > score:
                best, score = (round(float(q[0]), 3), round(float(q[1]), 3)), s
    return best


def agent_path(grid: OccupancyGrid, cmap: np.ndarray, radius: float, start, goal, margin: float) -> np.ndarray | None:
    """The agent's (radius [m]) shortest grid path from `start` to `goal`, keeping `margin` [m] from
    what it walks round and preferring open space: the points after `start`, ending at `goal`. When
    the goal is out of reach (in or beside an obstacle), the path to the reachable place nearest to
    it; None when the agent cannot move at all."""
    comfort = radius + 1.0
    cost = 1.0 + 3.0 * np.clip((comfort - cmap) / comfort, 0.0, 1.0) ** 2
    need = radius + margin
    # the agent may stand closer than margin (or, pressed into a corner, closer than its radius): the
    # cells round it count as free out to where the free space begins, or it is walled in by them
    reach = max(margin, math.sqrt(2.0) * (need - float(cmap[grid.index(start)]))) + 1.5 * grid.cell
    cmap = cmap.copy()
    around = grid.near(start, reach)
    cmap[around] = np.maximum(cmap[around], need)
    length, path = shortest_path(grid, need, start, grid.near(goal, 0.3), cost, cmap)
    if math.isfinite(length):
        return np.vstack([path[1:], [goal]]) if len(path) > 1 else np.array([goal], dtype=float)
    labels = grid.components(need, cmap)
    near = labels[grid.near(start, need + 2 * grid.cell)]
    near = near[near > 0]
    if near.size == 0:
        return None
    here = int(np.bincount(near).argmax())  # the agent's own cell may touch an obstacle
    centres = grid.centres()
    d = np.hypot(centres[..., 0] - goal[0], centres[..., 1] - goal[1])
    d[labels != here] = np.inf
    mask = np.zeros(grid.shape, dtype=bool)
    mask[np.unravel_index(int(np.argmin(d)), grid.shape)] = True
    length, path = shortest_path(grid, need, start, mask, cost, cmap)
    return path[1:] if math.isfinite(length) and len(path) > 1 else None


def walk_waypoints(spec: SceneSpec, target, config: PlannerConfig | None = None) -> list[tuple[float, float]]:
    """Waypoints for the agent's walk from where it stands in `spec` to `target`, round obstacles and
    boxes where they stand: greedy cuts of its grid path (:func:`agent_path`), each the farthest path
    point that a straight line from the last one reaches with the agent's clearance and within
    `max_walk`. Empty when the straight way is free and short enough (or there is no path)."""
    cfg = config or PlannerConfig()
    agent = spec.agent()
    grid = OccupancyGrid.of(spec.replace(goal=None, goals=()), cfg.cell or grid_cell(spec), boxes=True)
    cmap = grid.clearance()
    start = np.asarray(agent.position, dtype=float)
    path = agent_path(grid, cmap, agent.radius, start, np.asarray(target, dtype=float), cfg.walk_margin)
    if path is None:
        return []
    # a line is free when it keeps the agent's radius (less half a cell: the grid rounds down), or as
    # much as its ends have (the agent may stand beside what it touches)
    need = agent.radius - 0.5 * grid.cell
    points: list[tuple[float, float]] = []
    here, k = start, 0
    while True:
        room = min(need, cmap[grid.index(here)])
        reach = [
            j for j in range(k, len(path))
            if math.dist(here, path[j]) <= cfg.max_walk
            and _segment_clearance(grid, cmap, here, path[j]) >= min(room, cmap[grid.index(path[j])])
        ]  # fmt: skip
        j = max(reach, default=k)
        if j == len(path) - 1:
            return points
        here, k = path[j], j + 1
        points.append((round(float(here[0]), 3), round(float(here[1]), 3)))


def _spaced(points, start, end, min_leg: float) -> list[tuple[float, float]]:
    """Drop waypoints closer than `min_leg` to the one before (or the start) or to `end`."""
    out: list[tuple[float, float]] = []
    for p in points:
        prev = out[-1] if out else start
        if math.dist(prev, p) >= min_leg and math.dist(p, end) >= min_leg:
            out.append(p)
    return out


def _arriving_from(way: np.ndarray, back: float):
    """The point `back` m of path length before the end of `way` (its start if shorter; None if empty)."""
    if len(way) == 0:
        return None
    steps = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(way, axis=0), axis=1))]
    return tuple(way[int(np.searchsorted(steps, max(steps[-1] - back, 0.0)))])


def _approach_point(grid, cmap, spec: SceneSpec, box, goal: Goal, need: float, cfg: PlannerConfig, come_from=None):
    """A point `approach` m before the goal along one of the goal pose's four axis directions, with a
    free straight run to the goal and room for the agent behind it; the one most in line with the
    box's way there, from `come_from` (default: where the box is; None if none fits)."""
    if cfg.approach <= 0:
        return None
    gx, gy = goal.position
    bx, by = box.position if come_from is None else come_from
    come = np.array([gx - bx, gy - by])
    come /= max(np.linalg.norm(come), 1e-9)
    agent_r = spec.agent().radius
    best, score = None, -math.inf
    for k in range(4):
        a = goal.angle + k * math.pi / 2
        u = np.array([math.cos(a), math.sin(a)])
        pre = np.array([gx, gy]) - cfg.approach * u
        half = 0.5 * (box.size[0] if k % 2 == 0 else box.size[1])  # the box's extent along u
        behind = pre - u * (half + 2.0 * agent_r)
        w, h = spec.arena.width, spec.arena.height
        if not (0 < behind[0] < w and 0 < behind[1] < h):
            continue
        room = _segment_clearance(grid, cmap, behind, (gx, gy))
        if room < max(need, agent_r):
            continue
        side = 0.5 * (box.size[1] if k % 2 == 0 else box.size[0])  # the box's extent across u
        s = float(u @ come) + 2.0 * min(max(room - side, 0.0), 0.5)  # in line with the way there, and open
        if s > score:
            best, score = (float(pre[0]), float(pre[1])), s
    return best


def box_goals(spec: SceneSpec, order: list[str] | tuple[str, ...] | None = None) -> list[Goal]:
    """The scene's box_pose goals with their box named, in `order` (box names) or the scene's."""
    goals = []
    for g in spec.box_goals():
        goals.append(g if g.box is not None else g.model_copy(update={"box": spec.box(None).name}))
    if not goals:
        raise BoxPushError(f"scene '{spec.name}' has no box_pose goal to animate (give 'goal' or 'goals')")
    if order is None:
        return goals
    by_box = {g.box: g for g in goals}
    unknown = [n for n in order if n not in by_box]
    if unknown:
        raise BoxPushError(
            f"--order: box '{unknown[0]}' has no goal in scene '{spec.name}'; boxes with goals: {', '.join(by_box)}"
        )
    if len(set(order)) != len(order):
        raise BoxPushError(f"--order: a box is named twice in {','.join(order)}")
    return [by_box[n] for n in order]

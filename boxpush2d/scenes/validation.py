"""Semantic checks of a SceneSpec beyond its schema: placement, overlaps, references, dead ends.

Each check returns messages of the form `<object path>: <problem>`; :func:`check_scene` gathers
them all so that a user sees every problem of a file at once.
"""

from __future__ import annotations

import math

import numpy as np

from boxpush2d.errors import ConfigError
from boxpush2d.scenes.geometry import (
    box_polygon,
    circle_polygon_overlap,
    inside_arena,
    is_convex,
    obstacle_polygon,
    polygons_overlap,
    target_polygon,
)
from boxpush2d.scenes.goals import BoxPoseGoal
from boxpush2d.scenes.occupancy import OccupancyGrid, grid_cell
from boxpush2d.scenes.spec import Goal, SceneSpec

# Clearance is judged on a grid; this slack keeps a gap of exactly the clearance acceptable.
_GRID_SLACK = 0.98


def _label(kind: str, i: int, name: str) -> str:
    return f"{kind}[{i}] ({name})"


def check_scene(spec: SceneSpec) -> list[str]:
    problems = _names(spec) + _placement(spec) + _overlaps(spec) + _goal_refs(spec) + _goals_refs(spec)
    if not problems:
        problems += dead_ends(spec)
    return problems


def validate_scene(spec: SceneSpec, source: str | None = None) -> SceneSpec:
    problems = check_scene(spec)
    if problems:
        raise ConfigError(problems, source)
    return spec


def _names(spec: SceneSpec) -> list[str]:
    seen: dict[str, str] = {}
    problems = []
    groups = (("agents", spec.agents), ("boxes", spec.boxes), ("obstacles", spec.obstacles))
    for kind, items in groups:
        for i, item in enumerate(items):
            where = _label(kind, i, item.name)
            if item.name in seen:
                problems.append(f"{where}.name: '{item.name}' is already used by {seen[item.name]}")
            else:
                seen[item.name] = where
    return problems


def _placement(spec: SceneSpec) -> list[str]:
    w, h = spec.arena.width, spec.arena.height
    problems = []
    for i, a in enumerate(spec.agents):
        x, y = a.position
        r = a.radius
        if not (r <= x <= w - r and r <= y <= h - r):
            problems.append(
                f"{_label('agents', i, a.name)}.position: {list(a.position)} with radius {r} "
                f"lies outside the arena [0, {w}] x [0, {h}]"
            )
    for i, b in enumerate(spec.boxes):
        if not inside_arena(box_polygon(b), spec):
            problems.append(
                f"{_label('boxes', i, b.name)}.position: the box lies (partly) outside the arena [0, {w}] x [0, {h}]"
            )
    for i, o in enumerate(spec.obstacles):
        where = _label("obstacles", i, o.name)
        if o.polygon is not None and not is_convex(o.polygon):
            problems.append(f"{where}.polygon: must be convex (split it into several obstacles)")
            continue
        if not inside_arena(obstacle_polygon(o), spec):
            problems.append(f"{where}: lies (partly) outside the arena [0, {w}] x [0, {h}]")
    for i, z in enumerate(spec.floor.zones):
        if not inside_arena(np.asarray(z.polygon, dtype=float), spec):
            problems.append(f"floor.zones[{i}] ({z.name}).polygon: lies outside the arena")
    if spec.goal is not None:
        problems += spec.goal.placement_problems(spec)
    return problems


def _overlaps(spec: SceneSpec) -> list[str]:
    problems = []
    obstacles = [(_label("obstacles", i, o.name), obstacle_polygon(o)) for i, o in enumerate(spec.obstacles)]
    boxes = [(_label("boxes", i, b.name), box_polygon(b)) for i, b in enumerate(spec.boxes)]
    target = spec.goal.target_square() if spec.goal is not None else None
    solid_for_target = obstacles + boxes if target is not None else []
    for i, a in enumerate(spec.agents):
        where = _label("agents", i, a.name)
        for j in range(i + 1, len(spec.agents)):
            other = spec.agents[j]
            if math.dist(a.position, other.position) < a.radius + other.radius:
                problems.append(f"{where}: overlaps {_label('agents', j, other.name)}")
        for other, poly in boxes + obstacles:
            if circle_polygon_overlap(a.position, a.radius, poly):
                problems.append(f"{where}: overlaps {other}")
        if solid_for_target and circle_polygon_overlap(a.position, a.radius, target_polygon(target)):
            problems.append(f"{where}: starts on goal.target")
    for i, (where, poly) in enumerate(boxes):
        for other, opoly in boxes[i + 1 :] + obstacles:
            if polygons_overlap(poly, opoly):
                problems.append(f"{where}: overlaps {other}")
    if solid_for_target:
        tpoly = target_polygon(target)
        for other, poly in solid_for_target:
            if polygons_overlap(tpoly, poly):
                problems.append(f"goal.target: overlaps {other}")
    return problems


def _goal_refs(spec: SceneSpec) -> list[str]:
    return spec.goal.reference_problems(spec) if spec.goal is not None else []


def _goals_refs(spec: SceneSpec) -> list[str]:
    """`goals`: box_pose goals, each naming an existing box, at most one goal per box (with `goal`)."""
    box_names = [b.name for b in spec.boxes]
    owner: dict[str, str] = {}
    g = spec.goal
    if isinstance(g, BoxPoseGoal) and box_names and (g.box is None or g.box in box_names):
        owner[g.box or box_names[0]] = "goal"
    problems = []
    for i, g in enumerate(spec.goals):
        where = f"goals[{i}]"
        if not isinstance(g, BoxPoseGoal):
            problems.append(f"{where}.kind: '{g.kind}' cannot be listed in goals; only box_pose goals can")
            continue
        if g.box is None:
            problems.append(
                f"{where}.box: required (the box this pose is for); boxes: {', '.join(box_names) or 'none'}"
            )
            continue
        if g.box not in box_names:
            problems.append(f"{where}.box: no box named '{g.box}'; boxes: {', '.join(box_names) or 'none'}")
            continue
        if g.box in owner:
            problems.append(f"{where}.box: box '{g.box}' already has a goal in {owner[g.box]}")
            continue
        owner[g.box] = where
        w, h = spec.arena.width, spec.arena.height
        if not (0 <= g.position[0] <= w and 0 <= g.position[1] <= h):
            problems.append(f"{where}.position: {list(g.position)} lies outside the arena")
            continue
        problems += g.pose_problems(spec, where)
    return problems


def box_clearance(spec: SceneSpec, box_name: str | None = None, agent_name: str | None = None) -> float:
    """Half the narrowest gap a box passes through with its agent behind it [m]."""
    box = spec.box(box_name)
    return max(0.5 * min(box.size), spec.agent(agent_name).radius)


def dead_ends(spec: SceneSpec) -> list[str]:
    """Problems when the goal (and each of `goals`) cannot be reached through gaps at least as wide
    as the clearance."""
    problems = _dead_ends(spec, spec.goal, "goal") if spec.goal is not None else []
    for i, g in enumerate(spec.goals):
        problems += [p for p in _dead_ends(spec, g, f"goals[{i}]") if p not in problems]
    return problems


def _dead_ends(spec: SceneSpec, g: Goal, where: str) -> list[str]:
    cell = grid_cell(spec)
    agent = spec.agent(g.agent_name(spec))
    walk = OccupancyGrid.of(spec, cell, boxes=True)
    walk_labels = walk.components(agent.radius * _GRID_SLACK)
    start = _component_at(walk, walk_labels, agent.position)
    if start == 0:
        return [f"agents ({agent.name}): starts in a gap narrower than its diameter"]
    walkable = walk_labels == start

    if g.moves_agent:
        reached = (walkable & g.reach_cells(walk, agent.radius)).any()
        return [] if reached else [g.unreachable(where, agent.name)]

    static = OccupancyGrid.of(spec, cell, boxes=False)
    cmap = static.clearance()
    reasons = []
    for name in g.moved_boxes(spec):
        box = spec.box(name)
        reach = 0.5 * math.hypot(*box.size) + agent.radius + 2 * cell
        if not (walkable & walk.near(box.position, reach)).any():
            reasons.append(f"agent '{agent.name}' cannot get to box '{name}'")
            continue
        clear = box_clearance(spec, name, agent.name)
        labels = static.components(clear * _GRID_SLACK, cmap)
        comp = _component_at(static, labels, box.position)
        if comp == 0:
            reasons.append(f"box '{name}' starts in a gap narrower than {2 * clear:.2f} m")
            continue
        if (labels == comp)[g.reach_cells(static, agent.radius)].any():
            return []
        reasons.append(f"box '{name}' cannot reach the goal region through gaps at least {2 * clear:.2f} m wide")
    return [f"{where}: dead end — {'; '.join(reasons)}"]


def _component_at(grid: OccupancyGrid, labels: np.ndarray, point) -> int:
    """The label at `point`, or the most common one within two cells (grid rounding)."""
    label = int(labels[grid.index(point)])
    if label:
        return label
    near = labels[grid.near(point, 2.0 * grid.cell)]
    near = near[near > 0]
    return int(np.bincount(near).argmax()) if near.size else 0

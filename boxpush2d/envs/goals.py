"""Goal measures shared by observations, rewards and termination: one place for the geometry."""

from __future__ import annotations

import math

from boxpush2d.physics.world import World, point_in_polygon
from boxpush2d.scenes.geometry import centroid, wrap_angle
from boxpush2d.scenes.spec import SceneSpec


def goal_box_name(spec: SceneSpec) -> str | None:
    g = spec.goal
    if g is None or not spec.boxes:
        return None
    if g.kind in ("agent_reach", "touch_target"):
        return spec.boxes[0].name
    return spec.box(g.box).name if g.kind != "box_outside_circle" else spec.boxes[0].name


def goal_point(spec: SceneSpec) -> tuple[float, float]:
    g = spec.goal
    if g.kind in ("box_pose", "agent_reach"):
        return tuple(g.position)
    if g.kind == "touch_target":
        return tuple(g.target.position)
    if g.kind == "box_in_region":
        return tuple(centroid(g.polygon))
    return tuple(g.center)


def _eligible_boxes(spec: SceneSpec) -> list[str]:
    g = spec.goal
    return list(g.boxes) if g.boxes else [b.name for b in spec.boxes]


def goal_distance(spec: SceneSpec, world: World, agent: str) -> float:
    """d^t [m]: what forward progress shrinks."""
    g = spec.goal
    if g.kind in ("agent_reach", "touch_target"):
        x, y, _ = world.pose(agent)
        return math.dist((x, y), goal_point(spec))
    if g.kind == "box_outside_circle":
        return min(max(0.0, g.radius - math.dist(world.pose(n)[:2], g.center)) for n in _eligible_boxes(spec))
    x, y, _ = world.pose(spec.box(g.box).name)
    return math.dist((x, y), goal_point(spec))


def orientation_error(spec: SceneSpec, world: World) -> float:
    """phi(j, g) [rad]: signed angle from the box's x-axis to the goal orientation, 0 if ignored."""
    g = spec.goal
    if g.kind != "box_pose" or g.angle is None:
        return 0.0
    phi = wrap_angle(g.angle - world.pose(spec.box(g.box).name)[2])
    if g.symmetric:  # a box turned by pi looks the same
        phi = wrap_angle(2.0 * phi) / 2.0
    return phi


def box_outside(spec: SceneSpec, world: World) -> str | None:
    """The first eligible box whose centre has left the circle (box_outside_circle goals)."""
    g = spec.goal
    for name in _eligible_boxes(spec):
        if math.dist(world.pose(name)[:2], g.center) > g.radius:
            return name
    return None


def is_finished(spec: SceneSpec, world: World, agent: str, touched_target: bool) -> bool:
    g = spec.goal
    if g is None:
        return False
    if g.kind == "touch_target":
        return touched_target
    if g.kind == "box_outside_circle":
        return box_outside(spec, world) is not None
    if g.kind == "box_in_region":
        x, y, _ = world.pose(spec.box(g.box).name)
        return point_in_polygon(x, y, g.polygon)
    if goal_distance(spec, world, agent) > g.tolerance.position:
        return False
    return g.kind == "agent_reach" or g.angle is None or abs(orientation_error(spec, world)) <= g.tolerance.angle

"""The scene schema: a scene is plain, validated, serialisable data.

Units are SI: metres, kilograms, seconds, radians; angles counter-clockwise from +x in the
`world` frame, whose origin is the arena's lower-left corner.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

import yaml
from pydantic import Field, model_validator

from boxpush2d.config import Closed
from boxpush2d.scenes.geometry import point_in_polygon
from boxpush2d.scenes.goals import (
    GOAL_KINDS,
    AgentReachGoal,
    BoxInRegionGoal,
    BoxOutsideCircleGoal,
    BoxPoseGoal,
    Goal,
    Target,
    Tolerance,
    TouchTargetGoal,
    make_goal,
)
from boxpush2d.scenes.units import (
    MAX_ANGLE,
    MIN_FEATURE,
    Angle,
    Color,
    Feature,
    Friction,
    Mass,
    Polygon,
    PosFloat,
    Side,
    Size2,
    Speed,
    Vec2,
)


class Arena(Closed):
    width: Side  # [m] at most MAX_ARENA_SIDE
    """Inner width along x [m]; the walls lie outside it."""
    height: Side  # [m] at most MAX_ARENA_SIDE
    """Inner height along y [m]; the walls lie outside it."""
    wall_thickness: Feature = 1.0  # [m] walls lie outside [0, width] x [0, height]
    """Thickness of the four border walls [m], built outside [0, width] x [0, height]."""


class Zone(Closed):
    """A floor region with its own friction; later zones lie over earlier ones."""

    name: str
    """Name of the zone (shown by the name overlay)."""
    polygon: Polygon
    """Outline of the zone as a list of at least 3 [x, y] points [m] in the world frame."""
    friction: Friction
    """Coulomb floor friction coefficient in the zone, 0-2 (dimensionless)."""


class Floor(Closed):
    friction: Friction = 0.5
    """Coulomb floor friction coefficient where no zone lies, 0-2 (dimensionless)."""
    zones: tuple[Zone, ...] = ()
    """Regions of their own friction; a later zone lies over an earlier one."""


class Agent(Closed):
    name: str = "agent"
    """Unique name of the agent, used by goals and in trajectories."""
    position: Vec2
    """Start position [x, y] of the agent's centre [m]."""
    angle: Angle = 0.0  # [rad], within +-MAX_ANGLE
    """Start heading [rad], counter-clockwise from +x."""
    radius: Feature = 0.5  # [m]
    """Radius of the agent's disc [m]."""
    mass: Mass = 10.0  # [kg]
    """Mass [kg]; floor friction on it is friction x mass x g."""
    max_force: Annotated[float, Field(gt=0, le=1e8)] = 400.0  # [N] the drive's force limit
    """Force limit of the drive that servos the agent's velocity [N]; heavy boxes slow it down."""
    max_speed: Speed = 3.0  # [m/s]
    """Speed the drive commands at full action [m/s]."""
    max_angular_speed: Speed = 3.0  # [rad/s]
    """Turn rate the drive commands at full action [rad/s]."""
    friction: Friction = 0.5  # contact friction against other bodies
    """Contact friction of the agent against boxes, obstacles and walls, 0-2."""
    tag: str = "agent"
    """Tag that rays report when they hit the agent."""
    color: Color = (40, 110, 220)
    """Fill colour: an RGB triple 0-255, e.g. [40, 110, 220]."""


class Box(Closed):
    name: str = "box"
    """Unique name of the box, used by goals and in trajectories."""
    position: Vec2
    """Start position [x, y] of the box's centre [m]."""
    angle: Angle = 0.0  # [rad], within +-MAX_ANGLE
    """Start orientation [rad], counter-clockwise from +x."""
    size: Size2  # [m] along the box's x and y axes
    """Side lengths [along x, along y] of the box in its own frame [m]."""
    mass: Mass = 10.0  # [kg]
    """Mass [kg]; floor friction resists it with friction x mass x g."""
    friction: Friction = 0.5  # contact friction of its sides; floor friction comes from the floor
    """Contact friction of the box's sides, 0-2; its floor friction comes from the floor."""
    tag: str = "box"
    """Tag that rays report when they hit the box."""
    color: Color = (235, 140, 40)
    """Fill colour: an RGB triple 0-255, e.g. [235, 140, 40]."""


class Obstacle(Closed):
    """A static obstacle: a rectangle (`position`, `size`, `angle`) or a convex `polygon`."""

    name: str
    """Name of the obstacle (shown by the name overlay and in validation messages)."""
    position: Vec2 | None = None
    """Centre [x, y] of a rectangular obstacle [m] (with `size`; not with `polygon`)."""
    size: Size2 | None = None
    """Side lengths [along x, along y] of a rectangular obstacle [m]."""
    angle: Angle = 0.0  # [rad], within +-MAX_ANGLE
    """Orientation of a rectangular obstacle [rad], counter-clockwise from +x."""
    polygon: Polygon | None = None
    """Outline of a convex obstacle as a list of at least 3 [x, y] points [m] (instead of position and size)."""
    friction: Friction = 0.5
    """Contact friction of the obstacle's sides, 0-2."""
    tag: str = "obstacle"
    """Tag that rays report when they hit the obstacle."""
    color: Color = (110, 110, 110)
    """Fill colour: an RGB triple 0-255, e.g. [110, 110, 110]."""

    @model_validator(mode="after")
    def _one_shape(self) -> Obstacle:
        rect = self.position is not None or self.size is not None
        if self.polygon is not None and rect:
            raise ValueError("give either 'polygon' or 'position' and 'size', not both")
        if self.polygon is None and (self.position is None or self.size is None):
            raise ValueError("a rectangle needs both 'position' and 'size' (or give 'polygon')")
        return self


class SceneSpec(Closed):
    """A whole scene. Serialise with :meth:`to_yaml`; build physics with `physics.World(spec)`."""

    name: str
    """Name of the scene (catalog name, or the family's)."""
    arena: Arena
    """The walled rectangle everything lies in."""
    floor: Floor = Floor()
    """Floor friction and its zones."""
    agents: Annotated[tuple[Agent, ...], Field(min_length=1)]
    """The agents (at least one); the envs drive the first."""
    boxes: tuple[Box, ...] = ()
    """The movable boxes."""
    obstacles: tuple[Obstacle, ...] = ()
    """The static obstacles: rectangles or convex polygons."""
    goal: Goal | None = None
    """The task's goal, which the envs use."""
    # Further box_pose goals, one per box, for scenes where several boxes each have their own pose
    # (the animation process delivers them in turn); `goal` stays the goal that the envs use.
    goals: tuple[Goal, ...] = ()
    """Further box_pose goals, one per box, that the animation delivers in turn after `goal`."""
    animation_tolerance: Tolerance | None = None
    """Where `boxpush2d animate` settles each box, tighter than the goals' training tolerance
    (default 0.05 m / 0.05 rad; `animate --settle-tolerance` overrides it)."""
    meta: dict[str, Any] = {}  # provenance, e.g. the family, parameters and seed that made it
    """Free-form provenance, e.g. the family, parameters and seed that made the scene."""

    @model_validator(mode="after")
    def _finite_meta(self) -> SceneSpec:
        bad = _non_finite(self.meta, "meta")
        if bad:
            raise ValueError(f"{bad}: must be a finite number (got NaN or infinity)")
        return self

    def to_dict(self) -> dict[str, Any]:
        data = self.model_dump(mode="json", exclude_none=True)
        if not data.get("goals"):
            data.pop("goals", None)  # scenes of one goal serialise as before
        return data

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.to_dict(), sort_keys=False, default_flow_style=None, width=100)

    # --- look-ups by name -------------------------------------------------------------------
    def agent(self, name: str | None = None) -> Agent:
        return _by_name(self.agents, name, "agent")

    def box(self, name: str | None = None) -> Box:
        return _by_name(self.boxes, name, "box")

    def friction_at(self, x: float, y: float) -> float:
        """The floor's friction coefficient at (x, y): the last zone listed that holds the point, else the floor's."""
        for z in reversed(self.floor.zones):
            if point_in_polygon(x, y, z.polygon):
                return z.friction
        return self.floor.friction

    def goal_box(self) -> Box | None:
        if self.goal is None or not self.boxes:
            return None
        return self.box(self.goal.box_name(self))

    def box_goals(self) -> tuple[Goal, ...]:
        """Every box_pose goal of the scene: `goal` (when it is one) and then `goals`."""
        first = (self.goal,) if isinstance(self.goal, BoxPoseGoal) else ()
        return first + self.goals

    def replace(self, **changes: Any) -> SceneSpec:
        """A validated copy with top-level fields replaced."""
        return SceneSpec.model_validate({**dict(self), **changes})


def _non_finite(value: Any, where: str) -> str | None:
    if isinstance(value, float) and not math.isfinite(value):
        return where
    if isinstance(value, dict):
        return next((w for k, v in value.items() if (w := _non_finite(v, f"{where}.{k}"))), None)
    if isinstance(value, list | tuple):
        return next((w for i, v in enumerate(value) if (w := _non_finite(v, f"{where}[{i}]"))), None)
    return None


def _by_name(items: tuple[Any, ...], name: str | None, kind: str) -> Any:
    if not items:
        raise KeyError(f"the scene has no {kind}")
    if name is None:
        return items[0]
    for item in items:
        if item.name == name:
            return item
    raise KeyError(f"no {kind} named '{name}'; known: {', '.join(i.name for i in items)}")


# The schema's names, wherever they are defined, importable from here.
__all__ = [
    "GOAL_KINDS", "MAX_ANGLE", "MIN_FEATURE", "Agent", "AgentReachGoal", "Angle", "BoxInRegionGoal",
    "BoxOutsideCircleGoal", "BoxPoseGoal", "TouchTargetGoal", "Arena", "Box", "Color", "Feature", "Floor",
    "Friction", "Goal", "Mass", "Obstacle", "Polygon", "PosFloat", "SceneSpec", "Side", "Size2", "Speed",
    "Target", "Tolerance", "Vec2", "Zone", "make_goal",
]  # fmt: skip

"""The scene schema: a scene is plain, validated, serialisable data.

Units are SI: metres, kilograms, seconds, radians; angles counter-clockwise from +x in the
`world` frame, whose origin is the arena's lower-left corner.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import yaml
from pydantic import Field, model_serializer, model_validator

from boxpush2d.config import MAX_ARENA_SIDE, Closed, unknown_name_message

PosFloat = Annotated[float, Field(gt=0)]
# Bounds that keep a user's number from deciding a huge allocation (grids and rays are sized from
# the arena) or a meaningless one (an angle of 1e20 rad has no float resolution left).
MAX_ANGLE = 4 * math.pi  # [rad]
Side = Annotated[float, Field(gt=0, le=MAX_ARENA_SIDE)]
Angle = Annotated[float, Field(ge=-MAX_ANGLE, le=MAX_ANGLE)]  # [rad]
# Physical ranges outside which no env can simulate the scene (a 1e-9 m wall forces a 1e-10 s step).
MIN_FEATURE = 0.01  # [m] the thinnest box side, wall, obstacle side or agent radius
Feature = Annotated[float, Field(ge=MIN_FEATURE, le=MAX_ARENA_SIDE)]  # [m]
Speed = Annotated[float, Field(gt=0, le=100.0)]  # [m/s] or [rad/s]
Mass = Annotated[float, Field(gt=0, le=1e6)]  # [kg]
Friction = Annotated[float, Field(ge=0.0, le=2.0)]  # Coulomb coefficient, dimensionless
Vec2 = tuple[float, float]
Size2 = tuple[Feature, Feature]
Polygon = Annotated[tuple[Vec2, ...], Field(min_length=3)]
Color = tuple[
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
]

GOAL_KINDS = ("box_pose", "agent_reach", "touch_target", "box_outside_circle", "box_in_region")


class Arena(Closed):
    width: Side  # [m] at most MAX_ARENA_SIDE
    height: Side  # [m] at most MAX_ARENA_SIDE
    wall_thickness: Feature = 1.0  # [m] walls lie outside [0, width] x [0, height]


class Zone(Closed):
    """A floor region with its own friction; later zones lie over earlier ones."""

    name: str
    polygon: Polygon
    friction: Friction


class Floor(Closed):
    friction: Friction = 0.5
    zones: tuple[Zone, ...] = ()


class Agent(Closed):
    name: str = "agent"
    position: Vec2
    angle: Angle = 0.0  # [rad], within +-MAX_ANGLE
    radius: Feature = 0.5  # [m]
    mass: Mass = 10.0  # [kg]
    max_force: Annotated[float, Field(gt=0, le=1e8)] = 400.0  # [N] the drive's force limit
    max_speed: Speed = 3.0  # [m/s]
    max_angular_speed: Speed = 3.0  # [rad/s]
    friction: Friction = 0.5  # contact friction against other bodies
    tag: str = "agent"
    color: Color = (40, 110, 220)


class Box(Closed):
    name: str = "box"
    position: Vec2
    angle: Angle = 0.0  # [rad], within +-MAX_ANGLE
    size: Size2  # [m] along the box's x and y axes
    mass: Mass = 10.0  # [kg]
    friction: Friction = 0.5  # contact friction of its sides; floor friction comes from the floor
    tag: str = "box"
    color: Color = (235, 140, 40)


class Obstacle(Closed):
    """A static obstacle: a rectangle (`position`, `size`, `angle`) or a convex `polygon`."""

    name: str
    position: Vec2 | None = None
    size: Size2 | None = None
    angle: Angle = 0.0  # [rad], within +-MAX_ANGLE
    polygon: Polygon | None = None
    friction: Friction = 0.5
    tag: str = "obstacle"
    color: Color = (110, 110, 110)

    @model_validator(mode="after")
    def _one_shape(self) -> Obstacle:
        rect = self.position is not None or self.size is not None
        if self.polygon is not None and rect:
            raise ValueError("give either 'polygon' or 'position' and 'size', not both")
        if self.polygon is None and (self.position is None or self.size is None):
            raise ValueError("a rectangle needs both 'position' and 'size' (or give 'polygon')")
        return self


class Target(Closed):
    """A square object the agent must touch (exploration); it is a sensor, not a wall."""

    position: Vec2
    size: Size2 = (3.0, 3.0)
    tag: str = "target"


class Tolerance(Closed):
    position: PosFloat = 0.5  # [m] epsilon_p
    angle: PosFloat = 0.26  # [rad] epsilon_phi


_GOAL_FIELDS: dict[str, tuple[set[str], set[str]]] = {
    # kind: (required, optional)
    "box_pose": ({"position"}, {"box", "angle", "tolerance", "symmetric"}),
    "agent_reach": ({"position"}, {"agent", "tolerance"}),
    "touch_target": ({"target"}, {"agent"}),
    "box_outside_circle": ({"center", "radius"}, {"boxes"}),
    "box_in_region": ({"polygon"}, {"box"}),
}


class Goal(Closed):
    kind: Literal["box_pose", "agent_reach", "touch_target", "box_outside_circle", "box_in_region"]
    box: str | None = None  # default: the first box
    agent: str | None = None  # default: the first agent
    boxes: tuple[str, ...] | None = None  # box_outside_circle: which boxes count (default all)
    position: Vec2 | None = None
    angle: Angle | None = None  # omitted: orientation is ignored (epsilon_phi -> infinity)
    symmetric: bool = False  # a box's pose also matches when turned by pi
    tolerance: Tolerance = Tolerance()
    target: Target | None = None
    center: Vec2 | None = None
    radius: PosFloat | None = None
    polygon: Polygon | None = None

    @model_validator(mode="before")
    @classmethod
    def _fields_of_kind(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        if "kind" in data and data["kind"] not in _GOAL_FIELDS:
            raise ValueError("kind: " + unknown_name_message("goal kind", str(data["kind"]), GOAL_KINDS))
        required, optional = _GOAL_FIELDS[data["kind"]]
        allowed = sorted(required | optional | {"kind"})
        missing = sorted(k for k in required if data.get(k) is None)
        extra = sorted(k for k in data if k in cls.model_fields and k not in allowed)
        problems = []
        if missing:
            problems.append(f"kind '{data['kind']}' needs {', '.join(missing)}")
        if extra:
            problems.append(
                f"kind '{data['kind']}' does not use {', '.join(extra)}; its keys are: {', '.join(allowed)}"
            )
        if problems:
            raise ValueError("; ".join(problems))
        return data

    @model_serializer(mode="wrap")
    def _only_fields_of_kind(self, handler):
        required, optional = _GOAL_FIELDS[self.kind]
        keep = required | optional | {"kind"}
        return {k: v for k, v in handler(self).items() if k in keep}


class SceneSpec(Closed):
    """A whole scene. Serialise with :meth:`to_yaml`; build physics with `physics.World(spec)`."""

    name: str
    arena: Arena
    floor: Floor = Floor()
    agents: Annotated[tuple[Agent, ...], Field(min_length=1)]
    boxes: tuple[Box, ...] = ()
    obstacles: tuple[Obstacle, ...] = ()
    goal: Goal | None = None
    # Further box_pose goals, one per box, for scenes where several boxes each have their own pose
    # (the animation process delivers them in turn); `goal` stays the goal that the envs use.
    goals: tuple[Goal, ...] = ()
    meta: dict[str, Any] = {}  # provenance, e.g. the family, parameters and seed that made it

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

    def goal_box(self) -> Box | None:
        if self.goal is None or not self.boxes:
            return None
        return self.box(self.goal.box)

    def box_goals(self) -> tuple[Goal, ...]:
        """Every box_pose goal of the scene: `goal` (when it is one) and then `goals`."""
        first = (self.goal,) if self.goal is not None and self.goal.kind == "box_pose" else ()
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

"""The goal kinds of the scene schema: one closed model per kind, each with only its own keys and
owning what the kind means everywhere: its point, the distance d^t that progress shrinks, the
orientation error, the finished test, its sensor region, its drawing, its checks and its planning
region. `Goal` is their union, told apart by `kind`; callers ask the goal, never its kind.

A new kind is a subclass of :class:`GoalBase` added to `GOAL_CLASSES` (tests enumerate it).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal, NamedTuple, Protocol

import numpy as np
from pydantic import BeforeValidator, ConfigDict, Field, TypeAdapter, model_validator

from boxpush2d.config import Closed, unknown_name_message
from boxpush2d.scenes.geometry import (
    centroid,
    inside_arena,
    obstacle_polygon,
    point_in_polygon,
    polygons_overlap,
    rect_polygon,
    target_polygon,
    wrap_angle,
)
from boxpush2d.scenes.units import Angle, Polygon, PosFloat, Size2, Vec2

if TYPE_CHECKING:
    from boxpush2d.physics.world import World
    from boxpush2d.scenes.occupancy import OccupancyGrid
    from boxpush2d.scenes.spec import SceneSpec


class Tolerance(Closed):
    position: PosFloat = 0.5  # [m] epsilon_p
    """Distance within which a position counts as reached, epsilon_p [m]."""
    angle: PosFloat = 0.26  # [rad] epsilon_phi
    """Angle within which an orientation counts as reached, epsilon_phi [rad]."""


class Target(Closed):
    """A square object the agent must touch (exploration); it is a sensor, not a wall."""

    position: Vec2
    """Centre [x, y] of the target square [m]."""
    size: Size2 = (3.0, 3.0)
    """Side lengths [along x, along y] of the target [m]."""
    tag: str = "target"
    """Tag that rays report when they hit the target."""


# --- what a goal hands to the physics, the renderers and the batched kernel --------------------
class Disc(NamedTuple):
    """A goal sensor region: the disc within which a position counts as reached."""

    center: Vec2
    radius: float


class Region(NamedTuple):
    """A goal sensor region: a polygon to bring a box into."""

    polygon: tuple[Vec2, ...]


class GoalCanvas(Protocol):
    """What a renderer draws goals with (render/frames.py and render/viewer.py); each kind's `draw`
    says which marks make it up."""

    def tolerance(self, center: Vec2, radius: float, bold: bool) -> None:
        """The circle within which a position counts as reached."""

    def pose(self, outline: np.ndarray, position: Vec2, angle: float, arrow: float) -> None:
        """A box at its goal pose: its outline there and an arrow of length `arrow` along its x-axis."""

    def target(self, polygon: np.ndarray) -> None:
        """The square the agent must touch."""

    def region(self, polygon: tuple[Vec2, ...]) -> None:
        """The region a box must be brought into."""

    def circle(self, center: Vec2, radius: float) -> None:
        """The circle a box must be pushed out of."""


_DEFAULT_TOLERANCE = Tolerance()


class KernelGoal(NamedTuple):
    """A goal as the batched kernel's per-world numbers (envs/kernels.goal_tests reads `code`)."""

    code: int
    tolerance: tuple[float, float] = (_DEFAULT_TOLERANCE.position, _DEFAULT_TOLERANCE.angle)
    angle: float | None = None
    symmetric: bool = False
    center: Vec2 = (0.0, 0.0)
    radius: float = 0.0
    region: tuple[Vec2, ...] | None = None
    eligible: tuple[str, ...] | None = None  # the boxes that may finish it, where it is one of several


def _missing_box(spec: SceneSpec, kind: str) -> list[str]:
    return [] if spec.boxes else [f"goal.kind: '{kind}' needs a box, but the scene has none"]


def _box_ref(spec: SceneSpec, name: str | None) -> list[str]:
    names = [b.name for b in spec.boxes]
    if name is None or name in names:
        return []
    return [f"goal.box: no box named '{name}'; boxes: {', '.join(names) or 'none'}"]


def _agent_ref(spec: SceneSpec, name: str | None) -> list[str]:
    names = [a.name for a in spec.agents]
    if name is None or name in names:
        return []
    return [f"goal.agent: no agent named '{name}'; agents: {', '.join(names)}"]


def _point_problems(spec: SceneSpec, field: str, p: Vec2) -> list[str]:
    if 0 <= p[0] <= spec.arena.width and 0 <= p[1] <= spec.arena.height:
        return []
    return [f"goal.{field}: {list(p)} lies outside the arena"]


def _kind_required(schema: dict[str, Any]) -> None:
    # `kind` has a default so that code can write BoxPoseGoal(position=...); a file must name it
    schema["required"] = ["kind", *schema.get("required", [])]


class GoalBase(Closed):
    """What every goal kind answers. Distances are [m], angles [rad]; `world` is a physics.World."""

    model_config = ConfigDict(json_schema_extra=_kind_required)

    code: ClassVar[int]  # the kind's number in the batched kernel (envs/kernels.goal_tests)
    moves_agent: ClassVar[bool] = False  # reached by the agent itself: no box is pushed
    oriented: ClassVar[bool] = False  # has an orientation that `randomize.goal_angle` may draw

    @model_validator(mode="before")
    @classmethod
    def _fields_of_kind(cls, data: Any) -> Any:
        """Name the kind and its keys when a key of another kind is given or one of its own is missing
        (this runs before Closed's check of unknown keys)."""
        if not isinstance(data, dict):
            return data
        kind = cls.model_fields["kind"].default
        allowed = sorted(cls.model_fields)
        missing = sorted(k for k, f in cls.model_fields.items() if f.is_required() and data.get(k) is None)
        extra = sorted(k for k in data if k in GOAL_KEYS and k not in cls.model_fields)
        problems = []
        if missing:
            problems.append(f"kind '{kind}' needs {', '.join(missing)}")
        if extra:
            problems.append(f"kind '{kind}' does not use {', '.join(extra)}; its keys are: {', '.join(allowed)}")
        if problems:
            raise ValueError("; ".join(problems))
        return data

    # --- measures --------------------------------------------------------------------------
    def point(self) -> tuple[float, float]:
        """The goal's point [m] (observations point at it)."""
        raise NotImplementedError

    def box_name(self, spec: SceneSpec) -> str | None:
        """The box that observations and box rays follow; None in a scene without boxes."""
        return spec.boxes[0].name if spec.boxes else None

    def agent_name(self, spec: SceneSpec) -> str:
        """The agent the goal is about (the one the envs drive)."""
        return spec.agent(None).name

    def distance(self, spec: SceneSpec, world: World, agent: str) -> float:
        """d^t [m]: what forward progress shrinks."""
        raise NotImplementedError

    def orientation(self) -> float | None:
        """The goal orientation [rad] of the box; None where orientation does not count."""
        return None

    def orientation_error(self, spec: SceneSpec, world: World) -> float:
        """phi(j, g) [rad]: signed angle from the box's x-axis to the goal orientation, 0 if ignored."""
        return 0.0

    def finished(self, spec: SceneSpec, world: World, agent: str, touched_target: bool) -> bool:
        """Whether the episode is won; `touched_target`: the agent touched the target this step."""
        raise NotImplementedError

    def outcome(self, spec: SceneSpec, world: World) -> dict[str, Any]:
        """Extra info of a step (`info` keys) that only this kind reports."""
        return {}

    def episode_extras(self, spec: SceneSpec, outcome: dict[str, Any]) -> dict[str, Any]:
        """Extra per-episode metrics of this kind, from the last step's `outcome` keys."""
        return {}

    # --- shapes ----------------------------------------------------------------------------
    def target_square(self) -> Target | None:
        """The square the agent must touch, a sensor body of the world; None for other kinds."""
        return None

    def sensor_region(self) -> Disc | Region | None:
        """The goal's sensor shape in the world and in the camera's picture; None if it has none."""
        return None

    def draw(self, canvas: GoalCanvas, spec: SceneSpec) -> None:
        """Draw the goal's marks with a renderer's canvas."""
        raise NotImplementedError

    def kernel(self, spec: SceneSpec) -> KernelGoal:
        """The goal as the batched kernel's numbers."""
        return KernelGoal(self.code)

    # --- checks and planning -----------------------------------------------------------------
    def placement_problems(self, spec: SceneSpec) -> list[str]:
        """Where the goal lies outside the arena."""
        return []

    def reference_problems(self, spec: SceneSpec) -> list[str]:
        """Names of boxes and agents that the scene lacks, and a goal pose that cannot be taken."""
        return []

    def moved_boxes(self, spec: SceneSpec) -> list[str]:
        """The boxes that may finish the goal (any one of them); none when the agent finishes it."""
        return []

    def reach_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray:
        """The cells of `grid` that the mover (a box, or the agent) must reach: the dead-end check."""
        raise NotImplementedError

    def planning_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray | None:
        """The cells a shortest path of the mover ends in (path optimality); None: no single optimum."""
        return self.reach_cells(grid, agent_radius)

    def unreachable(self, where: str, agent: str) -> str:
        """The dead-end message of a goal that the agent itself cannot reach (`moves_agent` kinds)."""
        return f"{where}: dead end — agent '{agent}' cannot reach the goal"


class BoxPoseGoal(GoalBase):
    """Bring a box to a position, and an orientation when `angle` is given."""

    code: ClassVar[int] = 0
    oriented: ClassVar[bool] = True
    kind: Literal["box_pose"] = "box_pose"
    """The goal kind: bring a box to a pose."""
    box: str | None = None  # default: the first box
    """Name of the box the goal is about; default: the first box."""
    position: Vec2
    """The goal position [x, y] of the box's centre [m]."""
    angle: Angle | None = None  # omitted: orientation is ignored (epsilon_phi -> infinity)
    """The box's goal orientation [rad]; omitted, orientation does not count."""
    symmetric: bool = False  # a box's pose also matches when turned by pi
    """The orientation also matches turned by pi (for boxes whose two ends look alike)."""
    tolerance: Tolerance = Tolerance()
    """How close counts as reached: position [m] and angle [rad]."""

    def point(self) -> tuple[float, float]:
        return tuple(self.position)

    def box_name(self, spec: SceneSpec) -> str | None:
        return spec.box(self.box).name if spec.boxes else None

    def distance(self, spec: SceneSpec, world: World, agent: str) -> float:
        x, y, _ = world.pose(spec.box(self.box).name)
        return math.dist((x, y), self.point())

    def orientation(self) -> float | None:
        return self.angle

    def orientation_error(self, spec: SceneSpec, world: World) -> float:
        if self.angle is None:
            return 0.0
        phi = wrap_angle(self.angle - world.pose(spec.box(self.box).name)[2])
        if self.symmetric:  # a box turned by pi looks the same
            phi = wrap_angle(2.0 * phi) / 2.0
        return phi

    def finished(self, spec: SceneSpec, world: World, agent: str, touched_target: bool) -> bool:
        if self.distance(spec, world, agent) > self.tolerance.position:
            return False
        return self.angle is None or abs(self.orientation_error(spec, world)) <= self.tolerance.angle

    def sensor_region(self) -> Disc:
        return Disc(self.position, self.tolerance.position)

    def draw(self, canvas: GoalCanvas, spec: SceneSpec) -> None:
        canvas.tolerance(self.position, self.tolerance.position, bold=False)
        if self.angle is not None:
            size = spec.box(self.box).size
            canvas.pose(rect_polygon(self.position, size, self.angle), self.position, self.angle, 0.6 * size[0])

    def kernel(self, spec: SceneSpec) -> KernelGoal:
        tol = (self.tolerance.position, self.tolerance.angle)
        return KernelGoal(self.code, tol, self.angle, self.symmetric if self.angle is not None else False)

    def placement_problems(self, spec: SceneSpec) -> list[str]:
        return _point_problems(spec, "position", self.position)

    def reference_problems(self, spec: SceneSpec) -> list[str]:
        problems = _missing_box(spec, self.kind) + _box_ref(spec, self.box)
        return problems or self.pose_problems(spec, "goal")

    def pose_problems(self, spec: SceneSpec, where: str) -> list[str]:
        """Where the box at its goal pose (with an orientation) leaves the arena or meets an obstacle."""
        if self.angle is None:
            return []
        pose_poly = rect_polygon(self.position, spec.box(self.box).size, self.angle)
        problems = []
        if not inside_arena(pose_poly, spec):
            problems.append(f"{where}: the box at its goal pose lies (partly) outside the arena")
        for i, o in enumerate(spec.obstacles):
            if polygons_overlap(pose_poly, obstacle_polygon(o)):
                problems.append(f"{where}: the box at its goal pose overlaps obstacles[{i}] ({o.name})")
        return problems

    def moved_boxes(self, spec: SceneSpec) -> list[str]:
        return [spec.box(self.box).name]

    def reach_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray:
        return grid.near(self.position, self.tolerance.position)


class _AgentGoal(GoalBase):
    """A goal the agent reaches itself: its `agent` (each kind declares the field, after `kind`)
    is what the envs drive and what d^t measures from."""

    moves_agent: ClassVar[bool] = True

    def agent_name(self, spec: SceneSpec) -> str:
        return spec.agent(self.agent).name

    def distance(self, spec: SceneSpec, world: World, agent: str) -> float:
        x, y, _ = world.pose(agent)
        return math.dist((x, y), self.point())

    def reference_problems(self, spec: SceneSpec) -> list[str]:
        return _agent_ref(spec, self.agent)


class AgentReachGoal(_AgentGoal):
    """Bring the agent to a position."""

    code: ClassVar[int] = 1
    kind: Literal["agent_reach"] = "agent_reach"
    """The goal kind: bring the agent to a position."""
    agent: str | None = None  # default: the first agent
    """Name of the agent the goal is about; default: the first agent."""
    position: Vec2
    """The goal position [x, y] of the agent's centre [m]."""
    tolerance: Tolerance = Tolerance()
    """How close counts as reached: position [m] (its angle is not used)."""

    def point(self) -> tuple[float, float]:
        return tuple(self.position)

    def finished(self, spec: SceneSpec, world: World, agent: str, touched_target: bool) -> bool:
        return self.distance(spec, world, agent) <= self.tolerance.position

    def sensor_region(self) -> Disc:
        return Disc(self.position, self.tolerance.position)

    def draw(self, canvas: GoalCanvas, spec: SceneSpec) -> None:
        canvas.tolerance(self.position, self.tolerance.position, bold=True)

    def kernel(self, spec: SceneSpec) -> KernelGoal:
        return KernelGoal(self.code, (self.tolerance.position, self.tolerance.angle))

    def placement_problems(self, spec: SceneSpec) -> list[str]:
        return _point_problems(spec, "position", self.position)

    def reach_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray:
        return grid.near(self.position, self.tolerance.position)

    def unreachable(self, where: str, agent: str) -> str:
        return f"{where}: dead end — agent '{agent}' cannot reach {list(self.position)}"


class TouchTargetGoal(_AgentGoal):
    """Touch a target square with the agent (exploration)."""

    code: ClassVar[int] = 2
    kind: Literal["touch_target"] = "touch_target"
    """The goal kind: touch a target square."""
    agent: str | None = None  # default: the first agent
    """Name of the agent the goal is about; default: the first agent."""
    target: Target
    """The square the agent must touch."""

    def point(self) -> tuple[float, float]:
        return tuple(self.target.position)

    def finished(self, spec: SceneSpec, world: World, agent: str, touched_target: bool) -> bool:
        return touched_target

    def target_square(self) -> Target:
        return self.target

    def draw(self, canvas: GoalCanvas, spec: SceneSpec) -> None:
        canvas.target(target_polygon(self.target))

    def placement_problems(self, spec: SceneSpec) -> list[str]:
        return (
            [] if inside_arena(target_polygon(self.target), spec) else ["goal.target: lies (partly) outside the arena"]
        )

    def reach_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray:
        t = self.target
        return grid.inside(rect_polygon(t.position, (t.size[0] + 2 * agent_radius, t.size[1] + 2 * agent_radius)))

    def planning_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray:
        t = self.target
        return grid.near(t.position, 0.5 * max(t.size) + agent_radius)

    def unreachable(self, where: str, agent: str) -> str:
        return f"{where}.target: dead end — agent '{agent}' cannot reach the target"


class BoxOutsideCircleGoal(GoalBase):
    """Push any one of some boxes out of a circle (the variable-mass task: which box is chosen)."""

    code: ClassVar[int] = 4
    kind: Literal["box_outside_circle"] = "box_outside_circle"
    """The goal kind: push a box out of a circle."""
    boxes: tuple[str, ...] | None = None  # which boxes count (default all)
    """The names of the boxes that count (default: all)."""
    center: Vec2
    """Centre [x, y] of the circle [m]."""
    radius: PosFloat
    """Radius of the circle [m]."""

    def point(self) -> tuple[float, float]:
        return tuple(self.center)

    def eligible(self, spec: SceneSpec) -> list[str]:
        return list(self.boxes) if self.boxes else [b.name for b in spec.boxes]

    def distance(self, spec: SceneSpec, world: World, agent: str) -> float:
        return min(max(0.0, self.radius - math.dist(world.pose(n)[:2], self.center)) for n in self.eligible(spec))

    def box_outside(self, spec: SceneSpec, world: World) -> str | None:
        """The first eligible box whose centre has left the circle."""
        for name in self.eligible(spec):
            if math.dist(world.pose(name)[:2], self.center) > self.radius:
                return name
        return None

    def finished(self, spec: SceneSpec, world: World, agent: str, touched_target: bool) -> bool:
        return self.box_outside(spec, world) is not None

    def outcome(self, spec: SceneSpec, world: World) -> dict[str, Any]:
        return {"box_outside": self.box_outside(spec, world)}

    def episode_extras(self, spec: SceneSpec, outcome: dict[str, Any]) -> dict[str, Any]:
        out = {"box_outside": outcome.get("box_outside")}
        if out["box_outside"] is not None:
            masses = {b.name: b.mass for b in spec.boxes}
            out["pushed_heavy"] = masses[out["box_outside"]] == max(masses.values())
        return out

    def draw(self, canvas: GoalCanvas, spec: SceneSpec) -> None:
        canvas.circle(self.center, self.radius)

    def kernel(self, spec: SceneSpec) -> KernelGoal:
        return KernelGoal(self.code, center=self.center, radius=self.radius, eligible=tuple(self.eligible(spec)))

    def placement_problems(self, spec: SceneSpec) -> list[str]:
        return _point_problems(spec, "center", self.center)

    def reference_problems(self, spec: SceneSpec) -> list[str]:
        names = [b.name for b in spec.boxes]
        unknown = [n for n in self.boxes or () if n not in names]
        return _missing_box(spec, self.kind) + [
            f"goal.boxes: no box named '{n}'; boxes: {', '.join(names)}" for n in unknown
        ]

    def moved_boxes(self, spec: SceneSpec) -> list[str]:
        return self.eligible(spec)

    def reach_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray:
        return grid.outside_circle(self.center, self.radius)

    def planning_cells(self, grid: OccupancyGrid, agent_radius: float) -> None:
        return None  # any box may go: no single optimum


class BoxInRegionGoal(GoalBase):
    """Bring a box's centre into a polygonal region."""

    code: ClassVar[int] = 3
    kind: Literal["box_in_region"] = "box_in_region"
    """The goal kind: bring a box into a region."""
    box: str | None = None  # default: the first box
    """Name of the box the goal is about; default: the first box."""
    polygon: Polygon
    """The region, a list of at least 3 [x, y] points [m]."""

    def point(self) -> tuple[float, float]:
        return tuple(centroid(self.polygon))

    def box_name(self, spec: SceneSpec) -> str | None:
        return spec.box(self.box).name if spec.boxes else None

    def distance(self, spec: SceneSpec, world: World, agent: str) -> float:
        x, y, _ = world.pose(spec.box(self.box).name)
        return math.dist((x, y), self.point())

    def finished(self, spec: SceneSpec, world: World, agent: str, touched_target: bool) -> bool:
        x, y, _ = world.pose(spec.box(self.box).name)
        return point_in_polygon(x, y, self.polygon)

    def sensor_region(self) -> Region:
        return Region(self.polygon)

    def draw(self, canvas: GoalCanvas, spec: SceneSpec) -> None:
        canvas.region(self.polygon)

    def kernel(self, spec: SceneSpec) -> KernelGoal:
        return KernelGoal(self.code, region=self.polygon)

    def placement_problems(self, spec: SceneSpec) -> list[str]:
        inside = inside_arena(np.asarray(self.polygon, dtype=float), spec)
        return [] if inside else ["goal.polygon: lies (partly) outside the arena"]

    def reference_problems(self, spec: SceneSpec) -> list[str]:
        return _missing_box(spec, self.kind) + _box_ref(spec, self.box)

    def moved_boxes(self, spec: SceneSpec) -> list[str]:
        return [spec.box(self.box).name]

    def reach_cells(self, grid: OccupancyGrid, agent_radius: float) -> np.ndarray:
        return grid.inside(self.polygon)


GOAL_CLASSES: tuple[type[GoalBase], ...] = (
    BoxPoseGoal,
    AgentReachGoal,
    TouchTargetGoal,
    BoxOutsideCircleGoal,
    BoxInRegionGoal,
)
GOAL_BY_KIND: dict[str, type[GoalBase]] = {c.model_fields["kind"].default: c for c in GOAL_CLASSES}
GOAL_KINDS = tuple(GOAL_BY_KIND)
GOAL_KEYS = frozenset(k for c in GOAL_CLASSES for k in c.model_fields)


def _known_kind(data: Any) -> Any:
    """An unknown or missing kind names the allowed kinds (before the union picks a class by kind)."""
    if not isinstance(data, dict | GoalBase):
        raise ValueError(f"expected a mapping with a kind, one of: {', '.join(sorted(GOAL_KINDS))}")
    if isinstance(data, dict):
        if "kind" not in data:
            raise ValueError(f"kind: required, one of: {', '.join(sorted(GOAL_KINDS))}")
        kind = data["kind"]
        if not isinstance(kind, str) or kind not in GOAL_BY_KIND:
            raise ValueError("kind: " + unknown_name_message("goal kind", str(kind), GOAL_KINDS))
    return data


Goal = Annotated[
    BoxPoseGoal | AgentReachGoal | TouchTargetGoal | BoxOutsideCircleGoal | BoxInRegionGoal,
    Field(discriminator="kind"),
    BeforeValidator(_known_kind),
]
"""A goal of any kind, told apart by its `kind` key."""

_GOAL_ADAPTER: TypeAdapter[Goal] = TypeAdapter(Goal)


def make_goal(data: dict[str, Any] | GoalBase) -> GoalBase:
    """A goal from plain data such as `{"kind": "agent_reach", "position": (1, 2)}` (ValidationError if bad)."""
    return _GOAL_ADAPTER.validate_python(data)

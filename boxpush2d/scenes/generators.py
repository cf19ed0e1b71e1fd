"""Procedural scene families. Each takes typed parameters and an RNG and returns a valid SceneSpec.

`generate(family, rng, params)` resamples until :func:`check_scene` passes, within a bounded number
of tries, and raises :class:`SceneGenerationError` naming the family, parameters and last problems.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import AfterValidator, Field, ValidationError

from boxpush2d.config import Closed, format_validation_error, parse_model, unknown_name_message
from boxpush2d.errors import ConfigError, SceneGenerationError
from boxpush2d.scenes.builder import SceneBuilder
from boxpush2d.scenes.geometry import rect_polygon
from boxpush2d.scenes.spec import PosFloat, SceneSpec, Side, Size2, Vec2
from boxpush2d.scenes.validation import check_scene

ArenaSize = tuple[Side, Side]  # [m] width, height; each at most config.MAX_ARENA_SIDE

BOX_LEVELS = tuple(range(1, 12))  # LV1 ... LV11, small to large


def box_level_scale(level: int) -> float:
    """Side-length factor of box size level LV`level`: LV1 x1.0, LV6 x1.5, LV11 x2.0."""
    return 1.0 + 0.1 * (level - 1)


# --------------------------------------------------------------------------------------------
# Box-manipulation study: sparse and dense. Seed 001 gives no floor size, distances, tolerances or
# obstacle sizes: every default below is boxpush2d's choice unless its comment cites the paper.
# --------------------------------------------------------------------------------------------
class BoxSceneParams(Closed):
    arena: ArenaSize = (24.0, 16.0)  # [m] boxpush2d's choice
    box_position: Vec2 = (6.0, 8.0)  # fixed across episodes, as in the paper (section 5); the place is ours
    goal_position: Vec2 = (18.0, 8.0)
    box_angle: float | None = None  # [rad]; None: drawn uniformly
    goal_angle: float | None = None  # [rad]; None: drawn uniformly
    ignore_orientation: bool = False  # goal without an angle (epsilon_phi -> infinity)
    tolerance_position: PosFloat = 0.75  # [m] epsilon_p
    tolerance_angle: PosFloat = 0.35  # [rad] epsilon_phi
    symmetric_goal: bool = False  # the goal pose also matches the box turned by pi
    box_size: Size2 = (
        1.5,
        1.0,
    )  # [m] at LV1; boxpush2d's choice (the paper's box is 6 x 3 x 2 to a 1^3 agent, section 5)
    box_level: Annotated[int, Field(ge=1, le=11)] = 1
    box_mass: PosFloat = 10.0  # [kg]
    agent_radius: PosFloat = 0.5  # [m]
    agent_spawn_radius: tuple[PosFloat, PosFloat] = (1.5, 4.0)  # [m] from the box
    # [rad] half-angle of the spawn arc, centred on the side of the box away from the goal;
    # pi: anywhere around the box, small: already behind it (an easy push)
    agent_spawn_arc: Annotated[float, Field(gt=0, le=math.pi)] = math.pi
    obstacle_layout: Literal["fixed", "random"] = "fixed"
    # [m] centres of a fixed layout of one's own (obstacle_layout fixed), in place of the scene's; each
    # obstacle is obstacle_size times its scale factor (the paper's 6.3.2: fixed places, scaled sizes)
    obstacle_positions: tuple[Vec2, ...] | None = Field(default=None, max_length=40)
    n_random_obstacles: Annotated[int, Field(ge=0, le=40)] = 6
    obstacle_size: Size2 = (1.0, 1.0)  # [m] at scale 1 (dense: rotated to stand across the path)
    obstacle_scale: Literal["none", "CA", "CB"] = "none"  # CA: one factor for all; CB: each its own
    scale_factors: tuple[PosFloat, ...] = (1.0, 2.0, 3.0, 4.0)  # the paper: four sizes, Fig. 12 shows 1 and 4
    friction: Annotated[float, Field(ge=0, le=2)] = 0.5


_SPARSE_ANCHORS = ((12.0, 3.0), (12.0, 13.0), (3.0, 13.5), (21.0, 2.5))
# Three layers between box and goal, staggered so that every layer has a gap off the straight line.
_DENSE_ANCHORS = (
    (9.5, 2.5), (9.5, 8.0), (9.5, 13.5),
    (12.5, 5.0), (12.5, 11.0),
    (15.5, 2.5), (15.5, 8.0), (15.5, 13.5),
)  # fmt: skip


def _scales(p: BoxSceneParams, n: int, rng: np.random.Generator) -> list[float]:
    if p.obstacle_scale == "none":
        return [1.0] * n
    if p.obstacle_scale == "CA":
        return [float(rng.choice(p.scale_factors))] * n
    return [float(f) for f in rng.choice(p.scale_factors, size=n)]


def _box_scene(name: str, anchors, obstacle_size, p: BoxSceneParams, rng) -> SceneBuilder:
    b = SceneBuilder(name, *p.arena, friction=p.friction)
    s = box_level_scale(p.box_level)
    size = (p.box_size[0] * s, p.box_size[1] * s)
    box_angle = p.box_angle if p.box_angle is not None else float(rng.uniform(-math.pi, math.pi))
    b.box(p.box_position, size, box_angle, mass=p.box_mass, name="box")
    if p.obstacle_layout == "fixed":
        positions = list(anchors if p.obstacle_positions is None else p.obstacle_positions)
    else:
        w, h = p.arena
        positions = []
        for _ in range(p.n_random_obstacles):
            pt = b.sample_point(rng, (0, 0, w, h), margin=1.0)
            if pt is not None:
                positions.append(pt)
    for i, (pos, f) in enumerate(zip(positions, _scales(p, len(positions), rng), strict=True)):
        b.obstacle(f"obstacle_{i}", pos, (obstacle_size[0] * f, obstacle_size[1] * f))
    lo, hi = p.agent_spawn_radius
    back = math.atan2(p.box_position[1] - p.goal_position[1], p.box_position[0] - p.goal_position[0])
    for _ in range(200):
        r, a = rng.uniform(lo, hi), back + rng.uniform(-p.agent_spawn_arc, p.agent_spawn_arc)
        pos = (p.box_position[0] + r * math.cos(a), p.box_position[1] + r * math.sin(a))
        w, h = p.arena
        inside = p.agent_radius <= pos[0] <= w - p.agent_radius and p.agent_radius <= pos[1] <= h - p.agent_radius
        if inside and b.circle_free(pos, p.agent_radius, gap=0.1):
            b.agent(pos, float(rng.uniform(-math.pi, math.pi)), radius=p.agent_radius)
            break
    else:
        b.agent((p.agent_radius * 2, p.agent_radius * 2), radius=p.agent_radius)
    goal_angle = None
    if not p.ignore_orientation:
        goal_angle = p.goal_angle if p.goal_angle is not None else float(rng.uniform(-math.pi, math.pi))
    b.set_goal(
        kind="box_pose",
        box="box",
        position=p.goal_position,
        angle=goal_angle,
        tolerance={"position": p.tolerance_position, "angle": p.tolerance_angle},
        symmetric=p.symmetric_goal,
    )
    return b


def sparse(rng: np.random.Generator, p: BoxSceneParams) -> SceneSpec:
    """Objects far apart; the box and goal positions fixed, their orientations random."""
    return _box_scene("sparse", _SPARSE_ANCHORS, p.obstacle_size, p, rng).build()


def dense(rng: np.random.Generator, p: BoxSceneParams) -> SceneSpec:
    """Three layers of obstacles between the box and the goal."""
    size = (p.obstacle_size[0], p.obstacle_size[1] * 2.5)
    return _box_scene("dense", _DENSE_ANCHORS, size, p, rng).build()


# --------------------------------------------------------------------------------------------
# Exploration study: random arena and structured transfer scenes
# --------------------------------------------------------------------------------------------
class ExploreParams(Closed):
    arena: ArenaSize = (50.0, 50.0)  # [m] the paper's 50 x 50 units (section 3.4), read as metres
    n_obstacles: Annotated[int, Field(ge=0, le=60)] = 10
    obstacle_size: PosFloat = 3.0  # [m] square side
    min_spawn_distance: Annotated[float, Field(ge=0)] = 2.0  # [m] free gap around every object
    target_distance: PosFloat = 45.0  # [m] agent-to-target centre distance
    target_size: PosFloat = 3.0  # [m]
    agent_radius: PosFloat = 0.5
    agent_max_speed: PosFloat = 5.0  # [m/s] boxpush2d's choice: the paper gives no speed


def explore(rng: np.random.Generator, p: ExploreParams) -> SceneSpec:
    """Random square obstacles; the target at a fixed distance from the agent."""
    w, h = p.arena
    b = SceneBuilder("explore", w, h)
    half_t = p.target_size / 2
    for _ in range(500):
        agent = b.sample_point(rng, (0, 0, w, h), margin=p.agent_radius + 0.5)
        ang = rng.uniform(-math.pi, math.pi)
        tx = agent[0] + p.target_distance * math.cos(ang)
        ty = agent[1] + p.target_distance * math.sin(ang)
        if half_t + 0.5 <= tx <= w - half_t - 0.5 and half_t + 0.5 <= ty <= h - half_t - 0.5:
            break
    else:
        raise SceneGenerationError(
            f"explore: target_distance {p.target_distance} does not fit in an arena of {w} x {h}"
        )
    b.agent(
        agent,
        float(rng.uniform(-math.pi, math.pi)),
        radius=p.agent_radius,
        max_speed=p.agent_max_speed,
    )
    b.set_goal(kind="touch_target", target={"position": (tx, ty), "size": (p.target_size, p.target_size)})
    side = p.obstacle_size
    for i in range(p.n_obstacles):
        for _ in range(200):
            c = b.sample_point(rng, (0, 0, w, h), margin=side / 2)
            if b.rect_free(c, (side, side), gap=p.min_spawn_distance):
                b.obstacle(f"obstacle_{i}", c, (side, side))
                break
    return b.build()


class _WalkerParams(Closed):
    """What every structured exploration scene shares: the target and the agent."""

    target_size: PosFloat = 3.0  # [m]
    agent_radius: PosFloat = 0.5  # [m]
    agent_max_speed: PosFloat = 5.0  # [m/s] boxpush2d's choice: the paper gives no speed


class CorridorParams(_WalkerParams):
    length: PosFloat = 60.0  # [m]
    width: PosFloat = 6.0  # [m]


def _corridor(name: str, rng, p: CorridorParams) -> SceneSpec:
    b = SceneBuilder(name, p.length, p.width)
    y = p.width / 2
    jitter = max(0.0, p.width / 2 - p.agent_radius - 0.3)
    b.agent(
        (2.0, y + rng.uniform(-jitter, jitter)),
        0.0,
        radius=p.agent_radius,
        max_speed=p.agent_max_speed,
    )
    t = min(p.target_size, p.width - 0.2)
    b.set_goal(kind="touch_target", target={"position": (p.length - t / 2 - 0.5, y), "size": (t, t)})
    return b.build()


def corridor(rng: np.random.Generator, p: CorridorParams) -> SceneSpec:
    """A long corridor; the target at its far end."""
    return _corridor("corridor", rng, p)


class TightCorridorParams(CorridorParams):
    width: PosFloat = 2.5


def corridor_tight(rng: np.random.Generator, p: TightCorridorParams) -> SceneSpec:
    """The corridor, only a little wider than the agent."""
    return _corridor("corridor_tight", rng, p)


class RoomsParams(_WalkerParams):
    arena: ArenaSize = (40.0, 20.0)
    wall_thickness: PosFloat = 1.0
    gap: PosFloat = 3.0  # [m] the opening between the rooms


def rooms(rng: np.random.Generator, p: RoomsParams) -> SceneSpec:
    """Two rooms joined by an opening in the wall between them; agent in one, target in the other."""
    w, h = p.arena
    b = SceneBuilder("rooms", w, h)
    x0, x1 = w / 2 - p.wall_thickness / 2, w / 2 + p.wall_thickness / 2
    gy = float(rng.uniform(p.gap / 2 + 1.0, h - p.gap / 2 - 1.0))
    b.wall(x0, 0, x1, gy - p.gap / 2, "wall_lower")
    b.wall(x0, gy + p.gap / 2, x1, h, "wall_upper")
    b.agent(b.sample_point(rng, (0, 0, x0, h), margin=1.5), float(rng.uniform(-math.pi, math.pi)),
            radius=p.agent_radius, max_speed=p.agent_max_speed)  # fmt: skip
    t = p.target_size
    b.set_goal(
        kind="touch_target",
        target={"position": b.sample_point(rng, (x1, 0, w, h), margin=t / 2 + 0.5), "size": (t, t)},
    )
    return b.build()


class TurnParams(_WalkerParams):
    arena: ArenaSize = (30.0, 30.0)
    width: PosFloat = 6.0  # [m] corridor width


def turn(rng: np.random.Generator, p: TurnParams) -> SceneSpec:
    """A corridor along the bottom that turns 90 degrees left, up the right side."""
    w, h = p.arena
    b = SceneBuilder("turn", w, h)
    b.wall(0, p.width, w - p.width, h, "inner_block")
    y = p.width / 2
    b.agent((2.0, y + rng.uniform(-1, 1)), 0.0, radius=p.agent_radius, max_speed=p.agent_max_speed)
    t = min(p.target_size, p.width - 0.2)
    b.set_goal(kind="touch_target", target={"position": (w - p.width / 2, h - t / 2 - 0.5), "size": (t, t)})
    return b.build()


class CrossroadParams(_WalkerParams):
    arena: ArenaSize = (40.0, 40.0)
    width: PosFloat = 6.0
    exit: Literal["random", "left", "straight", "right"] = "random"


def crossroad(rng: np.random.Generator, p: CrossroadParams) -> SceneSpec:
    """Two corridors crossing; the agent enters from the bottom, the target waits at one exit."""
    w, h = p.arena
    b = SceneBuilder("crossroad", w, h)
    cx0, cx1 = (w - p.width) / 2, (w + p.width) / 2
    cy0, cy1 = (h - p.width) / 2, (h + p.width) / 2
    b.wall(0, 0, cx0, cy0, "block_sw")
    b.wall(cx1, 0, w, cy0, "block_se")
    b.wall(0, cy1, cx0, h, "block_nw")
    b.wall(cx1, cy1, w, h, "block_ne")
    b.agent(
        (w / 2 + rng.uniform(-1, 1), 2.0),
        math.pi / 2,
        radius=p.agent_radius,
        max_speed=p.agent_max_speed,
    )
    exit_ = p.exit if p.exit != "random" else str(rng.choice(["left", "straight", "right"]))
    t = min(p.target_size, p.width - 0.2)
    pos = {
        "left": (t / 2 + 0.5, h / 2),
        "straight": (w / 2, h - t / 2 - 0.5),
        "right": (w - t / 2 - 0.5, h / 2),
    }
    b.set_goal(kind="touch_target", target={"position": pos[exit_], "size": (t, t)})
    return b.build(meta={"exit": exit_})


# --------------------------------------------------------------------------------------------
# Physics-aware study: friction bands and variable mass
# --------------------------------------------------------------------------------------------
class FrictionBandsParams(Closed):
    arena: ArenaSize = (16.0, 8.0)  # [m] boxpush2d's choice: seed 000 gives no floor size
    low_friction: Annotated[float, Field(ge=0, le=2)] = 0.2
    high_friction: Annotated[float, Field(ge=0, le=2)] = 0.8
    start_band: Literal["low", "high"] = "low"
    box_size: Size2 = (1.0, 1.0)
    box_mass: PosFloat = 10.0
    region_size: Size2 = (3.0, 2.5)  # [m] the target region
    # [m] least distance from the band boundary to the region's near edge (the far wall keeps 0.3):
    # a region far from the boundary makes a detour over the start band differ from the straight push
    region_gap: Annotated[float, Field(ge=0.3)] = 0.3
    agent_radius: PosFloat = 0.4


def friction_bands(rng: np.random.Generator, p: FrictionBandsParams) -> SceneSpec:
    """Two horizontal bands (low friction below, high above); the target region on the other band.

    The straight line from box to region crosses between bands early; a path that stays on the
    low band for longer is longer but cheaper, so energy-aware and baseline policies can differ.
    """
    w, h = p.arena
    mid = h / 2
    b = SceneBuilder("friction_bands", w, h, friction=p.high_friction)
    b.zone("low_band", [(0, 0), (w, 0), (w, mid), (0, mid)], p.low_friction)
    b.zone("high_band", [(0, mid), (w, mid), (w, h), (0, h)], p.high_friction)
    start_lo, start_hi = (0.0, mid) if p.start_band == "low" else (mid, h)
    goal_lo, goal_hi = (mid, h) if p.start_band == "low" else (0.0, mid)
    rw, rh = p.region_size
    gap = p.region_gap
    if mid < rh + gap + 0.3 or mid < 2.4 or w < rw + 7.0:
        raise SceneGenerationError(
            f"friction_bands: arena {w:g} x {h:g} m is too small for its bands and region {rw:g} x {rh:g} m "
            f"{gap:g} m from the band boundary (each band, half the arena's height, needs at least "
            f"max(region height + region_gap + 0.3, 2.4) m and the width at least region width + 7 m)"
        )
    by = float(rng.uniform(start_lo + 1.2, start_hi - 1.2))
    bx = float(rng.uniform(2.5, 4.0))
    b.box((bx, by), p.box_size, float(rng.uniform(-math.pi, math.pi)), mass=p.box_mass)
    rx = float(rng.uniform(w - rw / 2 - 2.5, w - rw / 2 - 0.5))
    near, far = (gap, 0.3) if p.start_band == "low" else (0.3, gap)  # the boundary is at goal_lo when low
    ry = float(rng.uniform(goal_lo + rh / 2 + near, goal_hi - rh / 2 - far))
    region = [
        (rx - rw / 2, ry - rh / 2),
        (rx + rw / 2, ry - rh / 2),
        (rx + rw / 2, ry + rh / 2),
        (rx - rw / 2, ry + rh / 2),
    ]
    ax = b.sample_point(
        rng,
        (0.5, start_lo, bx, start_hi),
        margin=p.agent_radius + 0.1,
        free_radius=p.agent_radius,
        gap=0.2,
    )
    b.agent(
        ax or (1.0, (start_lo + start_hi) / 2),
        float(rng.uniform(-math.pi, math.pi)),
        radius=p.agent_radius,
    )
    b.set_goal(kind="box_in_region", box="box", polygon=region)
    return b.build()


VARIABLE_MASS_CONFIGURATIONS = 16  # 2 choices (light box left/right) for each of 4 facings


class VariableMassParams(Closed):
    arena: ArenaSize = (12.0, 12.0)
    circle_radius: PosFloat = 4.0  # [m]
    box_distance: PosFloat = 2.0  # [m] from the agent (the circle's centre)
    box_size: Size2 = (1.0, 1.0)
    light_mass: PosFloat = 10.0  # [kg]
    heavy_mass: PosFloat = 50.0  # [kg]
    configuration: Annotated[int, Field(ge=0, lt=VARIABLE_MASS_CONFIGURATIONS)] = 0
    # drawn at every reset from these instead (boxpush2d's option: seed 000 trains one policy per
    # configuration, on 10 of the 16 picked at random, and reports no held-out test)
    configurations: (
        Annotated[list[Annotated[int, Field(ge=0, lt=VARIABLE_MASS_CONFIGURATIONS)]], Field(min_length=1)] | None
    ) = None
    facing: Annotated[int, Field(ge=0, le=3)] | None = None  # None: drawn from the 4 facings
    friction: Annotated[float, Field(ge=0, le=2)] = 0.5
    agent_radius: PosFloat = 0.4


def light_on_left(configuration: int, facing: int) -> bool:
    """Bit `facing` of the configuration index: 1 puts the light box on the agent's left."""
    return bool((configuration >> facing) & 1)


def variable_mass(rng: np.random.Generator, p: VariableMassParams) -> SceneSpec:
    """The agent at the centre of a circle, a light and a heavy box either side of it."""
    w, h = p.arena
    c = (w / 2, h / 2)
    b = SceneBuilder("variable_mass", w, h, friction=p.friction)
    configuration = p.configuration if p.configurations is None else int(rng.choice(p.configurations))
    facing = p.facing if p.facing is not None else int(rng.integers(4))
    heading = facing * math.pi / 2
    left = (
        c[0] + p.box_distance * math.cos(heading + math.pi / 2),
        c[1] + p.box_distance * math.sin(heading + math.pi / 2),
    )
    right = (
        c[0] + p.box_distance * math.cos(heading - math.pi / 2),
        c[1] + p.box_distance * math.sin(heading - math.pi / 2),
    )
    light, heavy = (left, right) if light_on_left(configuration, facing) else (right, left)
    b.box(light, p.box_size, heading, mass=p.light_mass, name="light_box", color=(240, 190, 80))
    b.box(heavy, p.box_size, heading, mass=p.heavy_mass, name="heavy_box", color=(150, 80, 30))
    b.agent(c, heading, radius=p.agent_radius)
    b.set_goal(kind="box_outside_circle", center=c, radius=p.circle_radius)
    return b.build(meta={"configuration": configuration, "facing": facing})


# --------------------------------------------------------------------------------------------
# Animation: a randomised family of furnished rooms for generalist push and navigate policies
# --------------------------------------------------------------------------------------------
def _ordered(r: tuple[float, float]) -> tuple[float, float]:
    if r[0] > r[1]:
        raise ValueError(f"a range [low, high] needs low <= high, got {list(r)}")
    return r


Range = Annotated[tuple[Annotated[float, Field(ge=0)], Annotated[float, Field(ge=0)]], AfterValidator(_ordered)]
Count = Annotated[
    tuple[Annotated[int, Field(ge=0, le=20)], Annotated[int, Field(ge=0, le=20)]], AfterValidator(_ordered)
]
Chance = Annotated[float, Field(ge=0, le=1)]
FrictionRange = Annotated[
    tuple[Annotated[float, Field(ge=0, le=2)], Annotated[float, Field(ge=0, le=2)]], AfterValidator(_ordered)
]


class FurnishedRoomParams(Closed):
    """Every range is [low, high], drawn uniformly per scene. The defaults span the catalog's rooms
    (living room, library, storeroom) and more: smaller and larger agents and boxes, light and heavy."""

    width: Range = (12.0, 26.0)  # [m] of the room
    height: Range = (9.0, 18.0)  # [m]
    wall_pieces: Count = (3, 7)  # sofas, bookshelves, desks, tv stands, cupboards along the walls
    free_pieces: Count = (2, 6)  # tables, armchairs, shelves, columns, pallets standing in the room
    clutter: Count = (1, 6)  # plants, bins, side tables, stools
    zones: Count = (0, 2)  # rugs and carpets with a friction of their own
    floor_friction: FrictionRange = (0.3, 0.6)
    zone_friction: FrictionRange = (0.2, 0.9)
    agent_radius: Range = (0.32, 0.6)  # [m]
    agent_mass: Range = (40.0, 90.0)  # [kg]
    agent_max_force: Range = (400.0, 900.0)  # [N]; raised where the box would be too heavy to push
    agent_max_speed: Range = (1.0, 2.5)  # [m/s]
    box_short_side: Range = (0.6, 1.1)  # [m]
    box_long_side: Range = (0.6, 1.8)  # [m] at least the short side
    box_mass: Range = (5.0, 40.0)  # [kg]
    goal_distance: Range = (1.0, 5.5)  # [m] box to goal: a waypoint leg (up to ~4 m) or a final leg
    oriented: Chance = 0.5  # chance that the goal has an orientation
    symmetric: Chance = 0.3  # chance that an oriented goal also matches the box turned by pi
    tolerance_position: Range = (0.5, 0.75)  # [m] epsilon_p
    tolerance_angle: Range = (0.26, 0.35)  # [rad] epsilon_phi
    agent_spawn_radius: Range = (1.2, 5.0)  # [m] from the box
    # [rad] half-angle of the spawn arc, centred on the side of the box away from the goal
    agent_spawn_arc: Annotated[float, Field(gt=0, le=math.pi)] = math.pi
    push_force_margin: Annotated[float, Field(ge=1)] = 1.5  # max_force >= this x mu x m_box x g
    # chance that a room is a store room of aisles instead: long racks in parallel along its longer
    # side, the box anywhere, as close as `aisle_box_gap` to a rack or a wall, its goal mostly along
    # the aisle (the legs the animation planner gives in warehouses, shops and server halls)
    aisle_room: Chance = 0.0
    aisle_racks: Count = (2, 6)  # as many as fit across the room
    aisle_width: Range = (1.8, 3.6)  # [m] between racks; at least the box's short side and the agent
    aisle_box_gap: Range = (0.05, 0.5)  # [m] the box's start to the nearest rack or wall


G = 9.81  # [m/s^2]
# (kind, long side [m], short side [m]): the catalog's pieces, their sizes drawn from these ranges.
_WALL_PIECES = (
    ("sofa", (1.8, 3.2), (0.8, 1.0)),
    ("bookshelf", (1.2, 4.0), (0.4, 0.8)),
    ("tv_stand", (1.5, 3.0), (0.5, 0.8)),
    ("desk", (1.4, 2.6), (0.7, 1.2)),
    ("cupboard", (1.0, 2.0), (0.5, 0.9)),
)
_FREE_PIECES = (  # the last flag: turned at any angle (else along the room's axes)
    ("coffee_table", (1.2, 2.4), (0.6, 1.0), False),
    ("armchair", (0.9, 1.4), (0.9, 1.4), True),
    ("reading_table", (1.6, 3.0), (0.9, 1.6), False),
    ("shelf", (2.0, 6.0), (0.6, 0.8), False),
    ("column", (0.4, 0.8), (0.4, 0.8), False),
    ("pallet", (1.0, 1.6), (0.8, 1.2), False),
)
_CLUTTER = (("plant", (0.4, 1.0)), ("bin", (0.3, 0.8)), ("side_table", (0.5, 0.8)), ("stool", (0.3, 0.5)))
_FURNITURE_COLOR = (120, 100, 80)


def _draw(rng: np.random.Generator, r: tuple[float, float]) -> float:
    """A value drawn uniformly from the range, to the millimetre (scene files stay readable)."""
    return round(float(rng.uniform(r[0], r[1])), 3) if r[1] > r[0] else float(r[0])


def _angle(rng: np.random.Generator) -> float:
    return round(float(rng.uniform(-math.pi, math.pi)), 4)


def _count(rng: np.random.Generator, r: tuple[int, int]) -> int:
    return int(rng.integers(r[0], r[1] + 1))


def _place(b: SceneBuilder, rng, name: str, centre, size, angle: float, gap: float) -> bool:
    """Adds obstacle `name` when it lies in the arena and `gap` away from everything placed."""
    centre = (round(centre[0], 3), round(centre[1], 3))
    poly = rect_polygon(centre, size, angle)
    w, h = b.arena.width, b.arena.height
    if poly[:, 0].min() < 0 or poly[:, 1].min() < 0 or poly[:, 0].max() > w or poly[:, 1].max() > h:
        return False
    if not b.rect_free(centre, size, angle, gap=gap):
        return False
    b.obstacle(name, centre, size, angle)
    return True


def _wall_piece(b: SceneBuilder, rng, i: int, passage: float) -> None:
    """A piece standing against one of the four walls, its long side along it."""
    kind, long_r, short_r = _WALL_PIECES[int(rng.integers(len(_WALL_PIECES)))]
    w, h = b.arena.width, b.arena.height
    for _ in range(20):
        side = int(rng.integers(4))  # south, east, north, west
        along = w if side in (0, 2) else h
        long_, short = min(_draw(rng, long_r), 0.6 * along), _draw(rng, short_r)
        t = _draw(rng, (long_ / 2, along - long_ / 2))
        off = short / 2 + _draw(rng, (0.0, 0.1))  # flush or nearly
        centre, size = {0: ((t, off), (long_, short)), 1: ((w - off, t), (short, long_)),
                        2: ((t, h - off), (long_, short)), 3: ((off, t), (short, long_))}[side]  # fmt: skip
        if _place(b, rng, f"{kind}_{i}", centre, size, 0.0, passage):
            return


def _free_piece(b: SceneBuilder, rng, i: int, passage: float) -> None:
    """A piece standing in the room, at least `passage` from everything else."""
    kind, long_r, short_r, any_angle = _FREE_PIECES[int(rng.integers(len(_FREE_PIECES)))]
    w, h = b.arena.width, b.arena.height
    for _ in range(20):
        size = (min(_draw(rng, long_r), 0.5 * max(w, h)), _draw(rng, short_r))
        if kind == "column":
            size = (size[0], size[0])
        angle = _angle(rng) if any_angle else float(rng.integers(2)) * math.pi / 2
        centre = (_draw(rng, (0, w)), _draw(rng, (0, h)))
        if _place(b, rng, f"{kind}_{i}", centre, size, angle, passage):
            return


def _clutter(b: SceneBuilder, rng, i: int, gap: float) -> None:
    """A small object anywhere: a plant, a bin, a side table, a stool."""
    kind, side_r = _CLUTTER[int(rng.integers(len(_CLUTTER)))]
    w, h = b.arena.width, b.arena.height
    for _ in range(20):
        s = _draw(rng, side_r)
        centre = (_draw(rng, (0, w)), _draw(rng, (0, h)))
        if _place(b, rng, f"{kind}_{i}", centre, (s, s), _angle(rng), gap):
            return


def _rug(b: SceneBuilder, rng, i: int, friction: tuple[float, float]) -> None:
    """A rectangular floor zone (rug, carpet) of 20-60% of the room's sides, with its own friction."""
    w, h = b.arena.width, b.arena.height
    zw, zh = round(w * float(rng.uniform(0.2, 0.6)), 3), round(h * float(rng.uniform(0.2, 0.6)), 3)
    x0, y0 = _draw(rng, (0, w - zw)), _draw(rng, (0, h - zh))
    b.zone(f"rug_{i}", [(x0, y0), (x0 + zw, y0), (x0 + zw, y0 + zh), (x0, y0 + zh)], _draw(rng, friction))


def _goal_point(b: SceneBuilder, at, d: float, a: float, half_diag: float) -> tuple[float, float] | None:
    """The goal `d` m from the box at `at` in direction `a` (to the millimetre), when the box fits
    there in the arena with a hair to spare; else None."""
    g = (round(at[0] + d * math.cos(a), 3), round(at[1] + d * math.sin(a), 3))
    m = half_diag + 0.05
    inside = m <= g[0] <= b.arena.width - m and m <= g[1] <= b.arena.height - m
    return g if inside and b.circle_free(g, half_diag, gap=0.05) else None


def _box_and_goal(b: SceneBuilder, rng, p: FurnishedRoomParams, half_diag: float, radius: float):
    """The box's place, free by the agent's radius all round, and its goal 1-5.5 m away in any
    direction; (None, None) when none is found."""
    w, h = b.arena.width, b.arena.height
    for _ in range(100):
        at = b.sample_point(rng, (0, 0, w, h), margin=half_diag + 0.2)
        at = at and (round(at[0], 3), round(at[1], 3))
        if at is None or not b.circle_free(at, half_diag, gap=radius):
            continue
        d, a = _draw(rng, p.goal_distance), _angle(rng)
        g = _goal_point(b, at, d, a, half_diag)
        if g is not None:
            return at, g
    return None, None


def _along(rng, axis: float) -> float:
    """An angle along the aisles (either way, within 0.3 rad) half the time, else any angle."""
    if rng.random() < 0.5:
        return round(axis + float(rng.integers(2)) * math.pi + float(rng.uniform(-0.3, 0.3)), 4)
    return _angle(rng)


def _aisles(b: SceneBuilder, rng, p: FurnishedRoomParams, passage: float, size) -> float:
    """Racks in parallel along the room's longer side, `aisle_width` apart, each with an open end
    (the way round) and sometimes one end against the wall; then a pallet or column and some clutter.
    Returns the aisles' direction [rad]."""
    w, h = b.arena.width, b.arena.height
    horizontal = w >= h
    along, across = (w, h) if horizontal else (h, w)
    narrow = max(p.aisle_width[0], passage, min(size) + 0.3)
    wide = max(p.aisle_width[1], narrow)
    end = (max(passage, max(size) + 0.6), 4.0)  # [m] the way round a rack's open end
    cursor = _draw(rng, (narrow, wide))
    for i in range(_count(rng, p.aisle_racks)):
        t = _draw(rng, (0.6, 1.0))
        if cursor + t + narrow > across:
            break
        gaps = [_draw(rng, end), _draw(rng, end)]
        if rng.random() < 0.3:  # one end against the wall: the only way round is the other
            gaps[int(rng.integers(2))] = 0.01  # (a hair from it: nothing passes)
        length = along - sum(gaps)
        a, c = gaps[0] + length / 2, cursor + t / 2
        centre, dims = ((a, c), (length, t)) if horizontal else ((c, a), (t, length))
        _place(b, rng, f"rack_{i}", centre, dims, 0.0, 0.0)
        cursor += t + _draw(rng, (narrow, wide))
    for i in range(_count(rng, (0, 2))):
        _free_piece(b, rng, i, max(passage, min(size) + 0.2))
    for i in range(_count(rng, (0, 3))):
        _clutter(b, rng, i, passage)
    return 0.0 if horizontal else math.pi / 2


def _aisle_box_and_goal(b: SceneBuilder, rng, p: FurnishedRoomParams, size, angle: float, axis: float):
    """The box in an aisle (within 1 m of a piece), `aisle_box_gap` from what is nearest, and its goal
    1-5.5 m away, mostly along the aisles, with the straight way there free for the box's short side
    (a planner's leg); (None, None) when none is found."""
    w, h = b.arena.width, b.arena.height
    half_diag, half_short = 0.5 * math.hypot(*size), 0.5 * min(size)
    for _ in range(200):
        at = b.sample_point(rng, (0, 0, w, h), margin=0.5 * max(size))
        at = at and (round(at[0], 3), round(at[1], 3))
        if at is None:
            continue
        poly = rect_polygon(at, size, angle)
        gap = _draw(rng, p.aisle_box_gap)
        if poly.min() < gap or poly[:, 0].max() > w - gap or poly[:, 1].max() > h - gap:
            continue
        if not b.rect_free(at, size, angle, gap=gap) or b.circle_free(at, half_diag + 1.0):
            continue  # (in the open, more than 1 m from any piece: not in an aisle)
        d = _draw(rng, p.goal_distance)
        a = axis + float(rng.integers(2)) * math.pi + float(rng.normal(0, 0.35)) if rng.random() < 0.7 else _angle(rng)
        g = _goal_point(b, at, d, a, half_diag)
        if g is None:
            continue
        way = np.linspace(at, g, max(2, int(d / 0.25)))[1:]
        if all(b.circle_free(tuple(q), half_short) for q in way):
            return at, g
    return None, None


def furnished_room(rng: np.random.Generator, p: FurnishedRoomParams) -> SceneSpec:
    """A furnished room of random size and layout: one box, its goal pose 1-5.5 m away, an agent."""
    w, h = _draw(rng, p.width), _draw(rng, p.height)
    b = SceneBuilder("furnished_room", w, h, friction=_draw(rng, p.floor_friction))
    for i in range(_count(rng, p.zones)):
        _rug(b, rng, i, p.zone_friction)
    radius = _draw(rng, p.agent_radius)
    short = _draw(rng, p.box_short_side)
    size = (max(short, _draw(rng, p.box_long_side)), short)
    passage = 2.0 * radius + 0.3  # [m] furniture leaves room to walk between
    half_diag = 0.5 * math.hypot(*size)
    axis = _aisles(b, rng, p, passage, size) if p.aisle_room > 0 and rng.random() < p.aisle_room else None
    if axis is None:
        for i in range(_count(rng, p.wall_pieces)):
            _wall_piece(b, rng, i, passage)
        for i in range(_count(rng, p.free_pieces)):
            _free_piece(b, rng, i, max(passage, min(size) + 0.2))
        for i in range(_count(rng, p.clutter)):
            _clutter(b, rng, i, passage)
        box_angle = _angle(rng)
        box_at, goal_at = _box_and_goal(b, rng, p, half_diag, radius)
    else:
        box_angle = _along(rng, axis)
        box_at, goal_at = _aisle_box_and_goal(b, rng, p, size, box_angle, axis)
    if box_at is None:  # generate() draws another room (a box already at its goal would be a free success)
        raise _Redraw("no free place for the box and its goal")
    floor_mu = max([b.friction] + [z.friction for z in b.zones])
    mass = _draw(rng, p.box_mass)
    force = max(_draw(rng, p.agent_max_force), round(p.push_force_margin * floor_mu * mass * G, 1))
    b.box(box_at, size, box_angle, mass=mass, name="box")
    agent = {"radius": radius, "mass": _draw(rng, p.agent_mass), "max_force": force,
             "max_speed": _draw(rng, p.agent_max_speed)}  # fmt: skip
    placed = b.spawn_point(rng, box_at, goal_at, radius, p.agent_spawn_radius, p.agent_spawn_arc)
    if placed is None:  # a corner fallback could put the agent inside a piece of furniture
        raise _Redraw("no free place for the agent round the box")
    b.agent(placed, _angle(rng), **agent)
    oriented = bool(rng.random() < p.oriented)
    b.set_goal(
        kind="box_pose",
        box="box",
        position=goal_at,
        angle=(_angle(rng) if axis is None else _along(rng, axis)) if oriented else None,
        tolerance={"position": _draw(rng, p.tolerance_position), "angle": _draw(rng, p.tolerance_angle)},
        symmetric=oriented and bool(rng.random() < p.symmetric),
    )
    return b.build()


# --------------------------------------------------------------------------------------------
# Registry
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Family:
    name: str
    params: type[Closed]
    make: Callable[[np.random.Generator, Any], SceneSpec]

    @property
    def doc(self) -> str:
        return (self.make.__doc__ or "").strip().splitlines()[0]


FAMILIES: dict[str, Family] = {
    f.name: f
    for f in (
        Family("sparse", BoxSceneParams, sparse),
        Family("dense", BoxSceneParams, dense),
        Family("explore", ExploreParams, explore),
        Family("rooms", RoomsParams, rooms),
        Family("corridor", CorridorParams, corridor),
        Family("corridor_tight", TightCorridorParams, corridor_tight),
        Family("turn", TurnParams, turn),
        Family("crossroad", CrossroadParams, crossroad),
        Family("friction_bands", FrictionBandsParams, friction_bands),
        Family("variable_mass", VariableMassParams, variable_mass),
        Family("furnished_room", FurnishedRoomParams, furnished_room),
    )
}

MAX_TRIES = 100


def family(name: str) -> Family:
    if name not in FAMILIES:
        raise ConfigError([unknown_name_message("scene family", name, list(FAMILIES))])
    return FAMILIES[name]


class _Redraw(Exception):
    """A family's draw found no room for something: generate() draws again (counted as a try)."""


def family_params(name: str, params: dict[str, Any] | Closed | None = None) -> Closed:
    fam = family(name)
    if isinstance(params, fam.params):
        return params
    return parse_model(fam.params, dict(params or {}), source=f"scene_params of '{name}'")


def generate(
    name: str,
    rng: np.random.Generator | int | None = None,
    params: dict[str, Any] | Closed | None = None,
    max_tries: int = MAX_TRIES,
) -> SceneSpec:
    """A valid scene of family `name`, drawn from `rng` alone (an int seeds a new Generator)."""
    fam = family(name)
    p = family_params(name, params)
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    problems: list[str] = []
    for _ in range(max_tries):
        try:
            spec = fam.make(gen, p)
        except ValidationError as err:  # parameters that make a scene the schema refuses
            raise ConfigError(format_validation_error(err, None), f"scene_params of '{name}'") from None
        except _Redraw as err:
            problems = [str(err)]
            continue
        problems = check_scene(spec)
        if not problems:
            meta = {"family": name, "params": p.model_dump(mode="json"), **spec.meta}
            return spec.replace(meta=meta)
    raise SceneGenerationError(
        f"scene family '{name}' produced no valid scene in {max_tries} tries with parameters "
        f"{p.model_dump(mode='json')}; last problems: {'; '.join(problems[:3])}"
    )

"""Property tests over thousands of generated scenes.

For every registered family and for the parameter ranges the studies use, a generated scene must
pass `check_scene`, hold no overlapping solids according to pymunk itself (independently of the
validator's own geometry), keep every object inside the arena, and survive a YAML round trip.

`BOXPUSH2D_PROPERTY_EXAMPLES` sets the number of examples per family test; the parameter tests run a
fifth of that. The default, 150, keeps this file near 75 s on a 2-core machine (each example costs
three `check_scene` runs and two YAML round trips, 5-120 ms by family); set it to 1000 or more for a
thorough run.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
import yaml
from hypothesis import event, given, settings
from hypothesis import strategies as st

from boxpush2d.errors import SceneGenerationError
from boxpush2d.physics import World
from boxpush2d.scenes import FAMILIES, SceneSpec, check_scene, generate, load, save
from boxpush2d.scenes.generators import (
    _CLUTTER,
    _FREE_PIECES,
    _WALL_PIECES,
    VARIABLE_MASS_CONFIGURATIONS,
    BoxSceneParams,
    FrictionBandsParams,
    FurnishedRoomParams,
    VariableMassParams,
    box_level_scale,
)

FURNITURE_KINDS = {k[0] for k in _WALL_PIECES + _FREE_PIECES + _CLUTTER}
EXAMPLES = int(os.environ.get("BOXPUSH2D_PROPERTY_EXAMPLES", "150"))
PARAM_EXAMPLES = max(10, EXAMPLES // 5)
FAMILY_SETTINGS = settings(max_examples=EXAMPLES, deadline=None)
PARAM_SETTINGS = settings(max_examples=PARAM_EXAMPLES, deadline=None)

seeds = st.integers(0, 2**32 - 1)
EPS = 1e-9
SENSOR_KINDS = {"target", "goal"}


# --- independent checks ---------------------------------------------------------------------
def solid_overlaps(world: World, spec: SceneSpec) -> list[str]:
    """Every solid shape that pymunk finds overlapping an agent or a box.

    pymunk also reports shapes that merely touch (contact distance 0); the schema allows touching
    (an agent may stand flush with a wall), so only a penetration deeper than EPS counts.
    """
    found = []
    for name in [a.name for a in spec.agents] + [b.name for b in spec.boxes]:
        for shape in world.body(name).shapes:
            for hit in world.space.shape_query(shape):
                if hit.shape.sensor:
                    continue
                depth = -min((p.distance for p in hit.contact_point_set.points), default=0.0)
                if depth > EPS:
                    found.append(f"{name} overlaps {world.shape_info(hit.shape)} by {depth:.3g} m")
    return found


def outside_arena(world: World, spec: SceneSpec) -> list[str]:
    """Agents, boxes, obstacles and the target whose pymunk bounding box leaves the arena."""
    w, h = spec.arena.width, spec.arena.height
    found = []
    kinds = []
    for shape in world.space.shapes:
        info = world.shape_info(shape)
        assert info is not None
        name, kind, _ = info
        kinds.append(kind)
        if kind in ("wall", "goal"):
            continue
        bb = shape.bb
        if bb.left < -EPS or bb.bottom < -EPS or bb.right > w + EPS or bb.top > h + EPS:
            found.append(f"{kind} {name}: {bb} outside [0, {w}] x [0, {h}]")
    assert kinds.count("agent") == len(spec.agents)
    assert kinds.count("box") == len(spec.boxes)
    assert kinds.count("obstacle") == len(spec.obstacles)
    assert kinds.count("wall") == 4
    return found


def assert_round_trip(spec: SceneSpec, path) -> None:
    save(spec, path)
    assert load(path) == spec
    assert SceneSpec.model_validate(yaml.safe_load(spec.to_yaml())) == spec


def assert_valid(spec: SceneSpec, path=None) -> World:
    assert check_scene(spec) == []
    world = World(spec)
    assert solid_overlaps(world, spec) == []
    assert outside_arena(world, spec) == []
    if path is not None:
        assert_round_trip(spec, path)
    return world


def box_corners(world: World, name: str) -> list[tuple[float, float]]:
    (shape,) = world.body(name).shapes
    body = world.body(name)
    return [tuple(body.local_to_world(v)) for v in shape.get_vertices()]


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    return tmp_path_factory.mktemp("scenes") / "scene.yaml"


# --- every family at its default parameters -------------------------------------------------
@pytest.mark.parametrize("name", list(FAMILIES))
@FAMILY_SETTINGS
@given(seed=seeds)
def test_generated_scene_is_valid(name, seed, scene_file):
    spec = generate(name, seed)
    assert spec.meta["family"] == name
    assert spec.meta["params"] == FAMILIES[name].params().model_dump(mode="json")
    assert_valid(spec, scene_file)


@pytest.mark.parametrize("name", list(FAMILIES))
@settings(max_examples=max(5, EXAMPLES // 50), deadline=None)
@given(seed=seeds)
def test_generation_depends_on_the_seed_alone(name, seed):
    assert generate(name, seed) == generate(name, np.random.default_rng(seed))


# --- box-manipulation study: obstacle scale, box size level, random layout --------------------
@pytest.mark.parametrize("name", ["sparse", "dense"])
@PARAM_SETTINGS
@given(
    seed=seeds,
    scale=st.sampled_from(["CA", "CB"]),
    level=st.integers(1, 11),
    layout=st.sampled_from(["random", "fixed"]),
)
def test_box_scene_parameters(name, seed, scale, level, layout, scene_file):
    params = {"obstacle_scale": scale, "box_level": level, "obstacle_layout": layout}
    try:
        spec = generate(name, seed, params)
    except SceneGenerationError:
        # Large obstacles standing across the dense layers may leave no valid scene.
        if name == "dense":
            event("dense: SceneGenerationError")
            return
        raise
    assert_valid(spec, scene_file)
    p = BoxSceneParams(**params)
    s = box_level_scale(level)
    assert spec.box().size == pytest.approx((p.box_size[0] * s, p.box_size[1] * s))
    base = p.obstacle_size if name == "sparse" else (p.obstacle_size[0], p.obstacle_size[1] * 2.5)
    factors = {o.size[0] / base[0] for o in spec.obstacles}
    for o in spec.obstacles:
        assert o.size[1] / base[1] == pytest.approx(o.size[0] / base[0])
    assert all(any(math.isclose(f, g) for g in p.scale_factors) for f in factors)
    if scale == "CA":
        assert len(factors) <= 1
    if layout == "fixed":
        assert len(spec.obstacles) == (4 if name == "sparse" else 8)
    else:
        assert len(spec.obstacles) <= p.n_random_obstacles


@pytest.mark.parametrize("scale", ["CA", "CB"])
def test_a_fixed_layout_of_ones_own_keeps_its_places_and_scales_its_sizes(scale, scene_file):
    # the box study's 6.3.2: the obstacles at fixed places, their sizes scaled (CA: all by one factor)
    places = [(12.0, 4.0), (12.0, 12.0), (9.0, 8.0 + 4.5), (15.0, 8.0 - 4.5)]
    params = {"obstacle_positions": places, "obstacle_scale": scale, "scale_factors": [1.0, 1.5, 2.0]}
    sizes = set()
    for seed in range(12):
        spec = generate("sparse", seed, params)
        assert_valid(spec, scene_file)
        assert np.allclose([o.position for o in spec.obstacles], places)
        factors = [o.size[0] for o in spec.obstacles]  # obstacle_size (1, 1) at scale 1
        assert all(any(math.isclose(f, g) for g in (1.0, 1.5, 2.0)) for f in factors)
        assert len(set(factors)) == 1 or scale == "CB"
        sizes.add(tuple(factors))
    assert len(sizes) > 1  # drawn per episode
    assert scale == "CA" or any(len(set(f)) > 1 for f in sizes)


# --- exploration study: the curriculum's ranges ---------------------------------------------
def _gap_rect_rect(a_center, a_side, b_center, b_size) -> float:
    """Separation of two axis-aligned rectangles along the better of x and y (SAT)."""
    dx = abs(a_center[0] - b_center[0]) - 0.5 * (a_side + b_size[0])
    dy = abs(a_center[1] - b_center[1]) - 0.5 * (a_side + b_size[1])
    return max(dx, dy)


def _dist_point_rect(p, center, side) -> float:
    dx = max(abs(p[0] - center[0]) - 0.5 * side, 0.0)
    dy = max(abs(p[1] - center[1]) - 0.5 * side, 0.0)
    return math.hypot(dx, dy)


@PARAM_SETTINGS
@given(
    seed=seeds,
    n_obstacles=st.integers(0, 20),
    gap=st.floats(2.0, 6.0),
    target_distance=st.floats(25.0, 45.0),
)
def test_explore_curriculum_ranges(seed, n_obstacles, gap, target_distance, scene_file):
    params = {
        "n_obstacles": n_obstacles,
        "min_spawn_distance": gap,
        "target_distance": target_distance,
    }
    spec = generate("explore", seed, params)
    assert_valid(spec, scene_file)
    agent, target = spec.agent(), spec.goal.target
    assert spec.goal.kind == "touch_target"
    assert math.dist(agent.position, target.position) == pytest.approx(target_distance, abs=1e-6)
    assert len(spec.obstacles) <= n_obstacles
    obstacles = spec.obstacles
    for i, o in enumerate(obstacles):
        side = o.size[0]
        assert o.size == (side, side) == (3.0, 3.0) and o.angle == 0.0
        assert _dist_point_rect(agent.position, o.position, side) >= agent.radius + gap - 1e-6
        assert _gap_rect_rect(o.position, side, target.position, target.size) >= gap - 1e-6
        for other in obstacles[i + 1 :]:
            assert _gap_rect_rect(o.position, side, other.position, other.size) >= gap - 1e-6


# --- physics-aware study: variable mass -----------------------------------------------------
def _light_is_left(spec: SceneSpec) -> bool:
    agent, light = spec.agent(), spec.box("light_box")
    hx, hy = math.cos(agent.angle), math.sin(agent.angle)
    ox, oy = light.position[0] - agent.position[0], light.position[1] - agent.position[1]
    cross = hx * oy - hy * ox
    assert abs(cross) > 1e-6, "the light box is neither left nor right of the agent"
    return cross > 0


def _check_variable_mass(spec: SceneSpec, configuration: int, facing: int) -> None:
    p = VariableMassParams()
    agent = spec.agent()
    light, heavy = spec.box("light_box"), spec.box("heavy_box")
    assert spec.meta["configuration"] == configuration
    assert spec.meta["facing"] == facing
    assert math.cos(agent.angle - facing * math.pi / 2) == pytest.approx(1.0)
    assert light.mass == p.light_mass < heavy.mass == p.heavy_mass
    for box in (light, heavy):
        assert math.dist(box.position, agent.position) == pytest.approx(p.box_distance)
    ox = light.position[0] + heavy.position[0] - 2 * agent.position[0]
    oy = light.position[1] + heavy.position[1] - 2 * agent.position[1]
    assert math.hypot(ox, oy) == pytest.approx(0.0, abs=1e-9)  # on opposite sides
    assert _light_is_left(spec) == bool((configuration >> facing) & 1)


@pytest.mark.parametrize("facing", range(4))
@pytest.mark.parametrize("configuration", range(VARIABLE_MASS_CONFIGURATIONS))
def test_variable_mass_every_configuration_and_facing(configuration, facing):
    params = {"configuration": configuration, "facing": facing}
    spec = generate("variable_mass", 0, params)
    assert_valid(spec)
    _check_variable_mass(spec, configuration, facing)


@PARAM_SETTINGS
@given(
    seed=seeds,
    configuration=st.integers(0, VARIABLE_MASS_CONFIGURATIONS - 1),
    facing=st.sampled_from([None, 0, 1, 2, 3]),
)
def test_variable_mass_light_box_side(seed, configuration, facing, scene_file):
    spec = generate("variable_mass", seed, {"configuration": configuration, "facing": facing})
    assert_valid(spec, scene_file)
    drawn = spec.meta["facing"]
    assert drawn in range(4) and (facing is None or drawn == facing)
    _check_variable_mass(spec, configuration, drawn)


# --- physics-aware study: friction bands ----------------------------------------------------
@PARAM_SETTINGS
@given(
    seed=seeds,
    start_band=st.sampled_from(["low", "high"]),
    low=st.floats(0.0, 0.95),
    high=st.floats(1.05, 2.0),
)
def test_friction_bands_box_starts_on_one_band_and_goal_lies_on_the_other(seed, start_band, low, high, scene_file):
    params = {"start_band": start_band, "low_friction": low, "high_friction": high}
    spec = generate("friction_bands", seed, params)
    world = assert_valid(spec, scene_file)
    start_mu, goal_mu = (low, high) if start_band == "low" else (high, low)
    box = spec.box(spec.goal.box)
    for x, y in [box.position, *box_corners(world, box.name)]:
        assert world.friction_at(x, y) == start_mu, (x, y)
    assert world.friction_at(*spec.agent().position) == start_mu
    assert spec.goal.kind == "box_in_region"
    region = np.asarray(spec.goal.polygon)
    (x0, y0), (x1, y1) = region.min(axis=0), region.max(axis=0)
    # an axis-aligned rectangle
    assert len(region) == 4
    assert np.isin(region[:, 0], [x0, x1]).all() and np.isin(region[:, 1], [y0, y1]).all()
    for x in np.linspace(x0, x1, 5):
        for y in np.linspace(y0, y1, 5):
            assert world.friction_at(x, y) == goal_mu, (x, y)
    assert FrictionBandsParams(**params).region_size == pytest.approx((x1 - x0, y1 - y0))


@PARAM_SETTINGS
@given(seed=seeds, start_band=st.sampled_from(["low", "high"]), gap=st.floats(0.3, 2.0))
def test_friction_bands_region_keeps_its_gap_from_the_band_boundary(seed, start_band, gap):
    params = {"arena": [16.0, 10.0], "region_size": [2.5, 2.0], "region_gap": gap, "start_band": start_band}
    region = np.asarray(generate("friction_bands", seed, params).goal.polygon)
    ys = region[:, 1]
    boundary = 5.0
    near = ys.min() - boundary if start_band == "low" else boundary - ys.max()
    assert near >= gap - 1e-9
    assert ys.max() <= 10.0 - 0.3 + 1e-9 and ys.min() >= 0.3 - 1e-9  # the far wall keeps its 0.3 m


def test_friction_bands_region_gap_that_does_not_fit_the_band_is_a_named_generation_error():
    with pytest.raises(SceneGenerationError, match=r"region 2.5 x 2 m 2.5 m from the band boundary"):
        generate("friction_bands", 0, {"arena": [16.0, 8.0], "region_size": [2.5, 2.0], "region_gap": 2.5})


def test_variable_mass_draws_its_configuration_from_the_given_set():
    drawn = {generate("variable_mass", seed, {"configurations": [3, 12]}).meta["configuration"] for seed in range(40)}
    assert drawn == {3, 12}


def test_friction_bands_too_small_an_arena_is_a_named_generation_error():
    with pytest.raises(SceneGenerationError, match=r"friction_bands: arena 8 x 6 m is too small.*region 3 x 2.5 m"):
        generate("friction_bands", 0, {"arena": [8.0, 6.0]})


# --- animation: furnished rooms ---------------------------------------------------------------
def _within(value: float, r, slack: float = 1e-3) -> bool:
    return r[0] - slack <= value <= r[1] + slack


@PARAM_SETTINGS
@given(seed=seeds, oriented=st.sampled_from([0.0, 1.0]), heavy=st.booleans())
def test_furnished_room_draws_within_its_ranges(seed, oriented, heavy, scene_file):
    params = {"oriented": oriented, **({"box_mass": [60.0, 80.0], "agent_max_force": [100.0, 200.0]} if heavy else {})}
    spec = generate("furnished_room", seed, params)
    assert_valid(spec, scene_file)
    p = FurnishedRoomParams(**params)
    a, box, g = spec.agent(), spec.box(), spec.goal
    assert _within(spec.arena.width, p.width) and _within(spec.arena.height, p.height)
    assert _within(a.radius, p.agent_radius) and _within(a.mass, p.agent_mass)
    assert _within(a.max_speed, p.agent_max_speed) and _within(box.mass, p.box_mass)
    assert _within(min(box.size), p.box_short_side) and max(box.size) <= p.box_long_side[1] + 1e-3
    # the agent can always push the box over the roughest floor of the room, with the margin
    mu = max([spec.floor.friction] + [z.friction for z in spec.floor.zones])
    assert a.max_force >= p.push_force_margin * mu * box.mass * 9.81 - 0.1
    if not heavy:
        assert _within(a.max_force, p.agent_max_force)
    assert _within(math.dist(box.position, g.position), p.goal_distance, 0.01)
    assert (g.angle is not None) == bool(oriented)
    assert _within(g.tolerance.position, p.tolerance_position) and _within(g.tolerance.angle, p.tolerance_angle)
    assert len(spec.floor.zones) <= p.zones[1] and all(_within(z.friction, p.zone_friction) for z in spec.floor.zones)
    kinds = {o.name.rsplit("_", 1)[0] for o in spec.obstacles}
    assert kinds and kinds <= FURNITURE_KINDS


def test_furnished_rooms_vary_and_cover_the_animator_legs():
    specs = [generate("furnished_room", seed) for seed in range(40)]
    sizes = {(s.arena.width, s.arena.height) for s in specs}
    radii = {s.agent().radius for s in specs}
    oriented = [s.goal.angle is not None for s in specs]
    legs = [math.dist(s.box().position, s.goal.position) for s in specs]
    assert len(sizes) == 40 and len(radii) > 30  # (drawn to the millimetre)
    assert 0.25 < np.mean(oriented) < 0.75  # both kinds of goal
    assert min(legs) < 2.0 and max(legs) > 4.0  # short legs, waypoint legs of ~4 m
    assert sum(bool(s.floor.zones) for s in specs) >= 10  # rugs with their own friction
    assert max(len(s.obstacles) for s in specs) >= 12


@PARAM_SETTINGS
@given(seed=seeds)
def test_aisle_rooms_put_the_box_in_an_aisle_of_parallel_racks(seed, scene_file):
    from boxpush2d.scenes.builder import SceneBuilder
    from boxpush2d.scenes.geometry import rect_polygon

    p = FurnishedRoomParams(aisle_room=1.0)
    spec = generate("furnished_room", seed, {"aisle_room": 1.0})
    assert_valid(spec, scene_file)
    racks = [o for o in spec.obstacles if o.name.startswith("rack_")]
    assert racks  # (one in a narrow room: two aisles up to 3.6 m wide fill it)
    horizontal = spec.arena.width >= spec.arena.height
    along = 0 if horizontal else 1
    for r in racks:  # along the room's longer side, each leaving a way round at one end at least
        assert r.size[along] > r.size[1 - along] and r.angle == 0.0
        side = spec.arena.width if horizontal else spec.arena.height
        ends = (r.position[along] - r.size[along] / 2, side - r.position[along] - r.size[along] / 2)
        assert max(ends) >= max(spec.box().size) + 0.6 - 1e-3
    across = sorted(r.position[1 - along] for r in racks)
    widths = [b - a for a, b in zip(across, across[1:], strict=False)]
    thick = max(min(r.size) for r in racks)
    assert all(w - thick >= min(spec.box().size) + 0.3 - 1e-3 for w in widths)  # the box fits every aisle
    box = spec.box()
    poly = rect_polygon(box.position, box.size, box.angle)
    b = SceneBuilder.around(spec)
    gap = p.aisle_box_gap
    assert b.rect_free(box.position, box.size, box.angle, gap=gap[0] - 1e-3)  # never touching
    assert not b.circle_free(box.position, 0.5 * math.hypot(*box.size) + 1.0)  # within 1 m of a piece
    assert poly.min() >= gap[0] - 1e-3 and _within(math.dist(box.position, spec.goal.position), p.goal_distance, 0.01)


def test_aisle_rooms_train_pushes_along_racks_the_open_family_never_draws():
    """The open family keeps every box the agent's radius from everything; aisle rooms put boxes
    closer, and their goals mostly along the aisle. A room with aisle_room 0 is drawn as before."""
    from boxpush2d.scenes.builder import SceneBuilder

    def nearest_gap_below(spec, gap):
        box = spec.box()
        return not SceneBuilder.around(spec).rect_free(box.position, box.size, box.angle, gap=gap)

    open_rooms = [generate("furnished_room", s) for s in range(30)]
    aisles = [generate("furnished_room", s, {"aisle_room": 1.0}) for s in range(30)]
    assert sum(nearest_gap_below(s, 0.3) for s in open_rooms) == 0
    assert sum(nearest_gap_below(s, 0.3) for s in aisles) >= 5
    along = []
    for s in aisles:
        d = np.subtract(s.goal.position, s.box().position)
        axis = 0 if s.arena.width >= s.arena.height else 1
        along.append(abs(d[axis]) > abs(d[1 - axis]))
    assert np.mean(along) > 0.7
    assert generate("furnished_room", 3, {"aisle_room": 0.0}) == open_rooms[3]


def test_furnished_room_ranges_must_be_ordered():
    from boxpush2d.errors import ConfigError

    with pytest.raises(ConfigError, match=r"agent_radius.*low <= high"):
        generate("furnished_room", 0, {"agent_radius": [0.6, 0.4]})

"""The compiled ray kernel against the reference RaySensor.cast (pymunk's segment queries).

Scenes of every family with random poses (bodies anywhere, overlapping obstacles included, so that
rays start inside shapes), rays from agents and from boxes, thin and thick casts, every layout,
tags that leave solids undetectable (they block without a one-hot) and tags that make sensor
shapes (targets, goal markers) visible.
"""

import math

import numpy as np
import pytest

from boxpush2d.physics import RaySensor, RaySensorConfig, World
from boxpush2d.physics.raycast import BodyStates, RayBatch, cast_world
from boxpush2d.scenes import FAMILIES, generate
from tests.physics.conftest import make_spec

TAG_SETS = (
    ("obstacle", "wall", "box"),
    ("wall",),  # obstacles and boxes block, undetected
    ("box",),  # walls and obstacles block, undetected
    ("target", "wall", "obstacle"),  # the target sensor square becomes visible
    ("goal", "box", "agent", "wall"),  # goal markers and other bodies
)
RADII = (0.0, 0.05, 0.3, 0.8)


def random_layout(rng) -> dict:
    kind = rng.integers(3)
    if kind == 0:
        return {"n_rays": int(rng.integers(1, 40))}
    if kind == 1:
        return {"rays_per_direction": int(rng.integers(0, 8)), "max_ray_degrees": float(rng.uniform(10, 180))}
    return {"fan_rays": int(rng.integers(2, 20)), "max_ray_degrees": float(rng.uniform(10, 180))}


def random_poses(spec, rng):
    w, h = spec.arena.width, spec.arena.height

    def moved(item):
        pos = (float(rng.uniform(0, w)), float(rng.uniform(0, h)))
        return item.model_copy(update={"position": pos, "angle": float(rng.uniform(-4, 4))})

    return spec.replace(agents=tuple(map(moved, spec.agents)), boxes=tuple(map(moved, spec.boxes)))


def random_sensor(world, owner, rng, radius):
    cfg = RaySensorConfig(
        **random_layout(rng),
        ray_length=float(rng.uniform(0.5, 30.0)),
        cast_radius=radius,
        detectable_tags=TAG_SETS[rng.integers(len(TAG_SETS))],
    )
    return RaySensor(cfg, world, owner)


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_kernel_matches_ray_sensor_on_random_poses(family):
    rng = np.random.default_rng(sorted(FAMILIES).index(family))
    checked = hits = 0
    for _ in range(10):
        spec = random_poses(generate(family, rng), rng)
        world = World(spec)
        owners = [a.name for a in spec.agents] + [b.name for b in spec.boxes]
        for owner in owners:
            for radius in RADII:
                sensor = random_sensor(world, owner, rng, radius)
                expected = sensor.cast()
                got = cast_world(world, sensor)
                np.testing.assert_allclose(got, expected, atol=1e-5, err_msg=f"{family} {owner} {sensor.config}")
                checked += len(expected)
                hits += int((expected[:, -2] == 0).sum())
    assert checked > 50 and hits > checked // 4  # the rays hit things, not only miss


def world_with(**kw):
    return World(make_spec(arena={"width": 10.0, "height": 10.0}, **kw))


def test_thick_casts_graze_corners_and_faces():
    # Rays sweeping past a rotated box's corner at distances around the cast radius.
    w = world_with(
        agents=[{"position": (2.0, 5.0), "radius": 0.5}],
        boxes=[{"name": "box", "position": (6.0, 5.0), "size": (1.0, 1.0), "angle": math.pi / 4}],
    )
    for radius in np.linspace(0.0, 1.5, 16):
        sensor = RaySensor(
            RaySensorConfig(fan_rays=61, max_ray_degrees=30.0, ray_length=8.0, cast_radius=float(radius)), w, "agent"
        )
        np.testing.assert_allclose(cast_world(w, sensor), sensor.cast(), atol=1e-5)


def test_a_ray_starting_inside_an_obstacle_hits_it_at_zero():
    w = world_with(
        agents=[{"position": (5.0, 5.0), "radius": 0.5}],
        obstacles=[{"name": "pillar", "position": (5.6, 5.0), "size": (1.0, 1.0)}],
    )
    sensor = RaySensor(RaySensorConfig(n_rays=8, ray_length=3.0), w, "agent")
    got = cast_world(w, sensor)
    np.testing.assert_allclose(got, sensor.cast(), atol=1e-12)
    assert got[0, -1] == 0.0 and got[0, 0] == 1.0  # east ray starts in the pillar: obstacle at alpha 0


def test_sensor_shapes_only_when_their_tag_is_detectable():
    target = {"position": (8.0, 5.0), "size": (2.0, 2.0)}
    w = world_with(agents=[{"position": (2.0, 5.0)}], goal={"kind": "touch_target", "target": target})
    blind = RaySensor(RaySensorConfig(n_rays=1, ray_length=20.0, detectable_tags=("wall",)), w, "agent")
    seeing = RaySensor(RaySensorConfig(n_rays=1, ray_length=20.0, detectable_tags=("target", "wall")), w, "agent")
    np.testing.assert_allclose(cast_world(w, blind), blind.cast(), atol=1e-12)
    np.testing.assert_allclose(cast_world(w, seeing), seeing.cast(), atol=1e-12)
    assert cast_world(w, blind)[0, 0] == 1.0  # through the target to the wall
    assert cast_world(w, seeing)[0, 0] == 1.0 and cast_world(w, seeing)[0, -1] < 0.5


def test_undetectable_solids_block_without_a_one_hot():
    w = world_with(
        agents=[{"position": (2.0, 5.0)}],
        obstacles=[{"name": "wall_piece", "position": (5.0, 5.0), "size": (1.0, 4.0)}],
    )
    sensor = RaySensor(RaySensorConfig(n_rays=1, ray_length=20.0, detectable_tags=("box",)), w, "agent")
    got = cast_world(w, sensor)
    np.testing.assert_allclose(got, sensor.cast(), atol=1e-12)
    assert got[0, 0] == 0.0 and got[0, -2] == 0.0 and got[0, -1] == pytest.approx(2.0 / 20.0)


def test_many_worlds_in_one_batch_match_each_world_alone():
    rng = np.random.default_rng(7)
    families = ["dense", "explore", "variable_mass", "sparse", "rooms", "friction_bands"]
    worlds = [World(random_poses(generate(f, rng), rng)) for f in families]
    configs = [
        RaySensorConfig(n_rays=16, ray_length=12.0, cast_radius=0.2, detectable_tags=("obstacle", "wall", "box")),
        RaySensorConfig(rays_per_direction=3, ray_length=6.0, detectable_tags=("wall", "target", "goal")),
    ]
    batch = RayBatch(len(worlds), configs)
    states = BodyStates(len(worlds))
    expected = []
    for i, world in enumerate(worlds):  # small scenes first, then larger: the batch grows and reloads
        owners = [world.names[0], world.names[-1]]
        sensors = [RaySensor(c, world, o) for c, o in zip(configs, owners, strict=True)]
        if i == 2:
            sensors[1] = None  # a slot can be off in some worlds
        batch.load(i, world, [None if s is None else s.layout for s in sensors])
        states.load(i, world, world.names)
        expected.append([None if s is None else s.cast() for s in sensors])
    state = states.read()
    for i, world in enumerate(worlds):
        for j, name in enumerate(world.names):
            assert state[i, j, :3] == pytest.approx(world.pose(name), abs=1e-12)
            assert state[i, j, 3:] == pytest.approx(world.velocity(name), abs=1e-12)
    batch.pose[:, : state.shape[1]] = state[:, :, :3]
    batch.cast(np.array([1, 3, 5]))  # a subset first ...
    batch.cast()  # ... then all
    for i, per_slot in enumerate(expected):
        for k, frame in enumerate(per_slot):
            if frame is not None:
                np.testing.assert_allclose(batch.enc(k)[i], frame, atol=1e-5)
                tags = batch.tags(k)[i]
                assert all((tag is None) == (f[-2] == 1.0) for tag, f in zip(tags, frame, strict=True))


def test_kernel_follows_bodies_moved_by_physics():
    rng = np.random.default_rng(3)
    world = World(generate("sparse", rng))
    agent = RaySensor(RaySensorConfig(n_rays=24, ray_length=10.0, cast_radius=0.1), world, world.names[0])
    box = RaySensor(RaySensorConfig(n_rays=24, ray_length=5.0, detectable_tags=("agent", "wall")), world, "box")
    for step in range(60):
        world.drive(world.names[0], 3.0 * math.cos(step / 9), 3.0 * math.sin(step / 7), 1.0)
        world.step(0.02)
        for sensor in (agent, box):
            np.testing.assert_allclose(cast_world(world, sensor), sensor.cast(), atol=1e-5)

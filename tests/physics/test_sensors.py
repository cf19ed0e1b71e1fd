"""Ray sensors against analytic distances, the ML-Agents encoding layout, and own-body exclusion."""

import math

import numpy as np
import pytest

from boxpush2d.errors import ConfigError
from boxpush2d.physics import RaySensor, RaySensorConfig, World
from tests.physics.conftest import make_spec

TAGS = ("obstacle", "wall", "box")


def sensor(world, owner="agent", **cfg):
    cfg.setdefault("detectable_tags", TAGS)
    return RaySensor(RaySensorConfig(**cfg), world, owner)


def square_room(**kw):
    return World(make_spec(arena={"width": 10.0, "height": 10.0}, **kw))


def test_rays_to_walls_match_analytic_distances_and_encoding():
    w = square_room(agents=[{"position": (3.0, 5.0), "radius": 0.5, "angle": 0.0}])
    out = sensor(w, n_rays=4, ray_length=20.0).cast()
    assert out.shape == (4, len(TAGS) + 2)
    # east, north, west, south, measured from the agent's edge
    np.testing.assert_allclose(out[:, -1], np.array([6.5, 4.5, 2.5, 4.5]) / 20.0, atol=1e-9)
    wall = TAGS.index("wall")
    np.testing.assert_array_equal(out[:, wall], np.ones(4))
    np.testing.assert_array_equal(out[:, -2], np.zeros(4))  # miss flag: all hit
    assert out[:, :-2].sum() == 4  # exactly one tag per ray


def test_ray_hits_a_rotated_box_at_its_corner():
    w = square_room(
        agents=[{"position": (3.0, 5.0), "radius": 0.5}],
        boxes=[{"name": "box", "position": (7.0, 5.0), "size": (1.0, 1.0), "angle": math.pi / 4}],
    )
    out = sensor(w, n_rays=1, ray_length=10.0).cast()
    expected = 7.0 - math.sqrt(0.5) - 3.5
    assert out[0, -1] == pytest.approx(expected / 10.0, abs=1e-9)
    assert out[0, TAGS.index("box")] == 1.0


def test_heading_turns_the_fan_and_the_fan_follows_ml_agents_order():
    cfg = RaySensorConfig(rays_per_direction=2, max_ray_degrees=90.0)
    np.testing.assert_allclose(np.degrees(cfg.angles()), [0, -45, 45, -90, 90])
    w = square_room(agents=[{"position": (5.0, 3.0), "radius": 0.5, "angle": math.pi / 2}])
    out = sensor(w, rays_per_direction=1, max_ray_degrees=90.0, ray_length=20.0).cast()
    # heading north: centre ray north, then east (right), then west (left)
    np.testing.assert_allclose(out[:, -1], np.array([6.5, 4.5, 4.5]) / 20.0, atol=1e-9)


def test_miss_sets_the_flag_and_full_fraction():
    w = square_room(agents=[{"position": (5.0, 5.0), "radius": 0.5}])
    out = sensor(w, n_rays=8, ray_length=1.0).cast()
    np.testing.assert_array_equal(out[:, -2], np.ones(8))
    np.testing.assert_array_equal(out[:, -1], np.ones(8))
    assert out[:, :-2].sum() == 0


def test_rays_on_a_box_start_at_its_edge_and_never_hit_it():
    w = square_room(
        agents=[{"position": (1.0, 1.0), "radius": 0.5}],
        boxes=[{"name": "box", "position": (5.0, 5.0), "size": (2.0, 1.0), "angle": 0.0}],
    )
    for radius in (0.0, 0.2):
        out = sensor(w, owner="box", n_rays=4, ray_length=10.0, cast_radius=radius).cast()
        expected = np.array([4.0 - radius, 4.5 - radius, 4.0 - radius, 4.5 - radius]) / 10.0
        np.testing.assert_allclose(out[:, -1], expected, atol=1e-6)
        assert out[:, TAGS.index("box")].sum() == 0


def test_agent_never_sees_itself_even_with_a_thick_cast():
    w = square_room(agents=[{"position": (5.0, 5.0), "radius": 0.5}])
    out = sensor(w, n_rays=30, ray_length=2.0, cast_radius=0.3, detectable_tags=("agent", "wall")).cast()
    assert out[:, 0].sum() == 0
    np.testing.assert_array_equal(out[:, -2], np.ones(30))


def test_sensor_shapes_only_block_rays_whose_tags_ask_for_them():
    spec = dict(
        agents=[{"position": (2.0, 5.0), "radius": 0.5}],
        goal={"kind": "touch_target", "target": {"position": (6.0, 5.0), "size": (1.0, 1.0)}},
    )
    w = square_room(**spec)
    without = sensor(w, n_rays=1, ray_length=20.0, detectable_tags=("wall",)).cast()
    with_target = sensor(w, n_rays=1, ray_length=20.0, detectable_tags=("wall", "target")).cast()
    assert without[0, -1] == pytest.approx(7.5 / 20.0) and without[0, 0] == 1.0
    assert with_target[0, -1] == pytest.approx(3.0 / 20.0) and with_target[0, 1] == 1.0


def test_a_solid_body_with_an_undetectable_tag_blocks_but_is_not_labelled():
    w = square_room(
        agents=[{"name": "a", "position": (2.0, 5.0)}, {"name": "b", "position": (6.0, 5.0)}],
    )
    out = sensor(w, owner="a", n_rays=1, ray_length=20.0, detectable_tags=("wall",)).cast()
    assert out[0].tolist() == [0.0, 0.0, pytest.approx(3.0 / 20.0)]


def test_observation_stack_repeats_then_shifts():
    w = square_room(agents=[{"position": (3.0, 5.0), "radius": 0.5}])
    s = sensor(w, n_rays=1, ray_length=20.0, stack=3)
    first = s.observe()
    assert first.shape == (s.config.size,)
    frame = len(first) // 3
    np.testing.assert_array_equal(first[:frame], first[-frame:])
    w.body("agent").position = (4.0, 5.0)
    second = s.observe()
    np.testing.assert_array_equal(second[:frame], first[:frame])
    assert second[-1] == pytest.approx(5.5 / 20.0)
    s.reset()
    assert s.observe()[0:frame].tolist() == second[-frame:].tolist()


def test_config_needs_exactly_one_layout():
    for bad in ({}, {"n_rays": 4, "rays_per_direction": 2}):
        with pytest.raises(ValueError, match="exactly one"):
            RaySensorConfig(**bad)
    from boxpush2d.config import parse_model

    with pytest.raises(ConfigError, match="did you mean 'ray_length'"):
        parse_model(RaySensorConfig, {"n_rays": 4, "ray_lenght": 3.0})

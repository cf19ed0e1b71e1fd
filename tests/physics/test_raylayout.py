"""The public ray layout: its segments end where the kernel's hits are, at walls placed in closed form."""

import math

import numpy as np
import pytest

from boxpush2d.physics import RaySensor, RaySensorConfig, World
from boxpush2d.physics.raycast import RayBatch, cast_world
from boxpush2d.physics.raylayout import RayLayout
from tests.physics.conftest import make_spec

SIZE = 10.0  # [m] the walls' inner faces are x = 0, x = SIZE, y = 0, y = SIZE


def wall_distance(x: float, y: float, theta: float) -> float:
    """[m] from (x, y) along direction theta to the first inner wall face of the square room."""
    dx, dy = math.cos(theta), math.sin(theta)
    ts = []
    if abs(dx) > 1e-12:
        ts.append(((SIZE if dx > 0 else 0.0) - x) / dx)
    if abs(dy) > 1e-12:
        ts.append(((SIZE if dy > 0 else 0.0) - y) / dy)
    return min(t for t in ts if t > 0)


@pytest.mark.parametrize(
    ("owner", "heading", "edge"),
    [
        ("agent", 0.3, lambda a: 0.5),  # an agent of radius 0.5: every ray starts 0.5 m out
        ("box", -0.7, lambda a: min(1.0 / max(abs(math.cos(a)), 1e-12), 0.5 / max(abs(math.sin(a)), 1e-12))),
    ],
)
def test_segments_end_at_the_walls_the_kernel_hits(owner, heading, edge):
    if owner == "agent":
        agent, boxes = {"position": (3.0, 4.0), "radius": 0.5, "angle": heading}, []
    else:  # the agent stands in a corner that none of the box's rays passes near
        agent = {"position": (9.0, 1.0), "radius": 0.5}
        boxes = [{"name": "box", "position": (6.0, 7.0), "size": (2.0, 1.0), "angle": heading}]
    w = World(make_spec(arena={"width": SIZE, "height": SIZE}, agents=[agent], boxes=boxes))
    sensor = RaySensor(RaySensorConfig(n_rays=7, ray_length=30.0, detectable_tags=("wall",)), w, owner)
    layout = sensor.layout
    fractions = cast_world(w, sensor)[:, -1]
    x, y, _ = w.pose(owner)
    pose = (x, y, heading)
    start, end = layout.ray_segments(pose, fractions)
    for i, a in enumerate(layout.angles):
        theta = heading + a
        d = np.array([math.cos(theta), math.sin(theta)])
        reach = wall_distance(x, y, theta)
        np.testing.assert_allclose(start[i], np.array([x, y]) + edge(a) * d, atol=1e-9)
        np.testing.assert_allclose(end[i], np.array([x, y]) + reach * d, atol=1e-9)  # on the wall
        assert fractions[i] * layout.length == pytest.approx(reach - edge(a), abs=1e-9)
    full_start, full_end = layout.ray_segments(pose)  # no fractions: the whole length
    np.testing.assert_allclose(full_start, start)
    np.testing.assert_allclose(np.linalg.norm(full_end - full_start, axis=1), 30.0)


def test_the_layout_is_plain_frozen_data_and_records_as_its_header():
    w = World(make_spec(arena={"width": SIZE, "height": SIZE}, agents=[{"position": (3.0, 4.0), "radius": 0.5}]))
    layout = RaySensor(RaySensorConfig(n_rays=4, detectable_tags=("wall", "target")), w, "agent").layout
    with pytest.raises(AttributeError):
        layout.length = 1.0
    with pytest.raises(ValueError):
        layout.angles[0] = 1.0  # read-only arrays
    assert layout.tag_columns(["box", "target", "wall"]).tolist() == [-1, 1, 0]
    d = layout.to_dict()
    assert d["angles"] == pytest.approx([0.0, math.pi / 2, math.pi, 3 * math.pi / 2]) and d["ray_width"] == 4
    back = RayLayout(owner=d["owner"], angles=d["angles"], offsets=d["offsets"], length=d["length"], tags=d["tags"])
    assert back.to_dict() == {**d, "cast_radius": 0.0, "stack": 1}


def test_the_kernel_refuses_a_recorded_layout_and_one_of_another_config():
    w = World(make_spec(arena={"width": SIZE, "height": SIZE}, agents=[{"position": (3.0, 4.0), "radius": 0.5}]))
    cfg = RaySensorConfig(n_rays=4)
    layout = RaySensor(cfg, w, "agent").layout
    recorded = RayLayout(owner="agent", angles=layout.angles, offsets=layout.offsets, length=layout.length,
                         tags=layout.tags)  # fmt: skip
    with pytest.raises(ValueError, match="no filter"):
        RayBatch(1, [cfg]).load(0, w, [recorded])
    with pytest.raises(ValueError, match="differ from slot 0"):
        RayBatch(1, [RaySensorConfig(n_rays=5)]).load(0, w, [layout])

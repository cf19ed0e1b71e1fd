"""Task metrics on constructed episodes with known answers."""

import math

import numpy as np
import pytest

from boxpush2d.scenes import generate
from boxpush2d.scenes.spec import SceneSpec
from boxpush2d.training.metrics import (
    EpisodeRecord,
    events_per_minute,
    low_band_fraction,
    min_clearance,
    optimal_length,
    path_optimality,
    smoothness,
)


def record(scene, agent, box=None, collisions=None, targets=None, dt=0.1, success=True):
    n = len(agent)
    return EpisodeRecord(
        scene=scene,
        time=np.arange(n) * dt,
        agent=np.asarray(agent, dtype=float),
        box=None if box is None else np.asarray(box, dtype=float),
        collisions=np.zeros(n - 1) if collisions is None else np.asarray(collisions),
        targets=np.zeros(n - 1) if targets is None else np.asarray(targets),
        energy=np.zeros(n - 1),
        success=success,
        goal_distance=0.0,
        orientation_error=0.0,
    )


def open_floor(**goal) -> SceneSpec:
    return SceneSpec.model_validate(
        {
            "name": "open",
            "arena": {"width": 20.0, "height": 10.0},
            "agents": [{"position": (2.0, 5.0), "radius": 0.5}],
            "boxes": [{"name": "box", "position": (4.0, 5.0), "size": (1.0, 1.0)}],
            "goal": {
                "kind": "box_pose",
                "box": "box",
                "position": (16.0, 5.0),
                "tolerance": {"position": 0.5},
                **goal,
            },
        }
    )


def test_cpm_tpm_cpt_over_a_fixed_wall_of_simulated_time():
    scene = generate("explore", 0)
    # two 60 s episodes at 1 s per decision: 3 collisions and 1 target, then 1 collision and 1 target
    a = record(scene, np.zeros((61, 3)), collisions=[1] * 3 + [0] * 57, targets=[0] * 59 + [1], dt=1.0)
    b = record(
        scene,
        np.zeros((61, 3)),
        collisions=[0] * 10 + [1] + [0] * 49,
        targets=[0] * 59 + [1],
        dt=1.0,
    )
    m = events_per_minute([a, b], wall=120.0)
    assert m["collisions_per_minute"] == pytest.approx(4 / 2)
    assert m["targets_per_minute"] == pytest.approx(2 / 2)
    assert m["collisions_per_target"] == pytest.approx(4 / 2)
    # a 90 s wall cuts the second episode after its 30th second: its collision at 11 s counts, its target does not
    m = events_per_minute([a, b], wall=90.0)
    assert m["collisions_per_minute"] == pytest.approx(4 / 1.5)
    assert m["targets_per_minute"] == pytest.approx(1 / 1.5)


def test_path_optimality_is_one_on_a_straight_free_path():
    scene = open_floor()
    xs = np.linspace(4.0, 15.5, 50)
    box = np.stack([xs, np.full(50, 5.0), np.zeros(50)], axis=1)
    agent = box - np.array([1.0, 0.0, 0.0])
    assert optimal_length(scene) == pytest.approx(11.5, abs=0.15)
    assert path_optimality(record(scene, agent, box)) == pytest.approx(1.0, abs=0.02)
    # a detour twice as long halves it; a failed episode has none
    detour = np.concatenate([box, box[::-1], box])
    assert path_optimality(record(scene, np.zeros((150, 3)), detour)) == pytest.approx(1 / 3, abs=0.02)
    assert math.isnan(path_optimality(record(scene, agent, box, success=False)))


def test_optimal_path_goes_around_a_wall():
    scene = open_floor().replace(obstacles=({"name": "wall", "position": (10.0, 4.0), "size": (1.0, 8.0)},))
    scene = SceneSpec.model_validate(scene.to_dict())
    # over the wall's top end (y = 8) at 0.5 m clearance: to (9.5, 8.5), along the top, down to the
    # goal, less its 0.5 m tolerance
    expected = 2 * math.hypot(5.5, 3.5) + 1.0 - 0.5
    assert optimal_length(scene) == pytest.approx(expected, rel=0.04)


def test_optimal_length_is_searched_once_per_scene(monkeypatch):
    import boxpush2d.training.metrics as metrics

    searched = []
    search = metrics._optimal_length
    monkeypatch.setattr(metrics, "_OPTIMAL", {})
    monkeypatch.setattr(metrics, "_optimal_length", lambda scene: searched.append(scene) or search(scene))
    scene = open_floor()
    walled = SceneSpec.model_validate(
        scene.replace(obstacles=({"name": "wall", "position": (10.0, 4.0), "size": (1.0, 8.0)},)).to_dict()
    )
    first = [optimal_length(s) for s in (scene, walled)]
    again = [optimal_length(SceneSpec.model_validate(s.to_dict())) for s in (scene, walled)]  # equal, not the same
    assert again == first and first[1] > first[0] + 1.0
    assert searched == [scene, walled]


def test_smoothness_is_mean_absolute_heading_change():
    assert smoothness(np.zeros(10)) == 0.0
    assert smoothness(np.array([0.0, 0.1, 0.3, 0.2])) == pytest.approx((0.1 + 0.2 + 0.1) / 3)
    # wrapping: from just below pi to just above -pi is a small turn
    assert smoothness(np.array([3.1, -3.1])) == pytest.approx(2 * math.pi - 6.2)


def test_low_band_fraction_of_a_path_crossing_the_bands():
    scene = generate("friction_bands", 0)  # low band y < 4, high band above, 16 m wide
    corners = np.array([[2.0, 2.0], [8.0, 2.0], [8.0, 6.0], [10.0, 6.0]])
    path = np.concatenate(
        [np.linspace(a, b, 61)[:-1] for a, b in zip(corners[:-1], corners[1:], strict=True)] + [corners[-1:]]
    )
    # 6 m along the low band, 2 of the 4 m crossing on it, then 2 m on the high band
    assert low_band_fraction(scene, path) == pytest.approx((6.0 + 2.0) / 12.0, abs=0.01)
    dense = np.stack([np.full(41, 8.0), np.linspace(2.0, 6.0, 41)], axis=1)
    assert low_band_fraction(scene, dense) == pytest.approx(0.5, abs=0.03)


def test_min_clearance_is_the_smallest_gap_to_a_wall():
    scene = open_floor()
    agent = np.array([[2.0, 5.0, 0.0], [2.0, 1.5, 0.0], [5.0, 5.0, 0.0]])
    assert min_clearance(record(scene, agent)) == pytest.approx(1.0, abs=0.1)


def test_aggregate_averages_a_metric_over_the_episodes_that_have_it():
    from boxpush2d.training.metrics import aggregate

    # a generated family gives low_band_fraction only to the rooms with a rug: no KeyError, the mean of those
    rows = [
        {"episode": 0, "success": True, "time_to_goal": 4.0},
        {"episode": 1, "success": False, "time_to_goal": 6.0, "low_band_fraction": 0.25},
        {"episode": 2, "success": True, "time_to_goal": 8.0, "low_band_fraction": 0.75},
    ]
    out = aggregate(rows, [])
    assert out["low_band_fraction"] == pytest.approx(0.5) and out["time_to_goal"] == pytest.approx(6.0)
    assert out["success_rate"] == pytest.approx(2 / 3) and "episode" not in out

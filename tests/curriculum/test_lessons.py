"""Lessons advance as in ML-Agents: only past min_lesson_length, strictly above the threshold,
on the smoothed measure; progress and success_rate measures; the state survives a checkpoint."""

import json

import numpy as np
import pytest

from boxpush2d.curriculum import Curriculum
from boxpush2d.errors import ConfigError

P = "scene_params.n_obstacles"


def curriculum(**criteria) -> Curriculum:
    lessons = [
        {"name": "a", "completion_criteria": criteria, "value": 1},
        {"name": "b", "completion_criteria": criteria, "value": 2},
        {"name": "c", "value": 3},
    ]
    return Curriculum.from_dict({P: {"curriculum": lessons}})


def feed(c: Curriculum, returns, successes=None, t0=0, total=10**6) -> list[bool]:
    successes = successes or [False] * len(returns)
    return [c.update(r, s, t0 + i, total) for i, (r, s) in enumerate(zip(returns, successes, strict=True))]


def test_advances_when_met_and_reports_the_change():
    c = curriculum(threshold=1.0, min_lesson_length=1, signal_smoothing=False)
    assert c.values(np.random.default_rng(0)) == {P: 1}
    assert feed(c, [2.0]) == [True]
    (change,) = c.last_changes
    assert (change.parameter, change.lesson, change.lesson_name, change.measure, change.value) == (
        P, 1, "b", 2.0, "2"
    )  # fmt: skip
    assert c.lesson_numbers() == {P: 1} and c.values(np.random.default_rng(0)) == {P: 2}


def test_not_before_the_threshold_and_strictly_above_it():
    c = curriculum(threshold=1.0, min_lesson_length=1, signal_smoothing=False)
    assert not any(feed(c, [0.5] * 50 + [1.0] * 10))
    assert c.lesson_numbers() == {P: 0}


def test_not_before_min_lesson_length_episodes_in_the_lesson():
    c = curriculum(threshold=1.0, min_lesson_length=5, signal_smoothing=False)
    assert feed(c, [10.0] * 5) == [False] * 4 + [True]
    # the buffer restarts with the new lesson: five more episodes before the next one
    assert feed(c, [10.0] * 5) == [False] * 4 + [True]
    assert c.lesson_numbers() == {P: 2}
    assert not any(feed(c, [10.0] * 20))  # the last lesson never completes


def test_smoothing_delays_advancement():
    # min_lesson_length 2, return 2 every episode, threshold 1.8:
    #   ep 1: 1 episode < 2, no measure;   ep 2: 0.25 * 0 + 0.75 * 2 = 1.5 (not > 1.8)
    #   ep 3: 0.25 * 1.5 + 0.75 * 2 = 1.875 > 1.8: advance
    smooth = curriculum(threshold=1.8, min_lesson_length=2, signal_smoothing=True)
    assert feed(smooth, [2.0] * 3) == [False, False, True]
    assert smooth.last_changes[0].measure == pytest.approx(1.875)
    plain = curriculum(threshold=1.8, min_lesson_length=2, signal_smoothing=False)
    assert feed(plain, [2.0] * 2) == [False, True]


def test_smoothed_values_by_hand_and_kept_across_lessons():
    c = curriculum(threshold=2.5, min_lesson_length=2, signal_smoothing=True)
    track = c.tracks[P]
    # buffer of the last 2 returns: [1] -> skip, [1,3] -> 2, [3,2] -> 2.5, [2,4] -> 3
    expected = [0.0, 0.25 * 0 + 0.75 * 2, None, None]
    expected[2] = 0.25 * expected[1] + 0.75 * 2.5  # 2.25
    expected[3] = 0.25 * expected[2] + 0.75 * 3.0  # 2.8125 > 2.5: advance
    seen = []
    for i, r in enumerate([1.0, 3.0, 2.0, 4.0]):
        c.update(r, False, i, 100)
        seen.append(track.smoothed)
    assert seen == pytest.approx(expected)
    assert c.lesson_numbers() == {P: 1}
    # the next lesson starts from the same smoothed value, on an empty buffer
    c.update(0.0, False, 4, 100)
    assert track.smoothed == pytest.approx(2.8125)
    c.update(0.0, False, 5, 100)
    assert track.smoothed == pytest.approx(0.25 * 2.8125)


def test_progress_measure():
    c = curriculum(measure="progress", threshold=0.5, min_lesson_length=0)
    results = [c.update(0.0, False, t, 100) for t in (40, 50)]
    assert results == [False, False]  # 0.5 is not above 0.5
    assert c.update(0.0, False, 60, 100)
    assert c.last_changes[0].measure == pytest.approx(0.6)


def test_success_rate_measure():
    c = curriculum(measure="success_rate", threshold=0.6, min_lesson_length=5, signal_smoothing=False)
    successes = [True, True, False, True, False, True, True, True]
    # windows of 5 from episode 5: 0.6, 0.6, 0.6, then [T, F, T, T, T] = 0.8
    assert feed(c, [0.0] * 8, successes) == [False] * 7 + [True]
    assert c.last_changes[0].measure == pytest.approx(0.8)


def test_parameters_share_one_buffer_as_in_ml_agents():
    crit = {"threshold": 0.0, "signal_smoothing": False}
    raw = {
        "a": {"curriculum": [{"name": "0", "completion_criteria": {**crit, "min_lesson_length": 2}, "value": 0},
                             {"name": "1", "value": 1}]},
        "b": {"curriculum": [{"name": "0", "completion_criteria": {**crit, "min_lesson_length": 4}, "value": 0},
                             {"name": "1", "value": 1}]},
    }  # fmt: skip
    c = Curriculum.from_dict(raw)
    assert feed(c, [1.0] * 6) == [False, True, False, False, False, True]
    assert [x.parameter for x in c.last_changes] == ["b"]  # "a" emptied the buffer at episode 2


def test_require_reset_is_reported():
    c = curriculum(threshold=0.0, min_lesson_length=1, require_reset=True)
    assert c.update(1.0, False, 0, 10)
    assert c.last_changes[0].require_reset


RAW = {
    "environment_parameters": {
        P: {"curriculum": [
            {"name": "a", "completion_criteria": {"threshold": 1.0, "min_lesson_length": 3}, "value": 1},
            {"name": "b", "completion_criteria": {"threshold": 5.0, "min_lesson_length": 3}, "value": 2},
            {"name": "c", "value": 3},
        ]},
        "rewards.collision": {"sampler_type": "uniform", "sampler_parameters": {"min_value": -1, "max_value": 0}},
    },
    "schedules": [
        {"schedule": "adaptive", "parameter": "scene_params.target_distance", "start": 20, "min": 10,
         "max": 40, "step": 5, "band": [0.3, 0.7], "window": 4},
        {"schedule": "sequence", "parameter": "scene_params.box_size", "levels": [[1, 1], [2, 2]],
         "timesteps_per_level": 5},
        {"schedule": "exponential", "parameter": "reward_params.penalty_offset", "min": 0.5, "max": 2.5,
         "tau": 10},
    ],
}  # fmt: skip


def test_state_dict_round_trip_resumes_identically():
    rng = np.random.default_rng(1)
    episodes = [(float(rng.normal(3, 2)), bool(rng.random() < 0.8)) for _ in range(40)]
    a = Curriculum.from_dict(RAW)
    for t, (r, s) in enumerate(episodes[:20]):
        a.update(r, s, t, 40)
    state = json.loads(json.dumps(a.state_dict()))
    b = Curriculum.from_dict(RAW)
    b.load_state_dict(state)
    assert b.state_dict() == a.state_dict()
    assert b.lesson_numbers() == a.lesson_numbers() != Curriculum.from_dict(RAW).lesson_numbers()
    for t, (r, s) in enumerate(episodes[20:], start=20):
        assert a.update(r, s, t, 40) == b.update(r, s, t, 40)
        assert a.values(np.random.default_rng(t)) == b.values(np.random.default_rng(t))
    assert b.state_dict() == a.state_dict()


def test_load_state_dict_names_what_does_not_fit():
    c = Curriculum.from_dict(RAW)
    state = c.state_dict()
    state["tracks"]["scene_params.n_obstacle"] = state["tracks"].pop(P)
    with pytest.raises(ConfigError) as info:
        c.load_state_dict(state)
    assert f"no state for '{P}'" in str(info.value)
    assert f"unknown parameter 'scene_params.n_obstacle' (did you mean '{P}'?)" in str(info.value)
    state = c.state_dict()
    state["tracks"][P]["lesson"] = 7
    with pytest.raises(ConfigError, match=rf"tracks\.{P}: lesson 7 is out of range 0\.\.2"):
        c.load_state_dict(state)

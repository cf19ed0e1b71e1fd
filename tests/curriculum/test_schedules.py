"""Schedules: the exponential ramp, sequence-then-mix and the adaptive band, against hand values."""

import math

import numpy as np
import pytest

from boxpush2d.curriculum import Curriculum
from boxpush2d.errors import ConfigError


def one(schedule: dict) -> Curriculum:
    return Curriculum.from_dict({"schedules": [schedule]})


def value_at(c: Curriculum, timesteps: int, rng=None):
    c.update(0.0, False, timesteps, 10**9)
    (v,) = c.values(rng or np.random.default_rng(0)).values()
    return v


def test_exponential_ramp_formula():
    c = one({"schedule": "exponential", "parameter": "reward_params.penalty_offset",
             "min": 0.5, "max": 2.5, "tau": 1000})  # fmt: skip
    assert value_at(c, 0) == pytest.approx(0.5)
    assert value_at(c, 1000) == pytest.approx(0.5 + 2.0 * (1 - math.exp(-1)))  # 1.7642
    assert value_at(c, 2000) == pytest.approx(2.229329434)  # 0.5 + 2 (1 - e^-2)
    assert value_at(c, 10**7) == pytest.approx(2.5)
    assert c.lesson_numbers() == {"reward_params.penalty_offset": 0}
    assert not c.last_changes  # a ramp has no lessons


def test_exponential_ramp_integer_and_decreasing():
    c = one({"schedule": "exponential", "parameter": "n", "min": 5, "max": 20, "tau": 100,
             "integer": True})  # fmt: skip
    assert value_at(c, 50) == 11  # 5 + 15 (1 - e^-0.5) = 10.90
    assert value_at(c, 100) == 14  # 14.48
    assert isinstance(value_at(c, 100), int)
    down = one({"schedule": "exponential", "parameter": "d", "min": 10, "max": 2, "tau": 10})
    assert value_at(down, 10) == pytest.approx(10 - 8 * (1 - math.exp(-1)))


def test_sequence_then_mix():
    c = one({"schedule": "sequence", "parameter": "scene_params.box_size", "levels": [1, 6, 11],
             "names": ["LV1", "LV6", "LV11"], "timesteps_per_level": 100})  # fmt: skip
    assert [value_at(c, t) for t in (0, 99)] == [1, 1]
    assert value_at(c, 100) == 6
    assert [(x.lesson, x.lesson_name, x.value) for x in c.last_changes] == [(1, "LV6", "6")]
    assert value_at(c, 299) == 11
    value_at(c, 300)
    assert [(x.lesson, x.lesson_name) for x in c.last_changes] == [(3, "mix")]
    rng = np.random.default_rng(0)
    draws = [c.values(rng)["scene_params.box_size"] for _ in range(3000)]
    for level in (1, 6, 11):
        assert draws.count(level) / 3000 == pytest.approx(1 / 3, abs=0.03)


def test_sequence_then_hold():
    c = one({"schedule": "sequence", "parameter": "p", "levels": [[1, 1], [2, 2]],
             "timesteps_per_level": 10, "then": "hold"})  # fmt: skip
    assert value_at(c, 5) == [1, 1]
    assert value_at(c, 10**6) == [2, 2]
    assert c.lesson_numbers() == {"p": 1}


ADAPTIVE = {"schedule": "adaptive", "parameter": "scene_params.n_obstacles", "start": 10,
            "min": 0, "max": 20, "step": 2, "band": [0.4, 0.6], "window": 5}  # fmt: skip


def episodes(c: Curriculum, successes) -> list[bool]:
    return [c.update(0.0, s, 0, 1) for s in successes]


def current(c: Curriculum):
    return c.values(np.random.default_rng(0))["scene_params.n_obstacles"]


def test_adaptive_steps_up_and_down_by_the_window():
    c = one(ADAPTIVE)
    assert episodes(c, [True] * 5) == [False] * 4 + [True]
    assert current(c) == 12 and isinstance(current(c), int)
    change = c.last_changes[0]
    assert (change.lesson, change.measure, change.value) == (1, 1.0, "12")
    assert episodes(c, [True] * 5)[-1] and current(c) == 14  # the window restarted
    assert episodes(c, [False] * 10) == [False] * 4 + [True] + [False] * 4 + [True]
    assert current(c) == 10 and c.lesson_numbers() == {"scene_params.n_obstacles": 0}
    assert not any(episodes(c, [True, False, True, False, True] * 4))  # 0.4 .. 0.6 holds
    assert current(c) == 10


def test_adaptive_stays_within_min_and_max():
    c = one({**ADAPTIVE, "start": 18, "step": 5})
    episodes(c, [True] * 30)
    assert current(c) == 20
    c = one({**ADAPTIVE, "start": 1})
    episodes(c, [False] * 30)
    assert current(c) == 0


def test_adaptive_holds_the_band_for_a_simulated_learner():
    # success probability falls with difficulty; the band [0.4, 0.6] means values 10 .. 15
    c = one({"schedule": "adaptive", "parameter": "d", "start": 0, "min": 0, "max": 25,
             "step": 1, "band": [0.4, 0.6], "window": 20})  # fmt: skip
    rng = np.random.default_rng(0)
    values, successes = [], []
    for _ in range(6000):
        v = c.values(rng)["d"]
        s = bool(rng.random() < 1 - v / 25)
        c.update(0.0, s, 0, 1)
        values.append(v)
        successes.append(s)
    late_v, late_s = np.array(values[2000:]), np.array(successes[2000:])
    assert 0.4 <= late_s.mean() <= 0.6
    assert np.mean((late_v >= 8) & (late_v <= 17)) > 0.95
    assert values[0] == 0 and max(values[:2000]) >= 10  # it climbed there


@pytest.mark.parametrize(
    ("schedule", "expected"),
    [
        ({**ADAPTIVE, "step": 0}, "step: must not be 0"),
        ({**ADAPTIVE, "band": [0.7, 0.3]}, "band: need 0 <= low <= high <= 1"),
        ({**ADAPTIVE, "start": 30}, "start: 30 must lie in [min, max] = [0, 20]"),
        ({**ADAPTIVE, "windw": 5}, "unknown key 'windw' (did you mean 'window'?)"),
        (
            {"schedule": "sequence", "parameter": "p", "levels": [1, 2], "names": ["a"],
             "timesteps_per_level": 5},
            "names: give one per level (2), got 1",
        ),
        (
            {"schedule": "sequence", "parameter": "p", "levels": [1], "timesteps_per_level": 5,
             "then": "shuffle"},
            "then: Input should be 'mix' or 'hold'",
        ),
        (
            {"schedule": "exponential", "parameter": "p", "min": 0, "max": 1, "tau": 0},
            "tau: Input should be greater than 0",
        ),
    ],
)  # fmt: skip
def test_bad_schedules_name_the_field(schedule, expected):
    with pytest.raises(ConfigError) as info:
        one(schedule)
    assert f"schedules[0] ({schedule['parameter']}): {expected}" in str(info.value)

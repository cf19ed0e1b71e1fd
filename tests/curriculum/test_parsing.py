"""Curriculum files: the exploration examples parse and fit the env, bad files name their mistake."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.curriculum import Curriculum, load_curriculum
from boxpush2d.errors import ConfigError

EXPLORATION = Path(__file__).resolve().parents[2] / "experiments" / "exploration"
THRESHOLDS = [1, 2, 2.5, 2.8, 3, 3.5]  # the table's seventh (4) belongs to the last lesson
TABLE = {
    "scene_params.n_obstacles": [8, 10, 13, 15, 17, 18, 20],
    "scene_params.min_spawn_distance": [6, 6, 4, 4, 3, 3, 2],
    "scene_params.target_distance": [25, 28, 30, 33, 35, 37, 40],
}
PENALTY = {"reward_params.penalty_offset": [0.5, 1.5, 2, 2.5, 2.5, 2.5, 2.5]}


def lessons_of(c: Curriculum, parameter: str):
    return c.tracks[parameter].lessons


@pytest.mark.parametrize(
    ("name", "table"),
    [("curriculum.yaml", TABLE), ("curriculum_hard_penalty.yaml", {**TABLE, **PENALTY})],
)
def test_exploration_files_hold_the_table(name, table):
    c = load_curriculum(EXPLORATION / name)
    assert c.parameters == tuple(table)
    rng = np.random.default_rng(0)
    for parameter, column in table.items():
        lessons = lessons_of(c, parameter)
        assert [x.value.draw(rng) for x in lessons] == column
        criteria = [x.completion_criteria for x in lessons[:-1]]
        assert [k.threshold for k in criteria] == THRESHOLDS
        assert {(k.measure, k.min_lesson_length, k.signal_smoothing) for k in criteria} == {("reward", 100, True)}
        assert lessons[-1].completion_criteria is None
    header = [x for x in (EXPLORATION / name).read_text().splitlines() if x.startswith("#")]
    assert any("table" in x for x in header)


def test_every_exploration_lesson_is_valid_for_the_env():
    c = load_curriculum(EXPLORATION / "curriculum_hard_penalty.yaml")
    env = gym.make("boxpush2d/Explore-v0", rewards="exploration_hard")
    rng = np.random.default_rng(0)
    for k in range(7):
        values = {p: lessons_of(c, p)[k].value.draw(rng) for p in c.parameters}
        env.unwrapped.set_parameters(values)
        env.reset(seed=k)
        now = env.unwrapped.parameters()
        assert now["scene_params"]["n_obstacles"] == values["scene_params.n_obstacles"]
        assert now["reward_params"]["penalty_offset"] == values["reward_params.penalty_offset"]
    env.close()


def test_bare_mapping_and_full_mlagents_file_load():
    bare = Curriculum.from_dict({"rewards.collision": -0.1, "scene_params.n_obstacles": 4})
    assert bare.values(np.random.default_rng(0)) == {
        "rewards.collision": -0.1,
        "scene_params.n_obstacles": 4,
    }
    full = Curriculum.from_dict(
        {
            "behaviors": {"Explore": {"trainer_type": "ppo", "max_steps": 1e6}},
            "environment_parameters": {"scene_params.n_obstacles": 4},
            "schedules": [
                {
                    "schedule": "exponential",
                    "parameter": "reward_params.penalty_offset",
                    "min": 0.5,
                    "max": 2.5,
                    "tau": 1e5,
                }  # fmt: skip
            ],
        }
    )
    assert full.parameters == ("scene_params.n_obstacles", "reward_params.penalty_offset")


def two_lessons(criteria: dict, first=1, second=2) -> dict:
    return {
        "curriculum": [
            {"name": "easy", "completion_criteria": criteria, "value": first},
            {"name": "hard", "value": second},
        ]
    }


P = "scene_params.n_obstacles"
BAD = {
    "unknown_key": (
        {P: two_lessons({"treshold": 1.0})},
        [f"{P}: curriculum[0] (easy).completion_criteria", "unknown key 'treshold'",
         "did you mean 'threshold'?", "allowed: behavior, measure, min_lesson_length"],
    ),
    "missing_threshold": (
        {P: two_lessons({"measure": "reward"})},
        [f"{P}: curriculum[0] (easy).completion_criteria.threshold: Field required"],
    ),
    "unknown_sampler": (
        {P: {"sampler_type": "unifrom", "sampler_parameters": {"min_value": 0, "max_value": 1}}},
        [f"{P}: sampler_type: unknown sampler_type 'unifrom'", "did you mean 'uniform'?",
         "allowed: constant, gaussian, multirangeuniform, uniform"],
    ),
    "unknown_sampler_in_lesson": (
        {P: two_lessons({"threshold": 1}, second={"sampler_type": "normal", "sampler_parameters": {}})},
        [f"{P}: curriculum[1] (hard).value.sampler_type: unknown sampler_type 'normal'"],
    ),
    "wrong_sampler_key": (
        {P: {"sampler_type": "uniform", "sampler_parameters": {"mean": 1}}},
        [f"{P}: sampler_parameters: a uniform sampler takes min_value, max_value, not mean"],
    ),
    "misspelled_sampler_key": (
        {P: {"sampler_type": "uniform", "sampler_parameters": {"min_valu": 1}}},
        ["sampler_parameters: unknown key 'min_valu'", "did you mean 'min_value'?"],
    ),
    "min_above_max": (
        {P: {"sampler_type": "uniform", "sampler_parameters": {"min_value": 3, "max_value": 1}}},
        ["min_value 3.0 is greater than max_value 1.0"],
    ),
    "unknown_measure": (
        {P: two_lessons({"measure": "rewards", "threshold": 1})},
        ["completion_criteria.measure: unknown measure 'rewards'", "did you mean 'reward'?"],
    ),
    "progress_threshold_above_one": (
        {P: two_lessons({"measure": "progress", "threshold": 2})},
        ["threshold: must lie in [0, 1] for measure 'progress'"],
    ),
    "lesson_without_criteria": (
        {P: {"curriculum": [{"name": "a", "value": 1}, {"name": "b", "value": 2}]}},
        [f"{P}: curriculum[0] (a): completion_criteria is required on every lesson but the last"],
    ),
    "missing_value": (
        {P: {"curriculum": [{"name": "a", "value": None}]}},
        [f"{P}: curriculum[0] (a).value: a value is required"],
    ),
    "unknown_section": (
        {"environment_parameter": {P: 1}, "schedules": []},
        ["unknown key 'environment_parameter'", "did you mean 'environment_parameters'?"],
    ),
    "unknown_schedule": (
        {"schedules": [{"schedule": "exponentail", "parameter": "x"}]},
        ["schedules[0] (x): unknown schedule 'exponentail'", "did you mean 'exponential'?"],
    ),
    "schedule_missing_tau": (
        {"schedules": [{"schedule": "exponential", "parameter": "x", "min": 0, "max": 1}]},
        ["schedules[0] (x): tau: Field required"],
    ),
    "scheduled_twice": (
        {"environment_parameters": {"x": 1},
         "schedules": [{"schedule": "exponential", "parameter": "x", "min": 0, "max": 1, "tau": 5}]},
        ["schedules[0] (x): parameter 'x' is already scheduled"],
    ),
    "empty": ({"environment_parameters": {}}, ["defines no parameters"]),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_curricula_name_the_field(case):
    raw, expected = BAD[case]
    with pytest.raises(ConfigError) as info:
        Curriculum.from_dict(raw, "bad.yaml")
    message = str(info.value)
    assert message.startswith("bad.yaml: ")
    for text in expected:
        assert text in message


def test_load_curriculum_names_the_file(tmp_path):
    path = tmp_path / "typo.yaml"
    path.write_text(f"{P}:\n  sampler_type: uniform\n  sampler_parameter: {{}}\n")
    with pytest.raises(ConfigError, match=r"typo\.yaml: .*unknown key 'sampler_parameter'"):
        load_curriculum(path)
    path.write_text(f"{P}: [1, 2\n")
    with pytest.raises(ConfigError, match=r"typo\.yaml: line \d+, column \d+: invalid YAML"):
        load_curriculum(path)
    with pytest.raises(ConfigError, match="missing.yaml: file not found"):
        load_curriculum(tmp_path / "missing.yaml")
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="must be a mapping of parameters, got list"):
        load_curriculum(path)


def test_criteria_on_the_last_lesson_warn_and_are_ignored():
    raw = {P: {"curriculum": [{"name": "only", "completion_criteria": {"threshold": 1}, "value": 1},
                              {"name": "last", "completion_criteria": {"threshold": 1}, "value": 2}]}}  # fmt: skip
    with pytest.warns(UserWarning, match="'last' is the last one"):
        c = Curriculum.from_dict(raw)
    for _ in range(5):
        c.update(10.0, True, 0, 100)
    assert c.lesson_numbers() == {P: 1}

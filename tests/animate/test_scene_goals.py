"""`goals` in a SceneSpec: one box_pose goal per further box, validated like `goal`."""

import pytest
import yaml

from boxpush2d.errors import ConfigError
from boxpush2d.scenes import catalog, check_scene, parse_scene
from boxpush2d.scenes.spec import SceneSpec


def _raw():
    return yaml.safe_load(catalog("storeroom").to_yaml())


def test_goals_round_trip_and_scenes_without_them_serialise_as_before():
    spec = catalog("storeroom")
    assert SceneSpec.model_validate(yaml.safe_load(spec.to_yaml())) == spec
    assert [g.box for g in spec.box_goals()] == ["crate_a", "crate_b"]
    assert "goals" not in catalog("library").to_dict()
    assert catalog("library").box_goals() == (catalog("library").goal,)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"box": "crate_c"}, "goals[0].box: no box named 'crate_c'; boxes: crate_a, crate_b"),
        ({"box": "crate_a"}, "goals[0].box: box 'crate_a' already has a goal in goal"),
        ({"box": None}, "goals[0].box: required (the box this pose is for); boxes: crate_a, crate_b"),
        ({"position": [30.0, 2.0]}, "goals[0].position: [30.0, 2.0] lies outside the arena"),
        ({"position": [8.0, 5.0]}, "goals[0]: the box at its goal pose overlaps obstacles[0] (shelf)"),
    ],
)
def test_a_bad_entry_of_goals_is_named(change, message):
    raw = _raw()
    raw["goals"][0].update(change)
    raw["goals"][0] = {k: v for k, v in raw["goals"][0].items() if v is not None}
    with pytest.raises(ConfigError) as err:
        parse_scene(raw, "room.yaml")
    assert message in str(err.value)


def test_two_goals_for_one_box_and_other_kinds_are_refused():
    raw = _raw()
    raw["goals"].append(dict(raw["goals"][0]))
    with pytest.raises(ConfigError, match=r"goals\[1\].box: box 'crate_b' already has a goal in goals\[0\]"):
        parse_scene(raw)
    raw = _raw()
    raw["goals"][0] = {"kind": "box_in_region", "box": "crate_b", "polygon": [[11, 1], [13, 1], [13, 3]]}
    with pytest.raises(ConfigError, match=r"goals\[0\].kind: 'box_in_region' cannot be listed in goals"):
        parse_scene(raw)


def test_a_goal_in_goals_behind_a_closed_wall_is_a_dead_end():
    raw = _raw()
    raw["obstacles"] += [
        {"name": "pen_side", "polygon": [[10.0, 0.0], [10.6, 0.0], [10.6, 4.4], [10.0, 4.4]]},
        {"name": "pen_top", "polygon": [[10.0, 4.4], [16.0, 4.4], [16.0, 5.0], [10.0, 5.0]]},
    ]
    problems = check_scene(SceneSpec.model_validate(raw))
    assert len(problems) == 1 and problems[0].startswith("goals[0]: dead end — box 'crate_b' cannot reach")

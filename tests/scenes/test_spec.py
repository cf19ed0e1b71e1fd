"""The scene schema: closed models, goal kinds, obstacle shapes, loading, the JSON Schema, resolve()."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pydantic import ValidationError
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.config import parse_model
from boxpush2d.errors import ConfigError
from boxpush2d.scenes import (
    FAMILIES,
    SceneSpec,
    catalog,
    catalog_names,
    generate,
    load,
    parse_scene,
    resolve,
    save,
)
from boxpush2d.scenes.goals import GOAL_CLASSES
from boxpush2d.scenes.spec import GOAL_KINDS, Obstacle

runner = CliRunner()

SCENE_KEYS = "agents, animation_tolerance, arena, boxes, floor, goal, goals, meta, name, obstacles"
AGENT_KEYS = "angle, color, friction, mass, max_angular_speed, max_force, max_speed, name, position, radius, tag"


def raw_scene(**changes):
    """Plain data of a small valid scene: a 10 x 10 m arena, one agent, one box, a box_pose goal."""
    data = {
        "name": "probe",
        "arena": {"width": 10.0, "height": 10.0},
        "agents": [{"name": "agent", "position": [1.0, 1.0]}],
        "boxes": [{"name": "crate", "position": [3.0, 3.0], "size": [1.0, 1.0]}],
        "goal": {"kind": "box_pose", "box": "crate", "position": [7.0, 7.0]},
    }
    data.update(changes)
    return data


def problems_of(raw, model=SceneSpec) -> list[str]:
    with pytest.raises(ConfigError) as info:
        parse_model(model, raw, "probe.yaml")
    assert info.value.source == "probe.yaml"
    assert str(info.value).startswith("probe.yaml: ")
    return info.value.problems


def test_raw_scene_is_valid():
    spec = parse_scene(raw_scene(), "probe.yaml")
    assert spec.box("crate").size == (1.0, 1.0)
    assert spec.goal_box() == spec.box("crate")


# --- closed models: unknown keys ------------------------------------------------------------
def test_unknown_top_level_key_names_the_key_suggests_and_lists_allowed():
    (problem,) = problems_of(raw_scene(agnets=[]))
    assert problem == (f"unknown key 'agnets' (did you mean 'agents'?); allowed: {SCENE_KEYS}")


def test_unknown_nested_key_names_the_object_and_its_allowed_keys():
    raw = raw_scene(agents=[{"name": "robot", "position": [1.0, 1.0], "raduis": 0.3}])
    (problem,) = problems_of(raw)
    assert problem == (f"agents[0] (robot): unknown key 'raduis' (did you mean 'radius'?); allowed: {AGENT_KEYS}")


def test_unknown_key_deep_inside_goal_tolerance():
    goal = {"kind": "box_pose", "position": [7.0, 7.0], "tolerance": {"positon": 1.0}}
    (problem,) = problems_of(raw_scene(goal=goal))
    assert problem == ("goal.tolerance: unknown key 'positon' (did you mean 'position'?); allowed: angle, position")


def test_unknown_key_without_a_close_match_gives_no_suggestion():
    (problem,) = problems_of(raw_scene(zzzz=1))
    assert problem == f"unknown key 'zzzz'; allowed: {SCENE_KEYS}"
    assert "did you mean" not in problem


def test_every_unknown_key_is_reported():
    (problem,) = problems_of(raw_scene(obstacels=[], gaol={}))
    assert "unknown key 'obstacels' (did you mean 'obstacles'?)" in problem
    assert "unknown key 'gaol' (did you mean 'goal'?)" in problem


def test_problems_in_several_objects_are_all_reported():
    raw = raw_scene(
        agents=[{"name": "robot", "position": [1.0, 1.0], "radius": -1.0}],
        boxes=[{"name": "crate", "position": [3.0, 3.0], "size": [1.0, 1.0], "mass": 0.0}],
    )
    problems = problems_of(raw)
    assert len(problems) == 2
    assert problems[0].startswith("agents[0] (robot).radius: ")
    assert problems[1].startswith("boxes[0] (crate).mass: ")
    assert all("greater than" in p for p in problems)


def test_models_are_frozen():
    spec = parse_scene(raw_scene())
    with pytest.raises(ValidationError):
        spec.name = "changed"
    assert spec.replace(name="changed").name == "changed"
    assert spec.name == "probe"


# --- goal kinds -------------------------------------------------------------------------------
GOAL_REQUIRED = {
    "box_pose": ["position"],
    "agent_reach": ["position"],
    "touch_target": ["target"],
    "box_outside_circle": ["center", "radius"],
    "box_in_region": ["polygon"],
}
GOAL_EXAMPLE = {
    "box_pose": {"kind": "box_pose", "position": [7.0, 7.0]},
    "agent_reach": {"kind": "agent_reach", "position": [7.0, 7.0]},
    "touch_target": {"kind": "touch_target", "target": {"position": [7.0, 7.0]}},
    "box_outside_circle": {"kind": "box_outside_circle", "center": [5.0, 5.0], "radius": 4.0},
    "box_in_region": {"kind": "box_in_region", "polygon": [[6, 6], [9, 6], [9, 9], [6, 9]]},
}
GOAL_KEYS = {
    "box_pose": "angle, box, kind, position, symmetric, tolerance",
    "agent_reach": "agent, kind, position, tolerance",
    "touch_target": "agent, kind, target",
    "box_outside_circle": "boxes, center, kind, radius",
    "box_in_region": "box, kind, polygon",
}
# a field each kind does not use
GOAL_FOREIGN = {
    "box_pose": ("target", {"position": [7.0, 7.0]}),
    "agent_reach": ("box", "crate"),
    "touch_target": ("tolerance", {"position": 1.0}),
    "box_outside_circle": ("position", [1.0, 1.0]),
    "box_in_region": ("center", [1.0, 1.0]),
}


def test_goal_tables_cover_every_kind():
    assert set(GOAL_REQUIRED) == set(GOAL_EXAMPLE) == set(GOAL_KEYS) == set(GOAL_KINDS)


@pytest.mark.parametrize("kind", GOAL_KINDS)
def test_goal_kind_example_is_valid(kind):
    spec = parse_scene(raw_scene(goal=GOAL_EXAMPLE[kind]))
    assert spec.goal.kind == kind
    # only the kind's own fields are written out, and they read back the same
    assert set(spec.to_dict()["goal"]) <= set(GOAL_KEYS[kind].split(", "))
    assert SceneSpec.model_validate(spec.to_dict()) == spec


@pytest.mark.parametrize("kind", GOAL_KINDS)
def test_goal_kind_requires_its_fields(kind):
    (problem,) = problems_of(raw_scene(goal={"kind": kind}))
    assert problem == f"goal: kind '{kind}' needs {', '.join(GOAL_REQUIRED[kind])}"


@pytest.mark.parametrize("kind", GOAL_KINDS)
def test_goal_kind_forbids_fields_of_other_kinds(kind):
    field, value = GOAL_FOREIGN[kind]
    (problem,) = problems_of(raw_scene(goal={**GOAL_EXAMPLE[kind], field: value}))
    assert problem == f"goal: kind '{kind}' does not use {field}; its keys are: {GOAL_KEYS[kind]}"


def test_goal_kind_both_missing_and_foreign_fields():
    (problem,) = problems_of(raw_scene(goal={"kind": "agent_reach", "box": "crate"}))
    assert "kind 'agent_reach' needs position" in problem
    assert "does not use box" in problem


def test_meta_must_be_finite_so_that_files_round_trip():
    (problem,) = problems_of(raw_scene(meta={"v": [1.0, float("nan")]}))
    assert "meta.v[1]: must be a finite number" in problem


def test_unknown_goal_kind_lists_the_kinds():
    (problem,) = problems_of(raw_scene(goal={"kind": "box_pos", "position": [7.0, 7.0]}))
    assert problem.startswith("goal: kind: unknown goal kind 'box_pos' (did you mean 'box_pose'?)")
    for kind in GOAL_KINDS:
        assert kind in problem


def test_goal_without_angle_omits_it():
    spec = parse_scene(raw_scene())
    assert spec.goal.angle is None
    assert "angle" not in spec.to_dict()["goal"]


# --- obstacles: polygon xor position + size ---------------------------------------------------
SQUARE = [[5.0, 5.0], [6.0, 5.0], [6.0, 6.0], [5.0, 6.0]]


@pytest.mark.parametrize(
    "fields",
    [
        {"polygon": SQUARE},
        {"position": [5.5, 5.5], "size": [1.0, 1.0]},
        {"position": [5.5, 5.5], "size": [1.0, 1.0], "angle": 0.3},
    ],
)
def test_obstacle_is_a_polygon_or_a_rectangle(fields):
    ob = parse_model(Obstacle, {"name": "o", **fields})
    assert (ob.polygon is None) == ("polygon" not in fields)


@pytest.mark.parametrize(
    "fields",
    [
        {"polygon": SQUARE, "position": [5.5, 5.5], "size": [1.0, 1.0]},
        {"polygon": SQUARE, "position": [5.5, 5.5]},
        {"polygon": SQUARE, "size": [1.0, 1.0]},
    ],
)
def test_obstacle_rejects_polygon_and_rectangle_together(fields):
    (problem,) = problems_of(raw_scene(obstacles=[{"name": "o", **fields}]))
    assert problem == ("obstacles[0] (o): give either 'polygon' or 'position' and 'size', not both")


@pytest.mark.parametrize("fields", [{}, {"position": [5.5, 5.5]}, {"size": [1.0, 1.0]}])
def test_obstacle_rectangle_needs_position_and_size(fields):
    (problem,) = problems_of(raw_scene(obstacles=[{"name": "o", **fields}]))
    assert problem == ("obstacles[0] (o): a rectangle needs both 'position' and 'size' (or give 'polygon')")


def test_obstacle_polygon_needs_three_points():
    (problem,) = problems_of(raw_scene(obstacles=[{"name": "o", "polygon": SQUARE[:2]}]))
    assert problem.startswith("obstacles[0] (o).polygon: ")
    assert "at least 3" in problem


# --- files ------------------------------------------------------------------------------------
def test_load_missing_file_names_the_file(tmp_path):
    path = tmp_path / "nowhere" / "scene.yaml"
    with pytest.raises(ConfigError) as info:
        load(path)
    assert info.value.source == str(path)
    assert str(path) in str(info.value)
    assert "file not found" in str(info.value)


def test_load_yaml_error_names_the_file_and_line(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: x\narena: {width: 10\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load(path)
    assert str(path) in str(info.value)
    assert "invalid YAML" in str(info.value)
    assert "line 3" in str(info.value)


@pytest.mark.parametrize("raw", [[1, 2], "scene", None, 3])
def test_a_scene_must_be_a_mapping(raw):
    with pytest.raises(ConfigError, match="must be a mapping of keys"):
        parse_scene(raw, "x.yaml")


def test_save_then_load_is_identity(tmp_path):
    spec = parse_scene(raw_scene())
    path = save(spec, tmp_path / "sub" / "probe.yaml")
    assert load(path) == spec
    assert not [p for p in path.parent.iterdir() if p.name != "probe.yaml"]  # no temp files left


# --- JSON Schema ------------------------------------------------------------------------------
def _refs(node):
    if isinstance(node, dict):
        if "$ref" in node:
            yield node["$ref"]
        for v in node.values():
            yield from _refs(v)
    elif isinstance(node, list):
        for v in node:
            yield from _refs(v)


def _check_schema(schema: dict) -> None:
    assert schema["type"] == "object"
    assert schema["additionalProperties"] is False
    for key in ("agents", "goal", "arena", "boxes", "obstacles", "floor"):
        assert key in schema["properties"]
    assert {"name", "arena", "agents"} <= set(schema["required"])
    defs = schema["$defs"]
    for ref in _refs(schema):
        assert ref.startswith("#/$defs/")
        assert ref.removeprefix("#/$defs/") in defs
    goal_defs = [c.__name__ for c in GOAL_CLASSES]
    for name in ("Agent", "Box", "Obstacle", "Arena", *goal_defs):
        assert defs[name]["additionalProperties"] is False
    # one definition per goal kind, told apart by `kind`, which a file must give
    assert {defs[n]["properties"]["kind"]["const"] for n in goal_defs} == set(GOAL_KINDS)
    assert all("kind" in defs[n]["required"] for n in goal_defs)
    union = schema["properties"]["goal"]["anyOf"][0]
    assert union["discriminator"]["propertyName"] == "kind" and len(union["oneOf"]) == len(GOAL_KINDS)


def test_scenes_schema_prints_json_schema():
    result = runner.invoke(app, ["scenes", "schema"])
    assert result.exit_code == 0, result.output
    _check_schema(json.loads(result.stdout))


def test_scenes_schema_writes_a_file(tmp_path):
    path = tmp_path / "scene.schema.json"
    result = runner.invoke(app, ["scenes", "schema", "--out", str(path)])
    assert result.exit_code == 0, result.output
    schema = json.loads(path.read_text(encoding="utf-8"))
    _check_schema(schema)
    assert schema == SceneSpec.model_json_schema()


# --- resolve() --------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(FAMILIES))
def test_resolve_family_name_generates_from_the_seed(name):
    spec = resolve(name, 7)
    assert spec.meta["family"] == name
    assert spec == generate(name, 7)


def test_resolve_family_passes_params():
    spec = resolve("sparse", 3, {"box_level": 6})
    assert spec.box().size == pytest.approx((1.5 * 1.5, 1.0 * 1.5))


@pytest.mark.parametrize("name", catalog_names())
def test_resolve_catalog_name(name):
    assert resolve(name) == catalog(name)


def test_resolve_yaml_path(tmp_path, monkeypatch):
    spec = parse_scene(raw_scene())
    path = save(spec, tmp_path / "probe.yaml")
    assert resolve(str(path)) == spec
    assert resolve(path) == spec
    monkeypatch.chdir(tmp_path)
    assert resolve("probe.yaml") == spec  # a bare file name, no separator
    assert resolve(spec) is spec


def test_resolve_missing_yaml_path_names_the_file(tmp_path):
    path = tmp_path / "missing.yaml"
    with pytest.raises(ConfigError, match="file not found") as info:
        resolve(str(path))
    assert str(path) in str(info.value)


@pytest.mark.parametrize(("name", "suggestion"), [("sprase", "sparse"), ("living_rom", "living_room")])
def test_resolve_unknown_name_suggests(name, suggestion):
    with pytest.raises(ConfigError) as info:
        resolve(name)
    text = str(info.value)
    assert f"unknown scene '{name}' (did you mean '{suggestion}'?)" in text
    for known in [*FAMILIES, *catalog_names()]:
        assert known in text
    assert "path to a .yaml file" in text


def test_resolve_params_only_for_families():
    with pytest.raises(ConfigError, match="generated families only"):
        resolve("living_room", params={"box_level": 2})


def test_resolve_family_rejects_unknown_param():
    with pytest.raises(ConfigError) as info:
        resolve("sparse", 0, {"box_levle": 2})
    assert "scene_params of 'sparse'" in str(info.value)
    assert "did you mean 'box_level'?" in str(info.value)


def test_catalog_unknown_name_suggests():
    with pytest.raises(ConfigError, match=r"did you mean 'library'\?"):
        catalog("libary")


def test_catalog_dir_is_where_the_package_is():
    import boxpush2d.scenes.io as io

    assert Path(io.__file__).parent / "catalog" == io.CATALOG_DIR

"""Malformed scene files are rejected by `boxpush2d scenes validate` with a clear message.

Every file under `malformed/` holds exactly one mistake, named in its first-line comment. The CLI must
exit 2, name the file, say what is wrong in words specific to the mistake, and never show a traceback.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

import boxpush2d.scenes
from boxpush2d.cli import app
from boxpush2d.scenes import catalog, catalog_names

MALFORMED_DIR = Path(__file__).parent / "malformed"
CATALOG_DIR = Path(boxpush2d.scenes.__file__).parent / "catalog"
REPO_ROOT = Path(__file__).resolve().parents[2]

# file -> substrings the validator's output must contain (besides the file's name)
EXPECTED: dict[str, tuple[str, ...]] = {
    "unknown_top_level_key.yaml": (
        "unknown key 'obstacels'",
        "did you mean 'obstacles'?",
        "allowed: agents, animation_tolerance, arena, boxes, floor, goal, goals, meta, name, obstacles",
    ),
    "unknown_box_key.yaml": (
        "boxes[0] (crate)",
        "unknown key 'sise'",
        "did you mean 'size'?",
        "allowed: angle, color, friction, mass, name, position, size, tag",
    ),
    "box_outside_arena.yaml": ("boxes[0] (crate).position", "outside the arena"),
    "agent_overlaps_obstacle.yaml": ("agents[0] (agent)", "overlaps obstacles[0] (pillar)"),
    "box_overlaps_box.yaml": ("boxes[0] (left)", "overlaps boxes[1] (right)"),
    "negative_mass.yaml": ("boxes[0] (crate).mass", "greater than 0"),
    "zero_box_size.yaml": ("boxes[0] (crate).size", "greater than or equal to 0.01"),
    "negative_agent_radius.yaml": ("agents[0] (agent).radius", "greater than or equal to 0.01"),
    "nan_position.yaml": ("boxes[0] (crate).position", "finite"),
    "infinite_arena.yaml": ("arena.width", "finite"),
    "friction_too_high.yaml": ("floor.friction", "less than or equal to 2"),
    "goal_missing_box.yaml": ("goal.box", "no box named 'cart'", "crate"),
    "dead_end.yaml": ("dead end", "crate"),
    "non_convex_obstacle.yaml": ("obstacles[0] (l_shape).polygon", "convex"),
    "yaml_syntax_error.yaml": ("invalid YAML", "line 8"),
    "top_level_list.yaml": ("must be a mapping", "list"),
    "duplicate_key.yaml": ("line 7", "key 'name' is given twice"),
    "goal_kind_misspelled.yaml": ("goal", "unknown goal kind", "did you mean", "box_in_region"),
    "goal_kind_missing_field.yaml": ("goal", "box_outside_circle", "needs radius"),
    "duplicate_names.yaml": ("obstacles[0] (crate).name", "already used by boxes[0] (crate)"),
}
SUBPROCESS_FILES = (
    "unknown_top_level_key.yaml",
    "nan_position.yaml",
    "dead_end.yaml",
    "yaml_syntax_error.yaml",
)

runner = CliRunner()


def malformed_files() -> list[str]:
    return sorted(p.name for p in MALFORMED_DIR.glob("*.yaml"))


def validate(*paths: Path):
    return runner.invoke(app, ["scenes", "validate", *map(str, paths)])


def assert_rejected(output: str, path: Path, expected: tuple[str, ...]) -> None:
    assert "Traceback" not in output
    assert str(path) in output
    for text in expected:
        assert text in output, f"{text!r} not in output:\n{output}"


def test_every_malformed_file_has_an_expectation_and_a_comment():
    assert malformed_files() == sorted(EXPECTED)
    for name in EXPECTED:
        first = (MALFORMED_DIR / name).read_text(encoding="utf-8").splitlines()[0]
        assert first.startswith("# ") and len(first) > 10, name


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_validate_rejects_malformed_file(name):
    path = MALFORMED_DIR / name
    result = validate(path)
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert_rejected(result.output, path, EXPECTED[name])
    assert "ok:" not in result.output
    assert "problems" not in result.output  # exactly one mistake per file


@pytest.mark.parametrize("name", SUBPROCESS_FILES)
def test_validate_rejects_malformed_file_in_subprocess(name):
    path = MALFORMED_DIR / name
    proc = subprocess.run(
        [sys.executable, "-m", "boxpush2d", "scenes", "validate", str(path)],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert proc.stdout == ""  # the problems go to stderr
    assert_rejected(proc.stderr, path, EXPECTED[name])


def test_catalog_names_match_catalog_files():
    files = sorted(p.stem for p in CATALOG_DIR.glob("*.yaml"))
    assert files
    assert catalog_names() == files


@pytest.mark.parametrize("name", catalog_names())
def test_catalog_scene_loads(name):
    spec = catalog(name)
    assert spec.name


def test_all_catalog_files_validate():
    paths = sorted(CATALOG_DIR.glob("*.yaml"))
    result = validate(*paths)
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    for p in paths:
        assert f"ok: {p}" in result.output


def test_validate_several_files_reports_each_bad_one():
    bad = [MALFORMED_DIR / n for n in ("negative_mass.yaml", "dead_end.yaml", "top_level_list.yaml")]
    good = CATALOG_DIR / "living_room.yaml"
    result = validate(bad[0], good, bad[1], bad[2])
    assert result.exit_code == 2, result.output
    assert f"ok: {good}" in result.output
    for p in bad:
        assert_rejected(result.output, p, EXPECTED[p.name])
        assert f"ok: {p}" not in result.output


def test_validate_missing_file_exits_2():
    path = MALFORMED_DIR / "no_such_scene.yaml"
    result = validate(path)
    assert result.exit_code == 2, result.output
    assert_rejected(result.output, path, ("file not found",))


def test_validate_ok_line_keeps_a_long_path_whole(tmp_path):
    folder = tmp_path / ("a_folder_with_a_long_name_" * 3)
    folder.mkdir()
    path = folder / "living_room.yaml"
    path.write_text((CATALOG_DIR / "living_room.yaml").read_text(encoding="utf-8"), "utf-8")
    result = validate(path)
    assert result.exit_code == 0, result.output
    assert f"ok: {path}" in result.output

"""Dead ends, gaps and placement checks on constructed scenes; catalog provenance; the demo."""

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.scenes import FAMILIES, catalog, catalog_names, check_scene, generate
from boxpush2d.scenes.occupancy import OccupancyGrid
from boxpush2d.scenes.spec import SceneSpec


def wall_with_gap(gap: float, box_size=(1.0, 1.0), agent_radius=0.4) -> SceneSpec:
    """A 20 x 10 arena cut by a wall at x = 10 with one opening of width `gap` centred at y = 5."""
    lo, hi = 5.0 - gap / 2, 5.0 + gap / 2
    return SceneSpec.model_validate(
        {
            "name": "gap",
            "arena": {"width": 20.0, "height": 10.0},
            "agents": [{"position": (2.0, 5.0), "radius": agent_radius}],
            "boxes": [{"name": "box", "position": (5.0, 5.0), "size": box_size}],
            "obstacles": [
                {"name": "lower", "polygon": [(9.5, 0.0), (10.5, 0.0), (10.5, lo), (9.5, lo)]},
                {"name": "upper", "polygon": [(9.5, hi), (10.5, hi), (10.5, 10.0), (9.5, 10.0)]},
            ],
            "goal": {"kind": "box_pose", "box": "box", "position": (15.0, 5.0)},
        }
    )


@pytest.mark.parametrize(("gap", "dead"), [(0.8, True), (0.95, True), (1.1, False), (3.0, False)])
def test_box_passes_a_gap_only_when_it_is_as_wide_as_its_clearance(gap, dead):
    problems = check_scene(wall_with_gap(gap))
    assert bool(problems) == dead, problems
    if dead:
        assert "dead end" in problems[0] and "box 'box'" in problems[0]


def test_a_large_agent_needs_a_gap_for_itself_too():
    # the box (0.6 m wide) fits a 1.2 m gap, but its 1.4 m agent behind it does not
    assert check_scene(wall_with_gap(1.2, box_size=(0.6, 0.6), agent_radius=0.7))
    assert not check_scene(wall_with_gap(1.6, box_size=(0.6, 0.6), agent_radius=0.7))


def test_agent_that_cannot_reach_the_box_is_a_dead_end():
    spec = wall_with_gap(0.3)
    moved = spec.replace(boxes=(spec.boxes[0].model_copy(update={"position": (15.0, 3.0)}),))
    moved = moved.replace(goal=spec.goal.model_copy(update={"position": (17.0, 7.0)}))
    problems = check_scene(moved)
    assert problems and "cannot get to box 'box'" in problems[0]


def test_goal_pose_inside_an_obstacle_is_reported():
    spec = wall_with_gap(3.0)
    bad = spec.replace(goal=spec.goal.model_copy(update={"position": (10.0, 1.0), "angle": 0.0}))
    assert any("goal pose overlaps obstacles[0] (lower)" in p for p in check_scene(bad))


def test_clearance_map_matches_the_distance_to_a_wall():
    spec = wall_with_gap(3.0)
    grid = OccupancyGrid.of(spec, 0.1)
    clearance = grid.clearance()
    i, j = grid.index((5.0, 5.0))  # nearest: the gap's corners at (9.5, 5 -+ 1.5)
    assert clearance[i, j] == pytest.approx(np.hypot(4.5, 1.5), abs=0.1)
    i, j = grid.index((2.0, 0.55))
    assert clearance[i, j] == pytest.approx(0.5, abs=0.1)


def test_catalog_family_scenes_are_what_the_generator_command_makes():
    for name in FAMILIES:
        stored = catalog(f"{name}_0")
        assert stored == generate(name, 0), f"regenerate {name}_0.yaml with `boxpush2d scenes generate`"


def test_every_catalog_scene_is_valid_and_authored_scenes_have_box_goals():
    for name in catalog_names():
        assert check_scene(catalog(name)) == []
    for name in ("living_room", "library"):
        spec = catalog(name)
        assert spec.goal.kind == "box_pose" and len(spec.obstacles) >= 5 and spec.floor.zones


def test_demo_writes_the_scene_sheet(tmp_path):
    result = CliRunner().invoke(app, ["demo", "--out", str(tmp_path), "--per-family", "2"])
    assert result.exit_code == 0, result.output
    import cv2

    sheet = cv2.imread(str(tmp_path / "scenes.png"))
    assert sheet is not None and sheet.shape[0] > 700 and sheet.std() > 10
    for name in FAMILIES:
        data = yaml.safe_load((tmp_path / "scenes" / f"{name}.yaml").read_text())
        assert data["meta"]["family"] == name


def test_scenes_show_draws_a_non_blank_picture(tmp_path):
    png = tmp_path / "room.png"
    result = CliRunner().invoke(app, ["scenes", "show", "living_room", "--png", str(png)])
    assert result.exit_code == 0, result.output
    import cv2

    img = cv2.imread(str(png))
    h, w, _ = img.shape  # the clean look: the whole 20 x 14 m arena with its 1 m walls, true aspect ratio
    assert max(h, w) <= 640 and w >= 630 and abs(w / h - 22.0 / 16.0) < 0.01, img.shape
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 10
    assert "living_room" in result.output

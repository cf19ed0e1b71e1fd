"""Scene fields are documented (JSON Schema descriptions, the README reference) and a value of the wrong
form gets an error that says the expected form; the README stands alone (its design notes, its stills)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from boxpush2d.cli import app
from boxpush2d.scenes import catalog, catalog_names
from boxpush2d.scenes.reference import END, START, reference
from boxpush2d.scenes.spec import SceneSpec

ROOT = Path(__file__).resolve().parents[2]
ROOM = """name: room
arena: {width: 8.0, height: 6.0}
agents: [{position: [1, 1]}]
boxes: [{name: chair, position: [4, 3], size: [0.6, 0.6], COLOR}]
"""


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("color: brown", "color: Input should be a valid tuple; expected a list of 3 integers 0-255 (fill colour: "
                         "an RGB triple 0-255, e.g. [235, 140, 40])"),
        ("color: [300, 0, 0]", "color[0]: Input should be less than or equal to 255"),
        ("mass: heavy", "mass: Input should be a valid number, unable to parse string as a number; expected a "
                        "number in (0, 1000000] (mass [kg]"),
        ("angle: [1, 2]", "angle: Input should be a valid number; expected a number in [-12.56637, 12.56637] "
                          "(start orientation [rad]"),
    ],
)  # fmt: skip
def test_type_errors_say_the_expected_form(tmp_path, value, expected):
    f = tmp_path / "room.yaml"
    f.write_text(ROOM.replace("COLOR", value))
    result = CliRunner().invoke(app, ["scenes", "validate", str(f)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert expected in " ".join(result.output.split()), result.output


def test_every_scene_field_has_a_json_schema_description():
    schema = SceneSpec.model_json_schema()
    models = {"SceneSpec": schema, **schema["$defs"]}
    missing = [f"{m}.{k}" for m, d in models.items() for k, v in d.get("properties", {}).items()
               if not v.get("description")]  # fmt: skip
    assert not missing and len(models) >= 10
    assert "RGB triple 0-255" in schema["$defs"]["Box"]["properties"]["color"]["description"]
    assert "pi" in schema["$defs"]["BoxPoseGoal"]["properties"]["symmetric"]["description"]


def test_the_readme_reference_is_the_schema_and_stands_alone():
    readme = (ROOT / "README.md").read_text()
    section = readme.split(START, 1)[1].split(END, 1)[0]
    assert section.strip() == reference().strip(), "run: python docs/scene_reference.py"
    for key in ("color", "tag", "goals", "symmetric", "wall_thickness", "max_force", "tolerance", "zones"):
        assert f"| `{key}` |" in section
    assert "../shared" not in readme and "(docs/design.md)" in readme and (ROOT / "docs" / "design.md").exists()
    for image in re.findall(r"\]\((docs/img/[^)]+\.png)\)", readme):
        assert (ROOT / image).exists(), image
    stills = {p.stem for p in (ROOT / "docs" / "img").glob("*.png") if not p.stem.startswith("clip_")}
    assert stills == set(catalog_names())  # python docs/stills.py
    clips = {p.stem for p in (ROOT / "docs" / "img").glob("clip_*.png")}
    assert clips == {
        f"clip_{s}_{k}" for s in ("living_room", "library", "storeroom") for k in ("first", "middle", "last")
    }
    assert all(f"(docs/img/{c}.png)" in readme for c in clips)  # python docs/clip_stills.py


def test_the_catalog_stills_are_the_catalog_as_it_is_drawn_today():
    import cv2
    import numpy as np

    from boxpush2d.render.frames import FrameRenderer, get_look

    sys.path.insert(0, str(ROOT / "docs"))
    from stills import SIZE  # noqa: E402  (the script's own size)

    look = get_look("clean").but(names=True, scale_bar=True)
    for name in ("living_room", "library", "storeroom"):
        drawn = FrameRenderer(catalog(name), SIZE, look).draw()
        kept = cv2.cvtColor(cv2.imread(str(ROOT / "docs" / "img" / f"{name}.png")), cv2.COLOR_BGR2RGB)
        assert kept.shape == drawn.shape, name
        assert np.abs(kept.astype(int) - drawn.astype(int)).mean() < 1.0, f"{name}: run python docs/stills.py"


def test_the_readme_example_scene_is_valid_and_its_agent_is_one_the_generalist_policies_know():
    from boxpush2d.config import parse_yaml
    from boxpush2d.scenes.generators import FurnishedRoomParams
    from boxpush2d.scenes.io import parse_scene

    readme = (ROOT / "README.md").read_text()
    block = re.search(r"```yaml\n(name: living_room\n.*?)```", readme, re.S).group(1)
    scene = parse_scene(parse_yaml(block, "README.md"), "README.md")
    family = FurnishedRoomParams()
    for agent in scene.agents:  # the README says the example agent lies within the family's ranges
        for value, (lo, hi) in (
            (agent.radius, family.agent_radius),
            (agent.mass, family.agent_mass),
            (agent.max_force, family.agent_max_force),
            (agent.max_speed, family.agent_max_speed),
        ):
            assert lo <= value <= hi

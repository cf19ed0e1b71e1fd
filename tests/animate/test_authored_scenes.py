"""The animation's authored scenes: the twenty held-out rooms and the two-aisle warehouse load,
validate and can be animated (a goal pose per box, a path for every box)."""

from pathlib import Path

import pytest

from boxpush2d.animate import box_goals, plan_box
from boxpush2d.scenes import check_scene, load

ANIMATION = Path(__file__).parents[2] / "experiments" / "animation"
HELDOUT = sorted((ANIMATION / "heldout").glob("*.yaml"))


def test_there_are_twenty_held_out_rooms_each_its_own():
    specs = [load(p) for p in HELDOUT]
    assert len(specs) == 20 and len({s.name for s in specs}) == 20
    assert [s.name for s in specs] == [p.stem for p in HELDOUT]
    agents = {(s.agent().radius, s.agent().mass) for s in specs}
    boxes = {(tuple(s.box().size), s.box().mass) for s in specs}
    assert len(agents) >= 8 and len(boxes) >= 15  # agents and boxes of other sizes and masses
    oriented = sum(s.goal.angle is not None for s in specs)
    assert 0 < oriented < 20  # with and without an orientation


@pytest.mark.parametrize("path", [*HELDOUT, ANIMATION / "scenes" / "warehouse.yaml"], ids=lambda p: p.stem)
def test_an_authored_room_validates_and_every_box_has_a_path(path):
    spec = load(path)
    assert check_scene(spec) == []
    for goal in box_goals(spec):
        plan = plan_box(spec, goal.box, goal)
        assert plan.length > 0 and len(plan.legs()) == len(plan.waypoints) + 1

"""The goal classes (boxpush2d.scenes.goals), enumerated from the registry: each kind owns its point,
distance, orientation error, finished test, sensor region, drawing and checks, against values worked out
by hand on a small scene, and the batched kernel's reading of `kernel()` agrees with the methods."""

from __future__ import annotations

import math

import numpy as np
import pytest

from boxpush2d.envs.kernels import goal_tests
from boxpush2d.physics import World
from boxpush2d.scenes.goals import GOAL_CLASSES, GOAL_KINDS, Disc, GoalBase, Region, Target, make_goal
from boxpush2d.scenes.occupancy import OccupancyGrid
from boxpush2d.scenes.spec import SceneSpec

# a 10 x 10 m arena; the agent at (1, 1); box 'crate' (1 x 1 m) at (3, 3), box 'heavy' at (6, 3)
BASE = {
    "name": "goal_probe",
    "arena": {"width": 10.0, "height": 10.0},
    "agents": [{"name": "agent", "position": [1.0, 1.0]}],
    "boxes": [
        {"name": "crate", "position": [3.0, 3.0], "size": [1.0, 1.0]},
        {"name": "heavy", "position": [6.0, 3.0], "size": [1.0, 1.0], "mass": 40.0},
    ],
}
SQUARE = [[6.0, 6.0], [9.0, 6.0], [9.0, 9.0], [6.0, 9.0]]
# kind: (goal, point, d^t [m], phi [rad], finished (no target touched), the box it concerns, drawn marks)
CASES = {
    "box_pose": ({"kind": "box_pose", "box": "crate", "position": [7.0, 7.0], "angle": 0.5},
                 (7.0, 7.0), 4 * math.sqrt(2), 0.5, False, "crate", ["tolerance", "pose"]),
    "agent_reach": ({"kind": "agent_reach", "position": [1.0, 4.0]}, (1.0, 4.0), 3.0, 0.0, False, "crate",
                    ["tolerance"]),
    "touch_target": ({"kind": "touch_target", "target": {"position": [8.0, 8.0], "size": [1.0, 1.0]}},
                     (8.0, 8.0), 7 * math.sqrt(2), 0.0, False, "crate", ["target"]),
    # 'heavy' counts not: d^t is the crate's way out, 2 m from the circle's rim
    "box_outside_circle": ({"kind": "box_outside_circle", "boxes": ["crate"], "center": [3.0, 3.0], "radius": 2.0},
                           (3.0, 3.0), 2.0, 0.0, False, "crate", ["circle"]),
    "box_in_region": ({"kind": "box_in_region", "box": "heavy", "polygon": SQUARE}, (7.5, 7.5),
                      math.hypot(1.5, 4.5), 0.0, False, "heavy", ["region"]),
}  # fmt: skip
# kind: a goal of that kind that the same scene has finished
FINISHED = {
    "box_pose": {"kind": "box_pose", "box": "crate", "position": [3.3, 3.0], "angle": 0.2},
    "agent_reach": {"kind": "agent_reach", "position": [1.0, 1.4]},
    "touch_target": None,  # finished by touching only (see below)
    "box_outside_circle": {"kind": "box_outside_circle", "center": [3.0, 3.0], "radius": 2.0},  # heavy is out
    "box_in_region": {"kind": "box_in_region", "polygon": [[2.0, 2.0], [4.0, 2.0], [4.0, 4.0], [2.0, 4.0]]},
}
# kind: (a point where its mover counts as arrived, one where not) for the dead-end check
REACH = {"box_pose": ((7.0, 7.0), (1.0, 1.0)), "agent_reach": ((1.0, 4.0), (7.0, 7.0)),
         "touch_target": ((8.0, 8.0), (1.0, 1.0)), "box_outside_circle": ((8.0, 8.0), (3.0, 3.0)),
         "box_in_region": ((7.5, 7.5), (1.0, 1.0))}  # fmt: skip
ABSTRACT = ("point", "distance", "finished", "draw", "reach_cells")


def scene(goal: dict) -> SceneSpec:
    return SceneSpec.model_validate({**BASE, "goal": goal})


class Recorder:
    """A GoalCanvas that notes what it was asked to draw."""

    def __init__(self):
        self.marks: list[tuple[str, tuple]] = []

    def __getattr__(self, name):
        return lambda *args, **kw: self.marks.append((name, args))


def test_the_registry_covers_every_kind_once():
    assert set(CASES) == set(FINISHED) == set(GOAL_KINDS) and len(GOAL_CLASSES) == len(GOAL_KINDS)
    assert len({c.code for c in GOAL_CLASSES}) == len(GOAL_CLASSES)  # the kernel tells them apart
    for cls in GOAL_CLASSES:
        for name in ABSTRACT:  # a new kind that forgets one fails here
            assert getattr(cls, name) is not getattr(GoalBase, name), f"{cls.__name__} lacks {name}"


@pytest.mark.parametrize("kind", GOAL_KINDS)
def test_each_kind_measures_its_scene(kind):
    raw, point, dist, phi, finished, box, marks = CASES[kind]
    spec = scene(raw)
    g, world = spec.goal, World(spec)
    assert type(g).model_fields["kind"].default == kind and make_goal(raw) == g
    assert g.point() == pytest.approx(point, abs=1e-12)
    assert g.distance(spec, world, "agent") == pytest.approx(dist, abs=1e-9)
    assert g.orientation_error(spec, world) == pytest.approx(phi, abs=1e-12)
    assert g.orientation() == (0.5 if kind == "box_pose" else None)
    assert g.finished(spec, world, "agent", False) is finished
    assert g.box_name(spec) == box and g.agent_name(spec) == "agent"
    canvas = Recorder()
    g.draw(canvas, spec)
    assert [m for m, _ in canvas.marks] == marks
    assert g.placement_problems(spec) == [] and g.reference_problems(spec) == []
    grid = OccupancyGrid.of(spec, 0.25)
    cells = g.reach_cells(grid, spec.agent().radius)
    inside, outside = REACH[kind]
    assert cells.shape == grid.shape and cells[grid.index(inside)] and not cells[grid.index(outside)]


@pytest.mark.parametrize("kind", GOAL_KINDS)
def test_each_kind_knows_when_it_is_finished(kind):
    raw = FINISHED[kind]
    if raw is None:  # touch_target: the env reports the touch
        spec = scene(CASES[kind][0])
        assert spec.goal.finished(spec, World(spec), "agent", True)
        return
    spec = scene(raw)
    assert spec.goal.finished(spec, World(spec), "agent", False)


def test_shapes_outcome_and_metrics_of_each_kind():
    goals = {k: scene(CASES[k][0]).goal for k in GOAL_KINDS}
    assert goals["box_pose"].sensor_region() == Disc((7.0, 7.0), 0.5)
    assert goals["agent_reach"].sensor_region() == Disc((1.0, 4.0), 0.5)
    assert goals["box_in_region"].sensor_region() == Region(tuple(map(tuple, SQUARE)))
    assert goals["touch_target"].sensor_region() is None and goals["box_outside_circle"].sensor_region() is None
    assert goals["touch_target"].target_square() == Target(position=(8.0, 8.0), size=(1.0, 1.0))
    assert [k for k, g in goals.items() if g.target_square() is not None] == ["touch_target"]
    assert [k for k, g in goals.items() if g.moves_agent] == ["agent_reach", "touch_target"]
    assert [k for k, g in goals.items() if g.oriented] == ["box_pose"]
    spec = scene(FINISHED["box_outside_circle"])
    assert spec.goal.outcome(spec, World(spec)) == {"box_outside": "heavy"}
    assert spec.goal.episode_extras(spec, {"box_outside": "heavy"}) == {"box_outside": "heavy", "pushed_heavy": True}
    assert all(goals[k].outcome(spec, World(spec)) == {} for k in GOAL_KINDS if k != "box_outside_circle")
    spec = scene(CASES["box_pose"][0])
    assert spec.goal.moved_boxes(spec) == ["crate"] and scene(FINISHED["box_outside_circle"]).goal.moved_boxes(
        spec
    ) == ["crate", "heavy"]


def test_each_kind_names_its_own_mistakes():
    bad = {
        "box_pose": ({"kind": "box_pose", "box": "cart", "position": [12.0, 7.0]}, "goal.position", "goal.box"),
        "agent_reach": ({"kind": "agent_reach", "agent": "bob", "position": [-1.0, 7.0]}, "goal.position",
                        "goal.agent"),
        "touch_target": ({"kind": "touch_target", "agent": "bob", "target": {"position": [9.8, 5.0]}},
                         "goal.target", "goal.agent"),
        "box_outside_circle": ({"kind": "box_outside_circle", "boxes": ["cart"], "center": [11.0, 3.0],
                                "radius": 2.0}, "goal.center", "goal.boxes"),
        "box_in_region": ({"kind": "box_in_region", "box": "cart", "polygon": [[8, 8], [11, 8], [11, 11]]},
                          "goal.polygon", "goal.box"),
    }  # fmt: skip
    assert set(bad) == set(GOAL_KINDS)
    for raw, placed, named in bad.values():
        spec = scene(raw)
        (placement,) = spec.goal.placement_problems(spec)
        (reference,) = spec.goal.reference_problems(spec)
        assert placement.startswith(placed + ":") and reference.startswith(named + ":")


@pytest.mark.parametrize("kind", GOAL_KINDS)
@pytest.mark.parametrize("done", [False, True])
def test_the_kernel_reads_each_kind_as_its_methods_do(kind, done):
    raw = FINISHED[kind] if done and FINISHED[kind] is not None else CASES[kind][0]
    touched = done and FINISHED[kind] is None
    spec = scene(raw)
    g, world = spec.goal, World(spec)
    k = g.kernel(spec)
    names = ["agent", *(b.name for b in spec.boxes)]
    state = np.zeros((1, len(names), 6))
    for row, name in enumerate(names):
        state[0, row, :3] = world.pose(name)
    nb = len(spec.boxes)
    region = np.asarray(k.region if k.region is not None else [(0.0, 0.0)], dtype=float)[None]
    eligible = np.array([[k.eligible is not None and b.name in k.eligible for b in spec.boxes]])
    dist, phi, success, outside = np.zeros(1), np.zeros(1), np.zeros(1, bool), np.zeros(1, np.int64)
    box_row = names.index(g.box_name(spec))
    goal_tests(state, np.array([0]), np.array([box_row]), np.array([k.code]), np.array([g.point()]),
               np.array([k.tolerance[0]]), np.array([k.tolerance[1]]), np.array([k.angle is not None]),
               np.array([k.angle or 0.0]), np.array([k.symmetric]), np.array([k.center]), np.array([k.radius]), region,
               np.array([len(region[0]) if k.region is not None else 0]), eligible, np.array([nb]),
               np.array([[1 + j for j in range(nb)]]), np.array([touched]), dist, phi, success, outside)  # fmt: skip
    assert dist[0] == pytest.approx(g.distance(spec, world, "agent"), abs=1e-12)
    assert phi[0] == pytest.approx(g.orientation_error(spec, world), abs=1e-12)
    assert bool(success[0]) is g.finished(spec, world, "agent", touched)

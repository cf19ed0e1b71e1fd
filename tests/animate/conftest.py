"""Small scenes for the animation tests, built as data (no file needed)."""

from __future__ import annotations

import pytest

from boxpush2d.scenes.spec import SceneSpec

AGENT = {"position": (2.0, 5.0), "radius": 0.45, "mass": 70.0, "max_force": 600.0, "max_speed": 1.5}


def wall_scene(gap: float | None, agent: tuple[float, float] = AGENT["position"]) -> SceneSpec:
    """A 20 x 10 arena cut by a wall at x = 10 with an opening of width `gap` at y = 2 (None: no
    opening); the box at (5, 7), its goal at (15, 7), the agent at `agent`. Not validated: a wall
    without a gap is a dead end."""
    obstacles = [{"name": "wall", "polygon": [(9.6, 0.0), (10.4, 0.0), (10.4, 10.0), (9.6, 10.0)]}]
    if gap is not None:
        lo, hi = 2.0 - gap / 2, 2.0 + gap / 2
        obstacles = [
            {"name": "lower", "polygon": [(9.6, 0.0), (10.4, 0.0), (10.4, lo), (9.6, lo)]},
            {"name": "upper", "polygon": [(9.6, hi), (10.4, hi), (10.4, 10.0), (9.6, 10.0)]},
        ]
    return SceneSpec.model_validate(
        {
            "name": "wall",
            "arena": {"width": 20.0, "height": 10.0},
            "agents": [{**AGENT, "position": agent}],
            "boxes": [{"name": "crate", "position": (5.0, 7.0), "size": (1.0, 0.8), "mass": 15.0}],
            "obstacles": obstacles,
            "goal": {"kind": "box_pose", "box": "crate", "position": (15.0, 7.0)},
        }
    )


def open_scene(angle: float | None = None) -> SceneSpec:
    """An empty 14 x 10 room: the box 3 m from its goal, the agent 2.5 m behind it."""
    goal = {"kind": "box_pose", "box": "crate", "position": (9.0, 5.0), "tolerance": {"position": 0.5}}
    if angle is not None:
        goal["angle"] = angle
    return SceneSpec.model_validate(
        {
            "name": "open",
            "arena": {"width": 14.0, "height": 10.0},
            "agents": [{**AGENT, "position": (3.5, 5.0)}],
            "boxes": [{"name": "crate", "position": (6.0, 5.0), "size": (1.0, 0.8), "mass": 15.0}],
            "goal": goal,
        }
    )


@pytest.fixture
def scripted():
    from boxpush2d.animate import scripted_role

    return scripted_role("push"), scripted_role("navigate")


def corridor_scene(box_angle: float = 1.5708, goal_angle: float | None = None) -> SceneSpec:
    """A 20 x 10 hall cut by a wall at x = 8-12 with a 1.1 m corridor through it at y = 5: narrower
    than the 1.2 x 0.8 box's long side, so the box goes through lengthwise or not at all. The
    box starts crosswise at (4, 5); its goal is at (16, 5)."""
    goal = {"kind": "box_pose", "box": "crate", "position": (16.0, 5.0)}
    if goal_angle is not None:
        goal.update(angle=goal_angle, symmetric=True)
    return SceneSpec.model_validate(
        {
            "name": "corridor_hall",
            "arena": {"width": 20.0, "height": 10.0},
            "agents": [{**AGENT, "position": (2.0, 2.0)}],
            "boxes": [{"name": "crate", "position": (4.0, 5.0), "angle": box_angle, "size": (1.2, 0.8), "mass": 15.0}],
            "obstacles": [
                {"name": "south_block", "polygon": [(8.0, 0.0), (12.0, 0.0), (12.0, 4.45), (8.0, 4.45)]},
                {"name": "north_block", "polygon": [(8.0, 5.55), (12.0, 5.55), (12.0, 10.0), (8.0, 10.0)]},
            ],
            "goal": goal,
        }
    )


def corner_scene() -> SceneSpec:
    """A 16 x 10 room with a shelf standing out of the south wall to y = 5.2 at x = 7.5-8.5; the box at
    (4, 4.6) and its goal at (12, 6.5): the straight push catches the shelf's end (its corner)."""
    return SceneSpec.model_validate(
        {
            "name": "shelf_end",
            "arena": {"width": 16.0, "height": 10.0},
            "agents": [{**AGENT, "position": (2.0, 4.6)}],
            "boxes": [{"name": "crate", "position": (4.0, 4.6), "size": (1.6, 0.8), "mass": 15.0}],
            "obstacles": [{"name": "shelf", "polygon": [(7.5, 0.0), (8.5, 0.0), (8.5, 5.2), (7.5, 5.2)]}],
            "goal": {"kind": "box_pose", "box": "crate", "position": (12.0, 6.5), "tolerance": {"position": 0.5}},
        }
    )

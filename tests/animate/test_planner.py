"""The planner: a clearance-aware grid path (scipy's Dijkstra), waypoints at open places, clear errors."""

import math

import numpy as np
import pytest

from boxpush2d.animate import NoPathError, PlannerConfig, box_goals, direct_plan, plan_box
from boxpush2d.errors import BoxPushError
from boxpush2d.scenes import catalog
from boxpush2d.scenes.occupancy import OccupancyGrid, grid_cell
from boxpush2d.scenes.paths import shortest_path, shortest_path_length
from boxpush2d.scenes.validation import box_clearance
from tests.animate.conftest import wall_scene


def _clearance(spec, points):
    grid = OccupancyGrid.of(spec, grid_cell(spec))
    cmap = grid.clearance()
    return np.array([cmap[grid.index(p)] for p in points])


def test_the_path_goes_through_the_gap_and_the_waypoints_keep_each_leg_free():
    spec = wall_scene(gap=3.0)
    goal = spec.goal
    plan = plan_box(spec, "crate", goal)
    assert plan.path[0] == pytest.approx(spec.box("crate").position)
    assert plan.path[-1] == pytest.approx(goal.position)
    crossing = plan.path[np.argmin(np.abs(plan.path[:, 0] - 10.0))]
    assert abs(crossing[1] - 2.0) < 1.0  # through the opening at y = 2
    need = box_clearance(spec, "crate")
    assert (_clearance(spec, plan.path[1:-1]) >= 0.98 * need).all()
    # legs are straight and free: every point of each straight leg clears the box
    points = [tuple(plan.path[0]), *plan.waypoints, tuple(goal.position)]
    assert len(points) >= 3
    for a, b in zip(points, points[1:], strict=False):
        t = np.linspace(0, 1, 50)[:, None]
        line = (1 - t) * np.array(a) + t * np.array(b)
        assert (_clearance(spec, line) >= 0.98 * need).all(), (a, b)
    legs = plan.legs()
    assert [g.position for g in legs[:-1]] == list(plan.waypoints) and legs[-1] == goal
    assert all(g.angle is None and g.box == "crate" for g in legs[:-1])


def test_the_planner_reports_a_wall_without_a_gap_naming_the_box_and_the_goal():
    spec = wall_scene(gap=None)
    with pytest.raises(NoPathError) as err:
        plan_box(spec, "crate", spec.goal)
    message = str(err.value)
    assert "box 'crate'" in message and "(15.00, 7.00)" in message and "no gap" in message
    assert isinstance(err.value, BoxPushError)


def test_a_gap_narrower_than_the_box_is_no_path():
    with pytest.raises(NoPathError):
        plan_box(wall_scene(gap=0.6), "crate", wall_scene(gap=0.6).goal)


def test_shortest_path_agrees_with_the_path_length_of_validation():
    spec = wall_scene(gap=3.0)
    grid = OccupancyGrid.of(spec, 0.1)
    mask = grid.near((15.0, 7.0), 0.3)
    length, path = shortest_path(grid, 0.5, (5.0, 7.0), mask)
    assert length == pytest.approx(shortest_path_length(grid, 0.5, (5.0, 7.0), mask))
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert steps.max() <= math.hypot(1, 2) * 0.1 + 1e-9 and steps.sum() == pytest.approx(length, rel=1e-6)
    assert shortest_path(OccupancyGrid.of(wall_scene(None), 0.1), 0.5, (5.0, 7.0), mask)[0] == math.inf


def test_without_waypoints_one_leg_goes_straight_to_the_goal():
    spec = wall_scene(gap=3.0)
    plan = direct_plan(spec, "crate", spec.goal)
    assert plan.waypoints == () and plan.legs() == [spec.goal]


def test_an_oriented_goal_gets_a_straight_approach_along_one_of_its_axes():
    spec = catalog("living_room")
    goal = box_goals(spec)[0]
    plan = plan_box(spec, goal.box, goal, PlannerConfig(approach=2.0))
    pre = np.array(plan.waypoints[-1]) - np.array(goal.position)
    assert np.linalg.norm(pre) == pytest.approx(2.0)
    axis = math.atan2(pre[1], pre[0]) - goal.angle
    assert abs(math.sin(2 * axis)) < 1e-6  # along the goal pose's x or y axis


def test_box_goals_follow_the_given_order_and_name_unknown_boxes():
    spec = catalog("storeroom")
    assert [g.box for g in box_goals(spec)] == ["crate_a", "crate_b"]
    assert [g.box for g in box_goals(spec, ["crate_b", "crate_a"])] == ["crate_b", "crate_a"]
    with pytest.raises(BoxPushError, match="box 'crate_c' has no goal.*crate_a, crate_b"):
        box_goals(spec, ["crate_c"])
    with pytest.raises(BoxPushError, match="named twice"):
        box_goals(spec, ["crate_a", "crate_a"])

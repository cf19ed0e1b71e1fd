"""Jams and the reasons a box is not delivered: recovery by another face, room behind the box at
every waypoint, boxes turned before a corridor, the two-aisle warehouse; with the scripted stand-ins
(and a blind pusher that drives the box straight at its goal, as a policy without a map would)."""

import math
from pathlib import Path

import numpy as np
import pytest

from boxpush2d.animate import Animator, ControllerConfig, RolePolicy, ScriptedPusher, plan_box
from boxpush2d.animate.planner import NoPathError, PlannerConfig, recovery_point
from boxpush2d.scenes import load
from boxpush2d.scenes.occupancy import OccupancyGrid, grid_cell
from boxpush2d.scenes.spec import Floor, Obstacle, SceneSpec, Zone
from tests.animate.conftest import AGENT, corner_scene, corridor_scene, open_scene, wall_scene

WAREHOUSE = Path(__file__).parents[2] / "experiments" / "animation" / "scenes" / "warehouse.yaml"


class BlindPusher(ScriptedPusher):
    """Pushes the face that points at the goal, never minding obstacles and never unjamming itself."""

    OPEN_WEIGHT = 0.0
    JAM_TIME = math.inf


def blind():
    return RolePolicy(BlindPusher(), "boxpush2d/Push-v0", {}, "blind")


def box_at(result, phase) -> tuple[float, float]:
    return tuple(result.episode.pose[phase["end_step"], result.episode.bodies.index("crate"), :2])


def test_a_box_jammed_on_a_shelf_end_is_pushed_free_by_another_face_and_delivered(scripted):
    _, navigate = scripted
    result = Animator(corner_scene(), blind(), navigate, ControllerConfig(waypoints=False)).run()
    assert result.success, result.summary()
    stalls = [p for p in result.phases if p["outcome"] == "stalled"]
    assert stalls and stalls[0]["leg"] == 0
    x, y = box_at(result, stalls[0])
    assert 6.3 < x < 7.0 and y < 5.2  # against the shelf's face, below its end
    recovery = [p for p in result.phases if p["leg"] == -1]
    assert recovery and recovery[-1]["outcome"] == "reached"
    rx, ry = box_at(result, recovery[-1])
    assert ry > 5.6  # pushed north along the shelf, past its end (from the south face, not the west one)
    last = [p for p in result.phases if p["role"] in ("navigate", "push")][-1]  # settle and rest follow it
    assert last["leg"] == 0 and last["outcome"] == "reached"  # re-planned from there


def test_a_box_that_stays_jammed_ends_with_where_it_jammed_not_a_circle_until_the_time_is_up(scripted):
    _, navigate = scripted
    config = ControllerConfig(waypoints=False, max_jams=1)
    result = Animator(corner_scene(), blind(), navigate, config).run()
    assert not result.success and result.delivered == []
    reason = result.failures["crate"]
    assert reason.startswith("jammed at (")
    x, y = (float(v) for v in reason[len("jammed at (") : -1].split(", "))
    assert (x, y) == pytest.approx(box_at(result, result.phases[-1]), abs=0.01)
    assert result.time < 0.5 * config.box_time  # given up, not timed out
    assert f"crate: {reason}" in result.summary() and result.to_dict()["failures"] == {"crate": reason}


def test_a_box_without_a_path_is_named_and_the_animation_goes_on(scripted):
    result = Animator(wall_scene(gap=None), *scripted).run()
    assert result.failures == {"crate": "no path from (5.00, 7.00)"} and not result.success
    assert result.time == 0.0 and result.phases == []
    assert "crate: no path from (5.00, 7.00)" in result.summary()


@pytest.mark.parametrize(("mass", "rug"), [(130.0, None), (60.0, 1.1)])
def test_a_box_the_agent_cannot_move_is_named_too_heavy_at_once(scripted, mass, rug):
    # the agent pushes with at most 600 N; the floor (0.5 by default, or a rug under the box) holds
    # the box with mu m g: 0.5 x 130 x 9.81 = 638 N, or 1.1 x 60 x 9.81 = 647 N
    spec = open_scene()
    zones = (Zone(name="rug", polygon=[(5, 4), (7, 4), (7, 6), (5, 6)], friction=rug),) if rug else ()
    spec = spec.replace(boxes=(spec.box().model_copy(update={"mass": mass}),), floor=Floor(zones=zones))
    result = Animator(spec, *scripted).run()
    mu = rug or 0.5
    assert result.failures == {"crate": f"too heavy at (6.00, 5.00): the floor's friction holds it with {mu:g} x "
                                        f"{mass:g} kg x g = {mu * mass * 9.81:.0f} N, and agent 'agent' pushes with "
                                        "at most 600 N"}  # fmt: skip
    assert result.time == 0.0 and result.phases == [] and not result.success
    # just light enough: the same box is pushed (and delivered)
    lighter = spec.replace(boxes=(spec.box().model_copy(update={"mass": 0.95 * 600 / (mu * 9.81)}),))
    assert "crate" not in Animator(lighter, *scripted).run().failures


def test_a_box_out_of_time_is_timed_out_where_it_stands(scripted):
    _, navigate = scripted
    config = ControllerConfig(box_time=5.0, navigate_time=2.0)
    result = Animator(open_scene(), RolePolicy(lambda obs: 5, "boxpush2d/Push-v0"), navigate, config).run()
    assert result.failures == {"crate": "timed out at (6.00, 5.00)"}


def test_recovery_points_leave_room_for_the_agent_and_avoid_the_directions_tried():
    spec = corner_scene()
    jammed = spec.replace(boxes=(spec.box().model_copy(update={"position": (6.72, 4.6)}),))
    first = recovery_point(jammed, "crate", spec.goal)
    assert first is not None and first[1] > 5.0 and abs(first[0] - 6.72) < 0.8  # north, along the shelf
    again = recovery_point(jammed, "crate", spec.goal, tried=[math.atan2(first[1] - 4.6, first[0] - 6.72)])
    assert again is not None and again[1] < 4.6  # that way was tried: now south
    # a box boxed in on three sides and the fourth too narrow to stand in: no recovery
    pocket = jammed.replace(
        obstacles=(
            *spec.obstacles,
            {"name": "lid", "polygon": [(5.7, 5.05), (7.5, 5.05), (7.5, 5.6), (5.7, 5.6)]},
            {"name": "back", "polygon": [(5.0, 3.0), (5.85, 3.0), (5.85, 5.6), (5.0, 5.6)]},
            {"name": "floor", "polygon": [(5.85, 3.0), (7.5, 3.0), (7.5, 4.15), (5.85, 4.15)]},
        )
    )
    assert recovery_point(pocket, "crate", spec.goal) is None


def test_a_box_pressed_against_an_aisle_side_is_pushed_free_by_the_agent_off_the_face_centre():
    # a 1.9 m aisle between two racks; the box (0.7 m wide) pressed against the south rack and an
    # agent wider than half the box: behind the box's centre the agent would stand in the rack
    spec = SceneSpec.model_validate(
        {
            "name": "aisle",
            "arena": {"width": 20.0, "height": 10.0},
            "agents": [{**AGENT, "position": (10.7, 4.4)}],
            "boxes": [{"name": "crate", "position": (9.5, 4.26), "size": (1.1, 0.7), "mass": 25.0}],
            "obstacles": [
                {"name": "south_rack", "polygon": [(4.0, 2.9), (16.0, 2.9), (16.0, 3.9), (4.0, 3.9)]},
                {"name": "north_rack", "polygon": [(4.0, 5.8), (16.0, 5.8), (16.0, 6.8), (4.0, 6.8)]},
            ],
            "goal": {"kind": "box_pose", "box": "crate", "position": (9.0, 4.85)},
        }
    )
    free = recovery_point(spec, "crate", spec.goal)
    assert free is not None  # (None before: no face had room for the agent behind its centre)
    assert abs(free[0] - 9.5) >= 0.5 and 4.2 < free[1] < 5.4  # along the aisle, not into either rack


def _thin_wall_room(goal):
    # a 0.2 m wall between a corridor (north) and an open office (south); the cabinet pressed against
    # the wall's corridor side: behind it, on the far side of the wall, the office is open
    return SceneSpec.model_validate(
        {
            "name": "thin_wall",
            "arena": {"width": 20.0, "height": 10.0},
            "agents": [{**AGENT, "position": (6.0, 6.5)}],
            "boxes": [{"name": "crate", "position": (10.0, 5.32), "size": (0.9, 0.6), "mass": 35.0}],
            "obstacles": [{"name": "wall", "polygon": [(0.0, 4.8), (20.0, 4.8), (20.0, 5.0), (0.0, 5.0)]}],
            "goal": {"kind": "box_pose", "box": "crate", "position": goal},
        }
    )


def test_a_box_pressed_against_a_thin_wall_is_not_pushed_from_the_room_behind_it():
    # pushed away from the wall (north), the agent would have to stand in the office, through the wall
    spec = _thin_wall_room((10.0, 8.5))
    with pytest.raises(NoPathError, match="no room for the agent behind box 'crate'") as err:
        plan_box(spec, "crate", spec.goal)
    assert err.value.pinned  # so the controller pushes it free by another face first
    free = recovery_point(spec, "crate", spec.goal)
    assert free is not None and abs(free[0] - 10.0) >= 0.5 and abs(free[1] - 5.32) < 0.4  # along the wall
    along = _thin_wall_room((15.0, 5.5))  # along the wall the agent stands in the corridor: planned
    assert plan_box(along, "crate", along.goal).box == "crate"


def test_a_plan_refused_for_want_of_room_behind_the_box_is_followed_when_nothing_frees_the_box(scripted, monkeypatch):
    import boxpush2d.animate.controller as controller

    spec = _thin_wall_room((10.0, 8.5))
    monkeypatch.setattr(controller, "recovery_point", lambda *a, **k: None)  # no face to push it free by
    result = Animator(spec, *scripted, ControllerConfig(box_time=20.0), seed=0).run()
    refused = plan_box(spec, "crate", spec.goal, PlannerConfig(first_room=False))
    assert result.plans and result.plans[0].waypoints == refused.waypoints  # tried as it is, not given up
    assert any(ph["role"] == "push" and ph["leg"] == 0 for ph in result.phases)
    assert not result.failures["crate"].startswith("no path")


def test_every_waypoint_of_the_warehouse_leaves_room_for_the_agent_behind_the_box():
    spec = load(WAREHOUSE)
    plan = plan_box(spec, "crate", spec.goal)
    grid = OccupancyGrid.of(spec.replace(boxes=(), goal=None), grid_cell(spec), boxes=True)
    cmap = grid.clearance()
    box, r = spec.box(), spec.agent().radius
    points = [tuple(plan.path[0]), *plan.waypoints, spec.goal.position]
    for p, nxt in zip(points[1:-1], points[2:], strict=True):
        u = np.subtract(nxt, p) / math.dist(nxt, p)
        stand = np.asarray(p) - u * (0.5 * math.hypot(*box.size) + r + 0.1)
        assert cmap[grid.index(stand)] >= r, (p, nxt)  # the agent fits where it pushes the box on


def test_the_two_aisle_warehouse_is_delivered_round_the_rack_end(scripted):
    spec = load(WAREHOUSE)
    result = Animator(spec, *scripted).run()
    assert result.success, result.summary()
    x, y, a = result.episode.path("crate")[-1]
    assert math.dist((x, y), spec.goal.position) <= 0.5 and abs(math.sin(a - spec.goal.angle)) <= math.sin(0.26)


def test_a_box_is_turned_lengthwise_before_a_corridor_too_narrow_to_turn_it_in(scripted):
    spec = corridor_scene(box_angle=math.pi / 2)
    plan = plan_box(spec, "crate", spec.goal)
    turned = [(p, a) for p, a in zip(plan.waypoints, plan.angles, strict=True) if a is not None]
    assert len(turned) == 1
    (px, py), angle = turned[0]
    assert 6.0 < px < 8.0 and abs(py - 5.0) < 0.3  # just before the corridor's mouth at x = 8
    assert abs(math.sin(angle)) < 0.05  # the box's long side along the corridor
    leg = plan.legs()[plan.waypoints.index((px, py))]
    assert leg.angle == angle and leg.symmetric
    result = Animator(spec, *scripted).run()
    assert result.success, result.summary()


def test_an_oriented_goal_is_approached_from_the_side_the_path_comes_in_from():
    # the goal (12, 2), long side along x, behind a wall at x = 8 (y 0-7): the box comes down from
    # the north round the wall's end, not along the straight line from its start (west)
    spec = SceneSpec.model_validate(
        {
            "name": "round_the_wall",
            "arena": {"width": 16.0, "height": 10.0},
            "agents": [{**AGENT, "position": (2.0, 2.0)}],
            "boxes": [{"name": "crate", "position": (4.0, 2.0), "size": (1.2, 0.8), "mass": 15.0}],
            "obstacles": [{"name": "wall", "polygon": [(7.8, 0.0), (8.2, 0.0), (8.2, 7.0), (7.8, 7.0)]}],
            "goal": {"kind": "box_pose", "box": "crate", "position": (12.0, 2.0), "angle": 0.0},
        }
    )
    plan = plan_box(spec, "crate", spec.goal)
    px, py = plan.waypoints[-1]  # the approach point, 2 m before the goal along one of its axes
    assert math.isclose(px, 12.0, abs_tol=1e-6) and math.isclose(py, 4.0, abs_tol=1e-6), plan.waypoints


def test_a_box_pressed_against_a_long_shelf_slides_along_it_to_its_end_and_is_delivered(scripted):
    # the box flush against the shelf's south face, where no path may start; its goal north of it
    shelf = {"name": "shelf", "polygon": [(2.0, 4.0), (10.0, 4.0), (10.0, 4.6), (2.0, 4.6)]}
    spec = SceneSpec.model_validate(
        {
            "name": "pinned",
            "arena": {"width": 14.0, "height": 9.0},
            "agents": [{**AGENT, "position": (3.0, 1.5)}],
            "boxes": [{"name": "crate", "position": (7.0, 3.6), "size": (1.2, 0.8), "mass": 15.0}],
            "obstacles": [shelf],
            "goal": {"kind": "box_pose", "box": "crate", "position": (7.0, 6.5)},
        }
    )
    plan = plan_box(spec, "crate", spec.goal)
    near_shelf = plan.path[plan.path[:, 1] < 3.7]
    assert near_shelf[:, 0].max() > 9.5 or near_shelf[:, 0].min() < 2.5  # along the shelf to an end
    oriented = spec.goal.model_copy(update={"angle": 0.0})  # a slide keeps the approach of an oriented goal
    ax, ay = plan_box(spec, "crate", oriented).waypoints[-1]
    assert math.isclose(math.dist((ax, ay), (7.0, 6.5)), 2.0, abs_tol=1e-6) and min(abs(ax - 7.0), abs(ay - 6.5)) < 1e-6
    # the shelf from wall to wall: no way north, pinned where it stands, and not pinned in open floor
    walled = spec.replace(obstacles=(*spec.obstacles, *rects([(0.0, 4.0, 2.0, 4.6), (10.0, 4.0, 14.0, 4.6)])))
    for where, pinned in (((7.0, 3.6), True), ((7.0, 2.0), False)):
        moved = walled.replace(boxes=(spec.box().model_copy(update={"position": where}),))
        with pytest.raises(NoPathError) as err:
            plan_box(moved, "crate", spec.goal)
        assert err.value.pinned is pinned
    result = Animator(spec, *scripted).run()
    assert result.success, result.summary()


def rects(corners) -> tuple[Obstacle, ...]:
    return tuple(
        Obstacle.model_validate({"name": f"block_{i}", "polygon": [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]})
        for i, (x0, y0, x1, y1) in enumerate(corners)
    )


class Overshooter(ScriptedPusher):
    """Aims 1 m past its goal and 2 m to its left (seen from the box): carries the box past every
    waypoint on one side, as a push that overshoots a turn does."""

    def __call__(self, obs):
        env = self.env
        aim = np.asarray(env.goal_point(), dtype=float)
        d = aim - np.asarray(env.world.pose(env.box_name)[:2])
        u = d / max(float(np.linalg.norm(d)), 1e-9)
        env.goal_point = lambda: tuple(aim + u + 2 * np.array([-u[1], u[0]]))  # (the instance's, for this step)
        try:
            return super().__call__(obs)
        finally:
            del env.goal_point


@pytest.mark.parametrize("replan", [0.6, 0.0])
def test_a_box_carried_past_a_waypoint_off_its_path_is_planned_again_from_where_it_is(scripted, replan):
    _, navigate = scripted
    config = ControllerConfig(replan_distance=replan, drift_distance=0.0, max_replans=2, box_time=120.0)
    result = Animator(
        corner_scene(), RolePolicy(Overshooter(), "boxpush2d/Push-v0", {}, "over"), navigate, config
    ).run()
    off = [p for p in result.phases if p["outcome"] == "off course"]
    if replan == 0:
        assert not off and len(result.plans) == 1  # passes count however far off
        return
    assert len(off) == 2 and len(result.plans) == 3  # at most max_replans, each a new plan
    for phase, before, plan in zip(off, result.plans[:-1], result.plans[1:], strict=True):
        where = box_at(result, phase)
        assert plan.path[0] == pytest.approx(where, abs=0.3)  # planned from where the box stood
        assert min(math.dist(where, w) for w in before.waypoints) > replan  # off its waypoint by more
    assert result.success  # the last pass counts: the box goes on


class Ditherer(ScriptedPusher):
    """A mode that turns left and right in place at the box (as an argmax policy can at a decision
    boundary), whose distribution holds the scripted push: `sample` draws it."""

    def __init__(self):
        super().__init__()
        self.turn, self.seeds = 4, []

    def __call__(self, obs):
        self.turn = 9 - self.turn  # 4, 5, 4, ...: each undoes the other
        return self.turn

    def sample(self, obs, seed: int):
        self.seeds.append(seed)
        return super().__call__(obs)


@pytest.mark.parametrize("sampling", [True, False])
def test_a_push_that_stalled_draws_its_actions_on_the_next_try(scripted, sampling):
    _, navigate = scripted
    pusher = Ditherer()
    config = ControllerConfig(stall_sampling=sampling, max_recoveries=0)
    result = Animator(open_scene(), RolePolicy(pusher, "boxpush2d/Push-v0"), navigate, config, seed=3).run()
    pushes = [p for p in result.phases if p["role"] == "push"]
    assert pushes[0]["outcome"] == "stalled"  # the mode alone never moves the box
    if not sampling:
        assert not result.success and pusher.seeds == []
        return
    assert result.success, result.summary()
    assert pushes[1]["outcome"] == "reached"
    steps = pushes[1]["end_step"] - pushes[1]["start_step"]
    assert len(pusher.seeds) >= steps > 0  # every action after the stall is drawn, none before
    again = Ditherer()  # the draws' seeds come from the run's seed
    Animator(open_scene(), RolePolicy(again, "boxpush2d/Push-v0"), navigate, config, seed=3).run()
    assert again.seeds == pusher.seeds


class Veerer(ScriptedPusher):
    """Pushes its first leg towards a point 3 m north of that leg's waypoint, then as the scripted
    pusher: a push that carries the box off to the side of its way. It does not keep its own course,
    as a learned policy does not."""

    keeps_course = False

    def __init__(self):
        super().__init__()
        self.binds = 0

    def bind(self, env) -> None:
        super().bind(env)
        self.binds += 1
        if self.binds == 1:
            point = env.goal_point
            env.goal_point = lambda: (point()[0], point()[1] + 3.0)


@pytest.mark.parametrize("drift", [0.6, 0.0])
def test_a_box_pushed_off_to_the_side_of_its_way_is_planned_again_from_where_it_is(scripted, drift):
    _, navigate = scripted
    config = ControllerConfig(drift_distance=drift)
    result = Animator(wall_scene(gap=3.0), RolePolicy(Veerer(), "boxpush2d/Push-v0"), navigate, config).run()
    first = next(p for p in result.phases if p["role"] == "push")
    if drift == 0:
        assert first["outcome"] != "off course" and len(result.plans) == 1
        return
    assert result.success, result.summary()
    assert first["outcome"] == "off course" and first["leg"] == 0
    start, way_end = np.array(result.plans[0].path[0]), np.array(result.plans[0].waypoints[0])
    x, y = box_at(result, first)
    u = (way_end - start) / np.linalg.norm(way_end - start)
    side = abs((x - start[0]) * u[1] - (y - start[1]) * u[0])
    assert 0.6 <= side < 0.8  # ended as soon as it was 0.6 m to the side
    assert result.plans[1].path[0] == pytest.approx((x, y), abs=0.05)  # planned again from there

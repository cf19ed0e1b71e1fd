"""The agent's walk to the pushing side: waypoints round what stands in the straight way, for a
navigation policy that does not plan its own way (a learned one), here a walker that heads straight
for its goal point as a policy without a map would."""

import math

import numpy as np
from matplotlib.path import Path

from boxpush2d.animate import Animator, ControllerConfig, RolePolicy
from boxpush2d.animate.planner import PlannerConfig, walk_waypoints
from boxpush2d.animate.scripted import steer
from boxpush2d.envs.base import behind_box_goal
from boxpush2d.scenes.geometry import point_polygon_distance
from boxpush2d.scenes.occupancy import OccupancyGrid, grid_cell
from tests.animate.conftest import open_scene, wall_scene

EAST = (15.0, 7.0)  # the agent starts beyond the wall from the box; the opening is at y = 1-3


class StraightWalker:
    """Heads straight for the env's goal point, whatever stands in the way."""

    def bind(self, env) -> None:
        self.env = env

    def __call__(self, obs) -> int:
        ax, ay, ah = self.env.world.pose(self.env.agent_name)
        gx, gy = self.env.goal_point()
        return steer(ah, (gx - ax, gy - ay))


def straight(kind: str) -> RolePolicy:
    env_id = "boxpush2d/Navigate-v0" if kind == "navigate" else "boxpush2d/Push-v0"
    return RolePolicy(StraightWalker(), env_id, {}, "straight")


def wall_gap(spec, a, b) -> float:
    """The least distance [m] from segment a-b to the wall's pieces (negative inside one)."""
    pieces = [o.polygon for o in spec.obstacles]
    least = math.inf
    for t in np.linspace(0.0, 1.0, 200):
        p = tuple((1 - t) * np.asarray(a) + t * np.asarray(b))
        for poly in pieces:
            inside = Path(poly).contains_point(p)
            least = min(least, -1.0 if inside else point_polygon_distance(p, poly))
    return least


def test_the_walk_goes_through_the_opening_in_free_straight_legs():
    spec = wall_scene(gap=2.0, agent=EAST)
    target = behind_box_goal(spec).goal.position
    points = walk_waypoints(spec, target)
    assert points, "the straight way crosses the wall"
    legs = list(zip([EAST, *points], [*points, target], strict=True))
    assert min(wall_gap(spec, a, b) for a, b in legs) >= 0.45 - 0.5 * grid_cell(spec)  # the agent passes
    assert all(math.dist(a, b) <= PlannerConfig().max_walk + 1e-9 for a, b in legs)
    grid = OccupancyGrid.of(spec.replace(goal=None, goals=()), grid_cell(spec), boxes=True)
    cmap = grid.clearance()
    assert all(cmap[grid.index(p)] >= 0.45 for p in points)  # the agent fits at every waypoint
    # with nothing in the way (the agent already west of the wall, clear of the box): no waypoints
    assert walk_waypoints(wall_scene(gap=2.0, agent=(2.0, 4.0)), target) == []


def test_a_straight_walker_reaches_the_box_through_the_waypoints_and_not_without_them(scripted):
    push, _ = scripted
    spec = wall_scene(gap=2.0, agent=EAST)
    on = Animator(spec, push, straight("navigate"), ControllerConfig(waypoints=True, box_time=60.0)).run()
    walks = [p for p in on.phases if p["role"] == "navigate"]
    assert len(walks) >= 2 and all(p["outcome"] == "arrived" for p in walks[: len(walks) - 1])
    first_push = next(p for p in on.phases if p["role"] == "push")
    x, y, _ = on.episode.pose[first_push["start_step"], on.episode.bodies.index("agent")]
    assert x < 5.0  # on the pushing side, west of the box
    off = Animator(spec, push, straight("navigate"), ControllerConfig(waypoints=False, box_time=60.0)).run()
    assert off.phases[0]["role"] == "navigate" and off.phases[0]["outcome"] == "timeout"  # against the wall


class DawdlesFirst(StraightWalker):
    """Stands still through its first phase (a walk waypoint it does not reach), then walks straight."""

    binds = 0

    def bind(self, env) -> None:
        super().bind(env)
        self.binds += 1

    def __call__(self, obs) -> int:
        return 0 if self.binds == 1 else super().__call__(obs)


def test_a_walk_waypoint_not_reached_has_the_walk_planned_again_from_where_the_agent_stands(scripted):
    push, _ = scripted
    spec = wall_scene(gap=2.0, agent=EAST)
    runs = {}
    for rewalks in (0, 2):
        navigate = RolePolicy(DawdlesFirst(), "boxpush2d/Navigate-v0", {}, "dawdles")
        config = ControllerConfig(box_time=60.0, rewalks=rewalks, strikes=1, max_recoveries=0)
        runs[rewalks] = [p for p in Animator(spec, push, navigate, config).run().phases if p["role"] == "navigate"]
    assert runs[0][0]["outcome"] == runs[2][0]["outcome"] == "timeout"  # the first walk waypoint
    # without a re-walk the agent heads straight for the box from there and is pinned on the wall
    assert [p["outcome"] for p in runs[0][1:]] == ["timeout"]
    # with one, the walk is planned again from where it stood and leads it round by the opening
    assert len(runs[2]) >= 3 and all(p["outcome"] == "arrived" for p in runs[2][1:])


class ToTheOtherBox:
    """A push policy that walks off to the other box, as a confused one might."""

    def bind(self, env) -> None:
        self.env = env

    def __call__(self, obs) -> int:
        ax, ay, ah = self.env.world.pose(self.env.agent_name)
        ox, oy, _ = self.env.world.pose("other")
        return steer(ah, (ox - ax, oy - ay))


def test_a_push_phase_that_moves_another_box_hands_back_at_once(scripted):
    _, navigate = scripted
    spec = open_scene()
    spec = spec.replace(boxes=(*spec.boxes, spec.boxes[0].model_copy(update={"name": "other", "position": (4.0, 7.5)})))
    push = RolePolicy(ToTheOtherBox(), "boxpush2d/Push-v0", {}, "wanders")
    result = Animator(spec, push, navigate, ControllerConfig(box_time=40.0, strikes=1, max_recoveries=0)).run()
    pushes = [p for p in result.phases if p["role"] == "push"]
    assert pushes[0]["outcome"] == "disturbed"
    start = np.array([4.0, 7.5])
    moved = np.linalg.norm(result.episode.path("other")[pushes[0]["end_step"], :2] - start)
    assert 0.3 < moved < 0.6  # stopped at disturb_distance, not pushed on until contact with the crate is lost


class SeesTags:
    """Records the tags of the boxes in the env of every phase it is bound to, and stands still."""

    def __init__(self):
        self.seen: list[tuple[str, ...]] = []

    def bind(self, env) -> None:
        self.seen.append(tuple(b.tag for b in env.scene.boxes))

    def __call__(self, obs) -> int:
        return 0


def test_the_policies_see_the_other_boxes_as_obstacles_unless_told_otherwise(scripted):
    push, _ = scripted
    spec = open_scene()
    spec = spec.replace(boxes=(*spec.boxes, spec.boxes[0].model_copy(update={"name": "other", "position": (4.0, 8.0)})))
    for sensed, want in (("obstacle", ("box", "obstacle")), ("box", ("box", "box"))):
        seer = SeesTags()
        config = ControllerConfig(box_time=2.0, others_sensed_as=sensed)
        Animator(spec, push, RolePolicy(seer, "boxpush2d/Navigate-v0", {}, "seer"), config, order=["crate"]).run()
        assert seer.seen and set(seer.seen) == {want}  # the moved box first, keeping its own tag


def test_an_agent_pressed_into_a_corner_still_gets_its_walk():
    # pressed into the corner of the wall and the arena's north edge, closer to both than its radius:
    # the free space begins farther from it than the walk margin, and the walk must still reach it
    corner = (10.4 + 0.38, 10.0 - 0.38)
    spec = wall_scene(gap=2.0, agent=corner)
    target = behind_box_goal(spec).goal.position
    points = walk_waypoints(spec, target)
    assert len(points) >= 2, "the straight way crosses the wall: the walk goes round by the opening"
    assert min(y for _, y in points) < 3.0  # down to the opening at y = 1-3
    legs = list(zip([corner, *points], [*points, target], strict=True))
    assert min(wall_gap(spec, a, b) for a, b in legs[1:]) >= 0.45 - 0.5 * grid_cell(spec)

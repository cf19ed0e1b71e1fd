"""The hierarchical controller with scripted stand-in policies: an easy scene, two boxes in order."""

import math

import numpy as np
import pytest

from boxpush2d.animate import Animator, ControllerConfig, RolePolicy, ScriptedPusher
from boxpush2d.episodes import load_trajectory, save_trajectory
from boxpush2d.errors import BoxPushError
from boxpush2d.scenes import catalog
from tests.animate.conftest import open_scene, wall_scene


def test_an_easy_scene_is_completed_by_the_scripted_stand_ins(scripted, tmp_path):
    result = Animator(open_scene(), *scripted).run()
    assert result.success and result.delivered == ["crate"]
    ep = result.episode
    assert ep.succeeded and ep.success[-1] and ep.steps == len(ep.reward)
    x, y, _ = ep.path("crate")[-1]
    assert math.dist((x, y), (9.0, 5.0)) <= 0.5
    assert result.time == pytest.approx(ep.time[-1]) and np.all(np.diff(ep.time) > 0)
    roles = [p["role"] for p in result.phases]
    assert roles[0] == "navigate" and "push" in roles
    # the Episode is a trajectory file like RecordEpisodes writes: `video` and `view` read it
    episodes, _ = load_trajectory(save_trajectory(tmp_path / "t.npz", [ep]))
    assert episodes[0].bodies == ["agent", "crate"] and episodes[0].rays is not None
    assert "success" in result.summary() and "1/1 boxes delivered" in result.summary()


def test_waypoints_take_the_box_through_the_gap_of_a_wall(scripted):
    result = Animator(wall_scene(gap=3.0), *scripted, ControllerConfig(waypoints=True)).run()
    assert result.success, result.summary()
    assert result.plans[0].waypoints and len({p["leg"] for p in result.phases}) > 1


def test_two_boxes_are_delivered_in_the_given_order(scripted):
    spec = catalog("storeroom")
    for order in (["crate_b", "crate_a"], ["crate_a", "crate_b"]):
        no_settle = ControllerConfig(settle={"enabled": False})  # the order is the point here; test_settle settles
        result = Animator(spec, *scripted, no_settle, order=order).run()
        assert result.success, result.summary()
        assert result.delivered == order
        boxes = [p["box"] for p in result.phases]
        first_of_second = boxes.index(order[1])
        assert set(boxes[:first_of_second]) == {order[0]} and set(boxes[first_of_second:]) == {order[1]}
        for g in spec.box_goals():  # every box ends at its own pose
            x, y, a = result.episode.path(g.box)[-1]
            assert math.dist((x, y), g.position) <= g.tolerance.position
            assert abs(math.sin(a - g.angle)) <= math.sin(g.tolerance.angle) + 1e-9  # symmetric goals


def test_a_policy_from_the_wrong_task_is_refused(scripted):
    push, navigate = scripted
    with pytest.raises(BoxPushError, match="push policy .* trained on 'boxpush2d/Explore-v0'"):
        Animator(open_scene(), RolePolicy(ScriptedPusher(), "boxpush2d/Explore-v0"), navigate)


def test_any_callable_is_a_policy_and_a_hopeless_one_runs_out_of_time(scripted):
    push, navigate = scripted
    calls = []

    def idle(obs):  # turns on the spot: never reaches the box
        calls.append(obs.shape)
        return 5

    config = ControllerConfig(box_time=5.0, navigate_time=2.0)
    result = Animator(open_scene(), RolePolicy(idle, "boxpush2d/Push-v0"), navigate, config).run()
    assert not result.success and result.delivered == [] and result.time == pytest.approx(5.0, abs=0.2)
    assert calls and calls[0] == (119,)  # the Push-v0 observation a trained policy would see
    assert "FAILED" in result.summary() and "0/1 boxes delivered" in result.summary()


def test_a_pinned_navigator_times_out_after_the_stall_time_not_the_whole_navigate_time(scripted):
    push, _ = scripted
    spin = RolePolicy(lambda obs: 5, "boxpush2d/Navigate-v0")  # turns on the spot: never gets closer
    config = ControllerConfig(box_time=30.0, navigate_time=20.0, navigate_stall_time=3.0, walk=False)
    first = Animator(open_scene(), push, spin, config).run().phases[0]
    assert first["role"] == "navigate" and first["outcome"] == "timeout"
    assert first["end_time"] - first["start_time"] == pytest.approx(3.0, abs=0.3)


def test_a_navigation_that_shoves_the_box_ends_as_a_strike(scripted):
    push, _ = scripted
    ram = RolePolicy(lambda obs: 0, "boxpush2d/Navigate-v0")  # drives straight on, into the box
    spec = open_scene()  # the agent starts on the goal's side of the box, facing it
    spec = spec.replace(agents=(spec.agents[0].model_copy(update={"position": (7.2, 5.0), "angle": math.pi}),))
    phases = {}
    for shove in (0.0, 1.0):
        config = ControllerConfig(box_time=30.0, navigate_time=20.0, walk=False, shove_distance=shove, strikes=1)
        phases[shove] = Animator(spec, push, ram, config).run().phases
    assert phases[0.0][0]["outcome"] != "shoved"  # off: the navigator pushes the box on
    first = phases[1.0][0]
    assert first["role"] == "navigate" and first["outcome"] == "shoved"
    assert first["end_time"] < phases[0.0][0]["end_time"]


def test_the_navigate_time_grows_with_the_way_to_walk(scripted):
    spec = open_scene()
    far = spec.replace(agents=(spec.agents[0].model_copy(update={"position": (1.0, 1.0)}),))  # some 5 m away
    phases = {}
    for pace in (0.0, 2.0):
        config = ControllerConfig(box_time=30.0, navigate_time=1.0, navigate_pace=pace, walk=False)
        phases[pace] = Animator(far, *scripted, config).run().phases[0]
    assert phases[0.0]["outcome"] == "timeout" and phases[0.0]["end_time"] == pytest.approx(1.0, abs=0.2)
    assert phases[2.0]["outcome"] == "arrived" and phases[2.0]["end_time"] > 2.0  # a walk of seconds, not cut at 1


def test_the_push_goal_of_a_leg_runs_ahead_of_the_box_on_the_leg_line_and_stops_at_the_waypoint():
    from boxpush2d.animate.controller import _Pursuit
    from boxpush2d.scenes.spec import BoxPoseGoal

    waypoint = BoxPoseGoal(box="crate", position=(8.0, 5.0), tolerance={"position": 0.6})
    carrot = _Pursuit(((2.0, 5.0), (8.0, 5.0)), 2.0, waypoint)
    g = carrot((3.0, 5.8))  # off the line: the goal is 2 m beyond its foot (3, 5), on the line
    assert g.position == pytest.approx((5.0, 5.0)) and g.box == "crate" and g.tolerance == waypoint.tolerance
    assert carrot((3.05, 5.0)) is None  # moved less than 0.1 m: the same goal
    assert carrot((1.0, 4.0)).position == pytest.approx((4.0, 5.0))  # behind the start: from the start
    assert carrot((6.5, 5.3)).position == pytest.approx((8.0, 5.0))  # never past the waypoint
    assert carrot((7.0, 5.0)) is None  # and it stays there
    assert _Pursuit(((0.0, 0.0), (4.0, 0.0)), 0.2, waypoint).ahead == pytest.approx(1.1)  # beyond the tolerance


def test_moving_the_goal_of_a_running_episode_observes_as_a_fresh_episode_with_that_goal():
    import gymnasium as gym

    from boxpush2d.scenes.spec import BoxPoseGoal

    spec = open_scene()
    kwargs = {"scene": spec, "randomize": {"box_angle": False, "goal_angle": False, "agent_angle": False}}
    env = gym.make("boxpush2d/Push-v0", **kwargs).unwrapped
    env.reset(seed=0)
    for _ in range(5):
        env.step(0)  # the agent moves: velocities and positions are not the reset ones
    moved = BoxPoseGoal(box="crate", position=(11.0, 7.0), tolerance={"position": 0.5})
    obs = env.move_goal(moved)
    now = spec.replace(
        agents=(spec.agent().model_copy(update={"position": tuple(env.world.pose("agent")[:2]), "angle": env.world.pose("agent")[2]}),),
        boxes=(spec.box().model_copy(update={"position": tuple(env.world.pose("crate")[:2]), "angle": env.world.pose("crate")[2]}),),
        goal=moved,
    )  # fmt: skip
    fresh = gym.make("boxpush2d/Push-v0", **{**kwargs, "scene": now}).unwrapped
    fresh.reset(seed=0)
    for name in ("agent", "crate"):  # the same state, moving as it moves
        body, was = fresh.world.body(name), env.world.body(name)
        body.velocity, body.angular_velocity = was.velocity, was.angular_velocity
    assert np.allclose(obs, fresh.move_goal(moved), atol=1e-4)
    assert not np.allclose(obs, env.move_goal(BoxPoseGoal(box="crate", position=(3.0, 2.0))))


def test_with_pursuit_the_push_goal_slides_along_each_leg_and_the_box_is_delivered(scripted, monkeypatch):
    from boxpush2d.animate import controller

    goals = []
    original = controller._Pursuit.__call__

    def spy(self, xy):
        goals.append(original(self, xy))
        return goals[-1]

    monkeypatch.setattr(controller._Pursuit, "__call__", spy)
    result = Animator(wall_scene(gap=3.0), *scripted, ControllerConfig(pursuit=2.0)).run()
    assert result.success, result.summary()
    moved = [g.position for g in goals if g is not None]
    waypoints = set(result.plans[0].waypoints)
    assert moved and any(p not in waypoints for p in moved)  # goals between the waypoints, on the legs

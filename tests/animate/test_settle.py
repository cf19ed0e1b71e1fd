"""Settle and hold: after its last leg a box is brought to rest on its goal pose within the animation
tolerance by a controller acting through the drive, then the agent steps back to its rest pose; the
steps carry the `settle` and `rest` labels; bad values of the options are refused with exit 2."""

import math

import numpy as np
import pytest

from boxpush2d.animate import Animator, ControllerConfig
from boxpush2d.animate.settle import DEFAULT_TOLERANCE, SettleConfig, angle_error
from boxpush2d.episodes.labels import PHASES
from boxpush2d.scenes import catalog, save
from boxpush2d.scenes.geometry import point_polygon_distance, rect_polygon
from boxpush2d.scenes.spec import SceneSpec
from tests.animate.conftest import AGENT, open_scene


def _end_state(result, box: str):
    """(position error [m], angle error [rad], speed [m/s]) of `box` in the episode's last state,
    measured here from the recorded poses, not taken from the result."""
    ep = result.episode
    i = ep.bodies.index(box)
    x, y, angle = ep.pose[-1, i]
    vx, vy, _ = ep.velocity[-1, i]
    goal = next(g for g in result.scene.box_goals() if g.box == box)
    err = math.dist((x, y), goal.position)
    phi = 0.0 if goal.angle is None else math.remainder(goal.angle - angle, 2 * math.pi)
    if goal.symmetric:
        phi = min(abs(phi), math.pi - abs(phi))
    return err, abs(phi), math.hypot(vx, vy)


def _assert_no_teleport(result) -> None:
    """The agent's displacement between recorded states never exceeds its top speed times the time
    between them: it moved through the drive, never by a set pose."""
    ep = result.episode
    agent = result.scene.agent()
    i = ep.bodies.index(agent.name)
    step = np.hypot(*np.diff(ep.pose[:, i, :2], axis=0).T)
    dt = np.diff(ep.time)
    assert (dt > 0).all()
    assert (step <= agent.max_speed * dt * 1.02 + 1e-6).all(), float((step / dt).max())


def test_a_catalog_episode_ends_at_rest_on_its_pose_within_the_animation_tolerance(scripted, tmp_path):
    spec = catalog("living_room")
    result = Animator(spec, *scripted, ControllerConfig(), seed=0).run()
    assert result.success and result.failures == {} and result.to_dict()["failures"] == {}
    box = spec.boxes[0].name
    err, phi, speed = _end_state(result, box)
    assert err <= DEFAULT_TOLERANCE.position and phi <= DEFAULT_TOLERANCE.angle and speed < 0.02
    final = result.final[box]  # what the summary reports is what the episode shows
    assert final["position_error"] == pytest.approx(err) and final["angle_error"] == pytest.approx(phi, abs=1e-9)
    assert final["speed"] == pytest.approx(speed) and final["settled"] is True
    assert f"{box} at the end: {err:.3f} m" in result.summary() and result.to_dict()["final"][box]["settled"]
    # the phases run navigate/push, then settle, then rest, and the steps carry those labels
    names = [PHASES[p] for p in result.episode.phase]
    assert "settle" in names and "rest" in names
    last_push = max(i for i, n in enumerate(names) if n == "push")
    assert names.index("settle") > last_push and names[-1] == "rest"
    assert set(names[names.index("settle") :]) <= {"settle", "rest"}
    roles = [p["role"] for p in result.phases]
    assert roles[-2:] == ["settle", "rest"] and result.phases[-2]["outcome"] == "settled"
    _assert_no_teleport(result)
    # the glTF export's rig extras carry the new phases, keyframe by keyframe
    import pygltflib

    from boxpush2d.export.gltf import export_gltf

    gltf = pygltflib.GLTF2().load(str(export_gltf({0: result.episode}, tmp_path / "a.glb")))
    rig = gltf.animations[0].extras["rig"]
    assert {"settle", "rest"} <= set(rig["phase"]) and rig["phase"][-1] == "rest"
    # stepped back (the default rest): the agent stands clear of the box, still
    agent = spec.agent()
    a = result.episode.pose[-1, result.episode.bodies.index(agent.name)]
    b = result.episode.pose[-1, result.episode.bodies.index(box)]
    gap = point_polygon_distance(a[:2], rect_polygon(b[:2], spec.box(box).size, b[2])) - agent.radius
    assert gap >= SettleConfig().step_back - 0.05


def test_without_settling_the_clip_ends_with_the_last_leg(scripted):
    spec = open_scene(angle=0.0)
    off = Animator(spec, *scripted, ControllerConfig(settle={"enabled": False}), seed=0).run()
    assert {"settle", "rest"}.isdisjoint(PHASES[p] for p in off.episode.phase)
    err, _, _ = _end_state(off, "crate")
    assert err > DEFAULT_TOLERANCE.position  # the training tolerance (0.5 m) let it stop short


def test_the_scene_tolerance_and_the_rest_point_are_followed(scripted):
    spec = open_scene(angle=0.0).replace(animation_tolerance={"position": 0.03, "angle": 0.04})
    config = ControllerConfig(settle={"rest": "point", "rest_point": (3.0, 2.0)})
    result = Animator(spec, *scripted, config, seed=0).run()
    err, phi, speed = _end_state(result, "crate")
    assert err <= 0.03 and phi <= 0.04 and speed < 0.02 and result.final["crate"]["settled"]
    a = result.episode.pose[-1, result.episode.bodies.index("agent")]
    assert math.dist(a[:2], (3.0, 2.0)) < 0.1
    _assert_no_teleport(result)
    # a tolerance given by the call wins over the scene's
    assert (
        Animator(spec, *scripted, ControllerConfig(settle={"tolerance": {"position": 0.2}})).settle.tolerance.position
        == 0.2
    )


def test_angle_errors_respect_symmetric_goals():
    assert angle_error(0.0, True, math.pi - 0.01) == pytest.approx(0.01)
    assert abs(angle_error(0.0, False, math.pi - 0.01)) == pytest.approx(math.pi - 0.01)
    assert angle_error(None, False, 1.0) == 0.0


@pytest.mark.parametrize(
    "option, value, message",
    [
        ("--settle-tolerance", "abc", "--settle-tolerance 'abc': expected POSITION[,ANGLE]"),
        ("--settle-tolerance", "0,0.05", "positive numbers"),
        ("--settle-tolerance", "0.05,nan", "positive numbers"),
        ("--settle-tolerance", "0.1,0.1,0.1", "expected POSITION[,ANGLE]"),
        ("--rest", "somewhere", "--rest 'somewhere': expected contact, step_back or a point X,Y"),
        ("--rest", "100,100", "must lie in the arena of scene 'open'"),
        ("--settle", "maybe", "--settle 'maybe': expected on or off"),
    ],
)
def test_bad_settle_options_exit_2_naming_the_problem(tmp_path, option, value, message):
    from typer.testing import CliRunner

    from boxpush2d.cli import app

    scene = save(open_scene(), tmp_path / "room.yaml")
    bad = CliRunner().invoke(app, ["animate", str(scene), "--style", "scripted", "--out", str(tmp_path / "o"),
                                   option, value])  # fmt: skip
    assert bad.exit_code == 2, bad.output
    assert message in " ".join(bad.output.split()) and "Traceback" not in bad.output
    assert not (tmp_path / "o").exists()  # refused before anything ran or was written


def test_a_bad_scene_tolerance_names_the_field():
    from boxpush2d.errors import ConfigError
    from boxpush2d.scenes import parse_scene

    with pytest.raises(ConfigError, match="animation_tolerance"):
        parse_scene({**open_scene().model_dump(mode="json"), "animation_tolerance": {"position": -1.0}})


def _room(box: dict, goal: dict, obstacles=(), agent=(2.0, 2.0), size=(8.0, 6.0)) -> SceneSpec:
    """A small room with one box already within its training tolerance of its goal: the clip is
    the settle and rest phases alone."""
    return SceneSpec.model_validate(
        {
            "name": "pocket",
            "arena": {"width": size[0], "height": size[1]},
            "agents": [{**AGENT, "position": agent}],
            "boxes": [{"name": "crate", "mass": 15.0, **box}],
            "obstacles": list(obstacles),
            "goal": {"kind": "box_pose", "box": "crate", "tolerance": {"position": 0.5}, **goal},
        }
    )


def _settle_phase(result) -> dict:
    return next(p for p in result.phases if p["role"] == "settle")


def test_a_square_crate_is_turned_in_place_by_strokes_that_orbit_its_centre(scripted):
    # a 1 x 1 crate's radius of gyration (0.41 m) is close to the farthest a push can land from its
    # middle (0.5 m): pushed straight there, the contact's friction cancels the torque and it slides
    spec = _room({"position": (4.0, 3.0), "angle": 0.15, "size": (1.0, 1.0)}, {"position": (4.0, 3.0), "angle": 0.0})
    result = Animator(spec, *scripted, ControllerConfig(), seed=0).run()
    err, phi, speed = _end_state(result, "crate")
    assert err <= DEFAULT_TOLERANCE.position and phi <= DEFAULT_TOLERANCE.angle and speed < 0.02
    settle = _settle_phase(result)
    assert settle["outcome"] == "settled" and settle["end_time"] - settle["start_time"] < 45.0
    _assert_no_teleport(result)


def test_a_box_past_its_goal_under_a_shelf_is_slid_out_pushed_and_slid_back(scripted):
    # the box overshot towards a shelf: the 0.75 m gap left behind it is too narrow for the agent
    # (0.9 m across), so it is shifted sideways beyond the shelf's end, pushed, and shifted back
    shelf = {"name": "shelf", "polygon": [(3.2, 5.2), (4.8, 5.2), (4.8, 6.0), (3.2, 6.0)]}
    spec = _room({"position": (4.0, 4.05), "size": (1.2, 0.8)}, {"position": (4.0, 3.7)}, [shelf])
    result = Animator(spec, *scripted, ControllerConfig(), seed=0).run()
    err, _, speed = _end_state(result, "crate")
    assert err <= DEFAULT_TOLERANCE.position and speed < 0.02 and result.final["crate"]["why"] is None
    box = result.episode.pose[:, result.episode.bodies.index("crate")]
    assert np.abs(box[:, 0] - 4.0).max() > 1.0  # it went round: the shelf's face was out of reach
    _assert_no_teleport(result)


def test_a_box_with_no_face_in_reach_ends_blocked_with_its_reason_and_is_not_bumped(scripted):
    # past its goal towards the wall along the whole room: nothing the agent can reach pushes it back
    spec = _room({"position": (4.0, 5.35), "size": (1.2, 0.8)}, {"position": (4.0, 5.05)})
    result = Animator(spec, *scripted, ControllerConfig(), seed=0).run()
    assert _settle_phase(result)["outcome"] == "blocked"
    final = result.final["crate"]
    assert final["settled"] is False and final["why"] == "no face in reach"
    assert final["position_error"] == pytest.approx(0.3, abs=0.02)  # left where it was, not pushed about
    assert "crate at the end: 0.3" in result.summary() and "(not settled: no face in reach)" in result.summary()


def test_the_agent_walks_round_other_boxes_not_through_them():
    import gymnasium as gym

    from boxpush2d.animate.settle import _Mover

    other = {"name": "other", "position": (4.0, 3.0), "size": (1.0, 1.0), "mass": 15.0}
    spec = _room({"position": (6.5, 3.0), "size": (1.0, 0.8)}, {"position": (6.5, 3.0)}, agent=(2.0, 3.0))
    spec = SceneSpec.model_validate({**spec.model_dump(mode="json"), "boxes": [*spec.model_dump()["boxes"], other]})
    env = gym.make("boxpush2d/Push-v0", scene=spec, action_mode="continuous").unwrapped
    env.reset(seed=0)
    mover = _Mover(env)
    assert not mover.way((2.0, 3.0), (6.0, 3.0))  # straight through the other box
    assert mover.way((2.0, 3.0), (2.0, 5.0)) and mover.way((2.0, 5.0), (6.0, 5.0))
    assert not mover.way((2.0, 3.0), (2.0, 5.9))  # into the wall
    env.close()

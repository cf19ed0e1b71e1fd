"""Phases, facing apart from travel, and box contact: on a scripted animation where the contact's start is
known from the physics, on a plain env episode, through the file (v3 and migrated v2) and the exports."""

from __future__ import annotations

import csv
import json
import math

import gymnasium as gym
import numpy as np
import pytest
from typer.testing import CliRunner

import boxpush2d  # noqa: F401
from boxpush2d.animate import Animator
from boxpush2d.cli import app
from boxpush2d.episodes import CONTACT_KINDS, EpisodeRecorder, RecordEpisodes, load_trajectory, save_trajectory
from boxpush2d.episodes.labels import FACES, PHASES, box_contacts
from boxpush2d.scenes.spec import SceneSpec
from tests.animate.conftest import open_scene

AGENT_BOX = CONTACT_KINDS.index("agent-box")


@pytest.fixture(scope="module")
def animation():
    from boxpush2d.animate import scripted_role

    result = Animator(open_scene(), scripted_role("push"), scripted_role("navigate")).run()
    assert result.success
    return result


def test_scripted_phases_follow_the_controller(animation):
    ep = animation.episode
    names = ep.phases()
    for ph in animation.phases:  # every decision of a controller phase carries that phase's role
        assert set(names[ph["start_step"] : ph["end_step"]]) == {ph["role"]}
    assert names[0] == "navigate" and "push" in names


def test_contact_begins_when_the_physics_says_so_on_the_face_behind_the_box(animation):
    ep = animation.episode
    touched = np.flatnonzero(ep.touching[:, AGENT_BOX])
    first = int(touched[0])  # the first decision in which the agent touched the crate
    contact = np.flatnonzero(ep.contact_face >= 0)
    assert ep.contact_face[: first + 1].max() == -1 or contact[0] == first  # none before that decision
    assert contact[0] in (first, first + 1)  # ... and at its end at the latest
    assert ep.bodies[ep.contact_box[contact[0]]] == "crate"
    # the crate starts at (6, 5), its goal is at (9, 5) and the agent comes from x = 3.5: it pushes the
    # crate's -x face (the crate is not turned first: no goal angle), near its middle
    pushing = ep.contact_face[touched + 1]
    assert FACES[int(np.bincount(pushing[pushing >= 0]).argmax())] == "-x"
    assert np.median(np.abs(ep.contact_offset[touched + 1][pushing == FACES.index("-x")])) < 0.2


def test_a_plain_env_episode_records_push_while_touching_the_box():
    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=60, scene="sparse"))
    env.reset(seed=1)
    env.action_space.seed(1)
    for _ in range(60):
        env.step(env.action_space.sample())
    (ep,) = env.episodes
    want = np.where(ep.touching[:, AGENT_BOX] > 0, PHASES.index("push"), PHASES.index("navigate"))
    np.testing.assert_array_equal(ep.phase, want)


def test_facing_and_travel_part_when_the_agent_steps_sideways():
    from boxpush2d.animate.scripted import LEFT

    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=15, action_mode="discrete6"))
    env.reset(seed=2)
    for _ in range(15):
        env.step(LEFT)
    (ep,) = env.episodes
    speed, travel = ep.travel()
    facing = ep.path(ep.agent)[:, 2]
    moving = speed > 0.3
    assert moving.sum() >= 10 and math.isnan(travel[0])  # standing at the start: no direction of travel
    np.testing.assert_allclose(np.cos(travel[moving] - facing[moving]), 0.0, atol=0.05)  # a right angle
    np.testing.assert_allclose(np.sin(travel[moving] - facing[moving]), 1.0, atol=0.05)  # to its left


def contact_scene(agent_xy, box_angle=0.0) -> SceneSpec:
    return SceneSpec.model_validate(
        {
            "name": "c",
            "arena": {"width": 10.0, "height": 10.0},
            "agents": [{"position": agent_xy, "radius": 0.5}],
            "boxes": [{"name": "crate", "position": (5.0, 5.0), "size": (2.0, 1.0), "angle": box_angle}],
        }
    )


@pytest.mark.parametrize(
    ("agent_xy", "box_angle", "face", "offset"),
    [
        ((3.5, 5.3), 0.0, "-x", 0.3),  # behind the crate, 0.3 m to its left
        ((6.52, 4.6), 0.0, "+x", -0.4),  # ahead, 0.02 m gap
        ((5.8, 6.0), 0.0, "+y", 0.8),  # on its left side
        ((5.0, 3.5), math.pi / 2, "-x", 0.0),  # the crate turned to face up: below it is its -x face
        ((3.0, 5.0), 0.0, None, 0.0),  # 0.5 m away: no contact
    ],
)
def test_contact_face_and_offset_in_the_box_frame(agent_xy, box_angle, face, offset):
    scene = contact_scene(agent_xy, box_angle)
    pose = np.array([[[*agent_xy, 0.0], [5.0, 5.0, box_angle]]])
    box, f, off = box_contacts(scene, ["agent", "crate"], pose, "agent")
    if face is None:
        assert box[0] == -1 and f[0] == -1
    else:
        assert box[0] == 1 and FACES[f[0]] == face and off[0] == pytest.approx(offset, abs=1e-9)


def test_settle_and_rest_survive_the_file_and_v2_files_migrate(tmp_path, animation):
    env = gym.make("boxpush2d/Push-v0", max_steps=10).unwrapped
    env.reset(seed=0)
    rec = EpisodeRecorder(list(env.world.names))
    rec.state(env)
    for k in range(4):
        _, r, _, _, info = env.step(0)
        rec.step(0, r, info, phase=("settle", "settle", "rest", "rest")[k])
        rec.state(env)
    path = save_trajectory(tmp_path / "t.npz", [rec.episode(env.scene, 0, {"agent": env.agent_name})])
    (ep,), _ = load_trajectory(path)
    assert ep.phases() == ["settle", "settle", "rest", "rest"]

    src = save_trajectory(tmp_path / "a.npz", [animation.episode])
    with np.load(src) as data:
        files = dict(data.items())
    header = json.loads(files["header"].tobytes().decode())
    header["version"] = 2
    files["header"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    for k in ("phase", "contact_box", "contact_face", "contact_offset"):
        files.pop(f"e0/{k}")
    np.savez(tmp_path / "v2.npz", **files)
    (old,), _ = load_trajectory(tmp_path / "v2.npz")
    np.testing.assert_array_equal(old.contact_face, animation.episode.contact_face)  # from the poses
    assert set(old.phases()) <= {"navigate", "push"}
    np.testing.assert_array_equal(old.phase == PHASES.index("push"), old.touching[:, AGENT_BOX] > 0)


def test_exports_carry_phase_facing_travel_and_contact(tmp_path, animation):
    path = save_trajectory(tmp_path / "a.npz", [animation.episode])
    ep = animation.episode
    res = CliRunner().invoke(
        app, ["export", str(path), "--csv", str(tmp_path / "kf"), "--json", str(tmp_path / "k.json")]
    )
    assert res.exit_code == 0, res.output
    with open(tmp_path / "kf" / "episode0_agent.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == ep.steps + 1
    phases = ep.phases()
    assert [r["phase"] for r in rows] == [phases[min(k, ep.steps - 1)] for k in range(ep.steps + 1)]
    assert [r["contact_face"] for r in rows] == [FACES[f] if f >= 0 else "" for f in ep.contact_face]
    speed, travel = ep.travel()
    for r, s, d, (_, _, facing) in zip(rows, speed, travel, ep.path("agent"), strict=True):
        assert float(r["speed"]) == pytest.approx(s)
        assert (r["travel"] == "") == math.isnan(d)  # no direction while standing still
        assert math.cos(float(r["theta"]) - facing) == pytest.approx(1.0)  # theta is the facing
    doc = json.loads((tmp_path / "k.json").read_text())
    agent = doc["episodes"][0]["bodies"]["agent"]
    assert agent["phase"] == [r["phase"] for r in rows] and doc["rig"]["phases"] == list(PHASES)
    assert "phase" not in doc["episodes"][0]["bodies"]["crate"]
    import pygltflib

    res = CliRunner().invoke(app, ["export", str(path), "--gltf", str(tmp_path / "a.glb")])
    assert res.exit_code == 0, res.output
    rig = pygltflib.GLTF2.load(str(tmp_path / "a.glb")).animations[0].extras["rig"]
    assert rig["agent"] == "agent" and rig["phase"] == agent["phase"] and rig["contact_face"] == agent["contact_face"]

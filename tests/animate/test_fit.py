"""`boxpush2d fit`: a short fit that improves an easy scene's animation, what it writes, and its errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from boxpush2d.animate.fit import FitConfig, fit
from boxpush2d.cli import app
from boxpush2d.scenes import check_scene, load, save
from boxpush2d.scenes.jitter import Jitter, jitter_scene

ROOT = Path(__file__).resolve().parents[2]
POLICIES = ROOT / "experiments" / "animation" / "policies"
PUSH_ROOM = ROOT / "experiments" / "animation" / "scenes" / "push_room.yaml"
runner = CliRunner()


def side_push_room(tmp_path: Path) -> Path:
    """The push room of the `default` push policy with the goal 2 m to the box's side instead of 3 m
    ahead: a push its policy rarely finishes in time (it learned pushes along +x)."""
    base = load(PUSH_ROOM)
    spec = base.replace(name="side_push", goal=base.goal.model_copy(update={"position": (6.0, 3.0)}))
    return save(spec, tmp_path / "side_push.yaml")


def test_a_short_fit_improves_the_animation_and_animate_uses_its_policy(tmp_path):
    from boxpush2d.animate import animate_main

    scene = side_push_room(tmp_path)
    out = tmp_path / "fit"
    cfg = FitConfig(budget=4096, eval_every=4096, episodes=6, box_time=10.0, target=1.0)
    report = fit(scene, out, cfg, push_from=POLICIES / "default_push", navigate_from="scripted", progress=False)
    assert report["success_after"] > report["success_before"], report["history"]
    assert report["steps_used"] >= 4096 and report["fitted"] == ["push"]
    assert sorted(p.name for p in out.iterdir()) == ["fit.json", "push"]  # no navigate, no staging left
    assert {p.name for p in (out / "push").iterdir()} == {"model.zip", "config.yaml", "summary.json"}
    summary = json.loads((out / "push" / "summary.json").read_text())
    assert (summary["success_before"], summary["success_after"]) == (report["success_before"], report["success_after"])
    assert summary["role_steps"] == report["steps_used"] and summary["source"] == str(POLICIES / "default_push")
    lines: list[str] = []
    result = animate_main(str(scene), push=out / "push", style="scripted", out=tmp_path / "anim", video=False,
                          html=False, settle="off", echo=lines.append)  # fmt: skip
    assert result.policies["push"] == str(out / "push")
    assert any(line.startswith("side_push: ") for line in lines)


def test_an_interrupted_fit_leaves_no_results(tmp_path, monkeypatch):
    from boxpush2d.animate import fit as fit_module
    from boxpush2d.training.train import Learner

    def interrupted(self, steps, callback=None):
        assert (tmp_path / "fit").exists()  # the staged policies of the first evaluation are written by now
        raise KeyboardInterrupt  # Ctrl-C while training

    fail = [{"seed": 0, "success": False, "time": 1.0, "failures": {}}]
    monkeypatch.setattr(fit_module, "evaluate_animation", lambda *a, **k: fail)
    monkeypatch.setattr(Learner, "learn", interrupted)
    with pytest.raises(KeyboardInterrupt):
        fit(side_push_room(tmp_path), tmp_path / "fit", FitConfig(budget=1024, eval_every=1024),
            push_from=POLICIES / "default_push", navigate_from="scripted", progress=False)  # fmt: skip
    assert not (tmp_path / "fit").exists()  # nor the folder it made


def scene_without(tmp_path: Path, *fields: str) -> Path:
    doc = load(PUSH_ROOM).model_dump(mode="json")
    for f in fields:
        doc.pop(f)
    path = tmp_path / f"no_{'_'.join(fields)}.yaml"
    import yaml

    path.write_text(yaml.safe_dump(doc))
    return path


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["{tmp}/missing.yaml"], "missing.yaml: file not found"),
        (["sparse"], "'sparse' is a scene family"),
        (["{room}", "--budget", "0"], "Invalid value for '--budget'"),
        (["{room}", "--budget", "lots"], "Invalid value for '--budget'"),
        (["{no_goal}"], "field 'goal': the scene has no box_pose goal"),
        (["{no_box}"], "field 'boxes': the scene has no box"),
        (["{room}", "--push-from", "{tmp}/nowhere"], "--push-from {tmp}/nowhere: no such policy folder"),
        (["{room}", "--navigate-from", "{config_only}"], "no model.zip in {config_only}"),
        (["{room}", "--navigate-from", "{push}"], "a navigate policy comes from boxpush2d/Navigate-v0"),
        (["{room}", "--push-from", "scripted", "--navigate-from", "scripted"], "no policy to fit"),
        (["{room}", "--push-from", "{push}", "--out", "{taken}"], "already exists"),
    ],
)
def test_fit_mistakes_are_exit_2_naming_the_file_or_field(tmp_path, args, message):
    config_only = tmp_path / "config_only"
    config_only.mkdir()
    (config_only / "config.yaml").write_text((POLICIES / "default_navigate" / "config.yaml").read_text())
    (tmp_path / "taken" / "push").mkdir(parents=True)
    names = {"tmp": tmp_path, "room": PUSH_ROOM, "no_goal": scene_without(tmp_path, "goal"),
             "no_box": scene_without(tmp_path, "boxes", "goal"), "config_only": config_only,
             "push": POLICIES / "default_push", "taken": tmp_path / "taken"}  # fmt: skip
    args = [a.format(**names) for a in args]
    result = runner.invoke(app, ["fit", "--out", str(tmp_path / "out"), "--no-progress", *args])  # a later --out wins
    assert result.exit_code == 2, result.output
    assert message.format(**names) in " ".join(result.output.split()), result.output
    assert "Traceback" not in result.output and not (tmp_path / "out").exists()


def test_jitter_moves_box_and_agent_within_their_ranges_and_keeps_the_rest():
    base = load(PUSH_ROOM)
    j = Jitter(box_shift=0.3, box_turn=0.5, agent_shift=1.0)
    draws = [jitter_scene(base, np.random.default_rng(s), j) for s in range(8)]
    assert draws[0] == jitter_scene(base, np.random.default_rng(0), j)  # one seed, one scene
    for d in draws:
        assert not check_scene(d)
        assert (d.goal, d.obstacles, d.floor, d.arena) == (base.goal, base.obstacles, base.floor, base.arena)
        (bx, by), (ax, ay) = np.subtract(d.boxes[0].position, base.boxes[0].position), d.agents[0].position
        assert max(abs(bx), abs(by)) <= 0.3 and abs(d.boxes[0].angle - base.boxes[0].angle) <= 0.5
        assert math.dist((ax, ay), base.agents[0].position) <= 1.0
    assert len({d.boxes[0].position for d in draws}) == 8
    around = Jitter(agent_spawn_radius=(1.0, 2.5), agent_spawn_arc=1.2)
    for s in range(8):  # the push role's spawn: behind the box, as the families place the agent
        d = jitter_scene(base, np.random.default_rng(s), around)
        box, agent = d.boxes[0].position, d.agents[0].position
        assert 1.0 - 1e-3 <= math.dist(box, agent) <= 2.5 + 1e-3
        back = math.atan2(box[1] - base.goal.position[1], box[0] - base.goal.position[0])
        away = math.atan2(agent[1] - box[1], agent[0] - box[0])
        assert abs(math.remainder(away - back, 2 * math.pi)) <= 1.2 + 1e-6


def test_an_env_with_randomize_jitter_draws_a_new_start_each_reset_and_keeps_the_goal():
    import gymnasium as gym

    j = Jitter().model_dump(mode="json")
    env = gym.make("boxpush2d/Push-v0", scene=str(PUSH_ROOM), randomize={"jitter": j}).unwrapped
    starts, goals = set(), set()
    for seed in range(4):
        env.reset(seed=seed)
        starts.add(env.world.pose("box"))
        goals.add(env.scene.goal.position)
    env.close()
    assert len(starts) == 4 and goals == {load(PUSH_ROOM).goal.position}

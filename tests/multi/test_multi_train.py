"""Parameter sharing: the agents of parallel envs as the slots of one SB3 VecEnv, trained by one PPO
policy through `boxpush2d train`; the saved model loads and acts for every agent."""

from __future__ import annotations

import csv

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import boxpush2d.multi as multi
from boxpush2d.cli import app
from boxpush2d.multi.vec import MultiAgentVecEnv
from boxpush2d.training.config import load_run_config
from tests.multi.fixtures.make_multi_rollouts import two_box_scene

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]
runner = CliRunner()


def test_each_agent_is_a_slot_and_its_steps_are_the_parallel_envs():
    venv = MultiAgentVecEnv("boxpush2d/PushCollab-v0", 2, seed=5, env_kwargs={"max_steps": 3})
    ref = [multi.parallel_env(max_steps=3) for _ in range(2)]
    obs = venv.reset()
    ref_obs = [r.reset(seed=5 + e)[0] for e, r in enumerate(ref)]
    assert venv.num_envs == 4
    assert np.array_equal(obs, np.stack([o[a] for o in ref_obs for a in ("agent_0", "agent_1")]))
    for t in range(3):
        actions = np.array([t % 6, 2, 3, (t + 1) % 6])
        obs, rewards, dones, infos = venv.step(actions)
        for e, r in enumerate(ref):
            o, rew, _, _, _ = r.step({"agent_0": actions[2 * e], "agent_1": actions[2 * e + 1]})
            assert rewards[2 * e : 2 * e + 2].tolist() == pytest.approx([rew["agent_0"], rew["agent_1"]])
            if t < 2:
                assert np.array_equal(obs[2 * e], o["agent_0"])
    assert dones.all() and all(i["TimeLimit.truncated"] for i in infos)  # max_steps 3: truncated, reset
    assert [i["agent"] for i in infos] == ["agent_0", "agent_1"] * 2
    assert all(i["episode"]["l"] == 3 for i in infos)


def test_a_retired_agent_pads_its_slot_until_the_episode_ends():
    venv = MultiAgentVecEnv("boxpush2d/PushCollab-v0", 1, seed=0,
                            env_kwargs={"scene": two_box_scene(), "retire": "delivered", "action_mode": "continuous",
                                        "max_steps": 30})  # fmt: skip
    venv.reset()
    ahead = np.array([[0.0, 1.0], [0.0, 0.0]], dtype=np.float32)
    for _ in range(20):
        obs, rewards, dones, infos = venv.step(ahead)
        if dones[0]:
            break
    assert dones.tolist() == [True, False] and "episode" in infos[0]
    obs, rewards, dones, infos = venv.step(ahead)
    assert not obs[0].any() and rewards[0] == 0.0 and not dones[0]
    for _ in range(30):
        obs, rewards, dones, infos = venv.step(ahead)
        if dones[1]:
            break
    assert dones.tolist() == [True, True] and "episode" not in infos[0] and "episode" in infos[1]


def test_push_collab_trains_a_shared_policy_that_saves_and_loads(tmp_path):
    raw = yaml.safe_load((ROOT / "configs" / "push_collab.yaml").read_text())
    raw.update(
        total_timesteps=2048, n_envs=2, eval={"every": 10**6, "episodes": 2}, checkpoint_every=1024
    )  # final eval only
    raw["env"]["kwargs"]["max_steps"] = 60
    raw["network"]["hidden_units"] = 32
    raw["hyperparameters"].update(n_steps=256, batch_size=256, n_epochs=1)
    cfg_path = tmp_path / "collab.yaml"
    cfg_path.write_text(yaml.safe_dump(raw))
    run = tmp_path / "run"
    result = runner.invoke(app, ["train", str(cfg_path), "--run-dir", str(run), "--no-progress"])
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((run / "eval.csv").open()))
    assert rows and {"delivered_fraction", "return/agent_0", "return/agent_1"} <= set(rows[-1])
    progress = list(csv.DictReader((run / "progress.csv").open()))
    keys = set(progress[-1])
    assert {"reward/group/forward", "reward/agent/approach", "agents/agent_1/reward/agent/approach"} <= keys
    assert int(float(progress[-1]["time/total_timesteps"])) >= 2048
    from stable_baselines3 import PPO

    model = PPO.load(run / "model.zip", device="cpu")
    env = multi.parallel_env(max_steps=5)
    obs, _ = env.reset(seed=0)
    acts, _ = model.predict(np.stack([obs[a] for a in env.agents]), deterministic=True)
    assert acts.shape == (2,) and all(
        env.action_space(a).contains(int(x)) for a, x in zip(env.agents, acts, strict=True)
    )
    assert load_run_config(run / "config.yaml").env.id == "boxpush2d/PushCollab-v0"
    out = tmp_path / "eval.csv"
    ev = runner.invoke(app, ["eval", str(run), "--episodes", "1", "--csv", str(out)])
    assert ev.exit_code == 0, ev.output
    row = next(csv.DictReader(out.open()))
    assert {"delivered_fraction", "return/agent_0", "collisions/agent_1"} <= set(row) and "success_rate" in ev.output
    # the final evaluation's episodes, every agent and box in them, as the video shows them
    from boxpush2d.episodes import load_trajectory

    episodes, _ = load_trajectory(run)
    assert len(episodes) == 2 and episodes[0].bodies == ["agent_0", "agent_1", "box_0"]
    video = runner.invoke(app, ["video", str(run), "--out", str(tmp_path / "collab.gif"), "--size", "96x64"])
    assert video.exit_code == 0, video.output
    assert (tmp_path / "collab.gif").stat().st_size > 0


def test_multi_agent_run_config_names_what_it_does_not_support(tmp_path):
    raw = yaml.safe_load((ROOT / "configs" / "push_collab.yaml").read_text())
    raw.update(vec_env="subproc", curriculum="experiments/exploration/curriculum.yaml")
    cfg_path = tmp_path / "bad.yaml"
    cfg_path.write_text(yaml.safe_dump(raw))
    result = runner.invoke(app, ["train", str(cfg_path), "--run-dir", str(tmp_path / "r"), "--no-progress"])
    assert result.exit_code == 2 and "vec_env" in result.output and "curriculum" in result.output
    assert "Traceback" not in result.output

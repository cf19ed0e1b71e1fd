"""The ONNX policy export against SB3: the same deterministic actions and logits on recorded observations,
its metadata, and the numpy reference of the observation assembly against the env's observations."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import onnxruntime as ort
import pytest
import torch
import yaml
from typer.testing import CliRunner

import boxpush2d  # noqa: F401 - registers the envs
from boxpush2d.cli import app
from boxpush2d.export.engine import assemble, stacks_for
from boxpush2d.export.policy import load_model, read_metadata
from boxpush2d.training.config import load_run_config
from boxpush2d.training.train import _new_model, make_env
from tests.test_hostile_inputs import _umask

ROOT = Path(__file__).resolve().parents[2]
EASY = ROOT / "configs" / "push_easy.yaml"
OBSERVATIONS = 1000


def make_run(tmp_path: Path, algo: str, action_mode: str | None = None) -> Path:
    """A run directory as `boxpush2d train` leaves it (config.yaml, model.zip), with the new model's weights."""
    raw = yaml.safe_load(EASY.read_text())
    raw.update(algo=algo, n_envs=1)
    if algo != "ppo":
        raw["hyperparameters"] = {"learning_starts": 64, "batch_size": 64}
    else:
        raw["hyperparameters"].update(n_steps=128, batch_size=64)
    if action_mode is not None:
        raw["env"]["kwargs"]["action_mode"] = action_mode
    run = tmp_path / f"{algo}-{action_mode}"
    run.mkdir()
    (run / "config.yaml").write_text(yaml.safe_dump(raw))
    cfg = load_run_config(run / "config.yaml")
    venv = make_env(cfg)
    model = _new_model(cfg, venv)
    model.save(run / "model.zip")
    venv.close()
    return run


@pytest.fixture(scope="module")
def observations() -> np.ndarray:
    """1,000 observations recorded in the env of the runs (the layout does not depend on the action mode)."""
    cfg = load_run_config(EASY)
    env = gym.make(cfg.env.id, **cfg.env_kwargs())
    env.action_space.seed(0)
    out, seed = [], 0
    obs, _ = env.reset(seed=seed)
    while len(out) < OBSERVATIONS:
        out.append(obs)
        obs, _, term, trunc, _ = env.step(env.action_space.sample())
        if term or trunc:
            seed += 1
            obs, _ = env.reset(seed=seed)
    env.close()
    return np.stack(out)


def sb3_logits(model, obs: np.ndarray) -> np.ndarray:
    """The policy head as SB3's own distribution objects give it (log-probabilities or the mean)."""
    with torch.no_grad():
        t = torch.as_tensor(obs)
        if type(model).__name__ == "DQN":
            return model.q_net(t).numpy()
        if type(model).__name__ == "SAC":
            mean, _, _ = model.actor.get_action_dist_params(t)
            return mean.numpy()
        dist = model.policy.get_distribution(t)
        if isinstance(model.action_space, gym.spaces.Box):
            return dist.distribution.mean.numpy()
        if isinstance(model.action_space, gym.spaces.Discrete):
            return dist.distribution.logits.numpy()  # normalised: log-softmax
        return np.concatenate([d.logits.numpy() for d in dist.distribution], axis=1)


def normalise(logits: np.ndarray, model) -> np.ndarray:
    """Raw category logits as log-probabilities, per dimension (what torch's Categorical keeps)."""
    space = model.action_space
    if type(model).__name__ in ("DQN", "SAC") or isinstance(space, gym.spaces.Box):
        return logits
    sizes = [int(space.n)] if isinstance(space, gym.spaces.Discrete) else [int(n) for n in space.nvec]
    parts = np.split(logits.astype(np.float64), np.cumsum(sizes)[:-1], axis=1)
    return np.concatenate(
        [
            p - np.log(np.exp(p - p.max(1, keepdims=True)).sum(1, keepdims=True)) - p.max(1, keepdims=True)
            for p in parts
        ],
        axis=1,
    )


@pytest.mark.parametrize(
    ("algo", "mode"),
    [("ppo", None), ("ppo", "continuous"), ("ppo", "multidiscrete"), ("dqn", None), ("sac", "continuous")],
)
def test_onnxruntime_gives_sb3s_deterministic_actions_and_logits(tmp_path, observations, algo, mode):
    run = make_run(tmp_path, algo, mode)
    res = CliRunner().invoke(app, ["export", str(run), "--onnx", str(tmp_path / "policy.onnx")])
    assert res.exit_code == 0, res.output
    _, _, model = load_model(run, None, None)
    obs = observations
    session = ort.InferenceSession(str(tmp_path / "policy.onnx"), providers=["CPUExecutionProvider"])
    action, logits = session.run(["action", "logits"], {"obs": obs})
    want, _ = model.predict(obs, deterministic=True)
    assert action.shape == want.shape and len(obs) == OBSERVATIONS
    if isinstance(model.action_space, gym.spaces.Box):
        np.testing.assert_allclose(action, want, atol=1e-5)
    else:
        np.testing.assert_array_equal(action, want)
    np.testing.assert_allclose(normalise(logits, model), sb3_logits(model, obs), atol=1e-5)
    assert len(np.unique(want, axis=0)) > 1  # the policy does not answer one action to everything


def test_metadata_describes_the_observation_layout_and_the_action_decoding(tmp_path):
    run = make_run(tmp_path, "ppo")
    CliRunner().invoke(app, ["export", str(run), "--onnx", str(tmp_path / "p.onnx")])
    assert (tmp_path / "p.onnx").stat().st_mode & 0o777 == 0o666 & ~_umask()  # the umask's mode, not 0600
    assert not list(tmp_path.glob(".p.onnx.*"))  # no temporary file left
    meta = read_metadata(tmp_path / "p.onnx")
    env = gym.make(meta["env_id"], **meta["env_kwargs"]).unwrapped
    env.reset(seed=0)
    parts = meta["observation"]["parts"]
    assert [p["name"] for p in parts] == list(env.config.observation)
    assert sum(p["size"] for p in parts) == meta["observation"]["size"] == env.observation_space.shape[0]
    assert [p["offset"] for p in parts] == list(np.cumsum([0] + [p["size"] for p in parts])[:-1])
    rays = {p["name"]: p["rays"] for p in parts if "rays" in p}
    assert rays["agent_rays"]["angles"] == pytest.approx(env.sensors["agent"].layout.angles.tolist())
    assert rays["agent_rays"]["offsets"] == pytest.approx([env.scene.agent().radius] * 8)
    assert rays["box_rays"]["owner"] == env.box_name and rays["box_rays"]["stack"] == 1
    action = meta["action"]
    assert action["mode"] == "discrete6" and action["n"] == 6 and action["table"]["0"] == [1.0, 0.0, 0.0]
    assert meta["decision_dt"] == pytest.approx(env.config.physics_dt * env.config.decision_period)


def _state(env) -> dict:
    w, spec = env.world, env.scene
    agent = spec.agent(env.agent_name)
    hits = {k: [(tag, f) for tag, f in zip(s.last_tags, s.last_fractions, strict=True)] for k, s in env.sensors.items()}
    return {
        "agent": w.pose(env.agent_name), "agent_velocity": w.velocity(env.agent_name),
        "max_speed": agent.max_speed, "max_angular_speed": agent.max_angular_speed,
        "box": w.pose(env.box_name), "box_size": spec.box(env.box_name).size,
        "boxes": [w.pose(b.name) for b in spec.boxes], "goal": env.goal_point(),
        "orientation_error": env.orientation_error(), "arena": (spec.arena.width, spec.arena.height), "rays": hits,
    }  # fmt: skip


@pytest.mark.parametrize(
    ("env_id", "kwargs"),
    [
        ("boxpush2d/Push-v0", {"sensors": {"agent": {"n_rays": 8, "stack": 3}, "box": {"n_rays": 4}}}),
        (
            "boxpush2d/Push-v0",
            {"observation": ["goal_in_agent", "boxes_in_agent", "box_position", "box_size", "agent_rays"]},
        ),
    ],
)
def test_the_numpy_reference_assembles_the_envs_observations(tmp_path, env_id, kwargs):
    from boxpush2d.export.policy import env_layout

    meta = env_layout(env_id, kwargs)
    env = gym.make(env_id, max_steps=40, **kwargs)
    env.action_space.seed(0)
    stacks = stacks_for(meta)
    checked = 0
    for seed in range(4):
        obs, _ = env.reset(seed=seed)
        for s in stacks.values():
            s.reset()
        done = False
        while not done:
            np.testing.assert_allclose(assemble(meta, _state(env.unwrapped), stacks), obs, atol=1e-6)
            checked += 1
            obs, _, term, trunc, _ = env.step(env.action_space.sample())
            done = term or trunc
    assert checked == 160


def test_bad_onnx_requests_exit_2(tmp_path):
    res = CliRunner().invoke(app, ["export", str(tmp_path), "--onnx", str(tmp_path / "p.onnx")])
    assert res.exit_code == 2 and "not a run directory" in res.output
    run = make_run(tmp_path, "ppo")
    res = CliRunner().invoke(app, ["export", str(run), "--onnx", str(tmp_path / "p.txt")])
    assert res.exit_code == 2 and "name the file .onnx" in res.output
    assert not (tmp_path / "p.txt").exists() and not (tmp_path / "p.onnx").exists()

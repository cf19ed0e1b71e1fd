"""Batched evaluation (many episodes at once on the core) against the one-by-one evaluation in a
single env: the same rows, aggregate metrics and recorded episodes for the same seeds, equal up to
rounding (the core's worlds sit at offsets of hundreds of metres in one Space: floats differ from
the single env's in the last digits, 1e-12 relative)."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
import yaml
from stable_baselines3 import PPO

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.envs.vector import make_batched_vec_env
from boxpush2d.training.evaluate import evaluate, model_policy

torch.set_num_threads(1)
EASY = Path(__file__).parents[2] / "configs" / "push_easy.yaml"


def one_by_one(policy):
    """The same policy without its batched form: evaluate() then plays episodes in a single env."""

    def act(obs):
        return policy(obs)

    act.reset, act.model = policy.reset, policy.model
    return act


def assert_same_episode(a, b, where):
    assert (a.seed, a.bodies, a.terms) == (b.seed, b.bodies, b.terms), where
    assert a.meta.keys() == b.meta.keys(), where
    for k, v in a.meta.items():
        assert v == (b.meta[k] if v is None or isinstance(v, str) else pytest.approx(b.meta[k], rel=1e-9, abs=1e-9))
    for field in ("time", "pose", "velocity", "action", "reward", "term_values", "began", "touching", "energy",
                  "success", "collisions", "targets", "phase", "rays", "ray_tags"):  # fmt: skip
        x, y = getattr(a, field), getattr(b, field)
        if x is None or y is None:
            assert x is None and y is None, f"{where} {field}"
        else:
            np.testing.assert_allclose(x, y, atol=1e-8, rtol=1e-9, err_msg=f"{where} {field}")
    assert (a.ray_tag_names, a.ray_angles, a.ray_offsets) == (b.ray_tag_names, b.ray_angles, b.ray_offsets)
    assert a.scene == b.scene, where


@pytest.mark.parametrize(
    ("env_id", "kw", "rays"),
    [("boxpush2d/Push-v0", {"sensors": {"agent": {"n_rays": 6}}}, True), ("boxpush2d/Explore-v0", {}, False)],
)
def test_batched_evaluation_equals_one_by_one(env_id, kw, rays, monkeypatch):
    from boxpush2d.training import evaluate as ev

    kw = {**kw, "max_steps": 40}
    venv = make_batched_vec_env(env_id, 1, seed=0, env_kwargs=kw)
    model = PPO("MlpPolicy", venv, seed=0, device="cpu", n_steps=16, batch_size=16, policy_kwargs={"net_arch": [8]})
    params = {"max_steps": 30}  # through the curriculum channel, as the trainer's lesson would
    monkeypatch.setattr(ev, "EVAL_BATCH", 2)  # 5 episodes on 2 worlds: worlds are reset for waiting episodes
    batched = evaluate(env_id, kw, model_policy(model), 5, seed=300, rays=rays, parameters=params)
    single = evaluate(env_id, kw, one_by_one(model_policy(model)), 5, seed=300, rays=rays, parameters=params)
    assert len(batched[0]) == len(single[0]) == 5
    for a, b in zip(batched[0], single[0], strict=True):  # the per-episode rows, seeds included
        assert a == pytest.approx(b, rel=1e-9, abs=1e-9, nan_ok=True)
    assert batched[1] == pytest.approx(single[1], rel=1e-9, abs=1e-9, nan_ok=True)
    assert [e.seed for e in batched[2]] == list(range(300, 305))
    for k, (a, b) in enumerate(zip(batched[2], single[2], strict=True)):
        assert_same_episode(a, b, f"episode {k}")
    assert max(len(e.reward) for e in batched[2]) == 30


def test_a_repeat_evaluation_on_the_kept_core_plays_as_the_first(monkeypatch):
    """The trainer's next evaluation reuses the last one's core; it must play exactly as a fresh core.
    The energy term normalises by each world's running range of pushing energy: that state is what
    reuse could carry over, so the policy pushes (the easy push, a fixed action per world)."""
    from boxpush2d.training import evaluate as ev

    env_id = "boxpush2d/Push-v0"
    kw = {**yaml.safe_load(EASY.read_text())["env"]["kwargs"], "rewards": "friction_energy", "max_steps": 40}

    def policy(obs):
        return 0

    policy.batched = lambda obs, starts: np.arange(len(obs)) % 3  # forward, and forward turning
    monkeypatch.setattr(ev, "EVAL_BATCH", 2)
    ev._drop_eval_core()
    first = evaluate(env_id, kw, policy, 6, seed=300)
    energy = first[2][0].terms.index("energy")
    assert sum(np.count_nonzero(e.term_values[:, energy]) for e in first[2]) >= 5  # it pushes
    core = ev._CORE["core"]
    again = evaluate(env_id, kw, policy, 6, seed=300)
    assert ev._CORE["core"] is core  # reused
    other = evaluate(env_id, {"max_steps": 30}, policy, 3, seed=7)  # another task: a new core
    assert ev._CORE["core"] is not core and len(other[0]) == 3
    np.testing.assert_equal(again[0], first[0])  # the rows exactly (NaN where a metric has none)
    np.testing.assert_equal(again[1], first[1])
    for k, (a, b) in enumerate(zip(first[2], again[2], strict=True)):
        assert_same_episode(a, b, f"episode {k}")
        np.testing.assert_array_equal(a.term_values, b.term_values)
    ev._drop_eval_core()


def test_a_sampled_action_is_drawn_by_its_seed_and_leaves_the_global_generator_alone():
    env = gym.make("boxpush2d/Push-v0", **yaml.safe_load(EASY.read_text())["env"]["kwargs"])
    obs, _ = env.reset(seed=0)
    model = PPO("MlpPolicy", env, seed=0, device="cpu", n_steps=16, batch_size=16, policy_kwargs={"net_arch": [8]})
    policy = model_policy(model)
    torch.manual_seed(123)
    before = torch.random.get_rng_state()
    draws = [int(policy.sample(obs, s)) for s in range(40)]
    assert torch.equal(torch.random.get_rng_state(), before)
    assert draws == [int(policy.sample(obs, s)) for s in range(40)]  # the same seeds, the same draws
    probs = model.policy.get_distribution(model.policy.obs_to_tensor(obs)[0]).distribution.probs[0]
    assert len(set(draws)) == int((probs > 0.05).sum()) > 1  # an untrained policy: every action is drawn
    assert int(policy(obs)) == int(probs.argmax())  # the mode is still the default

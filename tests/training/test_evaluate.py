"""Batched evaluation (many episodes at once on the core) against the one-by-one evaluation in a
single env: the same rows, aggregate metrics and recorded episodes for the same seeds, equal up to
rounding (the core's worlds sit at offsets of hundreds of metres in one Space: floats differ from
the single env's in the last digits, 1e-12 relative)."""

import numpy as np
import pytest
import torch
from stable_baselines3 import PPO

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.envs.vector import make_batched_vec_env
from boxpush2d.training.evaluate import evaluate, model_policy

torch.set_num_threads(1)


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

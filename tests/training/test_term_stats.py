"""The trainer's per-term TensorBoard means (`TermStats`) read the batched core's arrays, not its dicts.

On the same seeds and actions, TermStats fed by the batched SB3 adapter logs the means and the
success rate that it logs when fed by DummyVecEnv's Monitor-wrapped single envs; a term that a
wrapper writes into the dicts (as CuriosityVecEnv writes `reward/curiosity`) is counted on both;
and without such a wrapper no env's task info is built on a step where it did not finish.
"""

import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.envs.vector import make_batched_vec_env
from boxpush2d.training.train import TermStats

ENV_ID = "boxpush2d/Push-v0"
N = 3
KW = {"max_steps": 30, "sensors": {"agent": {"n_rays": 4}, "box": {"n_rays": 4}}}


class Model:
    """What TermStats reaches through its model: the logger (keeping what it records) and the env."""

    def __init__(self, venv):
        self.values: dict[str, float] = {}
        self.logger, self.venv = self, venv

    def record(self, key, value):
        self.values[key] = value

    def get_env(self):
        return self.venv


def rollouts(venv, actions, wrapper_term: bool) -> tuple[list[dict[str, float]], int]:
    """TermStats's records after each block of 40 steps (one 'rollout' each), and the episodes ended."""
    stats, model = TermStats(), Model(venv)
    stats.model = model
    venv.reset()
    out, ended = [], 0
    for t, a in enumerate(actions):
        _, _, dones, infos = venv.step(a)
        if wrapper_term:  # as CuriosityVecEnv does, env by env
            for i, info in enumerate(infos):
                info["reward/extra"] = 0.25 * i + 0.001 * t
        stats.locals = {"infos": infos, "dones": dones}
        stats._on_step()
        ended += int(dones.sum())
        if (t + 1) % 40 == 0:
            model.values = {}
            stats._on_rollout_end()
            out.append(dict(model.values))
    return out, ended


@pytest.mark.parametrize("wrapper_term", [False, True])
def test_term_means_from_the_arrays_equal_those_from_the_dicts(wrapper_term, monkeypatch):
    ref = make_vec_env(ENV_ID, n_envs=N, seed=4, env_kwargs=KW, vec_env_cls=DummyVecEnv)
    bat = make_batched_vec_env(ENV_ID, N, seed=4, env_kwargs=KW)
    built: list[int] = []
    info_of = bat.core.info_of
    monkeypatch.setattr(bat.core, "info_of", lambda cap, i: built.append(i) or info_of(cap, i))
    ref.action_space.seed(0)
    actions = [np.array([ref.action_space.sample() for _ in range(N)]) for _ in range(120)]
    (a, ended_a), (b, ended_b) = rollouts(ref, actions, wrapper_term), rollouts(bat, actions, wrapper_term)
    assert len(a) == len(b) == 3 and ended_a == ended_b >= 3 * N
    for k, (ra, rb) in enumerate(zip(a, b, strict=True)):
        assert set(ra) == set(rb), k
        assert {"reward/forward", "rollout/success_rate"} <= set(ra) and ("reward/extra" in ra) == wrapper_term
        for key, value in ra.items():
            assert rb[key] == pytest.approx(value, rel=1e-9, abs=1e-12), (k, key)
    # only the envs that finished had their task info built (their terminal infos, by the adapter itself)
    assert len(built) == ended_b


def test_a_term_written_into_the_dicts_in_any_way_is_noticed():
    """`own_terms` turns on however a wrapper writes a `reward/<name>` (item, update, setdefault, |=),
    and not for other keys; a written dict still fills the task's own keys when asked."""
    venv = make_batched_vec_env(ENV_ID, 2, seed=0, env_kwargs=KW)
    venv.reset()

    def step():
        return venv.step(np.zeros(2, dtype=np.int64))[3]

    infos = step()
    infos[0]["note"] = 1
    infos[1].update(other=2)
    assert not infos.own_terms
    for write in (
        lambda info: info.__setitem__("reward/x", 1.0),
        lambda info: info.update({"reward/x": 1.0}),
        lambda info: info.setdefault("reward/x", 1.0),
        lambda info: info.__ior__({"reward/x": 1.0}),
    ):
        infos = step()
        write(infos[1])
        assert infos.own_terms
        assert dict(infos[1].own_items())["reward/x"] == 1.0
        assert infos[1]["goal_distance"] > 0 and "reward/forward" in infos[1]
        assert "reward/forward" not in dict(infos[1].own_items())

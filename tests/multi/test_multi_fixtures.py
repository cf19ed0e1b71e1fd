"""The multi-agent push on the batched core against rollouts recorded from the per-env implementation
before it (tests/multi/fixtures/multi_rollouts.npz, written by make_multi_rollouts.py from
tests/multi/oracle.py): three cases (the default task; three agents with seven agent terms and six
group terms; an agent that delivers a box and leaves), three seeds, 300 decisions with resets.

Through the PettingZoo env (the core with one world) and through the SB3 VecEnv (the core with one
world per seed side by side in one Space, at their offsets): every live agent's observation, reward,
reward terms, termination, truncation and key infos agree to 1e-6. Contacts that began within one
decision are compared as sorted lists (their order within a physics step is the order the Space
lists its contacts, which the per-env ledger did not keep either).
"""

from pathlib import Path

import numpy as np
import pytest

import boxpush2d.multi as multi
from boxpush2d.multi.vec import MultiAgentVecEnv
from tests.multi.fixtures.make_multi_rollouts import SCALARS, SEEDS, STEPS, cases, key, record

FIXTURE = Path(__file__).parent / "fixtures" / "multi_rollouts.npz"
TOL = 1e-6
CASES = cases()


@pytest.fixture(scope="module")
def fixture():
    return np.load(FIXTURE)


def expected(data, label: str, seed: int) -> dict[str, np.ndarray]:
    head = key(label, seed, "")
    return {k[len(head) :]: data[k] for k in data.files if k.startswith(head)}


def assert_same(got: np.ndarray, want: np.ndarray, what: str) -> None:
    if want.dtype.kind in "fc":
        assert np.array_equal(np.isnan(got), np.isnan(want)), what
        np.testing.assert_allclose(np.nan_to_num(got), np.nan_to_num(want), atol=TOL, rtol=0, err_msg=what)
    else:
        np.testing.assert_array_equal(got, want, err_msg=what)


@pytest.mark.parametrize("label", list(CASES))
def test_the_parallel_env_reproduces_the_per_env_rollouts(fixture, label):
    for seed in SEEDS:
        want = expected(fixture, label, seed)
        got = record(lambda **kw: multi.parallel_env(**kw), label, CASES[label], seed)
        assert set(got) == set(want)
        for field in want:
            assert_same(got[field], want[field], f"{label} seed {seed}: {field}")


@pytest.mark.parametrize("label", list(CASES))
def test_the_vec_env_steps_every_seed_side_by_side_as_the_per_env_rollouts(fixture, label):
    """One world per seed in one core: slot e·K + j is agent j of seed e's rollout."""
    want = [expected(fixture, label, seed) for seed in SEEDS]
    kwargs = dict(CASES[label])
    venv = MultiAgentVecEnv("boxpush2d/PushCollab-v0", len(SEEDS), seed=SEEDS[0], env_kwargs=kwargs)
    k = venv.k
    obs = venv.reset()
    for e in range(len(SEEDS)):
        assert_same(obs[e * k : (e + 1) * k], want[e]["reset_obs0"], f"{label} seed {SEEDS[e]}: first reset")
    resets = [0] * len(SEEDS)
    for t in range(STEPS):
        actions = np.concatenate([w["actions"][t] for w in want])
        obs, rewards, dones, infos = venv.step(actions)
        for e, w in enumerate(want):
            where = f"{label} seed {SEEDS[e]} step {t}"
            reset_now = resets[e] < len(w["reset_steps"]) and w["reset_steps"][resets[e]] == t
            for j in range(k):
                s = e * k + j
                if not w["live"][t, j]:  # a retired agent's padded slot (its world's new episode after a reset)
                    assert rewards[s] == 0.0 and (reset_now or not obs[s].any()), where
                    continue
                info = infos[s]
                step_obs = info["terminal_observation"] if dones[s] else obs[s]
                assert_same(step_obs, w["obs"][t, j], f"{where}: obs of agent {j}")
                assert rewards[s] == pytest.approx(w["reward"][t, j], abs=TOL), where
                assert dones[s] == (w["terminated"][t, j] or w["truncated"][t, j]), where
                for name in [f for f in w if f.startswith("reward/")] + list(SCALARS):
                    assert info[name] == pytest.approx(w[name][t, j], abs=TOL), f"{where}: {name}"
                assert ",".join(sorted(info["contacts_began"])) == w["contacts_began"][t, j], where
                assert ",".join(info["touching"]) == w["touching"][t, j], where
            if reset_now:
                assert_same(obs[e * k : (e + 1) * k], w["reset_obs"][resets[e]], f"{where}: reset")
                resets[e] += 1
    assert resets == [len(w["reset_steps"]) for w in want]
    venv.close()

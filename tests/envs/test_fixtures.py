"""Every registered id under every action mode against rollouts recorded before the batched core.

tests/envs/fixtures/rollouts.npz was written by tests/envs/fixtures/make_rollouts.py from the
single envs of that time. Each case is replayed here through the vector entry point (one env per
seed, same-step autoreset so that the reset observation comes back at the step that ends an
episode) and through `gymnasium.make` (the core with N = 1; one seed of some cases, every case
and seed with BOXPUSH2D_FULL=1); two cases also run as 64
worlds in one core. Observations, rewards, every reward term, terminations, truncations and the
key infos (contacts that began, in order; contact kinds touching; energy; goal measures; zone;
box outside) must agree to 1e-6.
"""

import os
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from boxpush2d.envs.single import SingleEnv
from tests.envs.fixtures.make_rollouts import SCALARS, SEEDS, STEPS, STRINGS, as_text, cases, key, record

FIXTURE = Path(__file__).parent / "fixtures" / "rollouts.npz"
TOL = 1e-6
CASES = cases()


@pytest.fixture(scope="module")
def fixture():
    return np.load(FIXTURE)


def expected(data, env_id: str, label: str, seed: int) -> dict[str, np.ndarray]:
    head = key(env_id, label, seed, "")
    return {k[len(head) :]: data[k] for k in data.files if k.startswith(head)}


def vector_rollouts(env_id: str, kwargs: dict, actions: np.ndarray, seeds=SEEDS) -> list[dict[str, np.ndarray]]:
    """What `record` gives, for every seed at once (one env per seed) through the vector entry point."""
    n = len(seeds)
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", autoreset_mode="SameStep",
                        **kwargs)  # fmt: skip
    obs0, info0 = venv.reset(seed=list(seeds))
    out = [{"reset_obs0": obs0[i], **{f"info0/{k}": np.asarray(info0[k][i]) for k in SCALARS}} for i in range(n)]
    cols = [{} for _ in range(n)]
    resets: list[list] = [[] for _ in range(n)]
    for t in range(STEPS):
        obs, reward, terminated, truncated, info = venv.step(actions[:, t])
        done = terminated | truncated
        for i in range(n):
            step_info, step_obs = info, obs[i]
            if done[i]:
                step_info, step_obs = info["final_info"], info["final_obs"][i]
                resets[i].append((t, obs[i]))
            c = cols[i]
            c.setdefault("obs", []).append(step_obs)
            for name, value in (("reward", reward), ("terminated", terminated), ("truncated", truncated)):
                c.setdefault(name, []).append(value[i])
            for k in step_info:
                if k.startswith("reward/") and step_info[f"_{k}"][i]:
                    c.setdefault(k, []).append(step_info[k][i])
            for k in SCALARS:
                c.setdefault(k, []).append(step_info[k][i])
            for k in STRINGS:
                present = k in step_info and step_info[f"_{k}"][i]
                c.setdefault(k, []).append(as_text(step_info[k][i] if present else None))
    venv.close()
    for i in range(n):
        out[i].update({k: np.array(v) for k, v in cols[i].items()})
        out[i]["reset_steps"] = np.array([t for t, _ in resets[i]], dtype=np.int64)
        out[i]["reset_obs"] = np.array([o for _, o in resets[i]], dtype=np.float32).reshape(len(resets[i]), -1)
    return out


def assert_matches(want: dict[str, np.ndarray], got: dict[str, np.ndarray], where: str) -> None:
    fields = set(want) - {"actions"}
    assert fields == set(got), f"{where}: fields differ: {sorted(fields ^ set(got))}"
    for k in sorted(fields):
        a, b = want[k], np.asarray(got[k])
        assert a.shape == b.shape, f"{where} {k}: shape {a.shape} vs {b.shape}"
        if a.dtype.kind == "f":
            bad = np.flatnonzero(~np.isclose(a, b, atol=TOL, rtol=0).reshape(len(a), -1).all(axis=1)) if a.ndim else []
            assert len(bad) == 0 and np.allclose(a, b, atol=TOL, rtol=0), (
                f"{where} {k}: differs first at row {bad[0] if len(bad) else '-'}"
            )
        else:
            np.testing.assert_array_equal(a, b.astype(a.dtype), err_msg=f"{where} {k}")


@pytest.mark.parametrize(("env_id", "label", "kwargs"), CASES, ids=[f"{e.split('/')[1]}-{m}" for e, m, _ in CASES])
def test_vector_env_reproduces_the_fixture(fixture, env_id, label, kwargs):
    want = [expected(fixture, env_id, label, s) for s in SEEDS]
    actions = np.stack([w["actions"] for w in want])
    for seed, w, g in zip(SEEDS, want, vector_rollouts(env_id, kwargs, actions), strict=True):
        assert_matches(w, g, f"{env_id} {label} seed {seed}")


@pytest.mark.parametrize(
    ("env_id", "label"), [("boxpush2d/Push-v0", "allterms"), ("boxpush2d/Explore-v0", "multidiscrete")]
)
def test_a_core_of_64_worlds_reproduces_the_fixture(fixture, env_id, label):
    kwargs = next(kw for e, m, kw in CASES if (e, m) == (env_id, label))
    seeds = [SEEDS[i % len(SEEDS)] for i in range(64)]  # every seed many times over, in one shared Space
    want = {s: expected(fixture, env_id, label, s) for s in SEEDS}
    actions = np.stack([want[s]["actions"] for s in seeds])
    for i, (seed, got) in enumerate(zip(seeds, vector_rollouts(env_id, kwargs, actions, seeds), strict=True)):
        assert_matches(want[seed], got, f"{env_id} {label} world {i} (seed {seed})")


# The single env is the core with N = 1 (boxpush2d.envs.single): `make test` replays one seed of every
# sixth case through `gymnasium.make`; BOXPUSH2D_FULL=1 replays every case and seed.
FULL = os.environ.get("BOXPUSH2D_FULL") == "1"
SINGLE = [(*c, s) for c in CASES for s in SEEDS] if FULL else [(*c, SEEDS[0]) for c in CASES[::6]]


@pytest.mark.parametrize(("env_id", "label", "kwargs", "seed"), SINGLE,
                         ids=[f"{e.split('/')[1]}-{m}-{s}" for e, m, _, s in SINGLE])  # fmt: skip
def test_single_env_reproduces_the_fixture(fixture, env_id, label, kwargs, seed):
    env = gym.make(env_id, **kwargs)
    assert isinstance(env.unwrapped, SingleEnv) and env.unwrapped.core.n == 1
    want = expected(fixture, env_id, label, seed)
    got = record(env_id, kwargs, seed)
    np.testing.assert_array_equal(got.pop("actions"), want["actions"])  # the same draws
    assert_matches(want, got, f"{env_id} {label} seed {seed} single env")


def test_the_fixture_covers_resets_terminations_and_every_term(fixture):
    ends = sum(int(fixture[k].sum()) for k in fixture.files if k.endswith("|terminated"))
    cuts = sum(int(fixture[k].sum()) for k in fixture.files if k.endswith("|truncated"))
    from boxpush2d.rewards import TERMS

    terms = {k.rsplit("|", 1)[1].removeprefix("reward/") for k in fixture.files if "|reward/" in k}
    assert ends >= 20 and cuts >= 100 and terms == set(TERMS)

"""The batched core sharded over worker processes (boxpush2d.envs.workers) against one in-process core.

K = 2 over N = 4 envs of Push-v0 with short episodes (autoresets), fed the same actions as K = 1:
bit-identical observations, rewards, dones, infos (the lazily fetched task keys of unfinished envs
too), reset infos and per-term arrays; the curriculum's env_method channel reaching the env asked
for; PPO learning the same parameters; refused actions and bad kwargs; no process or shared block
left after close, and workers that exit when their parent's pipe closes.
"""

import multiprocessing as mp
from multiprocessing import shared_memory

import numpy as np
import pytest
import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.logger import KVWriter, Logger
from stable_baselines3.common.monitor import Monitor

from boxpush2d.envs.vector import BatchedVecEnv, make_batched_vec_env
from boxpush2d.envs.workers import ShardedVecEnv, shard_bounds
from boxpush2d.errors import ConfigError
from boxpush2d.training.config import RunConfig
from boxpush2d.training.train import TermStats, make_env

torch.set_num_threads(1)
ENV_ID = "boxpush2d/Push-v0"
N, SEED = 4, 5
SHORT = {"max_steps": 12, "sensors": {"agent": {"n_rays": 8}, "box": {"n_rays": 4}}}


@pytest.fixture(scope="module")
def pair():
    """(K = 1, K = 2) over the same envs, seeds and kwargs."""
    one = make_batched_vec_env(ENV_ID, N, seed=SEED, env_kwargs=SHORT)
    two = make_batched_vec_env(ENV_ID, N, seed=SEED, env_kwargs=SHORT, workers=2)
    yield one, two
    one.close()
    two.close()


def same(a, b, where: str) -> None:
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            same(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b, strict=True)):
            same(x, y, f"{where}[{k}]")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype, where
        np.testing.assert_array_equal(a, b, err_msg=where)
    else:
        assert type(a) is type(b) and (a == b or (a != a and b != b)), f"{where}: {a!r} != {b!r}"


def without_wall_time(info: dict) -> dict:
    out = dict(info)  # every key: an unfinished env's task keys come from its worker here
    if "episode" in out:
        out["episode"] = {**out["episode"], "t": 0.0}  # seconds since the env was built
    return out


def test_shards_are_contiguous_and_cover_the_batch():
    assert shard_bounds(8, 2) == [(0, 4), (4, 8)]
    assert shard_bounds(5, 2) == [(0, 2), (2, 5)]
    assert shard_bounds(3, 3) == [(0, 1), (1, 2), (2, 3)]
    with pytest.raises(ValueError, match="workers must be between 1 and the number of envs \\(3\\)"):
        shard_bounds(3, 4)


def test_two_workers_step_exactly_as_one_core(pair):
    one, two = pair
    assert isinstance(one, BatchedVecEnv) and isinstance(two, ShardedVecEnv)
    assert two.observation_space == one.observation_space and two.action_space == one.action_space
    same(two.reset(), one.reset(), "reset")
    same(two.reset_infos, one.reset_infos, "reset infos")
    rng = np.random.default_rng(0)
    dones = 0
    for t in range(60):
        if t == 20:  # the curriculum's channel, to one env of the second worker
            for venv in pair:
                venv.env_method("set_parameters", {"max_steps": 5}, indices=[2])
        a = rng.integers(0, one.action_space.n, N) if one.action_space.shape == () else \
            rng.uniform(-1, 1, (N, *one.action_space.shape)).astype(one.action_space.dtype)  # fmt: skip
        (o1, r1, d1, i1), (o2, r2, d2, i2) = one.step(a), two.step(a)
        same(o2, o1, f"obs {t}")
        same(r2, r1, f"rewards {t}")
        same(d2, d1, f"dones {t}")
        same(i2.reward_terms, i1.reward_terms, f"reward terms {t}")
        assert i2.own_terms == i1.own_terms
        same([without_wall_time(x) for x in i2], [without_wall_time(x) for x in i1], f"infos {t}")
        same(two.reset_infos, one.reset_infos, f"reset infos {t}")
        dones += int(d1.sum())
    assert dones >= 15  # many autoresets
    # env 2 took the change, and only env 2; answers come in the order asked for
    params = two.env_method("parameters", indices=[3, 2, 0])
    assert params == [one.env_method("parameters", indices=[i])[0] for i in (3, 2, 0)]
    assert [p["max_steps"] for p in params] == [12, 5, 12]
    two.set_attr("marker", 7, indices=[1, 3])
    assert two.get_attr("marker", indices=[3, 1]) == [7, 7]
    assert two.env_is_wrapped(Monitor) == [True] * N


def test_a_camera_observation_passes_through_shared_memory_as_one_core_gives_it():
    kw = {"max_steps": 4, "sensors": {"camera": {"size": (16, 16), "fov": 12.0, "tags": ["box", "goal"]}}}
    one = make_batched_vec_env(ENV_ID, 2, seed=1, env_kwargs=kw)
    two = make_batched_vec_env(ENV_ID, 2, seed=1, env_kwargs=kw, workers=2)
    try:
        assert isinstance(one.observation_space, spaces.Dict) and two.observation_space == one.observation_space
        same(two.reset(), one.reset(), "reset")
        one.action_space.seed(1)
        ended = 0
        for t in range(6):  # episode ends and their autoresets
            a = np.stack([one.action_space.sample() for _ in range(2)])
            (o1, r1, d1, i1), (o2, r2, d2, i2) = one.step(a), two.step(a)
            same(o2, o1, f"obs {t}")
            same((r2, d2), (r1, d1), f"rewards, dones {t}")
            same([without_wall_time(x) for x in i2], [without_wall_time(x) for x in i1], f"infos {t}")
            ended += int(d1.sum())
        assert ended == 2  # both envs' terminal observations (dicts) were compared
    finally:
        one.close()
        two.close()


def test_a_refused_action_names_the_env_and_leaves_every_worker_as_it_was(pair):
    one, two = pair
    for venv in pair:  # the module's envs, whatever the tests before this one left them in
        venv.reset()
    bad = np.zeros((N, *one.action_space.shape), dtype=one.action_space.dtype)
    bad[3] = one.action_space.n if one.action_space.shape == () else 9.0
    for venv in pair:
        with pytest.raises(ValueError, match="action of env 3 .* is outside the action space"):
            venv.step(bad)
    with pytest.raises(ValueError, match="expected 4 actions"):
        two.step(bad[:3])
    good = np.zeros_like(bad)
    (o1, r1, _, _), (o2, r2, _, _) = one.step(good), two.step(good)
    same(o2, o1, "obs after a refused step")
    same(r2, r1, "rewards after a refused step")


def test_an_unfinished_env_info_is_read_before_the_next_step(pair):
    _, two = pair
    two.reset()
    infos = two.step(np.zeros((N, *two.action_space.shape), dtype=two.action_space.dtype))[3]
    two.step(np.zeros((N, *two.action_space.shape), dtype=two.action_space.dtype))
    with pytest.raises(RuntimeError, match="no longer held by its worker"):
        infos[1]["goal_distance"]


class Records(KVWriter):
    """What SB3's logger writes at each dump (the rollout's TermStats means, losses, ...)."""

    def __init__(self):
        self.rows = []

    def write(self, key_values, key_excluded, step=0):
        self.rows.append({k: v for k, v in key_values.items() if not k.startswith("time/")})  # wall clock


def test_ppo_learns_the_same_with_two_workers():
    runs = {}
    for k in (1, 2):
        cfg = RunConfig(env={"id": ENV_ID, "kwargs": SHORT}, n_envs=N, vec_env="batched", workers=k, seed=0)
        venv = make_env(cfg)  # as the trainer builds it
        assert isinstance(venv, ShardedVecEnv if k > 1 else BatchedVecEnv)
        model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=2, seed=0, verbose=0, device="cpu")
        records = Records()
        model.set_logger(Logger(None, [records]))
        model.learn(256, callback=TermStats())
        runs[k] = ([p.detach().clone() for p in model.policy.parameters()], records.rows)
        venv.close()
    (p1, rows1), (p2, rows2) = runs[1], runs[2]
    assert all(torch.equal(a, b) for a, b in zip(p1, p2, strict=True))
    assert rows1 == rows2 and len(rows1) == 2
    assert "reward/forward" in rows1[-1] and "rollout/ep_rew_mean" in rows1[-1]  # per-term means, episodes


def test_close_leaves_no_process_and_no_shared_memory():
    venv = ShardedVecEnv(ENV_ID, 2, 2, seed=0, env_kwargs=SHORT)
    procs, names = list(venv._procs), [shm.name for shm in venv._blocks]
    assert all(p.is_alive() for p in procs)
    venv.close()
    venv.close()  # twice: nothing more
    with pytest.raises(RuntimeError, match="this ShardedVecEnv is closed"):
        venv.get_attr("np_random")
    assert len(procs) == 1  # and this process steps the first slice
    assert not any(p.is_alive() for p in procs) and [p.exitcode for p in procs] == [0]
    assert not set(procs) & set(mp.active_children())
    for name in names:
        with pytest.raises(FileNotFoundError):
            shared_memory.SharedMemory(name=name)


def test_workers_exit_when_their_parent_is_gone():
    venv = ShardedVecEnv(ENV_ID, 2, 2, seed=0, env_kwargs=SHORT)
    procs = list(venv._procs)
    for pipe in venv._pipes:  # what a parent's death does to the pipes: closed without a word
        pipe.close()
    for p in procs:
        p.join(20)
    assert [p.exitcode for p in procs] == [0]
    venv._pipes.clear()
    venv.close()


def test_a_bad_env_kwarg_is_the_config_error_of_one_core():
    with pytest.raises(ConfigError) as one:
        make_batched_vec_env(ENV_ID, 2, env_kwargs={"max_stepz": 3})
    with pytest.raises(ConfigError) as two:
        make_batched_vec_env(ENV_ID, 2, env_kwargs={"max_stepz": 3}, workers=2)
    assert str(two.value) == str(one.value) and "max_stepz" in str(one.value)

"""The batched vector env and its SB3 adapter against N per-env references (tests.envs.oracle), step for step.

Long random rollouts with short episodes (many resets): observations within 1e-5, the same
rewards, every `reward/<term>` and every other info, terminations and truncations, for every
registered task; gymnasium's next-step and same-step autoreset; SB3's conventions against
DummyVecEnv of Monitor-wrapped single envs; the curriculum's parameter channel; PPO on the adapter.
"""

import json

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv

import boxpush2d
from boxpush2d.envs.vector import VECTOR_ENTRY_POINTS, BatchedVecEnv, BatchedVectorEnv, make_batched_vec_env
from tests.envs.oracle import oracle

torch.set_num_threads(1)
N = 3
SHORT = {"max_steps": 50}
STEPS = {  # per id: dozens of resets over the N envs, within the file's time budget
    "boxpush2d/Push-v0": 2000,
    "boxpush2d/PushDense-v0": 1000,
    "boxpush2d/Navigate-v0": 1000,
    "boxpush2d/Explore-v0": 700,
    "boxpush2d/ExploreCamera-v0": 700,
    "boxpush2d/FrictionBands-v0": 800,
    "boxpush2d/VariableMass-v0": 1000,
}


def actions(space: gym.Space, steps: int, seed: int = 0) -> list[np.ndarray]:
    space.seed(seed)  # drawn once, before stepping: both sides get the same ones
    return [np.stack([space.sample() for _ in range(N)]) for _ in range(steps)]


def pair(
    env_id: str, mode: AutoresetMode = AutoresetMode.NEXT_STEP, **kwargs
) -> tuple[SyncVectorEnv, BatchedVectorEnv]:
    """The reference (N single envs in a SyncVectorEnv) and the batched env, built alike."""
    ref = SyncVectorEnv([lambda: oracle(env_id, **kwargs) for _ in range(N)], autoreset_mode=mode)
    return ref, BatchedVectorEnv(env_id, N, autoreset_mode=mode, **kwargs)


def assert_same(a, b, where: str) -> None:
    """Equal infos (or values): floats within 1e-5 (observations) or 1e-9, the rest exactly."""
    if isinstance(a, tuple | list) and not isinstance(b, str):
        assert type(a) is type(b) and len(a) == len(b), f"{where}: {a!r} vs {b!r}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, dict):
        assert set(a) == set(b), f"{where}: keys differ: {set(a) ^ set(b)}"
        for k in a:
            assert_same(a[k], b[k], f"{where}[{k}]")
    elif isinstance(a, np.ndarray) and a.dtype == object:
        assert a.shape == b.shape, where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray) and np.issubdtype(a.dtype, np.floating):
        assert a.dtype == b.dtype and a.shape == b.shape, f"{where}: {a.dtype}{a.shape} vs {b.dtype}{b.shape}"
        np.testing.assert_allclose(a, b, atol=1e-5 if a.dtype == np.float32 else 1e-9, rtol=0, err_msg=where)
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype, f"{where}: {a.dtype} vs {b.dtype}"
        np.testing.assert_array_equal(a, b, err_msg=where)
    elif isinstance(a, float):
        assert a == pytest.approx(b, abs=1e-9), where
    else:
        assert a == b, f"{where}: {a!r} vs {b!r}"


@pytest.fixture
def with_vector_entry_points():
    """Register the vector entry points if the registry does not name them yet (then put it back)."""
    changed = []
    for env_id, entry in VECTOR_ENTRY_POINTS.items():
        spec = gym.spec(env_id)
        if spec.vector_entry_point is None:
            spec.vector_entry_point = entry
            changed.append(spec)
    yield
    for spec in changed:
        spec.vector_entry_point = None


def test_every_task_has_a_vector_entry_point():
    assert set(VECTOR_ENTRY_POINTS) == set(boxpush2d.ENV_IDS) == set(STEPS)


@pytest.mark.parametrize("env_id", sorted(STEPS))
def test_batched_matches_single_envs_over_long_rollouts(env_id, with_vector_entry_points):
    ref = SyncVectorEnv([lambda: oracle(env_id, **SHORT) for _ in range(N)])
    bat = gym.make_vec(env_id, num_envs=N, vectorization_mode="vector_entry_point", **SHORT)
    assert isinstance(bat, BatchedVectorEnv)
    assert bat.single_observation_space == ref.single_observation_space
    assert bat.action_space == ref.action_space and bat.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs_r, info_r = ref.reset(seed=11)
    obs_b, info_b = bat.reset(seed=11)
    assert_same(obs_b, obs_r, "reset obs")
    assert_same(info_b, info_r, "reset info")
    ends = rewarded = 0
    for t, a in enumerate(actions(ref.single_action_space, STEPS[env_id])):
        r = ref.step(a)
        b = bat.step(a)
        assert_same(b[0], r[0], f"step {t} obs")
        assert_same(b[1], r[1], f"step {t} reward")
        assert_same(b[2], r[2], f"step {t} terminated")
        assert_same(b[3], r[3], f"step {t} truncated")
        assert_same(b[4], r[4], f"step {t} info")
        rewarded += any(k.startswith("reward/") for k in b[4])
        ends += int(np.sum(r[2] | r[3]))
    assert ends >= 30 and rewarded > STEPS[env_id] // 2  # many resets happened, next-step style
    bat.close()


def test_same_step_autoreset_gives_final_obs_and_final_info():
    env_id = "boxpush2d/Push-v0"
    ref, bat = pair(env_id, AutoresetMode.SAME_STEP, **SHORT)
    assert_same(bat.reset(seed=5), ref.reset(seed=5), "reset")
    finals = 0
    for t, a in enumerate(actions(ref.single_action_space, 400)):
        r, b = ref.step(a), bat.step(a)
        assert_same(b, r, f"step {t}")
        finals += int(b[4].get("_final_obs", np.zeros(N, bool)).sum())
    assert finals >= 10


def test_env_i_behaves_as_a_single_env_reset_with_seed_plus_i():
    env_id = "boxpush2d/Navigate-v0"
    bat = BatchedVectorEnv(env_id, N, **SHORT)
    singles = [oracle(env_id, **SHORT) for _ in range(N)]
    obs, _ = bat.reset(seed=100)
    for i, env in enumerate(singles):
        assert_same(obs[i], env.reset(seed=100 + i)[0], f"env {i} reset")
    pending = [False] * N  # next-step autoreset, by hand
    for t, a in enumerate(actions(bat.single_action_space, 300)):
        obs, rew, term, trunc, _ = bat.step(a)
        for i, env in enumerate(singles):
            if pending[i]:
                o, r, te, tr = (*env.reset()[:1], 0.0, False, False)
            else:
                o, r, te, tr, _ = env.step(a[i])
            assert_same(obs[i], o, f"step {t} env {i}")
            assert rew[i] == pytest.approx(r, abs=1e-9) and (term[i], trunc[i]) == (te, tr)
            pending[i] = te or tr


def test_partial_reset_with_a_mask_and_disabled_autoreset():
    env_id = "boxpush2d/Push-v0"
    ref, bat = pair(env_id, AutoresetMode.DISABLED, **SHORT)
    assert_same(bat.reset(seed=2), ref.reset(seed=2), "reset")
    for t, a in enumerate(actions(ref.single_action_space, 300)):
        r, b = ref.step(a), bat.step(a)
        assert_same(b, r, f"step {t}")
        done = r[2] | r[3]
        if done.any():
            assert_same(bat.reset(options={"reset_mask": done}), ref.reset(options={"reset_mask": done}), "mask")


def test_stacked_thick_rays_and_every_part_match():
    # Ray history (stack 3), thick casts, a box sensor seeing the agent, and every observation part.
    kwargs = {
        **SHORT,
        "sensors": {
            "agent": {"n_rays": 10, "cast_radius": 0.25, "stack": 3, "detectable_tags": ["obstacle", "wall", "box", "goal"]},
            "box": {"n_rays": 6, "ray_length": 8.0, "stack": 2, "detectable_tags": ["agent", "wall"]},
        },
        "observation": [
            "goal_in_box", "orientation", "box_in_agent", "boxes_in_agent", "goal_in_agent", "agent_velocity",
            "box_position", "box_size", "agent_rays", "box_rays",
        ],
        "randomize": {"agent_angle": True},
        "action_mode": "continuous",
    }  # fmt: skip
    ref, bat = pair("boxpush2d/Push-v0", **kwargs)
    assert_same(bat.reset(seed=9), ref.reset(seed=9), "reset")
    for t, a in enumerate(actions(ref.single_action_space, 400)):
        assert_same(bat.step(a), ref.step(a), f"step {t}")


def test_call_get_attr_set_attr_and_render():
    bat = BatchedVectorEnv("boxpush2d/Push-v0", 2, render_mode="rgb_array", render_size=(64, 64))
    bat.reset(seed=0)
    bat.step(np.zeros(2, dtype=np.int64))
    assert bat.get_attr("agent_name") == ("agent", "agent")
    bat.set_attr("marker", [1, 2])
    assert bat.get_attr("marker") == (1, 2)
    assert [p["max_steps"] for p in bat.call("parameters")] == [600, 600]
    frames = bat.render()
    assert len(frames) == 2 and frames[0].shape == (64, 64, 3)


# --------------------------------------------------------------------------------------------
# stable-baselines3
# --------------------------------------------------------------------------------------------
def dummy(env_id: str, n: int, seed: int, **kwargs) -> DummyVecEnv:
    return make_vec_env(env_id, n_envs=n, seed=seed, env_kwargs=kwargs, vec_env_cls=DummyVecEnv)


def sb3_step_same(b, r, t):
    assert_same(b[0], r[0], f"step {t} obs")
    assert_same(b[1], r[1], f"step {t} rewards")
    assert_same(b[2], r[2], f"step {t} dones")
    for i, (ib, ir) in enumerate(zip(b[3], r[3], strict=True)):
        ib, ir = dict(ib), dict(ir)
        eb, er = ib.pop("episode", None), ir.pop("episode", None)
        assert (eb is None) == (er is None), f"step {t} env {i}: episode info"
        if eb is not None:  # Monitor's wall-clock "t" differs
            assert (eb["r"], eb["l"]) == (er["r"], er["l"]), f"step {t} env {i}"
        assert_same(ib, ir, f"step {t} env {i} info")


@pytest.mark.parametrize(("env_id", "steps"), [("boxpush2d/Push-v0", 1200), ("boxpush2d/Explore-v0", 500)])
def test_sb3_adapter_matches_dummy_vec_env(env_id, steps):
    ref = dummy(env_id, N, 21, **SHORT)
    bat = make_batched_vec_env(env_id, N, seed=21, env_kwargs=SHORT)
    assert isinstance(bat, BatchedVecEnv)
    assert bat.observation_space == ref.observation_space and bat.action_space == ref.action_space
    assert_same(bat.reset(), ref.reset(), "reset")
    dones = 0
    for t, a in enumerate(actions(ref.action_space, steps)):
        r, b = ref.step(a), bat.step(a)
        sb3_step_same(b, r, t)
        dones += int(r[2].sum())
    assert dones >= 20
    assert bat.env_is_wrapped(Monitor) == [True] * N


def test_sb3_adapter_forwards_the_curriculum_channel_and_seeds():
    env_id = "boxpush2d/Push-v0"
    ref = dummy(env_id, N, 3, **SHORT)
    bat = make_batched_vec_env(env_id, N, seed=3, env_kwargs=SHORT)
    for venv in (ref, bat):
        venv.reset()
        venv.env_method("set_parameters", {"max_steps": 20, "rewards.collision": -2.0}, indices=[1])
        venv.env_method("set_parameters", {"scene_params.box_level": 3}, indices=2)
    assert bat.env_method("parameters") == ref.env_method("parameters")
    assert bat.get_attr("agent_name", indices=[0]) == ["agent"]
    bat.set_attr("marker", 5, indices=[2])
    assert bat.get_attr("marker", indices=2) == [5]
    for venv in (ref, bat):
        venv.seed(77)
    assert_same(bat.reset(), ref.reset(), "reseeded reset")
    for t, a in enumerate(actions(ref.action_space, 300, seed=1)):
        sb3_step_same(bat.step(a), ref.step(a), t)
    assert bat.env_method("parameters", indices=[1])[0]["max_steps"] == 20


def test_ppo_learns_on_the_adapter():
    venv = make_batched_vec_env(
        "boxpush2d/Push-v0", 4, seed=0, env_kwargs={**SHORT, "sensors": {"agent": {"n_rays": 8}, "box": {"n_rays": 4}}}
    )
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=2, seed=0, verbose=0, device="cpu")
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(512)
    assert model.num_timesteps >= 512
    assert any(not torch.equal(a, b) for a, b in zip(before, model.policy.parameters(), strict=True))
    assert len(model.ep_info_buffer) > 0  # Monitor-style episode infos reach SB3's logger
    obs = venv.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert venv.action_space.contains(action[0])


def test_the_reset_share_weighs_one_reset_against_an_episode_at_the_cores_rate(monkeypatch):
    import boxpush2d.bench as bench

    clock = [0.0]
    monkeypatch.setattr(bench.time, "perf_counter", lambda: clock[0])

    class Core:  # resets take 0.01 s per world on the fake clock; episodes are 100 and 300 steps
        n, max_steps = 2, np.array([100, 300])

        def reset(self, idx):
            clock[0] += 0.01 * len(idx)

    # 200 steps on average at 1000 env steps/s: 0.2 s of stepping per episode, then 0.01 s of reset
    assert bench.reset_share(Core(), 1000.0) == pytest.approx(0.01 / 0.21)


def test_bench_runs_end_to_end_on_a_tiny_config():
    from boxpush2d.bench import BenchConfig, run_bench

    cfg = BenchConfig(num_envs=(2,), rays=(4,), env_steps=12, min_steps=6, rounds=1, ppo_envs=(2,),
                      ppo_timesteps=64, ppo_rounds=1, ppo_net=(16,), ppo={"n_steps": 32, "batch_size": 64,
                      "n_epochs": 1}, eval_episodes=1, memory_envs=2, memory_subprocess=False)  # fmt: skip
    result = run_bench(cfg)
    (row,) = result["rows"]
    for key in ("physics_separate_steps_per_s", "physics_shared_steps_per_s", "core_steps_per_s",
                "single_envs_steps_per_s", "single_env_steps_per_s", "heap_kib_per_env_core"):  # fmt: skip
        assert row[key] > 0, key
    assert 0.0 < row["reset_share"] < 1.0  # every world's reset is timed, whatever the block's length
    assert row["core_vs_single_envs"] == pytest.approx(row["core_steps_per_s"] / row["single_envs_steps_per_s"])
    (ppo,) = result["ppo"]
    assert ppo["ppo_vs_ceiling"] == pytest.approx(ppo["ppo_core_steps_per_s"] / ppo["ppo_ceiling_steps_per_s"])
    assert result["eval_episodes_per_s"]["4+4"] > 0
    met = [a["met"] for a in result["aims"].values() if a["met"] is not None]
    assert len(met) == 4 and all(isinstance(m, bool) for m in met)  # the 4th from the committed runs below


def test_the_evaluation_aim_comes_from_the_runs_that_reached_their_target(tmp_path):
    from boxpush2d.bench import eval_vs_train

    runs = {"ppo_time_to_90_a.json": {"reached": True, "train_seconds_to_target": 100.0, "eval_seconds": 15.0},
            "ppo_time_to_90_b.json": {"reached": True, "train_seconds_to_target": 40.0, "eval_seconds": 10.0},
            "ppo_time_to_90_c.json": {"reached": False, "train_seconds_to_target": None, "eval_seconds": 158.0}}  # fmt: skip
    for name, r in runs.items():
        (tmp_path / name).write_text(json.dumps(r))
    aim = eval_vs_train(tmp_path)
    assert aim["value"] == pytest.approx(0.25) and aim["met"] is False  # the worst of 0.15 and 0.25
    assert "ppo_time_to_90_c.json" in aim["note"].split("not reached")[1]
    (tmp_path / "ppo_time_to_90_b.json").unlink()
    assert eval_vs_train(tmp_path)["met"] is True
    assert eval_vs_train(tmp_path / "none")["value"] is None


def test_sb3_infos_answer_keys_outside_the_task_info_without_building_it(monkeypatch):
    """SB3 asks every info for "episode" every step: that must not build the task's info (its cost
    grows with terms x envs); asking for a task key builds it, and every key it holds is one that
    vector.TASK_INFO_KEYS (or `reward/`) names."""
    from boxpush2d.envs import vector

    bat = make_batched_vec_env("boxpush2d/Push-v0", N, seed=5, env_kwargs=SHORT)
    built = []
    info_of = bat.core.info_of
    monkeypatch.setattr(bat.core, "info_of", lambda cap, i: built.append(i) or info_of(cap, i))
    bat.reset()
    _, _, dones, infos = bat.step(np.zeros(N, dtype=np.int64))
    assert not dones.any()
    for info in infos:
        assert info.get("episode") is None and "terminal_observation" not in info
        assert info["is_success"] is False and info["TimeLimit.truncated"] is False
    assert built == []
    assert infos[1]["goal_distance"] > 0 and built == [1]
    extra = [k for k in infos[1] if not k.startswith("reward/") and k not in ("is_success", "TimeLimit.truncated")]
    assert extra and set(extra) <= vector.TASK_INFO_KEYS


@pytest.mark.parametrize(
    "argv, want",
    [
        (["/x/boxpush2d/__main__.py", "bench", "--json", "b.json"], "boxpush2d bench --json b.json"),
        (["/usr/bin/boxpush2d", "bench"], "boxpush2d bench"),
    ],
)
def test_the_bench_records_the_command_a_user_would_type(monkeypatch, argv, want):
    import boxpush2d.bench as bench

    monkeypatch.setattr(bench.sys, "argv", argv)
    assert bench._command() == want

"""Every registered boxpush2d id: env_checker without warnings, determinism, pickling, rendering."""

import gc
import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import boxpush2d
from boxpush2d.envs.actions import ACTION_MODES
from boxpush2d.errors import ConfigError

ALL_IDS = sorted(i for i in gym.registry if i.startswith("boxpush2d/"))


def test_the_registry_holds_every_task():
    assert set(ALL_IDS) == set(boxpush2d.ENV_IDS) and len(ALL_IDS) >= 6


def check_without_warnings(env):
    """check_env on `env` raises no warning. Garbage left by earlier tests is collected first, so a
    ResourceWarning from another test's unclosed file is not blamed on this env."""
    gc.collect()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=False)
    messages = [str(w.message) for w in caught]
    assert messages == [], messages


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_env_checker_passes_without_warnings(env_id):
    check_without_warnings(gym.make(env_id, render_mode="rgb_array"))


@pytest.mark.parametrize("mode", sorted(ACTION_MODES))
def test_every_action_mode_on_push(mode):
    check_without_warnings(gym.make("boxpush2d/Push-v0", action_mode=mode))


def flat(obs) -> np.ndarray:
    """An observation as one float vector (a camera env's Dict: each part in key order)."""
    if isinstance(obs, dict):
        return np.concatenate([np.ravel(obs[k]).astype(float) for k in sorted(obs)])
    return np.ravel(obs)


def rollout(env, seed, steps=300):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    trace = [flat(obs)]
    for _ in range(steps):
        obs, r, te, tr, info = env.step(env.action_space.sample())
        trace += [flat(obs), np.array([r, te, tr])]
        if te or tr:
            obs, _ = env.reset()
            trace.append(flat(obs))
    return np.concatenate([np.ravel(t) for t in trace])


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_same_seed_same_300_step_rollout(env_id):
    a = rollout(gym.make(env_id), seed=7)
    b = rollout(gym.make(env_id), seed=7)
    np.testing.assert_array_equal(a, b)
    c = rollout(gym.make(env_id), seed=8)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_pickled_env_round_trips(env_id):
    env = gym.make(env_id).unwrapped
    env.reset(seed=3)
    for _ in range(20):
        env.step(env.action_space.sample())
    twin = pickle.loads(pickle.dumps(env))
    # pymunk does not pickle its contact cache (solver warm start), so a pickled env is compared
    # from a reset: same seed, same rollout as the original, with the same cross-episode state.
    for got, want in ((twin.core.energy_norm.step_energy, env.core.energy_norm.step_energy),
                      (twin.core.energy_norm.episode_energy, env.core.energy_norm.episode_energy)):  # fmt: skip
        np.testing.assert_array_equal([got.lo, got.hi], [want.lo, want.hi])
    np.testing.assert_array_equal(rollout(env, seed=11, steps=100), rollout(twin, seed=11, steps=100))


def test_a_curriculum_change_survives_pickling_pending_or_in_effect():
    env = gym.make("boxpush2d/Push-v0").unwrapped
    default = env.config.max_steps
    env.set_parameters({"max_steps": 7})  # pending: in effect from the next reset
    twin = pickle.loads(pickle.dumps(env))
    assert twin.config.max_steps == default and twin.next_config()["max_steps"] == 7
    twin.reset(seed=0)
    assert twin.config.max_steps == 7
    applied = pickle.loads(pickle.dumps(twin))  # now in effect: still so after the next reset
    applied.reset(seed=0)
    applied.action_space.seed(0)
    truncated = [applied.step(applied.action_space.sample())[3] for _ in range(7)]
    assert truncated == [False] * 6 + [True]


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_render_returns_a_non_blank_frame(env_id):
    env = gym.make(env_id, render_mode="rgb_array", render_size=(256, 192))
    env.reset(seed=0)
    env.step(env.action_space.sample())
    frame = env.render()
    assert frame.shape == (192, 256, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 8 and frame.std() > 10


@pytest.mark.parametrize("env_id", ALL_IDS)
def test_reward_terms_in_info_sum_to_the_reward(env_id):
    env = gym.make(env_id)
    env.reset(seed=1)
    for _ in range(100):
        _, r, te, tr, info = env.step(env.action_space.sample())
        parts = [v for k, v in info.items() if k.startswith("reward/")]
        assert parts and sum(parts) == r
        assert isinstance(info["is_success"], bool)
        if te or tr:
            env.reset()


def test_misspelled_keys_and_names_are_errors_that_list_the_known_ones():
    with pytest.raises(ConfigError, match="unknown key 'max_step' \\(did you mean 'max_steps'\\?\\)"):
        gym.make("boxpush2d/Push-v0", max_step=10)
    with pytest.raises(ConfigError, match="unknown reward term 'colision'"):
        gym.make("boxpush2d/Push-v0", rewards={"colision": -1.0})
    with pytest.raises(ConfigError, match="unknown action mode 'discrete5'.*allowed"):
        gym.make("boxpush2d/Push-v0", action_mode="discrete5")
    with pytest.raises(ConfigError, match="unknown key 'n_ray'"):
        gym.make("boxpush2d/Push-v0", sensors={"agent": {"n_ray": 4}})
    with pytest.raises(ConfigError, match="unknown key 'box_lvl'"):
        gym.make("boxpush2d/Push-v0", scene_params={"box_lvl": 3})
    with pytest.raises(ConfigError, match="unknown scene 'spars'"):
        gym.make("boxpush2d/Push-v0", scene="spars")
    with pytest.raises(ConfigError, match="unknown observation part"):
        gym.make("boxpush2d/Push-v0", observation=["goal_in_box", "box_sise"])


def test_each_reset_draws_a_new_scene_from_the_env_rng_only():
    env = gym.make("boxpush2d/Explore-v0").unwrapped
    env.reset(seed=0)
    first = env.scene
    env.reset()
    assert env.scene != first
    env.reset(seed=0)
    assert env.scene == first


def test_catalog_and_yaml_scenes_with_randomized_orientations(tmp_path):
    from boxpush2d.scenes import catalog, save

    path = save(catalog("living_room"), tmp_path / "room.yaml")
    env = gym.make("boxpush2d/Push-v0", scene=str(path), randomize={"box_angle": True, "goal_angle": True}).unwrapped
    env.reset(seed=0)
    a = (env.scene.boxes[0].angle, env.scene.goal.angle)
    env.reset(seed=1)
    assert (env.scene.boxes[0].angle, env.scene.goal.angle) != a
    assert env.scene.obstacles == catalog("living_room").obstacles


def test_box_size_can_be_an_observation_input():
    env = gym.make("boxpush2d/Push-v0", observation=["goal_in_box", "box_size"], scene_params={"box_level": 11})
    obs, _ = env.reset(seed=0)
    diag = np.hypot(24.0, 16.0)
    np.testing.assert_allclose(obs[2:], np.array([3.0, 2.0]) / diag, rtol=1e-6)

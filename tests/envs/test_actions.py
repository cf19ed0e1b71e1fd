"""Actions outside the action space are refused with a ValueError naming the value and the space,
for every action mode, by the single env and the batched core alike; the env stays usable."""

import math
import re

import gymnasium as gym
import numpy as np
import pytest

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.envs.actions import ACTION_MODES
from boxpush2d.envs.vector import BatchedVectorEnv

BAD = {
    "discrete6": [6, -1, -7, 10**9, 2.5, math.nan],
    "discrete7": [7, -1, 10**9],
    "diffdrive": [4, -1, 10**9],
    "multidiscrete": [[3, 1, 1], [-1, 1, 1], [1, 1, 10**9], [1.0, math.nan, 1.0], [1, 1]],
    "continuous": [[math.nan, 0.0], [math.inf, 0.0], [0.0, -math.inf], [1.5, 0.0], [0.0, -1.01], [0.0, 0.0, 0.0]],
}


def test_every_mode_has_bad_actions():
    assert set(BAD) == set(ACTION_MODES)


def shown(value) -> str:
    return re.escape(repr(value.tolist() if isinstance(value, np.ndarray) else value))


@pytest.mark.parametrize("mode", sorted(ACTION_MODES))
def test_single_env_refuses_and_stays_usable(mode):
    env = gym.make("boxpush2d/Push-v0", action_mode=mode)
    env.reset(seed=0)
    space = env.action_space
    for bad in BAD[mode]:
        with pytest.raises(ValueError, match=f"action .*is outside the action space {re.escape(str(space))}") as err:
            env.step(np.asarray(bad) if isinstance(bad, list) else bad)
        assert str(space) in str(err.value)
        if not isinstance(bad, list) or len(bad) == (space.shape or (1,))[0]:  # a value of the right shape is named
            value = np.asarray(bad).tolist() if isinstance(bad, list) else bad
            assert repr(value) in str(err.value) or "nan" in str(err.value), err.value
        obs, reward, *_ = env.step(space.sample())  # still usable
        assert env.observation_space.contains(obs) and math.isfinite(reward)


@pytest.mark.parametrize("mode", sorted(ACTION_MODES))
def test_batched_core_refuses_naming_the_env_and_stays_usable(mode):
    venv = BatchedVectorEnv("boxpush2d/Push-v0", 3, action_mode=mode)
    venv.reset(seed=0)
    space = venv.single_action_space
    before = venv.core.obs.copy()
    for bad in BAD[mode]:
        good = np.stack([space.sample() for _ in range(3)])
        if isinstance(bad, list) and len(bad) != (space.shape or (1,))[0]:
            actions = np.stack([np.asarray(bad, dtype=float)] * 3)
        else:
            actions = good.astype(float if isinstance(bad, float) or np.asarray(bad).dtype.kind == "f" else np.int64)
            actions[1] = bad
        with pytest.raises(ValueError, match=re.escape(str(space))) as err:
            venv.step(actions)
        if not (isinstance(bad, list) and len(bad) != (space.shape or (1,))[0]):
            assert "env 1" in str(err.value), err.value
        np.testing.assert_array_equal(venv.core.obs, before)  # nothing moved
    obs, rewards, *_ = venv.step(np.stack([space.sample() for _ in range(3)]))
    assert obs.shape == (3, *venv.single_observation_space.shape) and np.isfinite(rewards).all()


def test_the_wrong_number_of_actions_is_refused():
    venv = BatchedVectorEnv("boxpush2d/Push-v0", 3)
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="expected 3 actions"):
        venv.step(np.zeros(2, dtype=np.int64))

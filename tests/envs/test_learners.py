"""SB3 learners run on the envs without wrappers, async vector envs work, and PPO learns to push."""

import os

import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3 import DQN, PPO, SAC
from stable_baselines3.common.env_util import make_vec_env

import boxpush2d  # noqa: F401  (registers the ids)

torch.set_num_threads(1)
FULL = os.environ.get("BOXPUSH2D_FULL") == "1"

# An easy push: box 2.5 m from its goal, orientation ignored, the agent spawned near the box.
EASY_PUSH = dict(
    scene_params=dict(
        box_position=(10.0, 8.0),
        goal_position=(12.5, 8.0),
        ignore_orientation=True,
        tolerance_position=1.0,
        agent_spawn_radius=(1.2, 2.0),
    ),
    max_steps=80,
    sensors={"agent": {"n_rays": 8}, "box": {"n_rays": 4}},
)


@pytest.mark.parametrize(
    ("algo", "env_id", "kwargs"),
    [
        (PPO, "boxpush2d/Push-v0", {}),
        (PPO, "boxpush2d/Explore-v0", {}),
        (DQN, "boxpush2d/Navigate-v0", {}),
        (DQN, "boxpush2d/FrictionBands-v0", {}),
        (SAC, "boxpush2d/Push-v0", {"action_mode": "continuous"}),
    ],
)
def test_sb3_learners_run_without_wrappers(algo, env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    extra = {"n_steps": 64, "batch_size": 64} if algo is PPO else {"learning_starts": 32, "batch_size": 32}
    model = algo("MlpPolicy", env, seed=0, verbose=0, **extra)
    model.learn(160)
    obs, _ = env.reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(action)


def test_async_vector_env():
    envs = gym.make_vec("boxpush2d/Push-v0", num_envs=2, vectorization_mode="async")
    try:
        obs, _ = envs.reset(seed=0)
        assert obs.shape == (2, *envs.single_observation_space.shape)
        for _ in range(20):
            obs, rew, te, tr, info = envs.step(envs.action_space.sample())
        assert np.isfinite(obs).all() and np.isfinite(rew).all()
        assert "reward/forward" in info
    finally:
        envs.close()


def success_rate(policy, episodes: int, seed: int) -> float:
    env = gym.make("boxpush2d/Push-v0", **EASY_PUSH)
    env.action_space.seed(seed)
    wins = 0
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        done = False
        while not done:
            action = env.action_space.sample() if policy is None else policy.predict(obs, deterministic=True)[0]
            obs, _, te, tr, info = env.step(action)
            done = te or tr
        wins += info["is_success"]
    return wins / episodes


@pytest.mark.skipif(not FULL, reason="the long version: BOXPUSH2D_FULL=1")
def test_short_ppo_run_learns_to_push():
    """Plain SB3 on make_vec_env learns, with no boxpush2d code between them. Long-only: the plain run
    costs about 3 min, and `make test` already checks learning through `train` on the same scene
    (tests/training/test_train.py, success >= 0.8) and the plain SB3 path above (the learners run).
    Measured when written: a random policy 0.00, PPO after 40k steps 0.21 (100 episodes)."""
    steps = 150_000
    venv = make_vec_env("boxpush2d/Push-v0", n_envs=4, seed=0, env_kwargs=EASY_PUSH)
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=256,
        batch_size=256,
        learning_rate=1e-3,
        gamma=0.98,
        ent_coef=0.01,
        seed=0,
    )
    random_rate = success_rate(None, 100, seed=1000)
    model.learn(steps)
    learned = success_rate(model, 100, seed=1000)
    assert random_rate <= 0.05
    assert learned >= random_rate + 0.12, (random_rate, learned)

"""Long random-action rollouts over every id and scene family: finite values, bodies in the arena."""

import gymnasium as gym
import numpy as np
import pytest

import boxpush2d
from boxpush2d.scenes import FAMILIES

EXPLORE_FAMILIES = ["explore", "rooms", "corridor", "corridor_tight", "turn", "crossroad"]
PUSH_FAMILIES = ["sparse", "dense", "friction_bands", "variable_mass", "furnished_room"]


def fuzz(env, steps: int, seed: int) -> None:
    env.reset(seed=seed)
    env.action_space.seed(seed)
    world_w, world_h = env.unwrapped.scene.arena.width, env.unwrapped.scene.arena.height
    for _ in range(steps):
        obs, reward, te, tr, info = env.step(env.action_space.sample())
        parts = obs.values() if isinstance(obs, dict) else [obs]  # a camera env: image and vector
        assert all(np.isfinite(p).all() for p in parts) and np.isfinite(reward)
        assert env.observation_space.contains(obs)
        u = env.unwrapped
        for name in u.world.names:
            x, y, _ = u.world.pose(name)
            assert 0.0 <= x <= world_w and 0.0 <= y <= world_h, name
        if te or tr:
            env.reset()
            world_w, world_h = u.scene.arena.width, u.scene.arena.height


@pytest.mark.parametrize("env_id", boxpush2d.ENV_IDS)
def test_fuzz_every_id(env_id):
    fuzz(gym.make(env_id, max_steps=150), steps=1500, seed=0)


@pytest.mark.parametrize("family", EXPLORE_FAMILIES)
def test_fuzz_explore_on_every_structured_family(family):
    fuzz(gym.make("boxpush2d/Explore-v0", scene=family, max_steps=200), steps=600, seed=1)


@pytest.mark.parametrize("family", PUSH_FAMILIES)
@pytest.mark.parametrize("mode", ["continuous", "discrete6", "multidiscrete", "diffdrive"])
def test_fuzz_push_families_and_action_modes(family, mode):
    kwargs = {"scene": family, "action_mode": mode, "max_steps": 150}
    if family in ("friction_bands", "variable_mass"):
        kwargs["observation"] = ["box_in_agent", "agent_velocity", "agent_rays"]
    fuzz(gym.make("boxpush2d/Push-v0", **kwargs), steps=400, seed=2)


def test_the_families_listed_here_are_the_registry():
    assert set(EXPLORE_FAMILIES + PUSH_FAMILIES) == set(FAMILIES)

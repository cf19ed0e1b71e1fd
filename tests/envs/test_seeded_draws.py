"""A seeded reset of a generated scene is drawn once: a repeat returns the same scene and leaves the
env's RNG exactly where a fresh draw would, so the episode that follows is the same."""

import gymnasium as gym
import numpy as np

import boxpush2d  # noqa: F401  (registers the ids)
import boxpush2d.envs.base as base


def rollout(env, seed):
    obs, _ = env.reset(seed=seed)
    rows, scene = [obs], env.unwrapped.scene
    env.action_space.seed(seed)
    for _ in range(30):
        obs, *_ = env.step(env.action_space.sample())
        rows.append(obs)
    # the episode after: an unseeded reset draws from where the seeded one left the RNG
    rows.append(env.reset()[0])
    return np.array(rows), scene


def test_a_repeat_seeded_reset_is_remembered_and_plays_the_same(monkeypatch):
    monkeypatch.setattr(base, "_SEEDED_DRAWS", {})
    drawn = []
    draw = base.BoxPushEnv._draw_scene
    monkeypatch.setattr(base.BoxPushEnv, "_draw_scene", lambda self, rng: drawn.append(1) or draw(self, rng))
    kw = {"scene": "dense", "randomize": {"box_angle": True}}
    # each env draws a scene when made (its spaces), then the seeded one and the unseeded one after it
    first, scene = rollout(gym.make("boxpush2d/Push-v0", **kw), 11)
    assert len(drawn) == 3
    again, same = rollout(gym.make("boxpush2d/Push-v0", **kw), 11)
    assert len(drawn) == 5 and same is scene  # the seeded draw came from memory
    np.testing.assert_array_equal(again, first)
    rollout(gym.make("boxpush2d/Push-v0", **{**kw, "scene_params": {"n_random_obstacles": 2}}), 11)
    assert len(drawn) == 8  # another config is another draw
    monkeypatch.setattr(base, "_SEEDED_DRAWS", {})
    monkeypatch.setattr(base, "_SEEDED_DRAWS_MAX", 0)  # nothing remembered: the reference
    fresh, _ = rollout(gym.make("boxpush2d/Push-v0", **kw), 11)
    np.testing.assert_array_equal(fresh, first)

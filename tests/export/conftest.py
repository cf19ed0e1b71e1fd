"""Recorded episodes for the export tests: an animation in which the crate moves, and random Push-v0 episodes."""

from __future__ import annotations

import gymnasium as gym
import pytest

import boxpush2d  # noqa: F401 - registers the envs
from boxpush2d.animate import animate_main
from boxpush2d.episodes import RecordEpisodes, save_trajectory
from tests.animate.conftest import open_scene


@pytest.fixture(scope="session")
def animation(tmp_path_factory):
    """An animate OUT directory: one episode in which the scripted agent pushes the crate to its goal."""
    out = tmp_path_factory.mktemp("animate")
    animate_main(open_scene(angle=None), style="scripted", out=out, video=False, html=False, echo=lambda _: None)
    return out


@pytest.fixture(scope="session")
def random_run(tmp_path_factory):
    """A trajectory file of three random Push-v0 episodes (each in its own randomised scene)."""
    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=25))
    env.action_space.seed(0)
    for seed in range(3):
        env.reset(seed=seed)
        done = False
        while not done:
            *_, term, trunc, _ = env.step(env.action_space.sample())
            done = term or trunc
    return save_trajectory(tmp_path_factory.mktemp("run") / "t.npz", env.episodes)

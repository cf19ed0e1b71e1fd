"""The exploration study's camera variant: its study file expands to valid runs that differ from the
ray variant only in what the agent observes."""

from pathlib import Path

import gymnasium as gym
from gymnasium import spaces

from boxpush2d.ablation.study import expand, load_study

STUDY = Path(__file__).resolve().parents[2] / "experiments" / "exploration" / "camera_study.yaml"


def test_the_camera_study_expands_and_its_env_sees_an_84x84_rgb_image():
    spec, base, _ = load_study(STUDY)
    runs = expand(spec, base)
    assert sorted({r.variant for r in runs}) == ["camera", "curriculum"] and len(runs) == 10
    by = {r.variant: r.config for r in runs if r.seed == 0}
    cam, rays = by["camera"], by["curriculum"]
    assert cam.curriculum == rays.curriculum and cam.total_timesteps == rays.total_timesteps
    env = gym.make(cam.env.id, **cam.env_kwargs())
    assert isinstance(env.observation_space, spaces.Dict)
    assert env.observation_space["image"].shape == (3, 84, 84)
    assert env.unwrapped.sensors == {}  # no rays left
    ray_env = gym.make(rays.env.id, **rays.env_kwargs())
    assert isinstance(ray_env.observation_space, spaces.Box) and "agent" in ray_env.unwrapped.sensors

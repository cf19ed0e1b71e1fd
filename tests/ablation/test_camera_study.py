"""The exploration study's camera variant as seed 002 sets it up: its study file expands to the
runs of the faithful study's curriculum variant with the LIDAR fan replaced by an 84x84 RGB camera,
74k steps and curiosity on (whose module encodes the camera's image)."""

from pathlib import Path

import gymnasium as gym
from gymnasium import spaces

from boxpush2d.ablation.study import expand, load_study
from boxpush2d.training.curiosity import ICM

EXPL = Path(__file__).resolve().parents[2] / "experiments" / "exploration"


def test_the_camera_study_is_the_curriculum_variant_seen_through_an_84x84_rgb_camera():
    spec, base, _ = load_study(EXPL / "camera_full_study.yaml")
    runs = expand(spec, base)
    assert {r.variant for r in runs} == {"camera"} and sorted(r.seed for r in runs) == [0, 1, 2, 3, 4]
    cam = next(r.config for r in runs if r.seed == 0)
    full_spec, full_base, _ = load_study(EXPL / "study_full.yaml")
    rays = next(r.config for r in expand(full_spec, full_base) if r.variant == "curriculum" and r.seed == 0)
    assert cam.curriculum == rays.curriculum and cam.total_timesteps == 74_000 != rays.total_timesteps
    assert cam.intrinsic == rays.intrinsic and cam.intrinsic.curiosity is not None
    assert cam.rewards == rays.rewards and cam.env_kwargs()["rewards"] == rays.env_kwargs()["rewards"]
    env = gym.make(cam.env.id, **cam.env_kwargs())
    assert isinstance(env.observation_space, spaces.Dict)
    assert env.observation_space["image"].shape == (3, 84, 84)
    assert env.unwrapped.sensors == {}  # no rays left
    ICM(env.observation_space, env.action_space)  # curiosity takes the camera's observations
    ray_env = gym.make(rays.env.id, **rays.env_kwargs())
    assert isinstance(ray_env.observation_space, spaces.Box) and "agent" in ray_env.unwrapped.sensors

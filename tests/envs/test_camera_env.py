"""Envs with a camera: a Dict observation (uint8 channels-first image and the vector parts) that
passes check_env, the same images from the single env and the batched core, and SB3 training."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

import boxpush2d  # noqa: F401
from boxpush2d.envs.vector import BatchedVectorEnv, make_batched_vec_env
from boxpush2d.errors import ConfigError
from boxpush2d.physics.camera import CameraConfig, pixel_centres

from ..physics.test_camera import inside_box
from .test_registry import check_without_warnings

TAGS = {"camera": {"size": (40, 40), "fov": 12.0, "tags": ["box", "goal", "obstacle", "wall"]}}
RGB = {"camera": {"size": (36, 36), "fov": 12.0, "channels": "rgb", "rotate": False}}
PIXELS_ONLY = {"sensors": {"agent": None, "box": None, **RGB}, "observation": []}


@pytest.mark.parametrize(
    "env_id, kwargs",
    [
        ("boxpush2d/Push-v0", {"sensors": TAGS}),
        ("boxpush2d/Push-v0", {"sensors": RGB}),
        ("boxpush2d/Push-v0", PIXELS_ONLY),
        ("boxpush2d/Explore-v0", {"sensors": {"camera": {"size": (48, 48), "fov": 20.0, "tags": ["target"]}}}),
    ],
)
def test_check_env_is_clean_with_a_camera(env_id, kwargs):
    env = gym.make(env_id, render_mode="rgb_array", **kwargs)
    space = env.observation_space
    assert isinstance(space, spaces.Dict)
    cam = CameraConfig(**kwargs["sensors"]["camera"])
    assert space["image"] == spaces.Box(0, 255, cam.shape, dtype=np.uint8)
    assert ("vector" in space.spaces) == bool(env.unwrapped.config.observation)
    check_without_warnings(env)


def test_the_image_shows_the_box_where_the_world_has_it():
    env = gym.make("boxpush2d/Push-v0", sensors=TAGS).unwrapped
    obs, _ = env.reset(seed=3)
    for _ in range(20):
        obs, *_ = env.step(2)  # forward
    cfg = env.config.sensors.camera
    want = inside_box(pixel_centres(cfg, env.world.pose(env.agent_name)), env.world.pose("box"), env.scene.box().size)
    assert want.sum() > 0
    np.testing.assert_array_equal(obs["image"][0] == 255, want)
    plain = gym.make("boxpush2d/Push-v0").unwrapped
    plain.reset(seed=3)
    for _ in range(20):
        ref, *_ = plain.step(2)
    np.testing.assert_array_equal(obs["vector"], ref)  # the vector parts are the camera-less observation


def test_batched_core_gives_the_single_envs_images():
    n, seed = 3, 11
    venv = BatchedVectorEnv("boxpush2d/Push-v0", n, sensors=RGB)
    singles = [gym.make("boxpush2d/Push-v0", sensors=RGB) for _ in range(n)]
    obs, _ = venv.reset(seed=seed)
    ref = [e.reset(seed=seed + i)[0] for i, e in enumerate(singles)]
    assert venv.observation_space["image"].shape == (n, 3, 36, 36)
    rng = np.random.default_rng(0)
    for _ in range(30):
        actions = rng.integers(0, 6, n)
        obs, _, term, trunc, _ = venv.step(actions)
        ref = [e.step(a)[0] for e, a in zip(singles, actions, strict=True)]
        for key in ("image", "vector"):
            np.testing.assert_array_equal(obs[key], np.stack([r[key] for r in ref]))
    assert not (obs["image"][0] == obs["image"][0, :, :1, :1]).all()  # not a blank image


def test_sb3_vec_env_gives_dict_terminal_observations():
    venv = make_batched_vec_env("boxpush2d/Push-v0", 2, seed=0, env_kwargs={"sensors": TAGS, "max_steps": 3})
    obs = venv.reset()
    assert obs["image"].shape == (2, 4, 40, 40) and obs["image"].dtype == np.uint8
    for _ in range(3):
        obs, _, dones, infos = venv.step(np.array([0, 1]))
    assert dones.all()
    assert set(infos[0]["terminal_observation"]) == {"image", "vector"}
    assert infos[0]["terminal_observation"]["image"].shape == (4, 40, 40)


def test_a_camera_config_error_names_the_field():
    with pytest.raises(ConfigError, match="channels"):
        gym.make("boxpush2d/Push-v0", sensors={"camera": {"channels": "depth"}})
    with pytest.raises(ConfigError, match="observe nothing"):
        gym.make("boxpush2d/Push-v0", sensors={"agent": None, "box": None}, observation=[])


def test_camera_bench_runs_end_to_end_on_a_tiny_config():
    from boxpush2d.bench_camera import CameraBenchConfig, camera_kwargs, run_camera_bench

    kw = camera_kwargs("boxpush2d/Push-v0", "tags", 64, 12.0)
    assert kw["observation"] == ["goal_in_box", "orientation", "box_in_agent", "agent_velocity"]
    result = run_camera_bench(CameraBenchConfig(num_envs=2, steps=5, rounds=1, cameras=(("rgb", 64),)))
    rows = {r["env"]: r for r in result["rows"]}
    assert set(rows) == {"rays 12+12", "camera rgb 64x64"}
    assert rows["rays 12+12"]["vs_rays"] == 1.0 and rows["camera rgb 64x64"]["steps_per_s"] > 0
    (aim,) = result["aims"].values()
    assert aim["value"] == rows["camera rgb 64x64"]["vs_rays"]

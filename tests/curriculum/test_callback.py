"""CurriculumCallback drives the envs of a short PPO run through set_parameters, through SB3's
DummyVecEnv and SubprocVecEnv alike, and writes curriculum.csv and the logger's lesson numbers."""

import csv

import pytest
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.curriculum import Curriculum, CurriculumCallback

torch.set_num_threads(1)
# Subprocess workers import the package named before ':' (forkserver children start bare).
IDS = {DummyVecEnv: "boxpush2d/Explore-v0", SubprocVecEnv: "boxpush2d:boxpush2d/Explore-v0"}
P = "scene_params.n_obstacles"
RAW = {
    P: {
        "curriculum": [
            {"name": "few", "value": 3, "completion_criteria": {
                "measure": "progress", "threshold": 0.1, "min_lesson_length": 1}},
            {"name": "more", "value": 7},
        ]
    },
    "reward_params.penalty_offset": {"sampler_type": "uniform",
                                     "sampler_parameters": {"min_value": 0.5, "max_value": 2.5}},
}  # fmt: skip


def n_obstacles(venv) -> list:
    return [(p["scene_params"] or {}).get("n_obstacles") for p in venv.env_method("parameters")]


@pytest.mark.parametrize("vec_env_cls", [DummyVecEnv, SubprocVecEnv])
def test_env_method_reaches_the_env_through_the_wrappers(vec_env_cls):
    venv = make_vec_env(IDS[vec_env_cls], n_envs=2, vec_env_cls=vec_env_cls, env_kwargs={"max_steps": 20})
    try:
        venv.env_method("set_parameters", {P: 5}, indices=[1])
        assert n_obstacles(venv) == [None, None]  # in effect from the next reset
        venv.reset()
        assert n_obstacles(venv) == [None, 5]
    finally:
        venv.close()


@pytest.mark.parametrize("vec_env_cls", [DummyVecEnv, SubprocVecEnv])
def test_callback_advances_the_lesson_in_a_short_ppo_run(tmp_path, vec_env_cls):
    venv = make_vec_env(IDS[vec_env_cls], n_envs=2, vec_env_cls=vec_env_cls, seed=0,
                        env_kwargs={"max_steps": 20})  # fmt: skip
    logger = configure(str(tmp_path / "log"), ["csv"])
    try:
        model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0, verbose=0)
        model.set_logger(logger)
        callback = CurriculumCallback(Curriculum.from_dict(RAW), log_path=tmp_path, seed=0)
        model.learn(384, callback=callback)
        assert n_obstacles(venv) == [7, 7]
        offsets = [p["reward_params"]["penalty_offset"] for p in venv.env_method("parameters")]
        assert all(0.5 <= x <= 2.5 for x in offsets) and offsets[0] != offsets[1]
    finally:
        venv.close()
        logger.close()  # else progress.csv stays open until the GC warns inside a later test

    with (tmp_path / "curriculum.csv").open() as f:
        rows = list(csv.DictReader(f))
    # two envs of 20-step episodes: the first episodes end at 40 timesteps, progress 40/384 > 0.1
    assert rows == [
        {"timesteps": "40", "parameter": P, "lesson": "1", "lesson_name": "more",
         "measure": str(40 / 384), "value": "7"}
    ]  # fmt: skip
    with (tmp_path / "log" / "progress.csv").open() as f:
        logged = list(csv.DictReader(f))
    assert [row[f"curriculum/{P}"] for row in logged][-1] == "1"
    assert callback.curriculum.lesson_numbers() == {P: 1, "reward_params.penalty_offset": 0}


def test_first_episodes_already_run_lesson_zero():
    venv = make_vec_env("boxpush2d/Explore-v0", n_envs=2, env_kwargs={"max_steps": 20})
    try:
        model = PPO("MlpPolicy", venv, n_steps=8, batch_size=16, n_epochs=1, seed=0)
        callback = CurriculumCallback(Curriculum.from_dict({P: 4}), log_path=None, seed=0)
        model.learn(16, callback=callback)
        # learn() resets the envs before callbacks run; the callback resets them again
        assert n_obstacles(venv) == [4, 4]
        assert all(len(e.unwrapped.scene.obstacles) == 4 for e in venv.envs)
    finally:
        venv.close()


@pytest.mark.parametrize("require_reset", [False, True])
def test_require_reset_resets_the_envs_at_the_rollout_end(require_reset):
    # 40-step episodes on two envs end at 80 timesteps, where the lesson completes; the next ends
    # would come at 160, after the rollout (2 x 64 = 128): only a reset brings the new value in.
    raw = {P: {"curriculum": [
        {"name": "few", "value": 3, "completion_criteria": {
            "measure": "progress", "threshold": 0.1, "min_lesson_length": 1,
            "require_reset": require_reset}},
        {"name": "more", "value": 7},
    ]}}  # fmt: skip
    venv = make_vec_env("boxpush2d/Explore-v0", n_envs=2, env_kwargs={"max_steps": 40})
    try:
        model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0)
        callback = CurriculumCallback(Curriculum.from_dict(raw), log_path=None, seed=0)
        model.learn(128, callback=callback)
        assert callback.curriculum.lesson_numbers() == {P: 1}
        assert n_obstacles(venv) == ([7, 7] if require_reset else [3, 3])
    finally:
        venv.close()

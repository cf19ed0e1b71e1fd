"""The in-policy observation normaliser: running statistics against numpy, and saved with the model."""

import numpy as np
import torch
from gymnasium import spaces

from boxpush2d.training.normalize import EPSILON, RunningNorm


def test_running_statistics_equal_those_of_all_batches_at_once():
    rng = np.random.default_rng(0)
    space = spaces.Box(-10.0, 10.0, shape=(3,), dtype=np.float32)
    norm = RunningNorm(space)
    batches = [rng.normal(loc=[1.0, -2.0, 0.01], scale=[0.5, 3.0, 0.002], size=(n, 3)) for n in (7, 100, 1, 33)]
    for b in batches:
        norm.update(b)
    everything = np.concatenate(batches)
    np.testing.assert_allclose(norm.mean.numpy(), everything.mean(0), rtol=1e-10)
    np.testing.assert_allclose(norm.var.numpy(), everything.var(0), rtol=1e-10)
    assert norm.count.item() == len(everything)
    z = norm(torch.as_tensor(everything, dtype=torch.float32)).numpy()
    np.testing.assert_allclose(z.mean(0), 0.0, atol=1e-5)
    expected = everything.std(0) / np.sqrt(everything.var(0) + EPSILON)  # epsilon keeps tiny variances finite
    np.testing.assert_allclose(z.std(0), expected, rtol=1e-4)


def test_outputs_are_clipped():
    norm = RunningNorm(spaces.Box(-1e6, 1e6, shape=(1,), dtype=np.float32), clip=5.0)
    norm.update(np.array([[0.0], [1.0]]))
    out = norm(torch.tensor([[1e6], [-1e6]], dtype=torch.float32)).numpy()
    np.testing.assert_array_equal(out, [[5.0], [-5.0]])


def test_statistics_travel_in_the_model_file(tmp_path):
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    from boxpush2d.training.normalize import NormStats, norm_layers

    venv = make_vec_env("Pendulum-v1", n_envs=2, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu",
                policy_kwargs={"features_extractor_class": RunningNorm})  # fmt: skip
    model.learn(256, callback=NormStats())
    (layer,) = norm_layers(model.policy)
    assert layer.count.item() >= 128  # rollouts were folded in before the next one started
    model.save(tmp_path / "m.zip")
    loaded = PPO.load(tmp_path / "m.zip", device="cpu")
    (again,) = norm_layers(loaded.policy)
    np.testing.assert_array_equal(again.mean.numpy(), layer.mean.numpy())
    obs = venv.reset()
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])

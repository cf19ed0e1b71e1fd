"""The curiosity reward: novelty ranks above familiarity (vector and image observations), the
wrapper adds exactly what it reports, it runs under PPO for every action-space kind and for a
camera's Dict observations, checkpoints round-trip, config errors name fields."""

import copy

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.config import parse_model
from boxpush2d.errors import ConfigError
from boxpush2d.training.curiosity import ICM, CuriosityConfig, CuriosityVecEnv

torch.set_num_threads(1)
SMALL = {"batch_size": 64, "train_every": 8, "buffer_size": 1024}

DIM = 16
ANCHORS = np.random.default_rng(1).uniform(-1, 1, (4, DIM)).astype(np.float32)


class RingEnv(gym.Env):
    """Four fixed states on a ring; action 1 steps forward, 0 back: 8 transitions, forever."""

    observation_space = spaces.Box(-1.0, 1.0, (DIM,), np.float32)
    action_space = spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.k = 0
        return ANCHORS[0], {}

    def step(self, action):
        self.k = (self.k + (1 if action == 1 else -1)) % 4
        return ANCHORS[self.k], 0.0, False, False, {}


IMAGE = (3, 36, 36)
IMAGES = np.random.default_rng(3).integers(0, 256, (4, *IMAGE), dtype=np.uint8)
CAMERA = {"sensors": {"agent": None, "camera": {"size": [36, 36], "fov": 20.0, "rotate": True, "channels": "rgb"}},
          "observation": ["agent_velocity"]}  # fmt: skip


class ImageRingEnv(RingEnv):
    """RingEnv seen through a camera: each state an image with the state's vector beside it."""

    observation_space = spaces.Dict(
        {"image": spaces.Box(0, 255, IMAGE, np.uint8), "vector": spaces.Box(-1.0, 1.0, (DIM,), np.float32)}
    )

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self._obs(), {}

    def step(self, action):
        super().step(action)
        return self._obs(), 0.0, False, False, {}

    def _obs(self):
        return {"image": IMAGES[self.k], "vector": ANCHORS[self.k]}


def _ring_obs(k):
    return {"image": IMAGES[k], "vector": ANCHORS[k]}


def test_repeated_image_transitions_earn_less_than_novel_ones():
    venv = CuriosityVecEnv(DummyVecEnv([ImageRingEnv, ImageRingEnv]), {**SMALL, "train_every": 4}, seed=0)
    assert venv._obs["image"].dtype == torch.uint8  # images stay bytes in the buffer
    venv.reset()
    rng = np.random.default_rng(0)
    for _ in range(600):
        venv.step(rng.integers(0, 2, 2))
    k = np.array([0, 1, 2, 3, 0, 1, 2, 3])
    a = np.array([1, 1, 1, 1, 0, 0, 0, 0])
    repeated = venv.intrinsic_reward(_ring_obs(k), a, _ring_obs((k + 2 * a - 1) % 4))
    far = np.random.default_rng(2)
    novel_obs = [{"image": far.integers(0, 256, (64, *IMAGE), dtype=np.uint8),
                  "vector": far.uniform(-1, 1, (64, DIM)).astype(np.float32)} for _ in range(2)]  # fmt: skip
    novel = venv.intrinsic_reward(novel_obs[0], rng.integers(0, 2, 64), novel_obs[1])
    # Measured: repeated mean 9e-3 (max 0.016), novel mean 0.27 (min 0.13).
    assert novel.mean() > 10 * repeated.mean()
    assert novel.min() > 3 * repeated.max()


def test_repeated_transitions_earn_less_than_novel_ones():
    venv = CuriosityVecEnv(DummyVecEnv([RingEnv, RingEnv]), {**SMALL, "train_every": 4}, seed=0)
    venv.reset()
    rng = np.random.default_rng(0)
    for _ in range(600):
        venv.step(rng.integers(0, 2, 2))
    assert venv.updates > 300
    k = np.array([0, 1, 2, 3, 0, 1, 2, 3])
    a = np.array([1, 1, 1, 1, 0, 0, 0, 0])
    repeated = venv.intrinsic_reward(ANCHORS[k], a, ANCHORS[(k + 2 * a - 1) % 4])
    far = np.random.default_rng(2).uniform(-1, 1, (2, 64, DIM)).astype(np.float32)
    novel = venv.intrinsic_reward(far[0], rng.integers(0, 2, 64), far[1])
    # Measured (450 updates): repeated mean 4e-3 (max 8e-3), novel mean 10 (min 3.6).
    assert novel.mean() > 100 * repeated.mean()
    assert novel.min() > 10 * repeated.max()
    assert venv.stats()["curiosity/intrinsic_mean"] > 0


def _pair(env_id, env_kwargs, seed=0):
    def make():
        return make_vec_env(env_id, n_envs=2, seed=seed, env_kwargs=env_kwargs)

    return make(), CuriosityVecEnv(make(), {**SMALL, "strength": 0.2}, seed=seed)


def _assert_same_obs(a, b):
    for k in a if isinstance(a, dict) else (None,):
        np.testing.assert_array_equal(a[k] if k else a, b[k] if k else b)


def _next_obs(infos, dones, obs):
    """The observations each transition ended in: the terminal one where an episode ended."""
    rows = [i["terminal_observation"] if d else None for i, d in zip(infos, dones, strict=True)]
    if isinstance(obs, dict):
        return {k: np.stack([r[k] if r is not None else v[j] for j, r in enumerate(rows)]) for k, v in obs.items()}
    return np.stack([r if r is not None else obs[j] for j, r in enumerate(rows)])


@pytest.mark.parametrize(
    ("env_id", "env_kwargs"),
    [
        ("boxpush2d/Explore-v0", {"max_steps": 15}),  # MultiDiscrete
        ("boxpush2d/Push-v0", {"max_steps": 15, "action_mode": "continuous"}),  # Box
        ("boxpush2d/Push-v0", {"max_steps": 15}),  # Discrete (discrete6)
        ("boxpush2d/Explore-v0", {"max_steps": 15, **CAMERA}),  # a camera's Dict observations
    ],
)
def test_rewards_are_env_rewards_plus_reported_curiosity(env_id, env_kwargs):
    base, wrapped = _pair(env_id, env_kwargs)
    obs_b, obs_w = base.reset(), wrapped.reset()
    space = base.action_space
    rng = np.random.default_rng(0)
    strength = wrapped.config.strength
    dones_seen, weighted = 0, []
    for _ in range(40):
        if isinstance(space, spaces.Box):
            actions = rng.uniform(-1, 1, (2, *space.shape)).astype(np.float32)
        elif isinstance(space, spaces.MultiDiscrete):
            actions = rng.integers(0, space.nvec, (2, len(space.nvec)))
        else:
            actions = rng.integers(0, space.n, 2)
        icm_before, last_obs, trained = copy.deepcopy(wrapped.icm), obs_w, wrapped.updates > 0
        obs_b, rew_b, done_b, info_b = base.step(actions)
        obs_w, rew_w, done_w, info_w = wrapped.step(actions)
        _assert_same_obs(obs_b, obs_w)
        np.testing.assert_array_equal(done_b, done_w)
        curiosity = np.array([i["reward/curiosity"] for i in info_w], dtype=rew_b.dtype)
        np.testing.assert_array_equal(rew_w, rew_b + curiosity)  # exact, in the env's dtype
        # Episode ends score the transition into the terminal observation, not the reset one.
        next_obs = _next_obs(info_w, done_w, obs_w)
        if trained:
            expected = strength * icm_before.intrinsic_reward(*wrapped._tensors(last_obs, actions, next_obs)).numpy()
            np.testing.assert_allclose(curiosity, np.minimum(expected, 1.0), rtol=1e-5, atol=1e-7)
        dones_seen += int(done_w.sum())
        weighted += curiosity.tolist()
    assert dones_seen == 4  # both envs truncated at steps 15 and 30
    assert wrapped.updates > 0 and all(i["reward/curiosity"] > 0 for i in info_w)
    assert 0.0 < min(w for w in weighted if w > 0) < 1.0
    if "sensors" not in env_kwargs:  # the camera's encoding errs less: no step reaches the cap
        # strength 0.2 puts some steps above ML-Agents' cap (weighted reward <= 1) and some below.
        assert 1.0 in weighted


@pytest.mark.parametrize(
    ("env_id", "env_kwargs"),
    [
        ("boxpush2d/Explore-v0", {}),
        ("boxpush2d/Push-v0", {"action_mode": "continuous"}),
        ("boxpush2d/Push-v0", {"action_mode": "discrete6"}),
    ],
)
def test_ppo_learns_through_the_wrapper(env_id, env_kwargs):
    venv = CuriosityVecEnv(
        make_vec_env(env_id, n_envs=2, seed=0, env_kwargs=env_kwargs),
        {**SMALL, "train_every": 16},
        seed=0,
    )
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=2, seed=0, verbose=0)
    model.learn(256)
    assert venv.num_steps == 128 and venv.updates > 0
    stats = venv.stats()
    assert np.isfinite(stats["curiosity/forward_loss"]) and stats["curiosity/intrinsic_mean"] > 0


def test_ppo_learns_through_the_wrapper_on_camera_observations():
    venv = CuriosityVecEnv(
        make_vec_env("boxpush2d/Explore-v0", n_envs=2, seed=0, env_kwargs=CAMERA), {**SMALL, "train_every": 16}, seed=0
    )
    model = PPO("MultiInputPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0, verbose=0)
    before = [p.detach().clone() for p in venv.icm.images.parameters()]
    model.learn(128)
    assert venv.num_steps == 64 and venv.updates > 0
    # the convolutional encoder is trained by the ICM's losses
    assert any(not torch.equal(b, p) for b, p in zip(before, venv.icm.images.parameters(), strict=True))


def test_same_seed_same_rewards_and_global_rng_untouched():
    def run(seed):
        venv = CuriosityVecEnv(make_vec_env("boxpush2d/Push-v0", n_envs=2, seed=0), SMALL, seed=seed)
        venv.reset()
        rng = np.random.default_rng(0)
        return np.concatenate([venv.step(rng.integers(0, 6, 2))[1] for _ in range(24)])

    state = torch.random.get_rng_state()
    first = run(3)
    assert torch.equal(state, torch.random.get_rng_state())
    np.testing.assert_array_equal(first, run(3))
    assert not np.array_equal(first, run(4))


def test_save_load_round_trip(tmp_path):
    def make(seed):
        return CuriosityVecEnv(make_vec_env("boxpush2d/Explore-v0", n_envs=2, seed=0), SMALL, seed)

    a = make(0)
    obs = a.reset()
    rng = np.random.default_rng(0)
    for _ in range(40):
        actions = rng.integers(0, 3, (2, 3))
        next_obs = a.step(actions)[0]
    a.save(tmp_path / "curiosity.pt")
    b = make(1)
    probe = (obs, actions, next_obs)
    assert not np.array_equal(a.intrinsic_reward(*probe), b.intrinsic_reward(*probe))
    b.load(tmp_path / "curiosity.pt")
    np.testing.assert_array_equal(a.intrinsic_reward(*probe), b.intrinsic_reward(*probe))
    assert a.stats() == b.stats()
    # Optimizer moments, minibatch RNG and buffer came along: further training stays identical.
    a.train(5)
    b.train(5)
    np.testing.assert_array_equal(a.intrinsic_reward(*probe), b.intrinsic_reward(*probe))

    other = CuriosityVecEnv(make_vec_env("boxpush2d/Explore-v0", n_envs=2), {**SMALL, "encoding_size": 32})
    with pytest.raises(ConfigError, match="encoding_size: checkpoint has 64"):
        other.load(tmp_path / "curiosity.pt")


def test_save_load_round_trip_with_images(tmp_path):
    def make(seed):
        return CuriosityVecEnv(DummyVecEnv([ImageRingEnv, ImageRingEnv]), SMALL, seed)

    a = make(0)
    a.reset()
    for t in range(20):
        a.step(np.array([t % 2, 1]))
    a.save(tmp_path / "curiosity.pt")
    b = make(1)
    b.load(tmp_path / "curiosity.pt")
    probe = (_ring_obs(np.array([0, 1])), np.array([1, 0]), _ring_obs(np.array([1, 0])))
    np.testing.assert_array_equal(a.intrinsic_reward(*probe), b.intrinsic_reward(*probe))
    assert torch.equal(a._obs["image"][:40], b._obs["image"][:40]) and b._filled == 40
    a.train(3)
    b.train(3)
    np.testing.assert_array_equal(a.intrinsic_reward(*probe), b.intrinsic_reward(*probe))


@pytest.mark.parametrize(
    ("raw", "names"),
    [
        ({"strength": -1.0}, ["strength"]),
        ({"strenght": 0.1}, ["strenght", "did you mean 'strength'"]),
        ({"forward_weight": 1.5}, ["forward_weight"]),
        ({"train_every": 0}, ["train_every"]),
        ({"batch_size": 512, "buffer_size": 256}, ["batch_size", "buffer_size"]),
    ],
)
def test_config_errors_name_the_field(raw, names):
    with pytest.raises(ConfigError) as err:
        parse_model(CuriosityConfig, raw)
    for name in names:
        assert name in str(err.value)
    with pytest.raises(ConfigError, match=names[0]):
        CuriosityVecEnv(DummyVecEnv([RingEnv]), raw)


def test_unsupported_spaces_are_named():
    with pytest.raises(ConfigError, match="observation space: must be a Box or a Dict"):
        ICM(spaces.Tuple((spaces.Box(0, 1, (2,)),)), spaces.Discrete(2))
    with pytest.raises(ConfigError, match=r"observation space\['x'\]: must be a vector Box"):
        ICM(spaces.Dict({"x": spaces.Discrete(3)}), spaces.Discrete(2))
    with pytest.raises(ConfigError, match=r"observation space\['image'\]: images need 36 x 36"):
        ICM(spaces.Dict({"image": spaces.Box(0, 255, (3, 16, 16), np.uint8)}), spaces.Discrete(2))
    with pytest.raises(ConfigError, match="action space"):
        ICM(spaces.Box(0, 1, (2,)), spaces.MultiBinary(3))
    with pytest.raises(ConfigError, match="buffer_size"):
        CuriosityVecEnv(DummyVecEnv([RingEnv] * 3), {"batch_size": 2, "buffer_size": 2})

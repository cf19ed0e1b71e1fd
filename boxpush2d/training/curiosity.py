"""An intrinsic curiosity reward for SB3 vector envs, after ML-Agents' curiosity reward signal.

Pathak et al.'s Intrinsic Curiosity Module (ICM): an encoder phi(s) is trained jointly with an
inverse model that predicts the action a_t from (phi(s_t), phi(s_t+1)) and a forward model that
predicts phi(s_t+1) from (phi(s_t), a_t). The intrinsic reward of a transition is the forward
model's error, 0.5 * sum_k (phi(s_t+1)_k - f(phi(s_t), a_t)_k)^2; the env's reward gains strength
times that.
Because the encoder only has to keep what the action changes, states the agent cannot influence
(noise, distant walls) stop being "interesting" once the ICM has seen them.

As in ML-Agents: loss = 10 * (0.2 * forward + 0.8 * inverse), Adam at 3e-4, encoding size 64,
hidden layers of 256 with Swish (SiLU), He-normal initialisation, and the intrinsic reward capped at
1 / strength and zero until the first update.

A Dict observation (a camera's `image` beside a `vector`) is encoded as ML-Agents encodes visual
observations for its reward signals: each image (channels first, uint8 scaled to [0, 1]) through
its "simple" convolutional encoder (8x8 stride 4 with 16 filters, 4x4 stride 2 with 32, Leaky ReLU),
the flattened maps and the vectors together into phi. Images are kept as uint8 in the buffer.

Use::

    envs = make_vec_env("boxpush2d/Explore-v0", n_envs=8)
    venv = CuriosityVecEnv(envs, {"strength": 0.02}, seed=0)
    PPO("MlpPolicy", venv).learn(100_000)

Wrap before any VecNormalize so that the normaliser sees the summed reward. Each env's Monitor (as
`make_vec_env` adds) sits inside, so `rollout/ep_rew_mean` stays the extrinsic return; the weighted
intrinsic reward of each step is in `info["reward/curiosity"]`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from boxpush2d.config import parse_model
from boxpush2d.errors import ConfigError
from boxpush2d.training.config import CuriosityConfig

# ML-Agents' scale of the ICM loss; Adam's steps ignore a constant factor except near its epsilon.
LOSS_MULTIPLIER = 10.0


def _mlp(n_in: int, hidden: int, n_out: int, out_act: bool) -> torch.nn.Sequential:
    """Linear-Swish-Linear(-Swish). ML-Agents' initialisation: He-normal for the layers followed by
    Swish, Glorot-uniform for a linear output; torch's default makes phi so small that the inverse
    model sits on a plateau for thousands of steps at lr 3e-4."""
    first, last = torch.nn.Linear(n_in, hidden), torch.nn.Linear(hidden, n_out)
    torch.nn.init.kaiming_normal_(first.weight)
    (torch.nn.init.kaiming_normal_ if out_act else torch.nn.init.xavier_uniform_)(last.weight)
    for layer in (first, last):
        torch.nn.init.zeros_(layer.bias)
    return torch.nn.Sequential(first, torch.nn.SiLU(), last, *([torch.nn.SiLU()] if out_act else []))


def _image_encoder(channels: int, height: int, width: int) -> tuple[torch.nn.Sequential, int]:
    """ML-Agents' "simple" visual encoder and the width of its flattened output."""
    net = torch.nn.Sequential(
        torch.nn.Conv2d(channels, 16, 8, stride=4),
        torch.nn.LeakyReLU(),
        torch.nn.Conv2d(16, 32, 4, stride=2),
        torch.nn.LeakyReLU(),
        torch.nn.Flatten(),
    )
    with torch.no_grad():
        width_out = int(net(torch.zeros(1, channels, height, width)).shape[1])
    return net, width_out


def observation_parts(space: spaces.Space) -> dict[str | None, tuple[tuple[int, ...], torch.dtype, bool]]:
    """Per observation part (None for a Box space, else each Dict key): (shape, buffer dtype, is an
    image). An image is a 3-D Box (channels, height, width) of at least 36 x 36 pixels."""
    if isinstance(space, spaces.Box):
        return {None: ((int(np.prod(space.shape)),), torch.float32, False)}
    if not isinstance(space, spaces.Dict):
        raise ConfigError([f"observation space: must be a Box or a Dict of Boxes, got {space}"], "ICM")
    parts: dict[str | None, tuple[tuple[int, ...], torch.dtype, bool]] = {}
    for key, sub in space.spaces.items():
        if not isinstance(sub, spaces.Box) or len(sub.shape) not in (1, 3):
            raise ConfigError(
                [f"observation space['{key}']: must be a vector Box or a channels-first image Box, got {sub}"], "ICM"
            )
        if len(sub.shape) == 3:
            if min(sub.shape[1:]) < 36:
                raise ConfigError([f"observation space['{key}']: images need 36 x 36 pixels or more, got {sub.shape}"],
                                  "ICM")  # fmt: skip
            dtype = torch.uint8 if sub.dtype == np.uint8 else torch.float32
            parts[key] = (tuple(int(v) for v in sub.shape), dtype, True)
        else:
            parts[key] = ((int(sub.shape[0]),), torch.float32, False)
    return parts


class ICM(torch.nn.Module):
    """Encoder, inverse and forward models for a Box or Dict (images and vectors) observation space
    and a Discrete, MultiDiscrete or Box action space. Discrete parts enter the forward model one-hot
    and are predicted with one cross-entropy per component; Box actions (rescaled to [-1, 1] when
    bounded) with squared error."""

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        encoding_size: int = 64,
        hidden_size: int = 256,
    ):
        super().__init__()
        self.parts = observation_parts(observation_space)
        if isinstance(action_space, spaces.Discrete):
            branches = [int(action_space.n)]
            start = np.array([action_space.start])
        elif isinstance(action_space, spaces.MultiDiscrete):
            branches = [int(n) for n in action_space.nvec.ravel()]
            start = action_space.start.ravel()
        elif isinstance(action_space, spaces.Box):
            branches = []
            low, high = action_space.low.ravel(), action_space.high.ravel()
            bounded = np.isfinite(low) & np.isfinite(high)
            # Unbounded components pass through unscaled (offset 0, scale 1).
            self.register_buffer("act_low", torch.as_tensor(np.where(bounded, low, -1.0)).float())
            self.register_buffer("act_high", torch.as_tensor(np.where(bounded, high, 1.0)).float())
        else:
            raise ConfigError([f"action space: must be Discrete, MultiDiscrete or Box, got {action_space}"], "ICM")
        self.branches = branches
        if branches:
            self.register_buffer("act_start", torch.as_tensor(start, dtype=torch.long))
        self.action_dim = len(branches) if branches else int(np.prod(action_space.shape))
        act_features = sum(branches) if branches else self.action_dim
        self.images = torch.nn.ModuleDict()
        features = 0
        for key, (shape, _, image) in self.parts.items():
            if image:
                self.images[key], width = _image_encoder(*shape)
                features += width
            else:
                features += shape[0]
        self.encoder = _mlp(features, encoding_size, encoding_size, out_act=True)
        self.inverse = _mlp(2 * encoding_size, hidden_size, act_features, out_act=False)
        self.forward_model = _mlp(encoding_size + act_features, hidden_size, encoding_size, False)

    def encode(self, obs: torch.Tensor | dict[str, torch.Tensor]) -> torch.Tensor:
        if not isinstance(obs, dict):
            return self.encoder(obs.reshape(len(obs), -1).float())
        features = []
        for key, (_, dtype, image) in self.parts.items():
            x = obs[key]
            if image:
                x = x.float() / 255.0 if dtype == torch.uint8 else x.float()
                features.append(self.images[key](x))
            else:
                features.append(x.reshape(len(x), -1).float())
        return self.encoder(torch.cat(features, dim=1))

    def _action_features(self, actions: torch.Tensor) -> torch.Tensor:
        """One-hot per discrete component, or the Box action in [-1, 1]: shape (batch, features)."""
        actions = actions.reshape(len(actions), -1)
        if not self.branches:
            return 2.0 * (actions.float() - self.act_low) / (self.act_high - self.act_low) - 1.0
        index = actions.long() - self.act_start
        return torch.cat(
            [torch.nn.functional.one_hot(index[:, k], n).float() for k, n in enumerate(self.branches)],
            dim=1,
        )

    def _errors(self, obs, actions, next_obs) -> tuple[torch.Tensor, torch.Tensor]:
        """(forward error per transition, inverse loss per transition)."""
        phi, phi_next = self.encode(obs), self.encode(next_obs)
        act = self._action_features(actions)
        predicted = self.forward_model(torch.cat([phi, act], dim=1))
        forward = 0.5 * ((phi_next - predicted) ** 2).sum(dim=1)
        out = self.inverse(torch.cat([phi, phi_next], dim=1))
        if not self.branches:
            inverse = ((out - act) ** 2).sum(dim=1)
        else:
            index = actions.reshape(len(actions), -1).long() - self.act_start
            logits = torch.split(out, self.branches, dim=1)
            inverse = sum(
                torch.nn.functional.cross_entropy(lg, index[:, k], reduction="none") for k, lg in enumerate(logits)
            )
        return forward, inverse

    def intrinsic_reward(self, obs, actions, next_obs) -> torch.Tensor:
        """0.5 * squared error of the forward model, summed over the encoding: shape (batch,)."""
        with torch.no_grad():
            return self._errors(obs, actions, next_obs)[0]

    def losses(self, obs, actions, next_obs) -> tuple[torch.Tensor, torch.Tensor]:
        """(forward loss, inverse loss), each a batch mean. As in ML-Agents, the forward loss also
        trains the encoder through phi(s_t+1); the inverse loss keeps phi from collapsing."""
        forward, inverse = self._errors(obs, actions, next_obs)
        return forward.mean(), inverse.mean()


def _copy(obs):
    """A copy of a vec env's observations: an array, or a dict of arrays (a Dict space)."""
    if isinstance(obs, dict):
        return {k: np.array(v, copy=True) for k, v in obs.items()}
    return np.array(obs, copy=True)


def _cloned(x):
    return {k: v.clone() for k, v in x.items()} if isinstance(x, dict) else x.clone()


class CuriosityVecEnv(VecEnvWrapper):
    """Adds `strength * intrinsic` to every reward of `venv` and trains an ICM on the transitions.

    Each step's weighted intrinsic reward is also written to `info["reward/curiosity"]`. Transitions
    that end an episode use `info["terminal_observation"]` (SB3 vec envs auto-reset). The ICM trains
    every `train_every` steps on minibatches from a ring buffer of the last `buffer_size`
    transitions. Given `seed`, the ICM's initial weights and its minibatches are deterministic; the
    global torch RNG is left as it was and torch's thread count is never touched.
    """

    def __init__(self, venv: VecEnv, config: CuriosityConfig | dict[str, Any] | None = None, seed: int = 0):
        super().__init__(venv)
        if not isinstance(config, CuriosityConfig):
            config = parse_model(CuriosityConfig, config or {}, source="curiosity config")
        self.config = config
        if config.buffer_size < venv.num_envs:
            raise ConfigError(
                [f"buffer_size: {config.buffer_size} is below the {venv.num_envs} transitions of one step"],
                "curiosity config",
            )
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            self.icm = ICM(venv.observation_space, venv.action_space, config.encoding_size)
        self.optimizer = torch.optim.Adam(self.icm.parameters(), lr=config.learning_rate)
        self.generator = torch.Generator().manual_seed(seed)
        n = config.buffer_size
        # one tensor per observation part (the key None for a Box space), images as uint8
        self._obs = {k: torch.zeros(n, *shape, dtype=dtype) for k, (shape, dtype, _) in self.icm.parts.items()}
        self._next_obs = {k: torch.zeros_like(v) for k, v in self._obs.items()}
        self._actions = torch.zeros(n, self.icm.action_dim)  # integers are exact in float32 here
        self._filled = self._cursor = 0
        self.num_steps = self.updates = 0  # vec-env steps seen, gradient steps taken
        self.intrinsic_mean = 0.0  # running mean of the unweighted intrinsic reward
        self._intrinsic_count = 0
        self.last_losses = (math.nan, math.nan)  # (forward, inverse) of the last gradient step
        self._last_obs: np.ndarray | dict[str, np.ndarray] | None = None
        self._pending_actions: np.ndarray | None = None

    # --- VecEnv API ---------------------------------------------------------------------------
    def reset(self):
        obs = self.venv.reset()
        self._last_obs = _copy(obs)
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._pending_actions = np.array(actions, copy=True)
        self.venv.step_async(actions)

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        if self._last_obs is None:
            raise RuntimeError("CuriosityVecEnv: call reset() before step()")
        next_obs = _copy(obs)
        for i in np.flatnonzero(dones):
            terminal = infos[i]["terminal_observation"]
            if isinstance(next_obs, dict):
                for k, part in next_obs.items():
                    part[i] = terminal[k]
            else:
                next_obs[i] = terminal
        batch = self._tensors(self._last_obs, self._pending_actions, next_obs)
        intrinsic = self.icm.intrinsic_reward(*batch).numpy()
        weighted = self._weight(intrinsic).astype(rewards.dtype)
        rewards = rewards + weighted
        for i, info in enumerate(infos):
            info["reward/curiosity"] = float(weighted[i])
        self._remember(intrinsic, *batch)
        self._last_obs = _copy(obs)
        self.num_steps += 1
        if self.num_steps % self.config.train_every == 0:
            self.train()
        return obs, rewards, dones, infos

    # --- curiosity ----------------------------------------------------------------------------
    def _tensors(self, obs, actions, next_obs) -> tuple[Any, torch.Tensor, Any]:
        """(obs, actions, next_obs) as the ICM takes them: a float tensor (n, features) for a Box
        space, a dict of tensors in the buffer's dtypes for a Dict."""
        n = len(actions)
        return self._observation(obs, n), torch.as_tensor(np.asarray(actions, np.float32).reshape(n, -1)), \
            self._observation(next_obs, n)  # fmt: skip

    def _observation(self, obs, n: int):
        parts = self.icm.parts
        if None in parts:
            return torch.as_tensor(np.asarray(obs, dtype=np.float32).reshape(n, -1))
        numpy_dtype = {torch.uint8: np.uint8, torch.float32: np.float32}
        return {k: torch.as_tensor(np.asarray(obs[k], dtype=numpy_dtype[dtype]).reshape(n, *shape))
                for k, (shape, dtype, _) in parts.items()}  # fmt: skip

    def _rows(self, store: dict, idx):
        """Rows idx of a buffer, in the form the ICM takes."""
        return store[None][idx] if None in store else {k: v[idx] for k, v in store.items()}

    def _weight(self, intrinsic: np.ndarray) -> np.ndarray:
        strength = self.config.strength
        if self.updates == 0 or strength == 0:
            return np.zeros_like(intrinsic)  # an untrained ICM's error is noise, not novelty
        # ML-Agents caps the weighted reward at 1 so that a surprise cannot swamp the task reward.
        return strength * np.minimum(intrinsic, 1.0 / strength)

    def intrinsic_reward(self, obs, actions, next_obs) -> np.ndarray:
        """The unweighted intrinsic reward of a batch of transitions under the current ICM."""
        return self.icm.intrinsic_reward(*self._tensors(obs, actions, next_obs)).numpy()

    def _remember(self, intrinsic: np.ndarray, obs, actions, next_obs) -> None:
        total = self._intrinsic_count + len(intrinsic)
        self.intrinsic_mean += (float(intrinsic.sum()) - len(intrinsic) * self.intrinsic_mean) / total
        self._intrinsic_count = total
        rows = (self._cursor + torch.arange(len(actions))) % self.config.buffer_size
        for store, batch in ((self._obs, obs), (self._next_obs, next_obs)):
            for k, part in batch.items() if isinstance(batch, dict) else ((None, batch),):
                store[k][rows] = part
        self._actions[rows] = actions
        self._cursor = int(rows[-1] + 1) % self.config.buffer_size
        self._filled = min(self._filled + len(actions), self.config.buffer_size)

    def train(self, gradient_steps: int | None = None) -> None:
        """Gradient steps on minibatches drawn uniformly from the buffer; by default `epochs` passes
        over the transitions collected in the last `train_every` steps."""
        cfg = self.config
        if self._filled == 0:
            return
        if gradient_steps is None:
            new = min(cfg.train_every * self.num_envs, self._filled)
            gradient_steps = cfg.epochs * math.ceil(new / cfg.batch_size)
        beta = cfg.forward_weight
        for _ in range(gradient_steps):
            idx = torch.randint(self._filled, (cfg.batch_size,), generator=self.generator)
            forward, inverse = self.icm.losses(self._rows(self._obs, idx), self._actions[idx],
                                               self._rows(self._next_obs, idx))  # fmt: skip
            loss = LOSS_MULTIPLIER * (beta * forward + (1.0 - beta) * inverse)
            self.optimizer.zero_grad()
            loss.backward()
            self.optimizer.step()
            self.updates += 1
            self.last_losses = (forward.item(), inverse.item())

    def stats(self) -> dict[str, float]:
        """Values to log, e.g. from a callback: `logger.record(k, v)` for each."""
        return {
            "curiosity/intrinsic_mean": self.intrinsic_mean,
            "curiosity/forward_loss": self.last_losses[0],
            "curiosity/inverse_loss": self.last_losses[1],
            "curiosity/updates": float(self.updates),
        }

    # --- checkpoints --------------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        n = self._filled
        return {
            "config": self.config.model_dump(),
            "icm": self.icm.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "generator": self.generator.get_state(),
            # a Box space's parts are plain tensors, as checkpoints before Dict spaces have them
            "buffer": (
                _cloned(self._rows(self._obs, slice(0, n))),
                self._actions[:n].clone(),
                _cloned(self._rows(self._next_obs, slice(0, n))),
            ),
            "counters": [self._cursor, self.num_steps, self.updates, self._intrinsic_count],
            "intrinsic_mean": self.intrinsic_mean,
            "last_losses": list(self.last_losses),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        saved = parse_model(CuriosityConfig, state["config"], source="curiosity checkpoint")
        if saved != self.config:
            differ = [k for k in CuriosityConfig.model_fields if getattr(saved, k) != getattr(self.config, k)]
            raise ConfigError(
                [
                    f"{k}: checkpoint has {getattr(saved, k)!r}, this wrapper {getattr(self.config, k)!r}"
                    for k in differ
                ],
                "curiosity checkpoint",
            )
        self.icm.load_state_dict(state["icm"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.generator.set_state(state["generator"])
        obs, actions, next_obs = state["buffer"]
        n = len(actions)
        for store, saved_part in ((self._obs, obs), (self._next_obs, next_obs)):
            for k, part in saved_part.items() if isinstance(saved_part, dict) else ((None, saved_part),):
                store[k][:n] = part
        self._actions[:n] = actions
        self._filled = n
        self._cursor, self.num_steps, self.updates, self._intrinsic_count = state["counters"]
        self.intrinsic_mean = state["intrinsic_mean"]
        self.last_losses = tuple(state["last_losses"])

    def save(self, path: str | Path) -> None:
        """Write the ICM, its optimizer, minibatch RNG, buffer and counters (not the envs)."""
        torch.save(self.state_dict(), path)

    def load(self, path: str | Path) -> None:
        """Restore what `save` wrote; the checkpoint's config must equal this wrapper's."""
        self.load_state_dict(torch.load(path, weights_only=True))

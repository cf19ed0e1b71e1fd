"""Observation normalisation that lives inside the policy, so a saved model carries it.

`RunningNorm` is an SB3 features extractor: (obs - mean) / sqrt(var + eps), clipped to +-`clip`.
Its mean, variance and count are torch buffers, so they are saved in `model.zip` with the weights,
restored by `--resume`, exported with the network, and applied by `predict` everywhere the model is
used (evaluation, animation) with no side file. `NormStats` updates them from each finished rollout,
and applies the update at the start of the next rollout: a rollout and the gradient steps on it
always see the same statistics (PPO's ratio compares log-probabilities under one normalisation).

Why boxpush2d needs it: the env normalises distances by the arena's diagonal (29 m on Push-v0's
floor), so the 0.1 m that decide where the agent touches the box arrive as 0.003; rescaled to unit
variance they are visible to the network.
"""

from __future__ import annotations

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

EPSILON = 1e-8


class RunningNorm(BaseFeaturesExtractor):
    """Flatten and standardise observations with statistics kept as buffers."""

    def __init__(self, observation_space: spaces.Box, clip: float = 5.0):
        dim = int(np.prod(observation_space.shape))
        super().__init__(observation_space, features_dim=dim)
        self.clip = float(clip)
        self.register_buffer("mean", torch.zeros(dim, dtype=torch.float64))
        self.register_buffer("var", torch.ones(dim, dtype=torch.float64))
        self.register_buffer("count", torch.zeros((), dtype=torch.float64))

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        x = observations.flatten(1).to(torch.float64)
        z = (x - self.mean) / torch.sqrt(self.var + EPSILON)
        return torch.clamp(z, -self.clip, self.clip).to(observations.dtype)

    @torch.no_grad()
    def update(self, batch: np.ndarray) -> None:
        """Fold a batch (rows of observations) into the running mean and variance (Chan et al.)."""
        x = torch.as_tensor(batch.reshape(batch.shape[0], -1), dtype=torch.float64)
        n = float(x.shape[0])
        if n == 0:
            return
        b_mean, b_var = x.mean(0), x.var(0, unbiased=False)
        total = self.count + n
        delta = b_mean - self.mean
        m2 = self.var * self.count + b_var * n + delta.square() * self.count * n / total
        self.mean.copy_(self.mean + delta * n / total)
        self.var.copy_(m2 / total)
        self.count.copy_(total)


def norm_layers(policy) -> list[RunningNorm]:
    """Every RunningNorm of a policy (one when actor and critic share the extractor, else two)."""
    return [m for m in policy.modules() if isinstance(m, RunningNorm)]


class NormStats(BaseCallback):
    """Fold each rollout's observations into the policy's RunningNorm before the next rollout."""

    def __init__(self):
        super().__init__()
        self._pending: np.ndarray | None = None

    def _on_rollout_end(self) -> None:
        obs = self.model.rollout_buffer.observations
        self._pending = np.asarray(obs).reshape(-1, *obs.shape[2:]).copy()

    def _on_rollout_start(self) -> None:
        if self._pending is None:
            return
        for layer in norm_layers(self.model.policy):
            layer.update(self._pending)
        self._pending = None

    def _on_step(self) -> bool:
        return True

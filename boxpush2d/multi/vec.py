"""Parameter sharing: every agent of M parallel envs is one slot of an SB3 VecEnv, so that one policy
(PPO's actor and critic) learns from all of them.

Slot e·K + k is agent k of env e; the M envs are the worlds of one batched core (boxpush2d.multi.core),
so that a decision of every agent of every env is one pass over the batch. An agent that retires (`retire: delivered`) reports done with its
episode's return; until its env's episode ends its slot then gives zero observations and rewards
("black death", as SuperSuit pads agents that left), and that padding is closed with a done when the
env resets, without an episode record, so that SB3's episode statistics count real agent episodes only.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from boxpush2d.multi import parallel_env
from boxpush2d.multi.core import MultiCore


class MultiAgentVecEnv(VecEnv):
    def __init__(self, task: str, n_envs: int, seed: int | None = 0, env_kwargs: dict[str, Any] | None = None):
        self.num_envs = 0  # get_attr asks before VecEnv sets it
        first = parallel_env(task, **dict(env_kwargs or {}))  # the config, checked, and the spaces
        self.core = MultiCore(first.config, n_envs)  # every agent of every env: one batch
        self.agent_names = list(first.possible_agents)
        self.k = len(self.agent_names)
        super().__init__(n_envs * self.k, first.observation_space(self.agent_names[0]),
                         first.action_space(self.agent_names[0]))  # fmt: skip
        first.close()
        self.n_worlds = n_envs
        self._env_seeds: list[int | None] = [None if seed is None else seed + e for e in range(n_envs)]
        self._obs = np.zeros((self.num_envs, *self.observation_space.shape), dtype=np.float32)
        self._ret = np.zeros(self.num_envs)
        self._len = np.zeros(self.num_envs, dtype=np.int64)
        self._padding = np.zeros(self.num_envs, dtype=bool)  # a retired agent's slot
        self._actions: np.ndarray | None = None
        self._names = np.array(self.agent_names * n_envs, dtype=object)

    def seed(self, seed: int | None = None):
        self._env_seeds = [None if seed is None else seed + e for e in range(self.n_worlds)]
        return self._env_seeds

    def _reset_env(self, e: int) -> None:
        if self._env_seeds[e] is not None:
            self.core.seed(e, self._env_seeds[e])
        self._env_seeds[e] = None  # later episodes continue the env's own RNG
        self.core.reset(e)
        sl = slice(e * self.k, (e + 1) * self.k)
        self._obs[sl] = self.core.obs[sl]
        self._ret[sl], self._len[sl], self._padding[sl] = 0.0, 0, False

    def reset(self) -> np.ndarray:
        for e in range(self.n_worlds):
            self._reset_env(e)
        return self._obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        core, k = self.core, self.k
        playing = core.playing.copy()
        actions = np.array(self._actions, dtype=core.mode.space.dtype)
        actions[~playing] = 0  # a retired agent's slot: its action is not used
        out = core.step(core.mode.check(actions, "agents"))
        rewards = np.where(playing, out["reward"], 0.0).astype(np.float32)
        self._obs[:] = np.where(playing[:, None], core.obs, 0.0)
        self._ret += np.where(playing, out["reward"], 0.0)
        self._len += playing
        dones = (out["terminated"] | out["truncated"]) & playing
        infos: list[dict[str, Any]] = [{"agent": a} for a in self._names]
        live = np.flatnonzero(playing)
        for s, info in zip(live.tolist(), core.infos(out, live), strict=True):
            infos[s].update(info)
        for s in np.flatnonzero(dones).tolist():
            info = infos[s]
            info["terminal_observation"] = self._obs[s].copy()
            info["TimeLimit.truncated"] = bool(out["truncated"][s] and not out["terminated"][s])
            info["episode"] = {"r": float(self._ret[s]), "l": int(self._len[s]), "t": 0.0}
            self._padding[s] = bool(core.playing[(s // k) * k : (s // k + 1) * k].any())  # its env goes on
        for e in np.flatnonzero(~core.playing.reshape(self.n_worlds, k).any(axis=1)).tolist():
            sl = slice(e * k, (e + 1) * k)
            pad = self._padding[sl] & ~dones[sl]
            for j in np.flatnonzero(pad):
                infos[e * k + j]["terminal_observation"] = np.zeros_like(self._obs[0])
            dones[sl] |= pad
            self._reset_env(e)
        return self._obs.copy(), rewards, dones, infos

    def close(self) -> None:
        self.core.close()

    # --- what SB3 asks of a VecEnv; the slots are agents, not envs with attributes of their own
    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        if attr_name == "render_mode":
            return [None] * len(self._get_indices(indices))
        raise AttributeError(f"MultiAgentVecEnv slots are agents; they have no attribute '{attr_name}' of their own")

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        raise AttributeError(f"MultiAgentVecEnv slots are agents; cannot set '{attr_name}'")

    def env_method(self, method_name: str, *args, indices=None, **kwargs) -> list[Any]:
        raise AttributeError(f"MultiAgentVecEnv slots are agents; they have no method '{method_name}'")

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False] * len(self._get_indices(indices))


__all__ = ["MultiAgentVecEnv"]

"""Parameter sharing: every agent of M parallel envs is one slot of an SB3 VecEnv, so that one policy
(PPO's actor and critic) learns from all of them.

Slot e·K + k is agent k of env e. An agent that retires (`retire: delivered`) reports done with its
episode's return; until its env's episode ends its slot then gives zero observations and rewards
("black death", as SuperSuit pads agents that left), and that padding is closed with a done when the
env resets, without an episode record, so that SB3's episode statistics count real agent episodes only.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from boxpush2d.multi import parallel_env


class MultiAgentVecEnv(VecEnv):
    def __init__(self, task: str, n_envs: int, seed: int | None = 0, env_kwargs: dict[str, Any] | None = None):
        self.num_envs = 0  # get_attr asks before VecEnv sets it
        self.envs = [parallel_env(task, **dict(env_kwargs or {})) for _ in range(n_envs)]
        first = self.envs[0]
        self.agent_names = list(first.possible_agents)
        self.k = len(self.agent_names)
        super().__init__(n_envs * self.k, first.observation_space(self.agent_names[0]),
                         first.action_space(self.agent_names[0]))  # fmt: skip
        self._env_seeds: list[int | None] = [None if seed is None else seed + e for e in range(n_envs)]
        self._obs = np.zeros((self.num_envs, *self.observation_space.shape), dtype=np.float32)
        self._ret = np.zeros(self.num_envs)
        self._len = np.zeros(self.num_envs, dtype=np.int64)
        self._padding = np.zeros(self.num_envs, dtype=bool)  # a retired agent's slot
        self._actions: np.ndarray | None = None

    def seed(self, seed: int | None = None):
        self._env_seeds = [None if seed is None else seed + e for e in range(len(self.envs))]
        return self._env_seeds

    def _reset_env(self, e: int) -> None:
        obs, _ = self.envs[e].reset(seed=self._env_seeds[e])
        self._env_seeds[e] = None  # later episodes continue the env's own RNG
        for k, a in enumerate(self.agent_names):
            self._obs[e * self.k + k] = obs[a]
        sl = slice(e * self.k, (e + 1) * self.k)
        self._ret[sl], self._len[sl], self._padding[sl] = 0.0, 0, False

    def reset(self) -> np.ndarray:
        for e in range(len(self.envs)):
            self._reset_env(e)
        return self._obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        n, k = self.num_envs, self.k
        rewards, dones = np.zeros(n, dtype=np.float32), np.zeros(n, dtype=bool)
        infos: list[dict[str, Any]] = [{} for _ in range(n)]
        for e, env in enumerate(self.envs):
            acts = {a: self._actions[e * k + j] for j, a in enumerate(self.agent_names) if a in env.agents}
            obs, rew, term, trunc, info = env.step(acts)
            for j, a in enumerate(self.agent_names):
                s = e * k + j
                infos[s] = {"agent": a}
                if a not in obs:  # retired earlier in this episode
                    self._obs[s] = 0.0
                    continue
                self._obs[s], rewards[s] = obs[a], rew[a]
                self._ret[s] += rew[a]
                self._len[s] += 1
                infos[s].update(info[a])
                if term[a] or trunc[a]:
                    dones[s] = True
                    infos[s]["terminal_observation"] = obs[a].copy()
                    infos[s]["TimeLimit.truncated"] = bool(trunc[a] and not term[a])
                    infos[s]["episode"] = {"r": float(self._ret[s]), "l": int(self._len[s]), "t": 0.0}
                    self._padding[s] = bool(env.agents)  # its env goes on without it
            if not env.agents:
                sl = slice(e * k, (e + 1) * k)
                pad = self._padding[sl] & ~dones[sl]
                for j in np.flatnonzero(pad):
                    infos[e * k + j]["terminal_observation"] = np.zeros_like(self._obs[0])
                dones[sl] |= pad
                self._reset_env(e)
        return self._obs.copy(), rewards, dones, infos

    def close(self) -> None:
        for env in self.envs:
            env.close()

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

"""Gymnasium envs of boxpush2d; `import boxpush2d` registers every id in ENV_IDS."""

import gymnasium as gym

from boxpush2d.envs.base import BoxPushEnv, EnvConfig
from boxpush2d.envs.tasks import TASKS

ENV_IDS = tuple(t.ENV_ID for t in TASKS)


def register_envs() -> None:
    for task in TASKS:
        if task.ENV_ID not in gym.registry:
            gym.register(
                id=task.ENV_ID,
                # the core with N = 1 (boxpush2d.envs.single); strings, so that importing boxpush2d
                # pulls in neither numba nor torch
                entry_point=f"boxpush2d.envs.single:{task.__name__}",
                vector_entry_point=f"boxpush2d.envs.vector:make_{task.__name__}",
            )


__all__ = ["ENV_IDS", "BoxPushEnv", "EnvConfig", "register_envs"]

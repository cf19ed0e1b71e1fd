"""The per-env implementation (the task class with its own Python step, pymunk-query rays and
observation parts): what `gymnasium.make` built before the single env became the core with N = 1,
kept as an independent reference for the core's tests."""

from boxpush2d.envs.base import BoxPushEnv
from boxpush2d.envs.core import task_class


def oracle(env_id: str, **kwargs) -> BoxPushEnv:
    return task_class(env_id)(**kwargs)

"""Several agents: boxpush2d's PettingZoo face.

`parallel_env(task="boxpush2d/PushCollab-v0", **kwargs)` gives a `pettingzoo.ParallelEnv`, `env(...)`
its AEC form (`pettingzoo.utils.parallel_to_aec`). MULTI_ENV_IDS are the registered multi-agent ids,
each with its defaults; keyword arguments override them (MultiConfig's fields).
"""

from __future__ import annotations

from typing import Any

from boxpush2d.config import unknown_name_message
from boxpush2d.errors import ConfigError

MULTI_ENV_SPECS: dict[str, dict[str, Any]] = {
    # ML-Agents' PushBlockCollab in small: one box that two agents must push together
    "boxpush2d/PushCollab-v0": {"scene": "push_collab", "scene_params": {"n_agents": 2, "needs": [2]}},
}
MULTI_ENV_IDS = tuple(MULTI_ENV_SPECS)
MULTI_ENV_SUMMARIES = {  # the README's table of multi-agent ids is written from these
    "boxpush2d/PushCollab-v0": "push a box that one agent cannot slide alone into the goal strip, together",
}
assert set(MULTI_ENV_SUMMARIES) == set(MULTI_ENV_IDS)


def _task_kwargs(task: str, kwargs: dict[str, Any]) -> dict[str, Any]:
    key = task if task.startswith("boxpush2d/") else f"boxpush2d/{task}"
    if key not in MULTI_ENV_SPECS:
        raise ConfigError([f"task: {unknown_name_message('multi-agent env id', task, list(MULTI_ENV_IDS))}"])
    base = dict(MULTI_ENV_SPECS[key])
    own = kwargs.get("scene", base["scene"]) == base["scene"]  # the task's scene_params are for its own scene
    params = {**(base["scene_params"] if own else {}), **kwargs.pop("scene_params", {})}
    return {**base, **kwargs, "scene_params": params}


def parallel_env(task: str = "boxpush2d/PushCollab-v0", **kwargs: Any):
    """The task as a PettingZoo ParallelEnv (boxpush2d.multi.parallel.MultiPushEnv)."""
    from boxpush2d.multi.parallel import MultiPushEnv

    return MultiPushEnv(**_task_kwargs(task, kwargs))


def env(task: str = "boxpush2d/PushCollab-v0", **kwargs: Any):
    """The task as a PettingZoo AEC env."""
    from pettingzoo.utils import parallel_to_aec

    return parallel_to_aec(parallel_env(task, **kwargs))


def is_multi(env_id: str) -> bool:
    return env_id in MULTI_ENV_IDS or f"boxpush2d/{env_id}" in MULTI_ENV_IDS


__all__ = ["MULTI_ENV_IDS", "MULTI_ENV_SPECS", "MULTI_ENV_SUMMARIES", "env", "is_multi", "parallel_env"]

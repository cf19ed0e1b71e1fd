"""The single env: the batched core with N = 1, the class `gymnasium.make(id)` builds for every task.

Description, Observation, Action, Reward, Termination:
    Exactly those of the task (boxpush2d.envs.tasks; each face carries its task's docstring).
    Stepping, sensing, rewards and observations are the core's (boxpush2d.envs.core.Core), the one
    implementation behind `gymnasium.make_vec(id, vectorization_mode="vector_entry_point")` as well.
Attributes:
    The world's slot of the core (an instance of the task class: its config, scene, World, sensors,
    weights, curriculum channel `set_parameters`, RNG `np_random`) answers every attribute the face
    does not hold itself, synchronised after each reset and step (world time, episode counters, the
    sensors' last rays), so that the renderer, the recorder and the animator's controllers read it
    as they read one env. `mode` is the core's action mode (its per-episode state, e.g. the
    continuous mode's speed, is the one that drives the agent).
Pickling:
    A pickled env is rebuilt from its kwargs and carries its cross-episode state (the RNG, a pending
    curriculum change, the energy normalisers); pymunk keeps no contact cache across a pickle, so a
    twin goes on from its next reset.
Registered ids:
    Every task id (boxpush2d.envs.tasks.TASKS): `gymnasium.make(id, **kwargs)`.
"""

from __future__ import annotations

import copy
from typing import Any, ClassVar

import gymnasium as gym

from boxpush2d.envs.base import BoxPushEnv
from boxpush2d.envs.tasks import TASKS


def _slot_attribute(name: str) -> property:
    """An attribute that the env reads and writes on its slot."""
    return property(lambda self: getattr(self.slot, name), lambda self, value: setattr(self.slot, name, value))


class SingleEnv(gym.Env):
    """One world of a task on the batched core (see the module docstring); a subclass per task sets TASK."""

    TASK: ClassVar[type[BoxPushEnv]]

    def __init__(self, **kwargs: Any):
        from boxpush2d.envs.core import Core  # numba and pymunk.batch only when an env is built

        self._kwargs = copy.deepcopy(kwargs)
        self.core = Core(self.TASK.ENV_ID, 1, kwargs)
        self.slot = self.core.slots[0]
        self.observation_space = self.core.observation_space
        self.action_space = self.core.action_space
        self.render_mode = self.core.render_mode

    # One RNG per env: the slot's, which draws the scenes. gym.Env defines these two, so __getattr__
    # never sees them: they are forwarded explicitly.
    _np_random = _slot_attribute("_np_random")
    _np_random_seed = _slot_attribute("_np_random_seed")

    @property
    def mode(self):
        return self.core.mode

    def __getattr__(self, name: str):
        slot = self.__dict__.get("slot")
        if slot is None or name.startswith("__"):
            raise AttributeError(name)
        return getattr(slot, name)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        (info,) = self.core.reset([0], [seed], options)
        self.core.sync()
        return self.core.observation_of(0), info

    def step(self, action):
        core = self.core
        out = core.step(core.mode.check(action), checked=True)  # refused as one env's action
        info = core.info_of(core.capture(), 0)
        core.sync()
        return (
            core.observation_of(0),
            float(out["reward"][0]),
            bool(out["terminated"][0]),
            bool(out["truncated"][0]),
            info,
        )

    def move_goal(self, goal):
        """Moves the running episode's goal (the same box and agent) without touching the world, and
        returns the observation with it (`Core.move_goal`)."""
        self.core.move_goal(0, goal)
        return self.core.observation_of(0)

    def render(self):
        return self.slot.render()

    def close(self) -> None:
        self.core.close()

    def __reduce__(self):
        slot = self.slot
        state = {"rng": slot._np_random, "seed": slot._np_random_seed, "config": slot.next_config(),
                 "energy": self.core.energy_norm, "spec": self.spec}  # fmt: skip
        return (_rebuild, (type(self), self._kwargs, state))


def _rebuild(cls: type[SingleEnv], kwargs: dict[str, Any], state: dict[str, Any]) -> SingleEnv:
    """A pickled env: built from its kwargs, with the state it carries across episodes."""
    env = cls(**kwargs)
    slot = env.slot
    slot._np_random, slot._np_random_seed = state["rng"], state["seed"]
    slot.schedule_config(state["config"])  # a curriculum's change, in effect from the next reset as before
    env.core.energy_norm = state["energy"]
    env.spec = state["spec"]
    return env


def _face(task: type[BoxPushEnv]) -> type[SingleEnv]:
    attrs = {"TASK": task, "__doc__": task.__doc__, "__module__": __name__, "metadata": task.metadata,
             "ENV_ID": task.ENV_ID, "DEFAULTS": task.DEFAULTS, "DEFAULT_PRESET": task.DEFAULT_PRESET}  # fmt: skip
    return type(task.__name__, (SingleEnv,), attrs)


SINGLE_ENVS: dict[str, type[SingleEnv]] = {}
for _task in TASKS:  # PushEnv, PushDenseEnv, ...: the entry points gymnasium.make builds
    globals()[_task.__name__] = SINGLE_ENVS[_task.ENV_ID] = _face(_task)

__all__ = ["SINGLE_ENVS", "SingleEnv"]

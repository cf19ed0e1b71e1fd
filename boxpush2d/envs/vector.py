"""Vector faces of the batched core: a gymnasium VectorEnv and a stable-baselines3 VecEnv.

Description:
    `BatchedVectorEnv` (a `gymnasium.vector.VectorEnv`) and `BatchedVecEnv` (a stable-baselines3
    `VecEnv`) hold one :class:`boxpush2d.envs.core.Core` of N worlds of a registered task: one
    implementation steps, senses, rewards and observes all N at once.
Observation, Action, Reward, Termination:
    Exactly those of the task (see its docstring), batched: observations (N, dim) float32,
    rewards (N,), terminations and truncations (N,) bool. Actions outside the action space are
    refused with a ValueError that names the env, the value and the space; the envs stay usable.
Infos:
    `BatchedVectorEnv` gives gymnasium's vector layout (an array per key and its `_key` mask),
    built from the core's arrays. `BatchedVecEnv` gives SB3's list of dicts: `is_success`,
    `TimeLimit.truncated`, and at an episode's end `terminal_observation` and (with `monitor=True`,
    the default) `episode` as SB3's Monitor writes it, are in each dict; the other keys of the
    task's info (every `reward/<name>`, contacts, energy, ...) are filled in when a dict is first
    asked for one of them (a key the task's info cannot hold, such as the "episode" SB3 looks up
    in every info every step, is answered without filling), and the list's `reward_terms` holds
    every term as (values, mask) arrays for readers of all envs at once (the trainer's per-term means;
    its `own_terms` says whether a wrapper also wrote a `reward/<name>` into the dicts). A step costs
    one dict per env and no Python call per env until someone reads a task key.
Autoreset and seeding:
    `BatchedVectorEnv` follows gymnasium 1.x: next-step autoreset by default (`autoreset_mode`
    may also be "same_step", which adds `final_obs` / `final_info` to infos, or "disabled", with
    `options={"reset_mask": ...}`); `reset(seed=s)` resets env i with seed s + i, so env i behaves
    as a single env reset with seed s + i. `BatchedVecEnv` follows SB3: reset inside `step_wait`,
    `seed(s)` for the next reset.
Registered ids:
    Every task id: `gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from stable_baselines3.common.vec_env import VecEnv

from boxpush2d.envs.core import Core
from boxpush2d.envs.tasks import TASKS


# --------------------------------------------------------------------------------------------
# Infos in gymnasium's vector layout
# --------------------------------------------------------------------------------------------
def _column(n: int, pairs: Sequence[tuple[int, Any]], ordered: bool) -> np.ndarray:
    """One key's values as `VectorEnv._add_info` stores them: the first value fixes the dtype."""
    first = pairs[0][1]
    if type(first) in (int, float, bool) or issubclass(type(first), np.number):
        if ordered and len(pairs) == n:  # env k gave the k-th value
            return np.array([v for _, v in pairs], dtype=type(first))
        array = np.zeros(n, dtype=type(first))
    elif isinstance(first, np.ndarray):
        array = np.zeros((n, *first.shape), dtype=first.dtype)
    else:
        array = np.full(n, None, dtype=object)
    for i, v in pairs:
        array[i] = v
    return array


def batch_infos(n: int, items: Sequence[tuple[int, dict[str, Any]]]) -> dict[str, Any]:
    """Infos in gymnasium's vector layout, as `VectorEnv._add_info` builds them env by env in the
    order of `items` ((env index, info) pairs): an array per key and a boolean mask `_key`; dict
    values nest; `final_obs` is an object array."""
    ordered = [i for i, _ in items] == list(range(n))
    columns: dict[str, list[tuple[int, Any]]] = {}
    for i, info in items:
        for key, value in info.items():
            columns.setdefault(key, []).append((i, value))
    out: dict[str, Any] = {}
    everyone = np.ones(n, dtype=np.bool_)
    for key, pairs in columns.items():
        if key == "final_obs":
            array = np.full(n, None, dtype=object)
            for i, v in pairs:
                array[i] = v
        elif isinstance(pairs[0][1], dict):
            array = batch_infos(n, pairs)
        else:
            array = _column(n, pairs, ordered)
        if len(pairs) == n:
            mask = everyone.copy()
        else:
            mask = np.zeros(n, dtype=np.bool_)
            mask[[i for i, _ in pairs]] = True
        out[key], out[f"_{key}"] = array, mask
    return out


def step_infos(core: Core, mask: np.ndarray) -> dict[str, Any]:
    """The core's last step infos of the envs in `mask`, in the vector layout (as _add_info would
    build them from the envs' own dicts: numbers zero and objects None where masked out)."""
    cap = core.capture()
    arrays = core.info_arrays(cap)
    out: dict[str, Any] = {}
    everyone = bool(mask.all())
    for key, values in arrays.items():
        if key.startswith("reward/"):
            term = key[7:]
            m = None if everyone and core.term_everywhere[term] else mask & core.term_mask[term]
        elif key == "box_outside":
            m = mask & cap["outside_goal"]
        else:
            m = None if everyone else mask
        if m is None:  # the common case: every env has the key, no mask to apply
            out[key], out[f"_{key}"] = values.copy(), mask.copy()
            continue
        if not m.any():
            continue
        if values.dtype == object:
            col = np.full(core.n, None, dtype=object)
            col[m] = values[m]
        else:
            col = np.where(m, values, np.zeros((), dtype=values.dtype))
        out[key], out[f"_{key}"] = col, m.copy()
    return out


def merge_infos(n: int, base: dict[str, Any], items: Sequence[tuple[int, dict[str, Any]]]) -> dict[str, Any]:
    """`base` (vector layout) with the per-env dicts of `items` added, as _add_info adds them."""
    if not items:
        return base
    extra = batch_infos(n, items)
    for key in [k for k in extra if not k.startswith("_")]:
        if key not in base:
            base[key], base[f"_{key}"] = extra[key], extra[f"_{key}"]
            continue
        m = extra[f"_{key}"]
        base[key][m] = extra[key][m]
        base[f"_{key}"] = base[f"_{key}"] | m
    return base


# --------------------------------------------------------------------------------------------
# gymnasium
# --------------------------------------------------------------------------------------------
class BatchedVectorEnv(VectorEnv):
    """A gymnasium VectorEnv of N envs of `env_id` (see the module docstring)."""

    def __init__(
        self,
        env_id: str,
        num_envs: int = 1,
        autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
        copy: bool = True,
        **env_kwargs: Any,
    ):
        self.core = Core(env_id, num_envs, env_kwargs)
        self.envs = self.core.slots
        self.num_envs = num_envs
        self.copy = copy
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        self.metadata = {**self.core.metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = self.core.render_mode
        self.single_observation_space = self.core.observation_space
        self.single_action_space = self.core.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._autoreset_envs = np.zeros(num_envs, dtype=np.bool_)

    def _out(self) -> np.ndarray:
        return self.core.observations(self.copy)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None):
        n = self.num_envs
        if seed is None:
            seed = [None] * n
        elif isinstance(seed, int):
            seed = [seed + i for i in range(n)]
        if len(seed) != n:
            raise ValueError(
                f"If seeds are passed as a list the length must match num_envs={n} but got length={len(seed)}."
            )
        mask = np.ones(n, dtype=np.bool_)
        if options is not None and "reset_mask" in options:
            options = dict(options)
            mask = options.pop("reset_mask")
            if not isinstance(mask, np.ndarray) or mask.shape != (n,) or mask.dtype != np.bool_ or not mask.any():
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({n},) with a True value")
        self._autoreset_envs[mask] = False
        idx = np.flatnonzero(mask)
        infos = self.core.reset(idx, [seed[i] for i in idx], options)
        return self._out(), batch_infos(n, list(zip(idx.tolist(), infos, strict=True)))

    def step(self, actions):
        core, n, mode = self.core, self.num_envs, self.autoreset_mode
        pending = self._autoreset_envs.copy()
        if mode == AutoresetMode.DISABLED and pending.any():
            raise RuntimeError(f"env {int(np.flatnonzero(pending)[0])} is done: reset it "
                               "(options={'reset_mask': ...}) before stepping")  # fmt: skip
        active = ~pending
        out = core.step(actions, active)
        rewards = np.where(active, out["reward"], 0.0)
        terminated, truncated = out["terminated"].copy(), out["truncated"].copy()
        done = terminated | truncated
        if mode == AutoresetMode.SAME_STEP and done.any():
            final = step_infos(core, done)
            infos = step_infos(core, active & ~done)
            final_obs = np.full(n, None, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = core.observation_of(i)
            idx = np.flatnonzero(done)
            resets = core.reset(idx)
            items = [(int(i), {**info, "final_obs": final_obs[i]}) for i, info in zip(idx, resets, strict=True)]
            infos = merge_infos(n, infos, items)
            infos["final_info"], infos["_final_info"] = final, done.copy()
        else:
            infos = step_infos(core, active)
            if pending.any():
                idx = np.flatnonzero(pending)
                infos = merge_infos(n, infos, list(zip(idx.tolist(), core.reset(idx), strict=True)))
        self._autoreset_envs = done if mode != AutoresetMode.SAME_STEP else np.zeros(n, dtype=np.bool_)
        return self._out(), rewards, terminated, truncated, infos

    def render(self) -> tuple[Any, ...]:
        self.core.sync()
        return tuple(env.render() for env in self.envs)

    def close_extras(self, **kwargs: Any) -> None:
        self.core.close()

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        self.core.sync()
        out = []
        for env in self.envs:
            attr = env.get_wrapper_attr(name)
            out.append(attr(*args, **kwargs) if callable(attr) else attr)
        return tuple(out)

    def get_attr(self, name: str) -> tuple[Any, ...]:
        return self.call(name)

    def set_attr(self, name: str, values: Any) -> None:
        if not isinstance(values, list | tuple):
            values = [values] * self.num_envs
        if len(values) != self.num_envs:
            raise ValueError(f"set_attr needs {self.num_envs} values, got {len(values)}")
        for env, value in zip(self.envs, values, strict=True):
            env.set_wrapper_attr(name, value)


# --------------------------------------------------------------------------------------------
# stable-baselines3
# --------------------------------------------------------------------------------------------
# The keys the task's info may hold besides `reward/<name>` (Core.info_of): a key outside them (SB3
# asks every info for "episode" every step) is answered without building the info.
TASK_INFO_KEYS = frozenset(("is_success", "contacts_began", "touching", "energy", "episode_energy", "goal_distance",
                            "orientation_error", "collisions", "targets", "time", "zone", "box_outside"))  # fmt: skip
# Set when they exist (every step, or at an episode's end), never by the fill: SB3 and the trainer
# look these up in every info every step, and each look-up is a plain dict look-up.
EAGER_KEYS = frozenset(("is_success", "TimeLimit.truncated", "episode", "terminal_observation"))

_get, _has, _set = dict.get, dict.__contains__, dict.__setitem__


def _may_be_lazy(key) -> bool:
    return key in TASK_INFO_KEYS or (isinstance(key, str) and key.startswith("reward/"))


def _is_term(key) -> bool:
    return isinstance(key, str) and key.startswith("reward/")


class StepSource:
    """One step's infos in arrays (the core and its capture), shared by that step's StepInfos;
    `own_terms` is set when a wrapper writes a `reward/<name>` into one of them."""

    __slots__ = ("cap", "core", "own_terms")

    def __init__(self, core: Core, cap: dict[str, Any]):
        self.core, self.cap, self.own_terms = core, cap, False


class StepInfo(dict):
    """One env's info: the keys SB3 reads now, the rest of the task's info when first asked for.
    Built by `dict`'s own constructor (the eager keys), then given its source and index: no Python
    call per env."""

    __slots__ = ("_i", "_lazy", "_src")

    def _full(self) -> StepInfo:
        if self._lazy is None:
            filled = {k: v for k, v in self._src.core.info_of(self._src.cap, self._i).items() if not _has(self, k)}
            dict.update(self, filled)
            self._lazy = frozenset(filled)
        return self

    def attach(self, src: StepSource, i: int) -> None:
        """Make this (eager) info env i's of the step `src` holds."""
        self._src, self._i, self._lazy = src, i, None

    @classmethod
    def filled(cls, data: dict[str, Any], lazy: frozenset[str], src: StepSource, i: int) -> StepInfo:
        """Env i's info already filled: `data` (as `copy()` gives it), of which `lazy` are the task's
        keys (the rest as `own_items()` gives them)."""
        info = cls(data)
        info._src, info._i, info._lazy = src, i, lazy
        return info

    def own_items(self) -> list[tuple[str, Any]]:
        """The keys set eagerly or by a wrapper (not the lazily filled task info)."""
        lazy = self._lazy or ()
        return [(k, v) for k, v in dict.items(self) if k not in lazy]

    def __getitem__(self, key):
        if self._lazy is None and key not in EAGER_KEYS and not _has(self, key) and _may_be_lazy(key):
            self._full()
        return dict.__getitem__(self, key)

    def get(self, key, default=None):
        if self._lazy is None and key not in EAGER_KEYS and not _has(self, key) and _may_be_lazy(key):
            self._full()
        return _get(self, key, default)

    def __contains__(self, key):
        return _has(self, key) or (self._lazy is None and _may_be_lazy(key) and _has(self._full(), key))

    def __setitem__(self, key, value):
        if _is_term(key):
            self._src.own_terms = True
        _set(self, key, value)

    def update(self, *args, **kwargs):
        other = dict(*args, **kwargs)
        if any(_is_term(k) for k in other):
            self._src.own_terms = True
        dict.update(self, other)

    def setdefault(self, key, default=None):
        if key not in self:
            self[key] = default
        return dict.__getitem__(self, key)

    def __ior__(self, other):
        self.update(other)
        return self

    def __iter__(self):
        return dict.__iter__(self._full())

    def __len__(self):
        return dict.__len__(self._full())

    def __eq__(self, other):
        return dict.__eq__(self._full(), other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self):
        return dict.__repr__(self._full())

    def keys(self):
        return dict.keys(self._full())

    def items(self):
        return dict.items(self._full())

    def values(self):
        return dict.values(self._full())

    def copy(self):
        return dict(self._full())

    def pop(self, key, *default):
        return dict.pop(self._full(), key, *default)

    def __reduce__(self):
        return (dict, (dict(self._full()),))


class StepInfos(list):
    """SB3's list of per-env infos, plus `reward_terms`: {"reward/<name>": (values, mask)} over envs,
    and `own_terms`: whether a wrapper wrote a `reward/<name>` into the dicts (readers of every env's
    terms then read those from the dicts, `StepInfo.own_items`)."""

    reward_terms: dict[str, tuple[np.ndarray, np.ndarray]]

    @property
    def own_terms(self) -> bool:
        return bool(self) and self[0]._src.own_terms  # one source for the step's infos


class BatchedVecEnv(VecEnv):
    """An SB3 VecEnv of N envs of `env_id` on the batched core, a drop-in for `make_vec_env`'s
    DummyVecEnv of Monitor-wrapped envs (see the module docstring)."""

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        env_kwargs: dict[str, Any] | None = None,
        monitor: bool = True,
        place: tuple[int, int] | None = None,
    ):
        self.core = Core(env_id, num_envs, env_kwargs, place)  # place: Core's, for a worker's shard
        self.envs = self.core.slots
        self.monitor = monitor
        super().__init__(num_envs, self.core.observation_space, self.core.action_space)
        self.metadata = self.core.metadata
        self.actions: np.ndarray | None = None
        self._returns = np.zeros(num_envs)
        self._lengths = np.zeros(num_envs, dtype=np.int64)
        self._t_start = time.time()

    def reset(self):
        n = self.num_envs
        groups: dict[str, list[int]] = {}  # envs with the same options reset together
        for i in range(n):
            groups.setdefault(repr(self._options[i] or None), []).append(i)
        for idx in groups.values():
            options = self._options[idx[0]] or None
            for i, info in zip(idx, self.core.reset(idx, [self._seeds[i] for i in idx], options), strict=True):
                self.reset_infos[i] = info
        self._returns[:] = 0.0
        self._lengths[:] = 0
        self._reset_seeds()
        self._reset_options()
        return self.core.observations()

    def step_async(self, actions: np.ndarray) -> None:
        self.actions = actions

    def step_wait(self):
        core = self.core
        out = core.step(self.actions)
        rewards = out["reward"].astype(np.float32)
        terminated, truncated = out["terminated"], out["truncated"]
        dones = terminated | truncated
        success = out["success"].tolist()
        cut = (truncated & ~terminated).tolist()
        src = StepSource(core, core.capture())
        # dict's own constructor per env, then three slot stores: no Python call per env
        eager = ({"is_success": s, "TimeLimit.truncated": c} for s, c in zip(success, cut, strict=True))
        infos = StepInfos(map(StepInfo, eager))
        for i, info in enumerate(infos):
            info.attach(src, i)
        if self.monitor:  # as stable_baselines3.common.monitor.Monitor: Python floats summed in order
            self._returns += out["reward"]
            self._lengths += 1
        done_idx = np.flatnonzero(dones)
        if len(done_idx):
            now = round(time.time() - self._t_start, 6)
            for i in done_idx:
                info = infos[i]._full()
                if self.monitor:
                    episode = {"r": round(float(self._returns[i]), 6), "l": int(self._lengths[i]), "t": now}
                    dict.__setitem__(info, "episode", episode)
                dict.__setitem__(info, "terminal_observation", core.observation_of(i))
            for i, reset_info in zip(done_idx, core.reset(done_idx), strict=True):
                self.reset_infos[i] = reset_info
            self._returns[done_idx] = 0.0
            self._lengths[done_idx] = 0
        infos.reward_terms = {f"reward/{k}": (v, core.term_mask[k]) for k, v in out["parts"].items()}
        return core.observations(), rewards, dones, infos

    def close(self) -> None:
        self.core.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        if self.render_mode != "rgb_array":
            return [None for _ in self.envs]
        self.core.sync()
        return [env.render() for env in self.envs]

    def _targets(self, indices) -> list[Any]:
        return [self.envs[int(i)] for i in self._get_indices(indices)]

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        self.core.sync()
        return [getattr(env, attr_name) for env in self._targets(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        for env in self._targets(indices):
            setattr(env, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        self.core.sync()
        return [getattr(env, method_name)(*method_args, **method_kwargs) for env in self._targets(indices)]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices=None) -> list[bool]:
        from stable_baselines3.common.monitor import Monitor

        wrapped = self.monitor and issubclass(Monitor, wrapper_class)
        return [wrapped for _ in self._get_indices(indices)]


def make_batched_vec_env(
    env_id: str,
    n_envs: int = 1,
    seed: int | None = None,
    env_kwargs: dict[str, Any] | None = None,
    workers: int = 1,
) -> VecEnv:
    """`stable_baselines3.common.env_util.make_vec_env(env_id, n_envs, seed, env_kwargs=...)`, batched:
    env i's first reset uses seed + i and its action space is seeded with seed + i. `workers` > 1
    shards the N envs over that many processes (boxpush2d.envs.workers.ShardedVecEnv), with the same
    results."""
    if workers > 1:
        from boxpush2d.envs.workers import ShardedVecEnv

        venv = ShardedVecEnv(env_id, n_envs, workers, seed=seed, env_kwargs=env_kwargs)
        if seed is not None:
            venv.seed(seed)
        return venv
    venv = BatchedVecEnv(env_id, n_envs, env_kwargs)
    if seed is not None:
        for i, env in enumerate(venv.envs):
            env.action_space.seed(seed + i)
        venv.seed(seed)
    return venv


# --------------------------------------------------------------------------------------------
# Entry points: `gym.register(..., vector_entry_point=VECTOR_ENTRY_POINTS[id])`
# --------------------------------------------------------------------------------------------
def _creator(env_id: str) -> Callable[..., BatchedVectorEnv]:
    def make(num_envs: int = 1, **kwargs: Any) -> BatchedVectorEnv:
        return BatchedVectorEnv(env_id, num_envs, **kwargs)

    make.__doc__ = f"The batched vector env of {env_id} (gymnasium.make_vec's vector_entry_point)."
    return make


VECTOR_ENTRY_POINTS: dict[str, str] = {}
for _task in TASKS:  # make_PushEnv, make_PushDenseEnv, ...: importable by name, one per task
    globals()[f"make_{_task.__name__}"] = _creator(_task.ENV_ID)
    VECTOR_ENTRY_POINTS[_task.ENV_ID] = f"{__name__}:make_{_task.__name__}"

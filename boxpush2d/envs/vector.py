"""Batched vector envs: N boxpush2d envs in one process, sensing and observations done for all at once.

Description:
    `BatchedVectorEnv` (a `gymnasium.vector.VectorEnv`) and `BatchedVecEnv` (a stable-baselines3
    `VecEnv`) hold N instances of a registered task. Each instance keeps its own scene generation,
    physics stepping, reward terms, termination and info (the reference code, unchanged); only its
    per-env sensing and observation assembly are replaced: after all envs have stepped, every body
    state is read with `pymunk.batch`, the rays of every sensor of every env are cast by one
    compiled kernel (:mod:`boxpush2d.physics.raycast`) and the observation parts are computed with
    numpy over the batch. A part without a batched version falls back to its per-env reader.
Observation, Action, Reward, Termination:
    Exactly those of the task (see its docstring), batched: observations (N, dim) float32,
    rewards (N,), terminations and truncations (N,) bool.
Autoreset and seeding:
    `BatchedVectorEnv` follows gymnasium 1.x: next-step autoreset by default (`autoreset_mode`
    may also be "same_step", which adds `final_obs` / `final_info` to infos, or "disabled", with
    `options={"reset_mask": ...}`); `reset(seed=s)` resets env i with seed s + i, so env i behaves
    as a single env reset with seed s + i. `BatchedVecEnv` follows SB3: reset inside `step_wait`,
    `infos[i]["terminal_observation"]`, `infos[i]["TimeLimit.truncated"]`, `seed(s)` for the next
    reset, and (with `monitor=True`, the default) `infos[i]["episode"]` as SB3's Monitor writes it.
Registered ids:
    Every task id: `gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")`
    once the id is registered with `vector_entry_point=VECTOR_ENTRY_POINTS[id]`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.envs.registration import load_env_creator
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numba import njit
from stable_baselines3.common.vec_env import VecEnv

from boxpush2d.envs.base import BoxPushEnv
from boxpush2d.envs.observations import PARTS, VELOCITY_BOUND
from boxpush2d.envs.tasks import TASKS
from boxpush2d.physics.raycast import BodyStates, RayBatch

SENSOR_KEYS = ("agent", "box")


# --------------------------------------------------------------------------------------------
# The envs held: the task's own code, observed from outside
# --------------------------------------------------------------------------------------------
class _ObservedOutside:
    """Mixin: the batch observes these envs, so their own `_observe` does nothing."""

    def _observe(self):
        return None


_CLASSES: dict[type, type] = {}


def batched_class(task: type[BoxPushEnv]) -> type[BoxPushEnv]:
    """The task class with its per-env observation left to the batch (its only change)."""
    if task not in _CLASSES:
        _CLASSES[task] = type(f"Batched{task.__name__}", (_ObservedOutside, task), {"__module__": __name__})
    return _CLASSES[task]


def _task_class(env_id: str) -> type[BoxPushEnv]:
    spec = gym.spec(env_id)
    cls = load_env_creator(spec.entry_point) if isinstance(spec.entry_point, str) else spec.entry_point
    if not (isinstance(cls, type) and issubclass(cls, BoxPushEnv)):
        raise ValueError(f"{env_id}: the batched vector env needs a BoxPushEnv task, not {cls!r}")
    return cls


# --------------------------------------------------------------------------------------------
# Observation parts over the batch: one compiled pass, each part the formula of its per-env
# reader in envs/observations.py (the equivalence tests hold them to it)
# --------------------------------------------------------------------------------------------
GEOMETRIC_PARTS = (
    "goal_in_box",
    "orientation",
    "box_in_agent",
    "boxes_in_agent",
    "goal_in_agent",
    "agent_velocity",
    "box_position",
    "box_size",
)
RAY_PARTS = {"agent_rays": "agent", "box_rays": "box"}


@njit(cache=True)
def _wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


@njit(cache=True)
def assemble(idx, codes, cols, state, agent_row, box_row, orient_row, box_rows, n_boxes, goal, diag, arena,
             box_size, limits, goal_angle, symmetric, has_orient, bound, out):  # fmt: skip
    """Write the geometric parts (codes index GEOMETRIC_PARTS; cols: first column) of envs idx
    into out[k] for k, e in enumerate(idx); state[e, row] is (x, y, angle, vx, vy, omega)."""
    for k in range(idx.shape[0]):
        e = idx[k]
        ax = state[e, agent_row[e], 0]
        ay = state[e, agent_row[e], 1]
        aa = state[e, agent_row[e], 2]
        bx = state[e, box_row[e], 0]
        by = state[e, box_row[e], 1]
        ba = state[e, box_row[e], 2]
        ca = math.cos(aa)
        sa = math.sin(aa)
        d = diag[e]
        for p in range(codes.shape[0]):
            c = cols[p]
            code = codes[p]
            if code == 0:  # goal_in_box: the goal in the box frame / diagonal
                cb = math.cos(ba)
                sb = math.sin(ba)
                dx = goal[e, 0] - bx
                dy = goal[e, 1] - by
                out[k, c] = (cb * dx + sb * dy) / d
                out[k, c + 1] = (-sb * dx + cb * dy) / d
            elif code == 1:  # orientation: (sin, cos) of phi
                phi = 0.0
                if has_orient[e]:
                    phi = _wrap(goal_angle[e] - state[e, orient_row[e], 2])
                    if symmetric[e]:
                        phi = _wrap(2.0 * phi) / 2.0
                out[k, c] = math.sin(phi)
                out[k, c + 1] = math.cos(phi)
            elif code == 2:  # box_in_agent: the box in the agent frame / diagonal, relative heading
                dx = bx - ax
                dy = by - ay
                out[k, c] = (ca * dx + sa * dy) / d
                out[k, c + 1] = (-sa * dx + ca * dy) / d
                out[k, c + 2] = math.sin(ba - aa)
                out[k, c + 3] = math.cos(ba - aa)
            elif code == 3:  # boxes_in_agent: every box in the agent frame / diagonal
                for j in range(n_boxes):
                    dx = state[e, box_rows[e, j], 0] - ax
                    dy = state[e, box_rows[e, j], 1] - ay
                    out[k, c + 2 * j] = (ca * dx + sa * dy) / d
                    out[k, c + 2 * j + 1] = (-sa * dx + ca * dy) / d
            elif code == 4:  # goal_in_agent
                dx = goal[e, 0] - ax
                dy = goal[e, 1] - ay
                out[k, c] = (ca * dx + sa * dy) / d
                out[k, c + 1] = (-sa * dx + ca * dy) / d
            elif code == 5:  # agent_velocity: in the agent frame / its limits, clipped
                vx = state[e, agent_row[e], 3]
                vy = state[e, agent_row[e], 4]
                fwd = ca * vx + sa * vy
                left = -sa * vx + ca * vy
                out[k, c] = min(max(fwd / limits[e, 0], -bound), bound)
                out[k, c + 1] = min(max(left / limits[e, 0], -bound), bound)
                out[k, c + 2] = min(max(state[e, agent_row[e], 5] / limits[e, 1], -bound), bound)
            elif code == 6:  # box_position / arena size
                out[k, c] = bx / arena[e, 0]
                out[k, c + 1] = by / arena[e, 1]
            elif code == 7:  # box_size / diagonal
                out[k, c] = box_size[e, 0] / d
                out[k, c + 1] = box_size[e, 1] / d


# --------------------------------------------------------------------------------------------
# The batch: N envs, their states, rays and observations
# --------------------------------------------------------------------------------------------
class EnvBatch:
    """N instances of one task, stepped one by one and observed all at once."""

    def __init__(self, env_id: str, num_envs: int, env_kwargs: dict[str, Any] | None = None):
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        self.env_id = env_id
        self.n = num_envs
        cls = batched_class(_task_class(env_id))
        kwargs = {**gym.spec(env_id).kwargs, **(env_kwargs or {})}
        self.envs: list[BoxPushEnv] = [cls(**kwargs) for _ in range(num_envs)]
        env0 = self.envs[0]
        cfg = env0.config
        self.observation_space = env0.observation_space
        self.action_space = env0.action_space
        self.parts = tuple(cfg.observation)
        sizes = [PARTS[p].size(env0) for p in self.parts]
        edges = np.cumsum([0, *sizes])
        slices = [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]
        geometric = [(GEOMETRIC_PARTS.index(p), sl.start) for p, sl in zip(self.parts, slices, strict=True)
                     if p in GEOMETRIC_PARTS]  # fmt: skip
        self._codes = np.array([c for c, _ in geometric], dtype=np.int64)
        self._cols = np.array([c for _, c in geometric], dtype=np.int64)
        self._ray_parts = [(RAY_PARTS[p], sl) for p, sl in zip(self.parts, slices, strict=True) if p in RAY_PARTS]
        # parts without a batched reader (added to envs/observations.py later): their per-env reader
        self._other_parts = [
            (p, sl) for p, sl in zip(self.parts, slices, strict=True) if p not in GEOMETRIC_PARTS and p not in RAY_PARTS
        ]
        self.low, self.high = env0._low, env0._high
        self.sensor_keys = [k for k in SENSOR_KEYS if getattr(cfg.sensors, k) is not None]
        self.rays = RayBatch(num_envs, [getattr(cfg.sensors, k) for k in self.sensor_keys])
        self.history = {}  # per sensor: env x stack x frame, oldest frame first
        for k in self.sensor_keys:
            sc = getattr(cfg.sensors, k)
            self.history[k] = np.zeros((num_envs, sc.stack, sc.count * sc.ray_width))
        self.states = BodyStates(num_envs)
        self.obs = np.zeros((num_envs, edges[-1]), dtype=np.float32)
        n = num_envs
        self.agent_row = np.zeros(n, dtype=np.intp)
        self.box_row = np.zeros(n, dtype=np.intp)
        self.orient_row = np.zeros(n, dtype=np.intp)
        self.box_rows = np.zeros((n, len(env0.scene.boxes)), dtype=np.intp)  # every box, scene order
        self.goal = np.zeros((n, 2))
        self.diag = np.ones(n)
        self.arena = np.ones((n, 2))
        self.box_size = np.zeros((n, 2))
        self.limits = np.ones((n, 2))
        self.goal_angle = np.zeros(n)
        self.symmetric = np.zeros(n, dtype=bool)
        self.has_orient = np.zeros(n, dtype=bool)
        self._worlds: list[Any] = [None] * n
        self._sensors: list[list[Any]] = [[None] * n for _ in self.sensor_keys]
        self._fresh = np.ones(n, dtype=bool)  # history to fill with the first frame
        self._all = np.arange(n)

    # --- per episode ------------------------------------------------------------------------
    def _load(self, i: int) -> None:
        env = self.envs[i]
        world, spec = env.world, env.scene
        names = world.names
        self.states.load(i, world, names)
        sensors = [env.sensors.get(k) for k in self.sensor_keys]
        self.rays.load(i, world, sensors, names)
        for k, sensor in enumerate(sensors):
            self._sensors[k][i] = sensor
        self.agent_row[i] = names.index(env.agent_name)
        self.box_row[i] = names.index(env.box_name) if env.box_name is not None else self.agent_row[i]
        boxes = [names.index(b.name) for b in spec.boxes]
        if len(boxes) != self.box_rows.shape[1] and "boxes_in_agent" in self.parts:
            raise ValueError(
                f"{self.env_id}: a scene with {len(boxes)} boxes; the observation holds {self.box_rows.shape[1]}"
            )
        self.box_rows[i, : len(boxes)] = boxes[: self.box_rows.shape[1]]
        self.goal[i] = env.goal_point()
        self.diag[i] = env.diagonal
        self.arena[i] = (spec.arena.width, spec.arena.height)
        self.box_size[i] = spec.box(env.box_name).size if env.box_name is not None else (0.0, 0.0)
        agent = spec.agent(env.agent_name)
        self.limits[i] = (agent.max_speed, agent.max_angular_speed)
        g = spec.goal
        self.has_orient[i] = g.kind == "box_pose" and g.angle is not None
        self.goal_angle[i] = g.angle if self.has_orient[i] else 0.0
        self.symmetric[i] = bool(g.symmetric) if self.has_orient[i] else False
        self.orient_row[i] = names.index(spec.box(g.box).name) if self.has_orient[i] else self.box_row[i]
        self._worlds[i] = world
        self._fresh[i] = True

    # --- sensing and observation ------------------------------------------------------------
    def observe(self, idx: np.ndarray | None = None) -> np.ndarray:
        """Sense envs `idx` (default all) in their current state and write `obs[idx]`."""
        idx = self._all if idx is None else np.asarray(idx, dtype=np.intp)
        if len(idx) == 0:
            return self.obs
        for i in idx:
            if self.envs[i].world is not self._worlds[i]:
                self._load(int(i))
        state = self.states.read(idx)
        d = state.shape[1]
        self.rays.pose[idx, :d] = state[idx, :, :3]
        self.rays.cast(idx)
        fresh = self._fresh[idx]
        for k, key in enumerate(self.sensor_keys):
            hist = self.history[key]
            enc = self.rays.enc(k)[idx].reshape(len(idx), -1)
            if hist.shape[1] > 1:
                hist[idx, :-1] = hist[idx, 1:]
                hist[idx[fresh]] = enc[fresh, None, :]
            hist[idx, -1] = enc
            frac, tags, sensors = self.rays.frac(k), self.rays.tags(k), self._sensors[k]
            for i in idx:  # what the reward's nearest_obstacle and the renderer read, as RaySensor.cast sets
                sensor = sensors[i]
                if sensor is not None:
                    sensor.last_fractions = frac[i]
                    sensor.last_tags = tags[i]
        self._fresh[idx] = False
        values = np.empty((len(idx), self.obs.shape[1]))
        assemble(idx, self._codes, self._cols, state, self.agent_row, self.box_row, self.orient_row, self.box_rows,
                 self.box_rows.shape[1], self.goal, self.diag, self.arena, self.box_size, self.limits,
                 self.goal_angle, self.symmetric, self.has_orient, VELOCITY_BOUND, values)  # fmt: skip
        for key, sl in self._ray_parts:
            values[:, sl] = self.history[key][idx].reshape(len(idx), -1)
        for part, sl in self._other_parts:
            values[:, sl] = np.stack([PARTS[part].read(self.envs[i]) for i in idx])
        self.obs[idx] = np.clip(values, self.low, self.high)
        return self.obs

    # --- forwarding -------------------------------------------------------------------------
    def targets(self, indices) -> list[BoxPushEnv]:
        if indices is None:
            return list(self.envs)
        if isinstance(indices, int | np.integer):
            return [self.envs[int(indices)]]
        return [self.envs[int(i)] for i in indices]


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
        self.batch = EnvBatch(env_id, num_envs, env_kwargs)
        self.envs = self.batch.envs
        self.num_envs = num_envs
        self.copy = copy
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        self.metadata = {**self.envs[0].metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = self.envs[0].render_mode
        self.single_observation_space = self.batch.observation_space
        self.single_action_space = self.batch.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._rewards = np.zeros(num_envs, dtype=np.float64)
        self._terminations = np.zeros(num_envs, dtype=np.bool_)
        self._truncations = np.zeros(num_envs, dtype=np.bool_)
        self._autoreset_envs = np.zeros(num_envs, dtype=np.bool_)

    def _out(self) -> np.ndarray:
        return self.batch.obs.copy() if self.copy else self.batch.obs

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
        self._terminations[mask] = False
        self._truncations[mask] = False
        self._autoreset_envs[mask] = False
        items = []
        for i in np.flatnonzero(mask):
            _, info = self.envs[i].reset(seed=seed[i], options=options)
            items.append((int(i), info))
        self.batch.observe(np.flatnonzero(mask))
        return self._out(), batch_infos(n, items)

    def step(self, actions):
        envs, n = self.envs, self.num_envs
        mode = self.autoreset_mode
        items = []
        for i in range(n):
            if mode == AutoresetMode.NEXT_STEP and self._autoreset_envs[i]:
                _, info = envs[i].reset()
                self._rewards[i], self._terminations[i], self._truncations[i] = 0.0, False, False
            else:
                if mode == AutoresetMode.DISABLED and self._autoreset_envs[i]:
                    raise RuntimeError(f"env {i} is done: reset it (options={{'reset_mask': ...}}) before stepping")
                _, r, te, tr, info = envs[i].step(actions[i])
                self._rewards[i], self._terminations[i], self._truncations[i] = r, te, tr
            items.append((i, info))
        self.batch.observe()
        done = np.logical_or(self._terminations, self._truncations)
        if mode == AutoresetMode.SAME_STEP and done.any():
            merged = []
            for i, info in items:
                if done[i]:
                    merged.append((i, {"final_obs": self.batch.obs[i].copy(), "final_info": info}))
                    _, info = envs[i].reset()
                merged.append((i, info))
            self.batch.observe(np.flatnonzero(done))
            items = merged
        self._autoreset_envs = done
        return (self._out(), self._rewards.copy(), self._terminations.copy(), self._truncations.copy(),
                batch_infos(n, items))  # fmt: skip

    def render(self) -> tuple[Any, ...]:
        return tuple(env.render() for env in self.envs)

    def close_extras(self, **kwargs: Any) -> None:
        for env in self.envs:
            env.close()

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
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
class BatchedVecEnv(VecEnv):
    """An SB3 VecEnv of N envs of `env_id`, a drop-in for `make_vec_env`'s DummyVecEnv of
    Monitor-wrapped envs (see the module docstring)."""

    def __init__(self, env_id: str, num_envs: int, env_kwargs: dict[str, Any] | None = None, monitor: bool = True):
        self.batch = EnvBatch(env_id, num_envs, env_kwargs)
        self.envs = self.batch.envs
        self.monitor = monitor
        super().__init__(num_envs, self.batch.observation_space, self.batch.action_space)
        self.metadata = self.envs[0].metadata
        self.actions: np.ndarray | None = None
        self._episode_rewards: list[list[float]] = [[] for _ in range(num_envs)]
        self._t_start = time.time()

    def reset(self):
        for i, env in enumerate(self.envs):
            maybe_options = {"options": self._options[i]} if self._options[i] else {}
            _, self.reset_infos[i] = env.reset(seed=self._seeds[i], **maybe_options)
            self._episode_rewards[i] = []
        self._reset_seeds()
        self._reset_options()
        return self.batch.observe().copy()

    def step_async(self, actions: np.ndarray) -> None:
        self.actions = actions

    def step_wait(self):
        n = self.num_envs
        rewards = np.zeros(n, dtype=np.float32)
        dones = np.zeros(n, dtype=bool)
        infos: list[dict[str, Any]] = []
        for i, env in enumerate(self.envs):
            _, reward, terminated, truncated, info = env.step(self.actions[i])
            rewards[i] = reward
            dones[i] = terminated or truncated
            if self.monitor:  # as stable_baselines3.common.monitor.Monitor
                self._episode_rewards[i].append(float(reward))
                if dones[i]:
                    ep = self._episode_rewards[i]
                    info["episode"] = {"r": round(sum(ep), 6), "l": len(ep), "t": round(time.time() - self._t_start, 6)}
            info["TimeLimit.truncated"] = truncated and not terminated
            infos.append(info)
        obs = self.batch.observe()
        done_idx = np.flatnonzero(dones)
        for i in done_idx:
            infos[i]["terminal_observation"] = obs[i].copy()
            _, self.reset_infos[i] = self.envs[i].reset()
            self._episode_rewards[i] = []
        if len(done_idx):
            self.batch.observe(done_idx)
        return self.batch.obs.copy(), rewards, dones, infos

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        if self.render_mode != "rgb_array":
            return [None for _ in self.envs]
        return [env.render() for env in self.envs]

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return [getattr(env, attr_name) for env in self.batch.targets(self._get_indices(indices))]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        for env in self.batch.targets(self._get_indices(indices)):
            setattr(env, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        targets = self.batch.targets(self._get_indices(indices))
        return [getattr(env, method_name)(*method_args, **method_kwargs) for env in targets]

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices=None) -> list[bool]:
        from stable_baselines3.common.monitor import Monitor

        wrapped = self.monitor and issubclass(Monitor, wrapper_class)
        return [wrapped for _ in self._get_indices(indices)]


def make_batched_vec_env(
    env_id: str, n_envs: int = 1, seed: int | None = None, env_kwargs: dict[str, Any] | None = None
) -> BatchedVecEnv:
    """`stable_baselines3.common.env_util.make_vec_env(env_id, n_envs, seed, env_kwargs=...)`, batched:
    env i's first reset uses seed + i and its action space is seeded with seed + i."""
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

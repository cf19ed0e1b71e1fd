"""The batched core sharded over K processes: `vec_env: batched` with `workers: K`.

`ShardedVecEnv` is an SB3 VecEnv of N envs that K processes step at once, each holding a `Shard`
(a :class:`boxpush2d.envs.vector.BatchedVecEnv`) over a contiguous slice of the N (EnvPool/PufferLib
style): the parent steps the first slice itself while K - 1 worker processes step the others (the
parent would otherwise sit idle in `step_wait`; on a machine of K cores, K processes fit).

Env i is built, seeded and reset as in one BatchedVecEnv of N (its first reset uses seed + i, its
action space is seeded with seed + i) and sits where that one core would place it in the shared
pymunk Space (Core's `place`), so K processes give bit for bit the observations, rewards, dones,
infos and reward terms of K = 1 for the same actions. (The grid's pitch is fixed by each core's first
scene: scenes whose arenas are drawn in different sizes may set another pitch in a shard, and then
the results agree to float rounding only.)

Actions, observations, rewards, dones and the eager info flags (`is_success`, `TimeLimit.truncated`)
pass through `multiprocessing.shared_memory` arrays that the parent creates and unlinks; the pipes
carry only commands, the infos of finished episodes (with their `terminal_observation` and
`episode`), their reset infos and the step's reward terms as (values, mask) arrays per shard. The
task keys of an unfinished env's info (contacts, energy, ...) are fetched from its shard when first
read, as `BatchedVecEnv` fills them lazily; they can be read until the next step.

Workers are forked from multiprocessing's forkserver, never from the parent (which may hold torch and
numba threads); the server imports this module once per parent (seconds), then a worker starts in a
fraction of a second. As with SB3's SubprocVecEnv, a script that builds one needs the
`if __name__ == "__main__":` guard. Workers exit when their pipe closes, so none outlives a parent
that dies, and ignore Ctrl-C (the parent closes them); `close` (also run at garbage collection and
exit) stops them and frees the shared memory. An error in a worker is raised in the parent with the
worker's traceback; actions are checked against the space in the parent first, so a refused action
names the env's global index and leaves every shard where it was.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import signal
import traceback
import weakref
from collections.abc import Sequence
from multiprocessing import shared_memory
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv

from boxpush2d.envs.actions import check_batch
from boxpush2d.envs.vector import BatchedVecEnv, StepInfo, StepInfos, StepSource
from boxpush2d.errors import ConfigError

JOIN_TIMEOUT = 10.0  # [s] a worker gets to exit after "close" before it is terminated


def shard_bounds(n: int, k: int) -> list[tuple[int, int]]:
    """K contiguous slices [start, stop) of N envs, sizes differing by at most one."""
    if not 1 <= k <= n:
        raise ValueError(f"workers must be between 1 and the number of envs ({n}), got {k}")
    edges = [round(j * n / k) for j in range(k + 1)]
    return list(zip(edges[:-1], edges[1:], strict=True))


def _layout(n: int, observation_space: spaces.Space, action_space: spaces.Space) -> dict[str, tuple]:
    """The shared arrays: name -> (shape, dtype), each over all N envs."""
    out: dict[str, tuple] = {}
    if isinstance(observation_space, spaces.Dict):
        for key, sub in observation_space.spaces.items():
            out[f"obs:{key}"] = ((n, *sub.shape), sub.dtype)
    else:
        out["obs"] = ((n, *observation_space.shape), observation_space.dtype)
    out["actions"] = ((n, *(action_space.shape or ())), action_space.dtype)
    out["rewards"] = ((n,), np.float32)
    for name in ("dones", "success", "cut"):
        out[name] = ((n,), np.bool_)
    return out


def _views(blocks: dict[str, tuple[str, tuple, Any]], start: int, stop: int):
    """Attach the named shared blocks and view rows [start, stop) of each."""
    opened, views = [], {}
    for name, (shm_name, shape, dtype) in blocks.items():
        shm = shared_memory.SharedMemory(name=shm_name)
        opened.append(shm)
        views[name] = np.ndarray(shape, dtype=dtype, buffer=shm.buf)[start:stop]
    return opened, views


def _write_obs(views: dict[str, np.ndarray], obs) -> None:
    if isinstance(obs, dict):
        for key, value in obs.items():
            views[f"obs:{key}"][...] = value
    else:
        views["obs"][...] = obs


def _error_message(exc: BaseException) -> tuple:
    if isinstance(exc, ConfigError):
        return ("config_error", exc.problems, exc.source)
    return ("error", type(exc).__name__, str(exc), traceback.format_exc())


class Shard:
    """One BatchedVecEnv over envs [start, stop) of a batch of `total`, answering the parent's
    commands: in a worker process, or in the parent for its own slice."""

    def __init__(self, env_id: str, start: int, stop: int, total: int, seed: int | None, env_kwargs, monitor: bool):
        self.start, self.stop = start, stop
        self.venv = BatchedVecEnv(env_id, stop - start, env_kwargs, monitor, place=(start, total))
        if seed is not None:  # as make_batched_vec_env: env i's action space gets seed + i
            for j, env in enumerate(self.venv.envs):
                env.action_space.seed(seed + start + j)
        self.views: dict[str, np.ndarray] = {}
        self.opened: list[shared_memory.SharedMemory] = []
        self.infos: StepInfos | None = None

    def handle(self, cmd: str, arg: Any) -> tuple:
        try:
            return ("ok", getattr(self, f"_{cmd}")(arg))
        except Exception as exc:  # noqa: BLE001 - reported to the parent, which raises it
            return _error_message(exc)

    def _attach(self, blocks) -> None:
        self.opened, self.views = _views(blocks, self.start, self.stop)

    def _step(self, actions) -> tuple:
        venv, views = self.venv, self.views
        venv.step_async(views["actions"].copy() if actions is None else actions)
        obs, rewards, dones, infos = venv.step_wait()
        self.infos = infos
        _write_obs(views, obs)
        views["rewards"][...] = rewards
        views["dones"][...] = dones
        views["success"][...] = [info["is_success"] for info in infos]
        views["cut"][...] = [info["TimeLimit.truncated"] for info in infos]
        finished = []
        for j in np.flatnonzero(dones).tolist():
            full = infos[j].copy()
            own = {k for k, _ in infos[j].own_items()}
            finished.append((j, full, frozenset(full) - own, venv.reset_infos[j]))
        return finished, infos.reward_terms

    def _info(self, j: int) -> dict[str, Any]:  # an unfinished env's task keys, of the last step
        return self.infos[j].copy()

    def _reset(self, arg) -> list[dict[str, Any]]:
        seeds, options = arg
        self.venv._seeds = list(seeds)  # SB3's per-env seeds for the next reset (VecEnv.seed adds i)
        self.venv.set_options(list(options))
        _write_obs(self.views, self.venv.reset())
        return self.venv.reset_infos

    def _get_attr(self, arg) -> list[Any]:
        return self.venv.get_attr(*arg)

    def _set_attr(self, arg) -> list[None]:
        self.venv.set_attr(*arg)
        return [None] * len(arg[2])

    def _env_method(self, arg) -> list[Any]:
        name, args, kwargs, indices = arg
        return self.venv.env_method(name, *args, indices=indices, **kwargs)

    def _env_is_wrapped(self, arg) -> list[bool]:
        return self.venv.env_is_wrapped(*arg)

    def _get_images(self, _) -> Sequence[np.ndarray | None]:
        return self.venv.get_images()

    def close(self) -> None:
        self.venv.close()
        for shm in self.opened:
            shm.close()
        self.opened, self.views = [], {}


def _serve(conn, *shard_args) -> None:
    """A worker process: one Shard, driven by commands on `conn` until "close" or the pipe's end."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle; it closes us
    try:
        shard = Shard(*shard_args)
    except Exception as exc:  # noqa: BLE001 - reported to the parent, which raises it
        conn.send(_error_message(exc))
        return
    try:
        conn.send(("ok", None))
        while True:
            try:
                cmd, arg = conn.recv()
            except (EOFError, OSError):  # the parent is gone: no orphan
                return
            if cmd == "close":
                return
            conn.send(shard.handle(cmd, arg))
    finally:
        shard.close()


class _RemoteInfos:
    """`StepSource.core` for the parent's StepInfos: an unfinished env's task keys come from its
    worker, while that worker still holds the step they belong to."""

    __slots__ = ("venv",)

    def __init__(self, venv: ShardedVecEnv):
        self.venv = venv

    def info_of(self, step: int, i: int) -> dict[str, Any]:
        venv = self.venv
        if step != venv.step_count or venv.waiting:
            raise RuntimeError(
                f"the info of env {i} at step {step} is no longer held by its worker (now at step "
                f"{venv.step_count}): read task keys of an unfinished env's info before the next step"
            )
        k, j = venv.locate(i)
        return venv._call(k, "info", j)


class ShardedVecEnv(VecEnv):
    """An SB3 VecEnv of N envs of `env_id` in K processes: this one steps the first slice, K - 1
    workers the others (see the module docstring)."""

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        workers: int,
        seed: int | None = None,
        env_kwargs: dict[str, Any] | None = None,
        monitor: bool = True,
    ):
        self.bounds = shard_bounds(num_envs, workers)
        self._shard = np.repeat(np.arange(workers), [b - a for a, b in self.bounds])
        self._locals: list[Shard] = []
        self._pipes, self._procs, self._blocks = [], [], []
        self._closer = weakref.finalize(self, _shutdown, self._locals, self._pipes, self._procs, self._blocks)
        self.step_count, self.waiting = 0, False
        self._deferred: tuple[str, Any] | None = None
        ctx = mp.get_context("forkserver")
        # the server imports this module (torch, numba's kernels) once per parent; each worker is a
        # fork of it, never of the parent (which may hold torch and numba threads)
        ctx.set_forkserver_preload([__name__])
        try:
            for start, stop in self.bounds[1:]:
                parent, child = ctx.Pipe()
                shard_args = (env_id, start, stop, num_envs, seed, env_kwargs, monitor)
                proc = ctx.Process(target=_serve, args=(child, *shard_args), daemon=True,
                                   name=f"boxpush2d-worker-{start}-{stop}")  # fmt: skip
                proc.start()
                child.close()  # the worker's end lives in the worker only: its EOF means the parent died
                self._pipes.append(parent)
                self._procs.append(proc)
            # this process's own slice, built while the workers build theirs (an error: as one core's)
            self._locals.append(Shard(env_id, *self.bounds[0], num_envs, seed, env_kwargs, monitor))
            self._gather(range(1, workers))
            local = self._locals[0].venv
            layout = _layout(num_envs, local.observation_space, local.action_space)
            shared, self._arrays = {}, {}
            for name, (shape, dtype) in layout.items():
                size = max(1, int(np.prod(shape)) * np.dtype(dtype).itemsize)
                shm = shared_memory.SharedMemory(create=True, size=size)
                self._blocks.append(shm)
                shared[name] = (shm.name, shape, dtype)
                self._arrays[name] = np.ndarray(shape, dtype=dtype, buffer=shm.buf)
            self._everyone("attach", lambda k: shared)
            super().__init__(num_envs, local.observation_space, local.action_space)
        except BaseException:
            self.close()
            raise
        self.metadata = local.metadata
        self._source = _RemoteInfos(self)

    # --- plumbing: shard 0 answers in this process, when its reply is gathered --------------
    def locate(self, i: int) -> tuple[int, int]:
        """(shard, index within its slice) of env i."""
        k = int(self._shard[i])
        return k, i - self.bounds[k][0]

    def _who(self, k: int) -> str:
        return f"envs {self.bounds[k][0]}..{self.bounds[k][1] - 1} " + ("(this process)" if k == 0 else f"(worker {k})")

    def _send(self, k: int, cmd: str, arg: Any = None) -> None:
        if not self._locals:
            raise RuntimeError(f"this ShardedVecEnv is closed (its {len(self.bounds)} shards stopped)")
        if k == 0:
            self._deferred = (cmd, arg)
        else:
            self._pipes[k - 1].send((cmd, arg))

    def _recv(self, k: int) -> tuple:
        if k == 0:
            cmd, arg = self._deferred
            self._deferred = None
            return self._locals[0].handle(cmd, arg)
        try:
            return self._pipes[k - 1].recv()
        except (EOFError, OSError):
            code = self._procs[k - 1].exitcode
            raise RuntimeError(f"{self._who(k)} died (exit code {code})") from None

    def _gather(self, ks: Sequence[int]) -> list[tuple]:
        """The replies of shards `ks` (sent to already): this process's own slice is stepped first,
        while the workers work; every reply is read, so the pipes stay in step; then the first
        error is raised."""
        got = {k: self._recv(k) for k in sorted(ks, key=bool)}
        for k in ks:
            msg = got[k]
            if msg[0] == "config_error":
                raise ConfigError(msg[1], msg[2])
            if msg[0] == "error":
                raise RuntimeError(f"{self._who(k)}: {msg[1]}: {msg[2]}\n{msg[3]}")
        return [got[k] for k in ks]

    def _everyone(self, cmd: str, make_arg) -> list[Any]:
        ks = range(len(self.bounds))
        for k in ks:
            self._send(k, cmd, make_arg(k))
        return [reply[1] for reply in self._gather(ks)]

    def _call(self, k: int, cmd: str, arg: Any = None) -> Any:
        self._send(k, cmd, arg)
        return self._gather([k])[0][1]

    def _routed(self, cmd: str, make_arg, indices) -> list[Any]:
        groups: dict[int, list[tuple[int, int]]] = {}  # shard -> (position asked, index in the slice)
        for pos, i in enumerate(self._get_indices(indices)):
            k, j = self.locate(int(i))
            groups.setdefault(k, []).append((pos, j))
        for k, pairs in groups.items():
            self._send(k, cmd, make_arg([j for _, j in pairs]))
        out: list[Any] = [None] * sum(len(p) for p in groups.values())
        for (_, pairs), reply in zip(groups.items(), self._gather(list(groups)), strict=True):
            for (pos, _), value in zip(pairs, reply[1], strict=True):
                out[pos] = value
        return out

    def _observations(self):
        if isinstance(self.observation_space, spaces.Dict):
            return {key: self._arrays[f"obs:{key}"].copy() for key in self.observation_space.spaces}
        return self._arrays["obs"].copy()

    # --- VecEnv -----------------------------------------------------------------------------
    def reset(self):
        seeds, options = self._seeds, self._options
        replies = self._everyone("reset", lambda k: (seeds[slice(*self.bounds[k])], options[slice(*self.bounds[k])]))
        for (start, _), reset_infos in zip(self.bounds, replies, strict=True):
            self.reset_infos[start : start + len(reset_infos)] = reset_infos
        self.step_count += 1  # unfinished infos of the last step are gone
        self._reset_seeds()
        self._reset_options()
        return self._observations()

    def step_async(self, actions: np.ndarray) -> None:
        a = check_batch(self.action_space, actions, self.num_envs)  # a refused action: no worker stepped
        buf = self._arrays["actions"]
        fits = a.shape == buf.shape and np.can_cast(a.dtype, buf.dtype, casting="safe")
        if fits:
            buf[...] = a
        self.waiting = True
        for k, (start, stop) in enumerate(self.bounds):
            self._send(k, "step", None if fits else a[start:stop])

    def step_wait(self):
        try:
            replies = [reply[1] for reply in self._gather(range(len(self.bounds)))]
        finally:
            self.waiting = False
            self.step_count += 1
        arrays = self._arrays
        rewards, dones = arrays["rewards"].copy(), arrays["dones"].copy()
        src = StepSource(self._source, self.step_count)
        eager = ({"is_success": s, "TimeLimit.truncated": c}
                 for s, c in zip(arrays["success"].tolist(), arrays["cut"].tolist(), strict=True))  # fmt: skip
        infos = StepInfos(map(StepInfo, eager))
        for i, info in enumerate(infos):
            info.attach(src, i)
        for (start, _), (finished, _) in zip(self.bounds, replies, strict=True):
            for j, full, lazy, reset_info in finished:
                infos[start + j] = StepInfo.filled(full, lazy, src, start + j)
                self.reset_infos[start + j] = reset_info
        infos.reward_terms = self._terms([terms for _, terms in replies])
        return self._observations(), rewards, dones, infos

    def _terms(self, shards: list[dict[str, tuple[np.ndarray, np.ndarray]]]) -> dict[str, tuple]:
        """The shards' (values, mask) per term, joined over all envs (a term a shard does not weigh:
        NaN and False there)."""
        out = {}
        for name in dict.fromkeys(name for terms in shards for name in terms):
            parts = [terms.get(name, (np.full(b - a, np.nan), np.zeros(b - a, dtype=bool)))
                     for terms, (a, b) in zip(shards, self.bounds, strict=True)]  # fmt: skip
            out[name] = (np.concatenate([v for v, _ in parts]), np.concatenate([m for _, m in parts]))
        return out

    def close(self) -> None:
        self._closer()  # once: later calls do nothing

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [image for images in self._everyone("get_images", lambda k: None) for image in images]

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        return self._routed("get_attr", lambda local: (attr_name, local), indices)

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        self._routed("set_attr", lambda local: (attr_name, value, local), indices)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        return self._routed("env_method", lambda local: (method_name, method_args, method_kwargs, local), indices)

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices=None) -> list[bool]:
        return self._routed("env_is_wrapped", lambda local: (wrapper_class, local), indices)


def _shutdown(locals_: list, pipes: list, procs: list, blocks: list) -> None:
    """Stop the workers (politely, then by force), close this process's slice and free the shared memory."""
    for shard in locals_:
        shard.close()
    locals_.clear()
    for pipe in pipes:
        with contextlib.suppress(BrokenPipeError, OSError):  # a worker already gone
            pipe.send(("close", None))
    for proc in procs:
        proc.join(JOIN_TIMEOUT)
        if proc.is_alive():
            proc.terminate()
            proc.join(JOIN_TIMEOUT)
    for pipe in pipes:
        pipe.close()
    pipes.clear()
    procs.clear()
    for shm in blocks:
        shm.close()
        shm.unlink()
    blocks.clear()


__all__ = ["Shard", "ShardedVecEnv", "shard_bounds"]

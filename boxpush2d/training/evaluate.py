"""Run a policy on the shared evaluation scenes and measure the task, episode by episode.

A policy that can act on a batch (`model_policy`'s `batched`) plays its episodes many at once on
the batched core (boxpush2d.envs.core), each world reset with its episode's own seed; any other
policy plays them one by one in a single env. Both record each episode with the one recorder
(boxpush2d.episodes) and give the same rows, metrics and episodes for the same seeds.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from boxpush2d.episodes import Episode, RecordEpisodes
from boxpush2d.episodes.recorder import finish_recording, start_recording
from boxpush2d.training.metrics import EpisodeRecord, aggregate, episode_metrics

Policy = Callable[[np.ndarray], Any]
EVAL_BATCH = 32  # worlds on the core at once (episodes beyond it wait for a world to finish)


def play(env: RecordEpisodes, policy: Policy, seed: int | None) -> Episode:
    """Play one episode through a recording wrapper and return what it recorded."""
    obs, _ = env.reset(seed=seed)
    done = False
    while not done:
        obs, _, terminated, truncated, _ = env.step(policy(obs))
        done = terminated or truncated
    return env.episodes[-1]


def model_policy(model, deterministic: bool = True) -> Policy:
    """A stateless policy from an SB3 model; recurrent models keep their state per episode."""
    state = {"h": None, "start": True}

    def act(obs):
        action, state["h"] = model.predict(
            obs,
            state=state["h"],
            episode_start=np.array([state["start"]]),
            deterministic=deterministic,
        )
        state["start"] = False
        return action

    def reset():
        state["h"], state["start"] = None, True
        state["hb"] = None

    def batched(obs, starts: np.ndarray):
        """Actions for a batch of observations; `starts` marks the worlds whose episode just began."""
        action, state["hb"] = model.predict(obs, state=state.get("hb"), episode_start=starts,
                                            deterministic=deterministic)  # fmt: skip
        return action

    def sample(obs, seed: int):
        """An action drawn from the policy's distribution, torch's generator seeded with `seed` for
        this draw only (the global generator is left as it was)."""
        import torch

        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            action, state["h"] = model.predict(obs, state=state["h"], episode_start=np.array([state["start"]]),
                                               deterministic=False)  # fmt: skip
        state["start"] = False
        return action

    act.reset = reset  # type: ignore[attr-defined]
    act.batched = batched  # type: ignore[attr-defined]
    act.sample = sample  # type: ignore[attr-defined]
    act.model = model  # type: ignore[attr-defined]
    return act


def random_policy(space: gym.Space, seed: int) -> Policy:
    space.seed(seed)
    return lambda obs: space.sample()


def evaluate(
    env_id: str,
    env_kwargs: dict[str, Any],
    policy: Policy,
    episodes: int,
    seed: int = 10_000,
    wall: float | None = None,
    rays: bool = False,
    parameters: dict[str, Any] | None = None,
) -> tuple[list[dict], dict[str, float], list[Episode]]:
    """Episodes on seeds seed, seed + 1, ... so that every policy meets the same scenes;
    `parameters` go through the env's curriculum channel first (e.g. the current lesson)."""
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        from boxpush2d.errors import BoxPushError

        raise BoxPushError(f"episodes: need at least 1 evaluation episode, got {episodes!r}")
    seeds = [seed + i for i in range(episodes)]
    if getattr(policy, "batched", None) is not None and _batchable(env_id):
        if hasattr(policy, "reset"):
            policy.reset()
        played = play_batched(env_id, env_kwargs, policy, seeds, rays, parameters)
    else:
        played = play_one_by_one(env_id, env_kwargs, policy, seeds, rays, parameters)
    records = [EpisodeRecord.from_episode(ep) for ep in played]
    rows = [
        {"episode": i, "seed": s, **episode_metrics(rec)} for i, (s, rec) in enumerate(zip(seeds, records, strict=True))
    ]
    return rows, aggregate(rows, records, wall), played


def play_one_by_one(
    env_id: str,
    env_kwargs: dict[str, Any],
    policy: Policy,
    seeds: list[int],
    rays: bool = False,
    parameters: dict[str, Any] | None = None,
) -> list[Episode]:
    """One episode per seed in a single env, one after the other (a policy without a batched form)."""
    env = RecordEpisodes(gym.make(env_id, **env_kwargs), rays=rays, env_id=env_id, env_kwargs=env_kwargs)
    if parameters:
        env.unwrapped.set_parameters(parameters)
    _check_spaces(env, policy)
    try:
        for s in seeds:
            if hasattr(policy, "reset"):
                policy.reset()
            play(env, policy, s)
    finally:
        env.close()
    return env.episodes


def _batchable(env_id: str) -> bool:
    from boxpush2d.envs.core import task_class

    try:
        task_class(env_id)
    except (ValueError, gym.error.Error):  # not a boxpush2d task (e.g. a multi-agent or foreign id)
        return False
    return True


def play_batched(
    env_id: str,
    env_kwargs: dict[str, Any],
    policy: Policy,
    seeds: list[int],
    rays: bool = False,
    parameters: dict[str, Any] | None = None,
    batch: int = EVAL_BATCH,
) -> list[Episode]:
    """One episode per seed, up to `batch` at once on the batched core: world k is reset with the
    seed of the next episode waiting whenever its episode ends, so each episode is the one a single
    env reset with that seed plays (`policy.batched(obs, starts)` acts for all worlds at once).
    Returns the episodes in the order of `seeds`, as RecordEpisodes records them."""
    n = max(1, min(batch, len(seeds)))
    core = _eval_core(env_id, env_kwargs, parameters, n)
    try:
        _check_spaces(core, policy)
        played: list[Episode | None] = [None] * len(seeds)
        episode_of = np.arange(n)  # the episode each world plays (-1: none left for it)
        core.reset(episode_of, [seeds[i] for i in episode_of])
        core.sync()
        recorders = [start_recording(slot, rays) for slot in core.slots]
        waiting = n
        starts = np.ones(n, dtype=bool)
        while (active := episode_of >= 0).any():
            actions = policy.batched(core.observations(copy=False), starts)
            out = core.step(actions, active)
            cap = core.capture()
            done = np.flatnonzero(active & (out["terminated"] | out["truncated"]))
            core.sync(np.flatnonzero(active))
            for k in np.flatnonzero(active):
                info = core.info_of(cap, k)
                recorders[k].step(actions[k], float(out["reward"][k]), info)
                recorders[k].state(core.slots[k])
                if k in done:
                    played[episode_of[k]] = finish_recording(recorders[k], core.slots[k], seeds[episode_of[k]],
                                                             info, env_id, env_kwargs)  # fmt: skip
            starts[:] = False
            if len(done):
                nxt = np.full(len(done), -1)
                fresh = min(len(done), len(seeds) - waiting)
                nxt[:fresh] = np.arange(waiting, waiting + fresh)
                waiting += fresh
                episode_of[done] = nxt
                again = done[:fresh]
                if len(again):
                    core.reset(again, [seeds[i] for i in episode_of[again]])
                    core.sync(again)
                    for k in again:
                        recorders[k] = start_recording(core.slots[k], rays)
                    starts[again] = True
    except BaseException:
        _drop_eval_core()  # a core left mid-episode is not reused
        raise
    return played  # type: ignore[return-value]


# The last evaluation's core, kept for the next evaluation of the same task: a trainer evaluates on
# the same config every round, and building N worlds costs about as much as playing a round of the
# easy push. Every world is reset with its episode's seed before it plays, which leaves nothing of
# the last evaluation in it but the per-world energy normaliser (reset here).
_CORE: dict[str, Any] = {}


def _eval_core(env_id: str, env_kwargs: dict[str, Any], parameters: dict[str, Any] | None, n: int):
    from boxpush2d.envs.core import Core
    from boxpush2d.rewards.compose import EnergyNormaliser

    key = json.dumps([env_id, env_kwargs, parameters or {}, n], sort_keys=True, default=str)
    if _CORE.get("key") == key:
        core = _CORE["core"]
        core.energy_norm = EnergyNormaliser(core.n)
        return core
    _drop_eval_core()
    core = Core(env_id, n, env_kwargs)
    if parameters:
        for slot in core.slots:
            slot.set_parameters(parameters)
    _CORE.update(key=key, core=core)
    return core


def _drop_eval_core() -> None:
    core = _CORE.pop("core", None)
    _CORE.pop("key", None)
    if core is not None:
        core.close()


def format_value(v: Any) -> str:
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return str(v)
    if isinstance(v, float) and math.isnan(v):
        return "-"
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def write_csv(path: Path, rows: list[dict]) -> None:
    import csv
    import io

    from boxpush2d.files import write_text_atomic

    keys = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=keys)
    w.writeheader()
    w.writerows(rows)
    write_text_atomic(Path(path), buf.getvalue())


def env_spaces(env_id: str, env_kwargs: dict[str, Any]) -> tuple[gym.Space, gym.Space]:
    """(observation, action) space of an env built like `gym.make(env_id, **env_kwargs)` (of one agent, the
    same for all, for a multi-agent id)."""
    from boxpush2d.multi import is_multi, parallel_env
    from boxpush2d.training.config import check_env_id

    if is_multi(env_id):
        penv = parallel_env(env_id, **env_kwargs)
        agent = penv.possible_agents[0]
        return penv.observation_space(agent), penv.action_space(agent)

    env = gym.make(check_env_id(env_id), **env_kwargs)
    try:
        return env.observation_space, env.action_space
    finally:
        env.close()


def load_policy(path: Path, env_id: str | None, algo: str | None):
    """(env id, env kwargs, policy) from a run directory or a model file (inside a run or bare).
    Nothing pickled in the file is loaded (training.models)."""
    from boxpush2d.config import unknown_name_message
    from boxpush2d.errors import BoxPushError
    from boxpush2d.files import RunDir
    from boxpush2d.training.config import ALGOS, check_env_id, load_run_config
    from boxpush2d.training.models import ModelFileError, load_model, read_model_data

    path = Path(path)
    run = RunDir(path if path.is_dir() else path.parent)
    from boxpush2d.multi import is_multi

    if env_id is not None and not is_multi(env_id):
        check_env_id(env_id)
    if run.is_run():  # the run's config holds the env's settings
        cfg = load_run_config(run.config)
        model_file = path if path.is_file() else run.model
        if not model_file.exists():
            raise BoxPushError(f"{path}: no model.zip (is the run finished?)")
        env_id = env_id or cfg.env.id
        spaces = env_spaces(env_id, cfg.env_kwargs())
        model = load_model(model_file, cfg.algo, spaces=spaces, hyperparameters=cfg.hyperparameters)
        return env_id, cfg.env_kwargs(), model_policy(model)
    if path.is_dir():
        raise BoxPushError(f"{path}: not a run directory (no config.yaml)")
    if not path.exists():
        raise BoxPushError(f"{path}: no such run directory or model file")
    if env_id is None:
        raise BoxPushError(f"{path}: a bare model file needs --env")
    if algo is not None and algo not in ALGOS:
        raise BoxPushError(unknown_name_message("algorithm", algo, list(ALGOS)))
    read_model_data(path)  # a damaged file is named as such, not as a mismatch with every algorithm
    spaces = env_spaces(env_id, {})
    errors = []
    for name in [algo] if algo else list(ALGOS):
        try:
            return env_id, {}, model_policy(load_model(path, name, spaces=spaces))
        except ModelFileError as err:  # try the next algorithm's file layout
            errors.append(f"{name}: {str(err).removeprefix(f'{path}: ')}")
    raise BoxPushError(
        f"{path}: not a model file of {', '.join([algo] if algo else ALGOS)} for {env_id}\n  " + "\n  ".join(errors)
    )


def _check_spaces(env: gym.Env, policy: Policy) -> None:
    model = getattr(policy, "model", None)
    if model is None:
        return
    want, got = _shapes(model.observation_space), _shapes(env.observation_space)
    if want != got:
        from boxpush2d.errors import BoxPushError

        raise BoxPushError(
            f"the model expects observations of shape {want} but this env gives {got}: evaluate the "
            "model's run directory (it holds the env's settings) or an env configured like it"
        )


def _shapes(space: gym.Space):
    """A Box's shape, or {key: shape} of a Dict (a camera env's image and vector)."""
    if isinstance(space, gym.spaces.Dict):
        return {k: v.shape for k, v in space.spaces.items()}
    return space.shape

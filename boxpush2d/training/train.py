"""`boxpush2d train`: a run config in, a run directory out (model, checkpoints, logs, metrics)."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure
from stable_baselines3.common.utils import set_random_seed
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

from boxpush2d.episodes import save_trajectory
from boxpush2d.errors import BoxPushError, ConfigError
from boxpush2d.files import RunDir, atomic_path, write_text_atomic
from boxpush2d.multi import is_multi
from boxpush2d.training.config import (
    RunConfig,
    algo_class,
    check_algo_action_space,
    load_run_config,
    load_run_curriculum,
)
from boxpush2d.training.evaluate import evaluate, model_policy, write_csv
from boxpush2d.training.models import load_model, policy_name
from boxpush2d.training.normalize import NormStats, RunningNorm

ACTIVATIONS = {"silu": torch.nn.SiLU, "tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}
EVAL_COLUMNS = (
    "success_rate", "return", "time_to_goal", "collisions", "collisions_per_minute", "targets_per_minute",
    "collisions_per_target", "path_optimality", "smoothness", "energy", "final_position_error",
    "final_orientation_error", "min_clearance", "low_band_fraction", "heavy_pushed_rate",
)  # fmt: skip


class TermStats(BaseCallback):
    """Per rollout: the mean of every reward term and the success rate of finished episodes."""

    def __init__(self):
        super().__init__()
        self._sums: dict[str, float] = {}
        self._count = 0
        self._success: list[float] = []
        self.success_rate = math.nan

    def _on_step(self) -> bool:
        infos, dones = self.locals["infos"], self.locals["dones"]
        batched = getattr(infos, "reward_terms", None)  # the batched core's terms as arrays over envs
        if batched is None:
            for info, done in zip(infos, dones, strict=True):
                for k, v in info.items():
                    if k.startswith("reward/"):
                        self._sums[k] = self._sums.get(k, 0.0) + float(v)
                self._count += 1
                if done:
                    self._success.append(float(info.get("is_success", False)))
            return True
        for k, (values, mask) in batched.items():
            self._sums[k] = self._sums.get(k, 0.0) + float(values[mask].sum())
        if infos.own_terms:  # a wrapper wrote terms into the dicts (reward/curiosity): read those per env
            for info in infos:
                for k, v in info.own_items():
                    if k.startswith("reward/"):
                        self._sums[k] = self._sums.get(k, 0.0) + float(v)
        self._count += len(infos)
        for i in np.flatnonzero(dones):  # no Python work per env on the other steps
            self._success.append(float(infos[i].get("is_success", False)))
        return True

    def _on_rollout_end(self) -> None:
        if hasattr(self.training_env, "stats"):  # intrinsic curiosity: its losses and mean reward
            for k, v in self.training_env.stats().items():
                self.logger.record(k, v)
        for k, v in self._sums.items():
            self.logger.record(k, v / max(1, self._count))
        if self._success:
            self.success_rate = float(np.mean(self._success[-100:]))
            self.logger.record("rollout/success_rate", self.success_rate)
        self._sums, self._count = {}, 0


class TaskEval(BaseCallback):
    """Every `every` timesteps: task metrics on the shared evaluation scenes, appended to eval.csv."""

    def __init__(self, cfg: RunConfig, run_dir: Path):
        super().__init__()
        self.curriculum = None  # set by train(): evaluation follows the current lesson
        self.cfg = cfg
        self.path = RunDir(run_dir).eval_csv
        self.rows: list[dict[str, Any]] = _read_csv(self.path)
        self._next = None

    def _on_training_start(self) -> None:
        every = self.cfg.eval.every
        self._next = (self.num_timesteps // every + 1) * every

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self.run()
            self._next += self.cfg.eval.every
        return True

    def _lesson_values(self) -> dict[str, Any] | None:
        if self.curriculum is None or not self.cfg.eval.follow_curriculum:
            return None
        return self.curriculum.values(np.random.default_rng(self.cfg.eval.seed))

    def run(self, rays: bool = False) -> dict[str, float]:
        ev = self.cfg.eval
        if is_multi(self.cfg.env.id):
            return self._run_multi()
        self.last_episodes, agg, self.last_trajectories = evaluate(
            self.cfg.env.id,
            self.cfg.env_kwargs(),
            model_policy(self.model, ev.deterministic),
            ev.episodes,
            ev.seed,
            ev.wall,
            rays=rays,
            parameters=self._lesson_values(),
        )
        row = {
            "timesteps": int(self.num_timesteps),
            **{k: agg.get(k, math.nan) for k in EVAL_COLUMNS},
        }
        if self.rows and int(self.rows[-1]["timesteps"]) == row["timesteps"]:
            self.rows[-1] = row  # the same policy evaluated again (the final, with rays)
        else:
            self.rows.append(row)
        write_csv(self.path, self.rows)
        for k in ("success_rate", "return", "collisions_per_minute", "path_optimality"):
            self.logger.record(f"eval/{k}", row[k])
        return row

    def _run_multi(self) -> dict[str, float]:
        from boxpush2d.multi.evaluate import evaluate_multi

        ev = self.cfg.eval
        model = self.model
        self.last_episodes, agg, self.last_trajectories = evaluate_multi(
            self.cfg.env.id, self.cfg.env_kwargs(), lambda obs: model.predict(obs, deterministic=ev.deterministic)[0],
            ev.episodes, ev.seed)  # fmt: skip
        row = {"timesteps": int(self.num_timesteps), **agg}
        if self.rows and int(self.rows[-1]["timesteps"]) == row["timesteps"]:
            self.rows[-1] = row
        else:
            self.rows.append(row)
        write_csv(self.path, self.rows)
        for k in ("success_rate", "delivered_fraction", "return"):
            self.logger.record(f"eval/{k}", row[k])
        return row


class AgentTermStats(BaseCallback):
    """Several agents: per rollout, the mean of every reward term of each agent (`agents/<name>/reward/...`)."""

    def __init__(self):
        super().__init__()
        self._sums: dict[str, float] = {}
        self._counts: dict[str, int] = {}

    def _on_step(self) -> bool:
        for info in self.locals["infos"]:
            agent = info.get("agent")
            for k, v in info.items():
                if agent is not None and k.startswith("reward/"):
                    key = f"agents/{agent}/{k}"
                    self._sums[key] = self._sums.get(key, 0.0) + float(v)
                    self._counts[key] = self._counts.get(key, 0) + 1
        return True

    def _on_rollout_end(self) -> None:
        for k, v in self._sums.items():
            self.logger.record(k, v / self._counts[k])
        self._sums, self._counts = {}, {}


class Checkpoints(BaseCallback):
    """Model and curriculum state every `every` timesteps, written atomically."""

    def __init__(self, every: int, run_dir: Path, curriculum_cb=None):
        super().__init__()
        self.every = every
        self.run = RunDir(run_dir)
        self.curriculum_cb = curriculum_cb
        self._next = None

    def _on_training_start(self) -> None:
        self._next = (self.num_timesteps // self.every + 1) * self.every

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self.save()
            self._next += self.every
        return True

    def save(self) -> Path:
        """The state JSON first, then the model: a checkpoint .zip always has its state beside it."""
        path = self.run.checkpoint(int(self.num_timesteps))
        state = {"timesteps": int(self.num_timesteps), "rng": rng_state()}
        env_rngs = env_rng_state(self.training_env)
        if env_rngs is not None:
            state["env_rng"] = env_rngs
        if self.curriculum_cb is not None:
            state["curriculum"] = self.curriculum_cb.curriculum.state_dict()
        if hasattr(self.training_env, "state_dict"):
            state["curiosity"] = str(path.with_suffix(".curiosity.pt"))
            with atomic_path(state["curiosity"]) as tmp:
                self.training_env.save(str(tmp))
        write_text_atomic(self.run.checkpoint_state(path), json.dumps(state))
        with atomic_path(path) as tmp:
            self.model.save(tmp)
        return path


class Progress(BaseCallback):
    """A rich progress bar: steps, success rate, ETA."""

    def __init__(self, total: int, stats: TermStats):
        super().__init__()
        self.total, self.stats = total, stats

    def _on_training_start(self) -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        self.bar = Progress(
            TextColumn("[bold]train"), BarColumn(), TextColumn("{task.completed:,}/{task.total:,} steps"),
            TextColumn("success {task.fields[success]}"), TimeRemainingColumn(),
        )  # fmt: skip
        self.task = self.bar.add_task("train", total=self.total, completed=self.num_timesteps, success="-")
        self.bar.start()

    def _on_step(self) -> bool:
        rate = self.stats.success_rate
        self.bar.update(
            self.task,
            completed=self.num_timesteps,
            success="-" if math.isnan(rate) else f"{rate:.2f}",
        )
        return True

    def _on_training_end(self) -> None:
        self.bar.stop()


def _read_csv(path: Path) -> list[dict[str, Any]]:
    import csv

    if not path.exists():
        return []
    with path.open() as f:
        return list(csv.DictReader(f))


def latest_checkpoint(run_dir: Path) -> Path | None:
    return RunDir(run_dir).latest_checkpoint()


def rng_state() -> dict[str, Any]:
    """The process-wide RNGs SB3 draws from (torch for actions, numpy for minibatches, random)."""
    import base64
    import random

    return {
        "torch": base64.b64encode(torch.get_rng_state().numpy().tobytes()).decode(),
        "numpy": _jsonable(np.random.get_state()),  # noqa: NPY002 - SB3 draws minibatches from the legacy global RNG
        "random": _jsonable(random.getstate()),
    }


def restore_rng_state(state: dict[str, Any]) -> None:
    import base64
    import random

    torch.set_rng_state(torch.frombuffer(bytearray(base64.b64decode(state["torch"])), dtype=torch.uint8))
    kind, keys, pos, has_gauss, cached = state["numpy"]
    np.random.set_state((kind, np.asarray(keys, dtype=np.uint32), pos, has_gauss, cached))  # noqa: NPY002
    version, internal, gauss = state["random"]
    random.setstate((version, tuple(internal), gauss))


def env_rng_state(venv) -> list[dict[str, Any]] | None:
    """Each env's np_random state (None where the vec env does not expose its envs' RNGs)."""
    try:
        gens = venv.get_attr("np_random")
    except Exception:  # noqa: BLE001 - a vec env without per-env attributes (the batched core)
        return None
    if not all(isinstance(g, np.random.Generator) for g in gens):
        return None
    return [_jsonable(g.bit_generator.state) for g in gens]


def restore_env_rng_state(venv, states: list[dict[str, Any]]) -> None:
    """Give each env its saved RNG and stop the vec env from re-seeding them at the next reset."""
    if len(states) != venv.num_envs:
        return
    for i, st in enumerate(states):
        bit = getattr(np.random, st["bit_generator"])()
        bit.state = st
        venv.set_attr("np_random", np.random.Generator(bit), indices=[i])
    base = venv.unwrapped if hasattr(venv, "unwrapped") else venv
    if hasattr(base, "_reset_seeds"):
        base._reset_seeds()


def _jsonable(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, tuple | list):
        return [_jsonable(x) for x in v]
    return v.item() if isinstance(v, np.generic) else v


def config_differences(old: RunConfig, new: RunConfig, allowed: tuple[str, ...] = ("total_timesteps",)) -> list[str]:
    """Dotted fields in which two run configs differ (`allowed` ones excepted)."""
    from boxpush2d.config import flatten

    a, b = flatten(old.model_dump(mode="json")), flatten(new.model_dump(mode="json"))
    return sorted(k for k in set(a) | set(b) if a.get(k, "<unset>") != b.get(k, "<unset>") and k not in allowed)


def make_env(cfg: RunConfig):
    from boxpush2d.multi import is_multi

    if is_multi(cfg.env.id):  # parameter sharing: every agent a slot
        from boxpush2d.multi.vec import MultiAgentVecEnv

        return MultiAgentVecEnv(cfg.env.id, cfg.n_envs, seed=cfg.seed, env_kwargs=cfg.env_kwargs())
    if cfg.vec_env == "batched":
        from boxpush2d.envs.vector import make_batched_vec_env

        venv = make_batched_vec_env(
            cfg.env.id, cfg.n_envs, seed=cfg.seed, env_kwargs=cfg.env_kwargs(), workers=cfg.workers
        )
    else:
        # "module:id" makes each subprocess import boxpush2d, which registers the ids there too
        env_id = f"boxpush2d:{cfg.env.id}" if cfg.env.id.startswith("boxpush2d/") else cfg.env.id
        venv = make_vec_env(
            env_id,
            n_envs=cfg.n_envs,
            seed=cfg.seed,
            env_kwargs=cfg.env_kwargs(),
            vec_env_cls=SubprocVecEnv if cfg.vec_env == "subproc" else DummyVecEnv,
        )
    if cfg.intrinsic is not None and cfg.intrinsic.curiosity is not None:
        from boxpush2d.training.curiosity import CuriosityVecEnv

        venv = CuriosityVecEnv(venv, cfg.intrinsic.curiosity, seed=cfg.seed)
    return venv


def policy_kwargs(cfg: RunConfig) -> dict[str, Any]:
    """The policy's architecture, rebuilt from the run config (never read from a model file)."""
    net = cfg.network
    kwargs: dict[str, Any] = {
        "net_arch": [net.hidden_units] * net.num_layers,
        "activation_fn": ACTIVATIONS[net.activation],
    }
    if net.normalize_observations:
        kwargs["features_extractor_class"] = RunningNorm
    return kwargs


def _new_model(cfg: RunConfig, venv):
    from gymnasium import spaces

    cls = algo_class(cfg.algo)
    if cfg.network.normalize_observations and not isinstance(venv.observation_space, spaces.Box):
        raise ConfigError(["network.normalize_observations: needs a vector observation (a Box), not a camera's Dict"])
    return cls(
        policy_name(cfg.algo, venv.observation_space),
        venv,
        seed=cfg.seed,
        device="cpu",
        verbose=0,
        policy_kwargs=policy_kwargs(cfg),
        **cfg.hyperparameters,
    )


def init_model_path(cfg: RunConfig) -> Path:
    """The model file a run's `init_from` names (a model.zip, or a run folder holding one)."""
    path = Path(cfg.init_from)
    if path.is_dir():
        path = RunDir(path).model
    if not path.is_file():
        raise ConfigError([f"init_from: {cfg.init_from}: no such model file (a model.zip or a run folder holding one)"])
    return path


def _initial_model(cfg: RunConfig, venv):
    """The weights (and observation statistics) of `init_from`, to be trained on with this config's
    hyperparameters; a network other than the config's is refused, naming both."""
    path = init_model_path(cfg)
    model = load_model(path, cfg.algo, env=venv, hyperparameters=cfg.hyperparameters)
    want = policy_kwargs(cfg)
    have = model.policy_kwargs
    mismatched = [k for k in ("net_arch", "activation_fn", "features_extractor_class") if have.get(k) != want.get(k)]
    if mismatched:
        raise ConfigError(
            [
                f"init_from: {path}: its network ({', '.join(f'{k} {have.get(k)}' for k in mismatched)}) is not this "
                f"config's ({', '.join(f'{k} {want.get(k)}' for k in mismatched)}); set `network` to match it"
            ]  # fmt: skip
        )
    model.num_timesteps = 0  # this run's budget counts its own steps, not the source's
    return model


def train(cfg: RunConfig, run_dir: str | Path, resume: bool = False, progress: bool = True) -> Path:
    """Train, evaluate and save; returns the run directory.

    A resumed run restarts the episodes that were in flight at the checkpoint (the envs' physics
    state is not saved) and then continues the saved RNG streams (torch, numpy, random and each
    env's np_random) and curriculum: it is
    reproducible (the same checkpoint resumes the same way), but not step-identical to a run that
    was never interrupted.
    """
    run = RunDir(run_dir)
    if run.root.exists() and not run.root.is_dir():
        raise BoxPushError(f"--run-dir {run.root}: is a file, not a folder")
    checkpoint = run.latest_checkpoint() if resume else None
    if not resume and run.config.exists():
        raise BoxPushError(f"{run.root} already holds a run; pass --resume to continue it or choose another --run-dir")
    if resume and checkpoint is None and run.model.exists():
        raise BoxPushError(f"{run.root} is finished and has no checkpoint to resume from")
    if resume and run.config.exists():
        changed = config_differences(load_run_config(run.config), cfg)
        if changed:
            raise ConfigError(
                [
                    f"--resume with a changed config: {', '.join(changed)} differ from the run's config.yaml; "
                    "resume with the same config (only total_timesteps may change) or train into a new --run-dir"
                ],  # fmt: skip
                str(run.root),
            )
    fresh_dir = not run.root.exists()
    venv = _open_env(cfg)
    try:
        run.root.mkdir(parents=True, exist_ok=True)
        if checkpoint is None:  # a resumed run's config.yaml is rewritten only once its checkpoint loads
            _write_config(cfg, run)
    except BaseException:
        venv.close()
        raise
    try:
        return _train(cfg, run, venv, checkpoint, progress)
    except BaseException:
        if checkpoint is None and run.latest_checkpoint() is None:
            _forget_failed_start(run, fresh_dir)
        raise


def _open_env(cfg: RunConfig):
    """The run's threads and seeds set, its vec env made and checked against the algorithm's action
    space (closed again when that check fails)."""
    torch.set_num_threads(cfg.torch_threads)
    set_random_seed(cfg.seed)
    venv = make_env(cfg)
    try:
        check_algo_action_space(cfg.algo, venv.action_space, cfg.env.id)
    except BaseException:
        venv.close()
        raise
    return venv


def _save_model(model, run: RunDir) -> None:
    with atomic_path(run.model) as tmp:
        model.save(tmp)


def _write_config(cfg: RunConfig, run: RunDir) -> None:
    write_text_atomic(run.config, yaml.safe_dump(cfg.model_dump(mode="json"), sort_keys=False))


def _forget_failed_start(run: RunDir, fresh_dir: bool) -> None:
    """A run that failed before its first checkpoint leaves nothing that blocks (or pollutes) a rerun."""
    import shutil

    if fresh_dir:
        shutil.rmtree(run.root, ignore_errors=True)
    else:
        for f in (run.config, run.eval_csv):
            f.unlink(missing_ok=True)


def _train(cfg: RunConfig, run: RunDir, venv, checkpoint: Path | None, progress: bool) -> Path:
    state: dict[str, Any] = {}
    logger = None
    try:
        if checkpoint is not None:
            state_file = run.checkpoint_state(checkpoint)
            try:
                state = json.loads(state_file.read_text())
            except (OSError, ValueError):
                raise BoxPushError(f"{state_file}: missing or damaged checkpoint state; cannot resume") from None
            model = load_model(checkpoint, cfg.algo, env=venv, hyperparameters=cfg.hyperparameters)
            _write_config(cfg, run)  # the same config, perhaps with a new total_timesteps
            try:
                if "rng" in state:
                    restore_rng_state(state["rng"])
                if "env_rng" in state:
                    restore_env_rng_state(venv, state["env_rng"])
                int(state["timesteps"])
            except (KeyError, TypeError, ValueError, AttributeError, RuntimeError) as err:
                raise BoxPushError(f"{state_file}: damaged checkpoint state ({err!r}); cannot resume") from None
            if "curiosity" in state:
                venv.load(state["curiosity"])
            if run.progress_csv.exists():  # SB3's CSV writer truncates; keep the earlier part beside it
                run.progress_csv.replace(run.earlier_progress(state["timesteps"]))
        elif cfg.init_from is not None:
            model = _initial_model(cfg, venv)
        else:
            model = _new_model(cfg, venv)
        logger = configure(str(run.root), ["csv", "tensorboard"])
        model.set_logger(logger)

        stats = TermStats()
        evaluator = TaskEval(cfg, run.root)
        callbacks: list[BaseCallback] = [stats, evaluator]
        if is_multi(cfg.env.id):
            callbacks.append(AgentTermStats())
        if cfg.network.normalize_observations:
            callbacks.insert(0, NormStats())
        curriculum_cb = _curriculum_callback(cfg, run.root, state.get("curriculum"))
        if curriculum_cb is not None:
            callbacks.insert(0, curriculum_cb)  # lessons move before the evaluation reads them
            evaluator.curriculum = curriculum_cb.curriculum
        saver = Checkpoints(cfg.checkpoint_every, run.root, curriculum_cb)
        callbacks.append(saver)
        if progress:
            callbacks.append(Progress(cfg.total_timesteps, stats))

        started = time.perf_counter()
        remaining = max(0, cfg.total_timesteps - model.num_timesteps)
        model.learn(remaining, callback=CallbackList(callbacks), reset_num_timesteps=checkpoint is None)
        saver.save()  # before the envs close: it reads their RNGs (from worker processes with `workers`)
    finally:
        venv.close()
        if logger is not None:  # progress.csv and the event file closed here, not whenever the GC gets to them
            logger.close()
    _save_model(model, run)
    final = evaluator.run(rays=True)
    write_csv(run.final_episodes, evaluator.last_episodes)
    if evaluator.last_trajectories is not None:
        save_trajectory(run.trajectories, evaluator.last_trajectories, meta={"run": str(run.root)})
    _, secs = run.training_seconds()
    summary = {
        "timesteps": int(model.num_timesteps),
        "wall_seconds": time.perf_counter() - started,  # this invocation's (a resumed run's last part)
        "train_seconds": secs[-1] if secs else None,  # every part's learning, from SB3's progress CSVs
        "final_eval": final,
    }
    if curriculum_cb is not None:  # where training left each parameter: "did it reach the last lesson?"
        summary["curriculum"] = curriculum_cb.curriculum.lessons_reached()
    write_text_atomic(run.summary, json.dumps(summary, indent=2, default=float))
    return run.root


class Learner:
    """A run config's env and learner in memory, starting from the weights of a model file, trained
    a chunk at a time (`boxpush2d fit` evaluates between chunks). It writes nothing until `save`."""

    def __init__(self, cfg: RunConfig, weights: str | Path):
        from stable_baselines3.common.logger import Logger

        self.cfg = cfg
        self.venv = _open_env(cfg)
        try:
            self.model = load_model(weights, cfg.algo, env=self.venv, hyperparameters=cfg.hyperparameters)
        except BaseException:
            self.venv.close()
            raise
        self.model.set_logger(Logger(None, []))  # no files, no stdout: the caller reports
        # one NormStats for every chunk: a rollout's statistics are applied at the next chunk's start
        self._norm = NormStats() if cfg.network.normalize_observations else None
        self.steps = 0  # [timesteps] trained here

    def learn(self, steps: int, callback: BaseCallback | None = None) -> int:
        """Train for at least `steps` timesteps (whole rollouts); returns the timesteps trained."""
        before = self.model.num_timesteps
        callbacks = [c for c in (self._norm, callback) if c is not None]
        self.model.learn(steps, callback=CallbackList(callbacks), reset_num_timesteps=False)
        done = int(self.model.num_timesteps - before)
        self.steps += done
        return done

    def save(self, run_dir: str | Path) -> Path:
        """config.yaml and model.zip, each written atomically, as `boxpush2d train` lays them out."""
        run = RunDir(run_dir)
        _write_config(self.cfg, run)
        _save_model(self.model, run)
        return run.root

    def close(self) -> None:
        self.venv.close()


def _curriculum_callback(cfg: RunConfig, run_dir: Path, state: dict | None):
    curriculum = load_run_curriculum(cfg)
    if curriculum is None:
        return None
    from boxpush2d.curriculum import CurriculumCallback

    if state is not None:
        curriculum.load_state_dict(state)
    return CurriculumCallback(curriculum, run_dir, seed=cfg.seed)

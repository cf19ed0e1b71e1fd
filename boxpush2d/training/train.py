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

from boxpush2d.errors import BoxPushError
from boxpush2d.render.trajectory import save_trajectory
from boxpush2d.scenes.io import write_text_atomic
from boxpush2d.training.config import RunConfig, algo_class
from boxpush2d.training.evaluate import evaluate, model_policy, write_csv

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
        infos = self.locals["infos"]
        batched = getattr(infos, "reward_terms", None)  # the batched core's terms as arrays over envs
        if batched is not None:
            for k, (values, mask) in batched.items():
                self._sums[k] = self._sums.get(k, 0.0) + float(values[mask].sum())
        for info, done in zip(infos, self.locals["dones"], strict=True):
            # with the batched core, only what wrappers added (e.g. reward/curiosity) is read per env
            for k, v in info.own_items() if batched is not None else info.items():
                if k.startswith("reward/"):
                    self._sums[k] = self._sums.get(k, 0.0) + float(v)
            self._count += 1
            if done:
                self._success.append(float(info.get("is_success", False)))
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
        self.path = run_dir / "eval.csv"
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
        if self.curriculum is None:
            return None
        return self.curriculum.values(np.random.default_rng(self.cfg.eval.seed))

    def run(self, rays: bool = False) -> dict[str, float]:
        ev = self.cfg.eval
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


class Checkpoints(BaseCallback):
    """Model and curriculum state every `every` timesteps, written atomically."""

    def __init__(self, every: int, run_dir: Path, curriculum_cb=None):
        super().__init__()
        self.every = every
        self.dir = run_dir / "checkpoints"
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
        self.dir.mkdir(parents=True, exist_ok=True)
        stem = f"model_{self.num_timesteps:012d}"
        tmp = self.dir / f".{stem}.tmp.zip"
        self.model.save(tmp)
        state = {"timesteps": int(self.num_timesteps)}
        if self.curriculum_cb is not None:
            state["curriculum"] = self.curriculum_cb.curriculum.state_dict()
        if hasattr(self.training_env, "state_dict"):
            state["curiosity"] = str(self.dir / f"{stem}.curiosity.pt")
            self.training_env.save(state["curiosity"])
        write_text_atomic(self.dir / f"{stem}.json", json.dumps(state))
        tmp.replace(self.dir / f"{stem}.zip")
        return self.dir / f"{stem}.zip"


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
    found = sorted((run_dir / "checkpoints").glob("model_*.zip"))
    return found[-1] if found else None


def make_env(cfg: RunConfig):
    if cfg.vec_env == "batched":
        from boxpush2d.envs.vector import make_batched_vec_env

        venv = make_batched_vec_env(cfg.env.id, cfg.n_envs, seed=cfg.seed, env_kwargs=cfg.env_kwargs())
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


def policy_name(algo: str, observation_space) -> str:
    """SB3's policy for the space: MLP for a vector, MultiInput (a CNN on the camera's `image`,
    an MLP on the rest) for a Dict; the LSTM variants for recurrent PPO."""
    from gymnasium import spaces

    if isinstance(observation_space, spaces.Dict):
        return "MultiInputLstmPolicy" if algo == "recurrent_ppo" else "MultiInputPolicy"
    return "MlpLstmPolicy" if algo == "recurrent_ppo" else "MlpPolicy"


def _new_model(cfg: RunConfig, venv):
    cls = algo_class(cfg.algo)
    net = cfg.network
    policy_kwargs = {
        "net_arch": [net.hidden_units] * net.num_layers,
        "activation_fn": ACTIVATIONS[net.activation],
    }
    return cls(
        policy_name(cfg.algo, venv.observation_space),
        venv,
        seed=cfg.seed,
        device="cpu",
        verbose=0,
        policy_kwargs=policy_kwargs,
        **cfg.hyperparameters,
    )


def train(cfg: RunConfig, run_dir: str | Path, resume: bool = False, progress: bool = True) -> Path:
    """Train, evaluate and save; returns the run directory."""
    run_dir = Path(run_dir)
    checkpoint = latest_checkpoint(run_dir) if resume else None
    if not resume and (run_dir / "config.yaml").exists():
        raise BoxPushError(f"{run_dir} already holds a run; pass --resume to continue it or choose another --run-dir")
    if resume and checkpoint is None and (run_dir / "model.zip").exists():
        raise BoxPushError(f"{run_dir} is finished and has no checkpoint to resume from")
    torch.set_num_threads(cfg.torch_threads)
    set_random_seed(cfg.seed)
    run_dir.mkdir(parents=True, exist_ok=True)
    write_text_atomic(run_dir / "config.yaml", yaml.safe_dump(cfg.model_dump(mode="json"), sort_keys=False))

    venv = make_env(cfg)
    state: dict[str, Any] = {}
    if checkpoint is not None:
        model = algo_class(cfg.algo).load(checkpoint, env=venv, device="cpu")
        state = json.loads(checkpoint.with_suffix(".json").read_text())
        if "curiosity" in state:
            venv.load(state["curiosity"])
        old = run_dir / "progress.csv"
        if old.exists():  # SB3's CSV writer truncates; keep the earlier part beside it
            old.replace(run_dir / f"progress.until_{state['timesteps']}.csv")
    else:
        model = _new_model(cfg, venv)
    model.set_logger(configure(str(run_dir), ["csv", "tensorboard"]))

    stats = TermStats()
    evaluator = TaskEval(cfg, run_dir)
    callbacks: list[BaseCallback] = [stats, evaluator]
    curriculum_cb = _curriculum_callback(cfg, run_dir, state.get("curriculum"))
    if curriculum_cb is not None:
        callbacks.insert(0, curriculum_cb)  # lessons move before the evaluation reads them
        evaluator.curriculum = curriculum_cb.curriculum
    saver = Checkpoints(cfg.checkpoint_every, run_dir, curriculum_cb)
    callbacks.append(saver)
    if progress:
        callbacks.append(Progress(cfg.total_timesteps, stats))

    started = time.perf_counter()
    remaining = max(0, cfg.total_timesteps - model.num_timesteps)
    try:
        model.learn(remaining, callback=CallbackList(callbacks), reset_num_timesteps=checkpoint is None)
    finally:
        venv.close()
    saver.save()
    tmp = run_dir / ".model.tmp.zip"
    model.save(tmp)
    tmp.replace(run_dir / "model.zip")
    final = evaluator.run(rays=True)
    write_csv(run_dir / "final_episodes.csv", evaluator.last_episodes)
    save_trajectory(run_dir / "trajectories.npz", evaluator.last_trajectories, meta={"run": str(run_dir)})
    summary = {
        "timesteps": int(model.num_timesteps),
        "wall_seconds": time.perf_counter() - started,
        "final_eval": final,
    }
    write_text_atomic(run_dir / "summary.json", json.dumps(summary, indent=2, default=float))
    return run_dir


def _curriculum_callback(cfg: RunConfig, run_dir: Path, state: dict | None):
    if cfg.curriculum is None:
        return None
    from boxpush2d.curriculum import Curriculum, CurriculumCallback, load_curriculum

    if isinstance(cfg.curriculum, str):
        curriculum = load_curriculum(cfg.curriculum)
    else:
        curriculum = Curriculum.from_dict(cfg.curriculum, source="run config curriculum")
    if state is not None:
        curriculum.load_state_dict(state)
    return CurriculumCallback(curriculum, run_dir, seed=cfg.seed)

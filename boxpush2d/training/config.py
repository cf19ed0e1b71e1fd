"""The run config of `boxpush2d train`: typed, closed, and kept apart from the env's own config."""

from __future__ import annotations

import inspect
import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from boxpush2d.config import Closed, parse_model, unknown_name_message
from boxpush2d.errors import ConfigError

ALGOS = ("ppo", "sac", "dqn", "recurrent_ppo")


def algo_class(name: str):
    if name == "ppo":
        from stable_baselines3 import PPO

        return PPO
    if name == "sac":
        from stable_baselines3 import SAC

        return SAC
    if name == "dqn":
        from stable_baselines3 import DQN

        return DQN
    from sb3_contrib import RecurrentPPO

    return RecurrentPPO


# What the trainer sets itself; a run config may not set them through `hyperparameters`.
_RESERVED = {
    "policy",
    "env",
    "seed",
    "verbose",
    "tensorboard_log",
    "policy_kwargs",
    "device",
    "_init_setup_model",
}


def signature_hyperparameters(algo: str) -> list[str]:
    """The keyword arguments of the algorithm's constructor that a run config may set (imports torch)."""
    params = inspect.signature(algo_class(algo).__init__).parameters
    return sorted(k for k in params if k not in _RESERVED and k != "self")


# signature_hyperparameters of the pinned SB3 / sb3-contrib, written out so that validating a config
# (a study's driver, `boxpush2d check`) does not import torch, which costs seconds in every fresh
# process; tests/training/test_run_checks.py holds it equal to the signatures.
HYPERPARAMETERS: dict[str, tuple[str, ...]] = {
    "ppo": ("batch_size", "clip_range", "clip_range_vf", "ent_coef", "gae_lambda", "gamma", "learning_rate",
            "max_grad_norm", "n_epochs", "n_steps", "normalize_advantage", "rollout_buffer_class",
            "rollout_buffer_kwargs", "sde_sample_freq", "stats_window_size", "target_kl", "use_sde", "vf_coef"),
    "sac": ("action_noise", "batch_size", "buffer_size", "ent_coef", "gamma", "gradient_steps", "learning_rate",
            "learning_starts", "n_steps", "optimize_memory_usage", "replay_buffer_class", "replay_buffer_kwargs",
            "sde_sample_freq", "stats_window_size", "target_entropy", "target_update_interval", "tau",
            "train_freq", "use_sde", "use_sde_at_warmup"),
    "dqn": ("batch_size", "buffer_size", "exploration_final_eps", "exploration_fraction", "exploration_initial_eps",
            "gamma", "gradient_steps", "learning_rate", "learning_starts", "max_grad_norm", "n_steps",
            "optimize_memory_usage", "replay_buffer_class", "replay_buffer_kwargs", "stats_window_size",
            "target_update_interval", "tau", "train_freq"),
    "recurrent_ppo": ("batch_size", "clip_range", "clip_range_vf", "ent_coef", "gae_lambda", "gamma",
                      "learning_rate", "max_grad_norm", "n_epochs", "n_steps", "normalize_advantage",
                      "sde_sample_freq", "stats_window_size", "target_kl", "use_sde", "vf_coef"),
}  # fmt: skip


def hyperparameter_names(algo: str) -> list[str]:
    return list(HYPERPARAMETERS[algo])


class CuriosityConfig(Closed):
    """The curiosity reward signal; names follow ML-Agents' `reward_signals.curiosity`."""

    strength: Annotated[float, Field(ge=0)] = 0.02  # weight of the intrinsic reward
    # SB3's PPO has one value head, so extrinsic and intrinsic rewards share the learner's gamma;
    # this field is not used and is kept so that ML-Agents-style files load unchanged.
    gamma: Annotated[float, Field(gt=0, le=1)] = 0.99
    encoding_size: Annotated[int, Field(ge=1)] = 64  # width of phi(s)
    learning_rate: Annotated[float, Field(gt=0)] = 3e-4
    # beta: the forward loss's share of the ICM loss; the inverse loss gets 1 - beta.
    forward_weight: Annotated[float, Field(ge=0, le=1)] = 0.2
    batch_size: Annotated[int, Field(ge=1)] = 256  # transitions per gradient step
    train_every: Annotated[int, Field(ge=1)] = 128  # [vec-env steps] between trainings
    # Passes over the transitions collected since the last training (ML-Agents' num_epoch); a pass
    # is ceil(new transitions / batch_size) gradient steps on minibatches from the whole buffer.
    epochs: Annotated[int, Field(ge=1)] = 3
    buffer_size: Annotated[int, Field(ge=1)] = 10240  # [transitions] ring buffer

    @model_validator(mode="after")
    def _batch_fits_buffer(self) -> CuriosityConfig:
        if self.batch_size > self.buffer_size:
            raise ValueError(f"batch_size ({self.batch_size}) must not exceed buffer_size ({self.buffer_size})")
        return self


def check_env_id(env_id: str) -> str:
    """`env_id` when it names a boxpush2d env, else a ConfigError; nothing is imported or built first.

    `module:Id` would make gymnasium import any installed module, and a foreign id (CartPole-v1)
    fails deep inside SB3, so only ids registered with a BoxPushEnv entry point are accepted.
    """
    import gymnasium as gym

    from boxpush2d.envs import ENV_IDS, BoxPushEnv

    text = str(env_id)
    name = text.removeprefix("boxpush2d:")
    spec = gym.registry.get(name) if ":" not in name else None
    entry = getattr(spec, "entry_point", None)
    if isinstance(entry, str):
        ok = entry.startswith("boxpush2d.")
    else:
        ok = isinstance(entry, type) and issubclass(getattr(entry, "TASK", entry), BoxPushEnv)  # single env: TASK
    if not ok:
        from boxpush2d.multi import MULTI_ENV_IDS

        known = [*ENV_IDS, *MULTI_ENV_IDS]
        raise ConfigError([f"env id: {unknown_name_message('boxpush2d env id', text, known)}"])
    return name


def _number(lo: float | None = None, hi: float | None = None, lo_open: bool = False, integer: bool = False):
    """A check of one hyperparameter: a finite (integer) number within bounds; returns a problem or None."""
    kind = "an integer" if integer else "a number"

    def check(v: Any) -> str | None:
        ok_type = isinstance(v, int) if integer else isinstance(v, int | float)
        if isinstance(v, bool) or not ok_type or not math.isfinite(v):
            return f"must be {kind}, got {v!r}"
        if lo is not None and (v <= lo if lo_open else v < lo):
            return f"must be {'>' if lo_open else '>='} {lo:g}, got {v!r}"
        if hi is not None and v > hi:
            return f"must be <= {hi:g}, got {v!r}"
        return None

    return check


def _optional(check):
    return lambda v: None if v is None else check(v)


def _boolean(v: Any) -> str | None:
    return None if isinstance(v, bool) else f"must be true or false, got {v!r}"


def _ent_coef(v: Any) -> str | None:
    if isinstance(v, str):
        head, _, init = v.partition("_")
        if head == "auto" and (not init or _number(0, lo_open=True)(_float_or_none(init)) is None):
            return None
        return f"must be a number >= 0, 'auto' or 'auto_<initial value>', got {v!r}"
    return _number(0)(v)


def _float_or_none(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _train_freq(v: Any) -> str | None:
    if isinstance(v, list | tuple) and len(v) == 2 and v[1] in ("step", "episode"):
        return _number(1, integer=True)(v[0])
    if _number(1, integer=True)(v) is None:
        return None
    return f"must be an integer >= 1 or [n, step|episode], got {v!r}"


def _gradient_steps(v: Any) -> str | None:
    return None if v == -1 and not isinstance(v, bool) else _number(1, integer=True)(v)


_UNIT = _number(0, 1)
# SB3 checks few of these itself, and those late (a NaN gamma surfaces as NaN logits mid-training).
HYPERPARAMETER_RULES = {
    "learning_rate": _number(0, lo_open=True),
    "n_steps": _number(1, integer=True),
    "batch_size": _number(1, integer=True),
    "n_epochs": _number(1, integer=True),
    "gamma": _UNIT,
    "gae_lambda": _UNIT,
    "clip_range": _number(0, lo_open=True),
    "clip_range_vf": _optional(_number(0, lo_open=True)),
    "normalize_advantage": _boolean,
    "ent_coef": _ent_coef,
    "vf_coef": _number(0),
    "max_grad_norm": _number(0, lo_open=True),
    "use_sde": _boolean,
    "sde_sample_freq": _number(-1, integer=True),
    "target_kl": _optional(_number(0, lo_open=True)),
    "stats_window_size": _number(1, integer=True),
    "buffer_size": _number(1, 10_000_000, integer=True),
    "learning_starts": _number(0, integer=True),
    "tau": _UNIT,
    "train_freq": _train_freq,
    "gradient_steps": _gradient_steps,
    "optimize_memory_usage": _boolean,
    "target_update_interval": _number(1, integer=True),
    "target_entropy": lambda v: None if v == "auto" else _number()(v),
    "use_sde_at_warmup": _boolean,
    "exploration_fraction": _UNIT,
    "exploration_initial_eps": _UNIT,
    "exploration_final_eps": _UNIT,
    "n_quantiles": _number(1, integer=True),
}


def hyperparameter_problems(algo: str, hyper: dict[str, Any], n_envs: int) -> list[str]:
    """What SB3 would reject (or silently mistrain on) for this algorithm, found before training."""
    problems = []
    for key, value in hyper.items():
        rule = HYPERPARAMETER_RULES.get(key)
        if rule is None:
            problems.append(f"hyperparameters.{key}: cannot be set from a run config; settable: "
                            f"{', '.join(k for k in hyperparameter_names(algo) if k in HYPERPARAMETER_RULES)}")  # fmt: skip
        elif (why := rule(value)) is not None:
            problems.append(f"hyperparameters.{key}: {why}")
    if problems or algo not in ("ppo", "recurrent_ppo"):
        return problems
    n_steps = hyper.get("n_steps", 2048 if algo == "ppo" else 128)
    batch = hyper.get("batch_size", 64 if algo == "ppo" else 128)
    if n_steps * n_envs < 2:
        problems.append(f"hyperparameters.n_steps: n_steps x n_envs must be > 1, got {n_steps} x {n_envs}")
    if batch < 2 and hyper.get("normalize_advantage", True):
        problems.append("hyperparameters.batch_size: must be > 1 when advantages are normalised")
    return problems


def check_algo_action_space(algo: str, action_space, env_id: str) -> None:
    """sac needs continuous actions and dqn discrete ones: say so before SB3 fails inside."""
    import gymnasium as gym

    supported = {"sac": (gym.spaces.Box,), "dqn": (gym.spaces.Discrete,)}.get(algo)
    if supported and not isinstance(action_space, supported):
        want = "continuous (Box)" if algo == "sac" else "Discrete"
        raise ConfigError(
            [
                f"algo '{algo}' needs a {want} action space, but {env_id} with these env.kwargs has {action_space}; "
                "choose env.kwargs.action_mode to match (continuous for sac, discrete6 for dqn)"
            ]  # fmt: skip
        )


class EnvSection(Closed):
    id: str = "boxpush2d/Push-v0"
    kwargs: dict[str, Any] = {}

    @model_validator(mode="after")
    def _boxpush_id(self) -> EnvSection:
        from boxpush2d.multi import is_multi

        if is_multi(self.id):  # a multi-agent id: its agents become the slots of one VecEnv
            return self
        try:
            check_env_id(self.id)
        except ConfigError as err:
            raise ValueError(err.problems[0].removeprefix("env id: ")) from None
        return self


class NetworkConfig(Closed):
    hidden_units: Annotated[int, Field(ge=1)] = 256
    num_layers: Annotated[int, Field(ge=1, le=8)] = 2
    activation: Literal["silu", "tanh", "relu"] = "silu"  # silu is ML-Agents' swish
    # standardise observations inside the policy (training.normalize.RunningNorm), saved with it
    normalize_observations: bool = False


class EvalConfig(Closed):
    every: Annotated[int, Field(ge=1)] = 50_000  # [timesteps] between evaluations
    episodes: Annotated[int, Field(ge=1)] = 50
    seed: int = 10_000  # evaluation scenes use seeds seed, seed + 1, ...
    deterministic: bool = True
    wall: Annotated[float, Field(gt=0)] | None = None  # [s] of simulated time for CPM/TPM/CPT
    # with a curriculum: evaluate on the current lesson (True) or on the task as configured (False)
    follow_curriculum: bool = True


class IntrinsicConfig(Closed):
    curiosity: dict[str, Any] | None = None  # fields of CuriosityConfig


class RunConfig(Closed):
    env: EnvSection = EnvSection()
    rewards: dict[str, Any] | str | None = None  # merged into env.kwargs.rewards
    algo: Literal["ppo", "sac", "dqn", "recurrent_ppo"] = "ppo"
    hyperparameters: dict[str, Any] = {}
    network: NetworkConfig = NetworkConfig()
    n_envs: Annotated[int, Field(ge=1, le=256)] = 8
    vec_env: Literal["dummy", "subproc", "batched"] = "dummy"  # batched: N worlds in one process
    # with vec_env batched: K processes, each stepping n_envs / K of the worlds (1: in this process)
    workers: Annotated[int, Field(ge=1)] = 1
    total_timesteps: Annotated[int, Field(ge=1)] = 1_000_000
    seed: int = 0
    eval: EvalConfig = EvalConfig()
    checkpoint_every: Annotated[int, Field(ge=1)] = 100_000  # [timesteps]
    curriculum: str | dict[str, Any] | None = None  # ML-Agents environment_parameters file or inline
    intrinsic: IntrinsicConfig | None = None
    torch_threads: Annotated[int, Field(ge=1)] = 1  # per run, so parallel runs share the cores
    # a model.zip (or a run folder holding one) whose weights a new run starts from: fine-tuning with
    # this config's hyperparameters; its network must be this config's
    init_from: str | None = None

    @model_validator(mode="after")
    def _known_hyperparameters(self) -> RunConfig:
        known = hyperparameter_names(self.algo)
        bad = [
            unknown_name_message(f"{self.algo} hyperparameter", k, known)
            for k in self.hyperparameters
            if k not in known
        ]
        if bad:
            raise ValueError("hyperparameters: " + "; ".join(bad))
        problems = hyperparameter_problems(self.algo, self.hyperparameters, self.n_envs)
        problems += self._workers_problems()
        from boxpush2d.multi import is_multi

        if is_multi(self.env.id):
            unsupported = {"algo": self.algo != "ppo", "vec_env": self.vec_env != "dummy",
                           "curriculum": self.curriculum is not None, "intrinsic": self.intrinsic is not None,
                           "rewards": self.rewards is not None}  # fmt: skip
            problems += [f"{k}: a multi-agent env id ({self.env.id}) trains with algo ppo, vec_env dummy, no "
                         "curriculum, intrinsic or top-level rewards (set env.kwargs.group_rewards / agent_rewards)"
                         for k, bad in unsupported.items() if bad]  # fmt: skip
        if problems:
            raise ValueError("; ".join(problems))
        return self

    def _workers_problems(self) -> list[str]:
        if self.workers == 1:
            return []
        if self.vec_env != "batched":
            return [f"workers: {self.workers} worker processes shard the batched core; with vec_env "
                    f"{self.vec_env} set workers: 1 (or vec_env: batched)"]  # fmt: skip
        if self.n_envs % self.workers:
            allowed = [k for k in range(1, self.n_envs + 1) if self.n_envs % k == 0]
            return [f"workers: {self.workers} does not divide n_envs ({self.n_envs}) into equal slices; "
                    f"allowed values: {', '.join(map(str, allowed))}"]  # fmt: skip
        return []

    def env_kwargs(self) -> dict[str, Any]:
        kwargs = dict(self.env.kwargs)
        if self.rewards is not None:
            kwargs["rewards"] = self.rewards
        return kwargs


def load_run_config(path: str | Path, overrides: dict[str, Any] | None = None) -> RunConfig:
    from boxpush2d.config import read_yaml

    raw = read_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError(["a run config must be a mapping of keys"], str(path))
    raw.update({k: v for k, v in (overrides or {}).items() if v is not None})
    return parse_model(RunConfig, raw, str(path))


def load_run_curriculum(cfg: RunConfig):
    """The run's curriculum (from its file or inline), or None."""
    if cfg.curriculum is None:
        return None
    from boxpush2d.curriculum import Curriculum, load_curriculum

    if isinstance(cfg.curriculum, str):
        return load_curriculum(cfg.curriculum)
    return Curriculum.from_dict(cfg.curriculum, source="run config curriculum")

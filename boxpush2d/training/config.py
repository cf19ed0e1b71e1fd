"""The run config of `boxpush2d train`: typed, closed, and kept apart from the env's own config."""

from __future__ import annotations

import inspect
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from boxpush2d.config import Closed, parse_model, unknown_name_message
from boxpush2d.errors import ConfigError

ALGOS = ("ppo", "sac", "dqn", "recurrent_ppo")
DISCRETE_ONLY = {"dqn"}
CONTINUOUS_ONLY = {"sac"}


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


def hyperparameter_names(algo: str) -> list[str]:
    params = inspect.signature(algo_class(algo).__init__).parameters
    return sorted(k for k in params if k not in _RESERVED and k != "self")


class EnvSection(Closed):
    id: str = "boxpush2d/Push-v0"
    kwargs: dict[str, Any] = {}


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
    curiosity: dict[str, Any] | None = None  # fields of training.curiosity.CuriosityConfig


class RunConfig(Closed):
    env: EnvSection = EnvSection()
    rewards: dict[str, Any] | str | None = None  # merged into env.kwargs.rewards
    algo: Literal["ppo", "sac", "dqn", "recurrent_ppo"] = "ppo"
    hyperparameters: dict[str, Any] = {}
    network: NetworkConfig = NetworkConfig()
    n_envs: Annotated[int, Field(ge=1, le=256)] = 8
    vec_env: Literal["dummy", "subproc", "batched"] = "dummy"  # batched: N worlds in one process
    total_timesteps: Annotated[int, Field(ge=1)] = 1_000_000
    seed: int = 0
    eval: EvalConfig = EvalConfig()
    checkpoint_every: Annotated[int, Field(ge=1)] = 100_000  # [timesteps]
    curriculum: str | dict[str, Any] | None = None  # ML-Agents environment_parameters file or inline
    intrinsic: IntrinsicConfig | None = None
    torch_threads: Annotated[int, Field(ge=1)] = 1  # per run, so parallel runs share the cores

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
        return self

    def env_kwargs(self) -> dict[str, Any]:
        kwargs = dict(self.env.kwargs)
        if self.rewards is not None:
            kwargs["rewards"] = self.rewards
        return kwargs


def load_run_config(path: str | Path, overrides: dict[str, Any] | None = None) -> RunConfig:
    from boxpush2d.scenes.io import read_yaml

    raw = read_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError(["a run config must be a mapping of keys"], str(path))
    raw.update({k: v for k, v in (overrides or {}).items() if v is not None})
    return parse_model(RunConfig, raw, str(path))

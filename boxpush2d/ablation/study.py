"""Study files: a base run config, seeds, variants as dotted overrides, generated variants, and a
shared evaluation. Expansion gives every run a stable id (a hash of its resolved config and seed)."""

from __future__ import annotations

import copy
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import gymnasium as gym
from pydantic import Field

from boxpush2d.config import Closed, parse_model, suggest, unknown_name_message
from boxpush2d.errors import ConfigError
from boxpush2d.scenes.io import read_yaml
from boxpush2d.training.config import RunConfig, hyperparameter_names


class GenerateConfig(Closed):
    drop_each: str | None = None  # "rewards": one variant per reward term, its weight set to 0
    scale_each: dict[str, list[float]] | None = None  # {"rewards": [0.5, 2.0]}: one per term and factor
    sweep: dict[str, list[Any]] | None = None  # {"dotted.path": [values]}: one variant per value


class StudyEval(Closed):
    episodes: Annotated[int, Field(ge=1)] = 50
    scenes: list[str] | None = None  # None: the run's own scene; else scene names (transfer)
    seed: int = 10_000
    wall: Annotated[float, Field(gt=0)] | None = None  # [s] simulated time for CPM/TPM/CPT


class StudySpec(Closed):
    name: str
    base: str  # a run config, relative to the study file
    seeds: Annotated[list[int], Field(min_length=1)]
    baseline: str = "full"
    variants: dict[str, dict[str, Any]] = {"full": {}}
    generate: GenerateConfig = GenerateConfig()
    eval: StudyEval = StudyEval()
    metrics: list[str] = ["success_rate", "time_to_goal", "collisions", "path_optimality", "energy"]
    overrides: dict[str, Any] = {}  # dotted overrides applied to every variant (e.g. budgets)


@dataclass(frozen=True)
class Run:
    id: str
    variant: str
    seed: int
    config: RunConfig


def load_study(path: str | Path) -> tuple[StudySpec, RunConfig, Path]:
    path = Path(path)
    raw = read_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError(["a study file must be a mapping of keys"], str(path))
    spec = parse_model(StudySpec, raw, str(path))
    base_path = (path.parent / spec.base).resolve()
    if not base_path.exists():
        base_path = Path(spec.base).resolve()
    if not base_path.exists():
        raise ConfigError([f"base: run config '{spec.base}' not found (relative to {path.parent})"], str(path))
    base = parse_model(RunConfig, read_yaml(base_path), str(base_path))
    return spec, base, base_path


# --- dotted overrides ---------------------------------------------------------------------------
def _env_class(env_id: str):
    entry = gym.spec(env_id).entry_point
    module, _, name = entry.partition(":")
    return getattr(__import__(module, fromlist=[name]), name)


def _known_keys(cfg: dict[str, Any], path: list[str]) -> list[str] | None:
    """Keys valid at `path` inside a resolved run config, or None where any key is allowed."""
    from boxpush2d.envs.base import EnvConfig, SensorsConfig
    from boxpush2d.physics.sensors import RaySensorConfig
    from boxpush2d.rewards import TERMS, RewardParams
    from boxpush2d.scenes.generators import FAMILIES

    if not path:
        return list(RunConfig.model_fields)
    head = path[0]
    if head == "hyperparameters":
        return hyperparameter_names(cfg["algo"]) if len(path) == 1 else None
    if head == "rewards":
        return [*TERMS, "preset"] if len(path) == 1 else None
    if head in ("network", "eval", "intrinsic"):
        model = RunConfig.model_fields[head].annotation
        model = getattr(model, "__args__", (model,))[0]
        return list(model.model_fields) if len(path) == 1 else None
    if head == "env":
        if len(path) == 1:
            return ["id", "kwargs"]
        if path[1] != "kwargs":
            return None
        if len(path) == 2:
            return list(EnvConfig.model_fields)
        sub = path[2]
        if sub == "sensors":
            return list(SensorsConfig.model_fields) if len(path) == 3 else list(RaySensorConfig.model_fields)
        if sub == "scene_params":
            scene = cfg["env"]["kwargs"].get("scene") or _env_class(cfg["env"]["id"]).DEFAULTS.get("scene")
            fam = FAMILIES.get(scene)
            return list(fam.params.model_fields) if fam and len(path) == 3 else None
        if sub == "rewards":
            return [*TERMS, "preset"]
        if sub == "reward_params":
            return list(RewardParams.model_fields)
        return None
    return None


def apply_override(raw: dict[str, Any], dotted: str, value: Any, where: str) -> None:
    parts = dotted.split(".")
    node = raw
    for i, part in enumerate(parts):
        known = _known_keys(raw, parts[:i])
        if known is not None and part not in known:
            prefix = ".".join(parts[:i]) or "(top level)"
            raise ConfigError(
                [
                    f"{where}: '{dotted}': no key '{part}' under {prefix}{suggest(part, known)}; "
                    f"valid: {', '.join(sorted(known))}"
                ]  # fmt: skip
            )
        if i == len(parts) - 1:
            node[part] = copy.deepcopy(value)
        else:
            if not isinstance(node.get(part), dict):
                node[part] = {}
            node = node[part]


def _resolved_weights(base: RunConfig) -> dict[str, float]:
    from boxpush2d.rewards import resolve_weights

    spec = base.rewards if base.rewards is not None else base.env.kwargs.get("rewards")
    return resolve_weights(spec, _env_class(base.env.id).DEFAULT_PRESET)


def _fmt(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def variant_overrides(spec: StudySpec, base: RunConfig) -> dict[str, dict[str, Any]]:
    """Every variant's dotted overrides: the written ones, then the generated ones."""
    out = dict(spec.variants)
    g = spec.generate
    weights = _resolved_weights(base) if (g.drop_each or g.scale_each) else {}
    if g.drop_each is not None:
        if g.drop_each != "rewards":
            raise ConfigError([f"generate.drop_each: '{g.drop_each}'; allowed: rewards"])
        for term in weights:
            out[f"no_{term}"] = {"rewards": {**weights, term: 0.0}}
    for what, factors in (g.scale_each or {}).items():
        if what != "rewards":
            raise ConfigError([f"generate.scale_each: '{what}'; allowed: rewards"])
        for term, w in weights.items():
            for f in factors:
                out[f"{term}_x{_fmt(f)}"] = {"rewards": {**weights, term: w * f}}
    for dotted, values in (g.sweep or {}).items():
        leaf = dotted.split(".")[-1]
        for v in values:
            out[f"{leaf}_{_fmt(v)}"] = {dotted: v}
    return out


def run_id(config: dict[str, Any]) -> str:
    blob = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:12]


def expand(spec: StudySpec, base: RunConfig) -> list[Run]:
    """All runs: variants x seeds, each config validated (dotted paths and the env's own config)."""
    variants = variant_overrides(spec, base)
    if spec.baseline not in variants:
        raise ConfigError([unknown_name_message("baseline variant", spec.baseline, list(variants))])
    base_raw = base.model_dump(mode="json")
    runs = []
    for name, overrides in variants.items():
        raw = copy.deepcopy(base_raw)
        for dotted, value in {**spec.overrides, **overrides}.items():
            if dotted == "rewards":
                raw["rewards"] = copy.deepcopy(value)
                continue
            apply_override(raw, dotted, value, f"variants.{name}")
        cfg = parse_model(RunConfig, raw, f"variant '{name}'")
        _check_env(cfg, name)
        for seed in spec.seeds:
            seeded = cfg.model_copy(update={"seed": seed})
            runs.append(Run(run_id(seeded.model_dump(mode="json")), name, seed, seeded))
    return runs


def _check_env(cfg: RunConfig, variant: str) -> None:
    """Build the env once so that a bad value fails now, not in a worker an hour later."""
    try:
        gym.make(cfg.env.id, **cfg.env_kwargs()).close()
    except ConfigError as err:
        raise ConfigError([f"variant '{variant}': {p}" for p in err.problems]) from None

"""Study files: a base run config, seeds, variants as dotted overrides, generated variants, and a
shared evaluation. Expansion gives every run a stable id (a hash of its resolved config and seed)."""

from __future__ import annotations

import copy
import hashlib
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import gymnasium as gym
from pydantic import Field, model_validator

from boxpush2d.config import Closed, parse_model, read_yaml, set_dotted, unknown_name_message
from boxpush2d.errors import BoxPushError, ConfigError
from boxpush2d.training.config import RunConfig, check_algo_action_space, check_env_id, hyperparameter_names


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

    @model_validator(mode="after")
    def _names_seeds_metrics(self) -> StudySpec:
        from boxpush2d.training.metrics import METRIC_NAMES

        problems = []
        if (why := name_problem(self.name)) is not None:
            problems.append(f"name: {why}")
        dup = sorted({s for s in self.seeds if self.seeds.count(s) > 1})
        if dup:
            problems.append(f"seeds: {', '.join(map(str, dup))} given twice; each seed is one run per variant")
        problems += [f"variants: {why}" for v in self.variants if (why := name_problem(v)) is not None]
        problems += [
            f"metrics: {unknown_name_message('metric', m, METRIC_NAMES)}" for m in self.metrics if m not in METRIC_NAMES
        ]
        if problems:
            raise ValueError("; ".join(problems))
        return self


_SAFE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]{0,99}")


def name_problem(name: str) -> str | None:
    """Study and variant names become folder and file names: letters, digits and . _ + - only."""
    if not _SAFE_NAME.fullmatch(name) or ".." in name:
        return (
            f"'{name}' is not a valid name: use 1-100 letters, digits, '.', '_', '+' or '-', "
            "starting with a letter or digit (no '/', no '..')"
        )
    return None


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
    entry = gym.spec(check_env_id(env_id)).entry_point
    if not isinstance(entry, str):
        return entry
    module, _, name = entry.partition(":")
    return getattr(__import__(module, fromlist=[name]), name)


def _reward_keys(raw: dict[str, Any]) -> list[str]:
    from boxpush2d.rewards import TERMS

    return [*TERMS, "preset"]


def _scene_params_model(raw: dict[str, Any]):
    from boxpush2d.multi import MULTI_ENV_SPECS, is_multi
    from boxpush2d.scenes.generators import FAMILIES

    env = raw.get("env") if isinstance(raw.get("env"), dict) else {}
    kwargs = env.get("kwargs") if isinstance(env.get("kwargs"), dict) else {}
    env_id = str(env.get("id", ""))
    if is_multi(env_id):  # several agents: the push_collab generator's parameters (n_agents, needs, ...)
        from boxpush2d.multi.scene import CollabParams

        own = MULTI_ENV_SPECS[env_id if env_id in MULTI_ENV_SPECS else f"boxpush2d/{env_id}"]["scene"]
        return CollabParams if kwargs.get("scene", own) == own else None
    scene = kwargs.get("scene") or _env_class(env_id).DEFAULTS.get("scene")
    fam = FAMILIES.get(scene) if isinstance(scene, str) else None
    return fam.params if fam else None


def _env_config(raw: dict[str, Any]):
    from boxpush2d.envs.base import EnvConfig
    from boxpush2d.multi import is_multi

    env = raw.get("env") if isinstance(raw.get("env"), dict) else {}
    if is_multi(str(env.get("id", ""))):
        from boxpush2d.multi.parallel import MultiConfig

        return MultiConfig
    return EnvConfig


def _curiosity_config(raw: dict[str, Any]):
    from boxpush2d.training.config import CuriosityConfig

    return CuriosityConfig


# The free dicts of a RunConfig and the keys valid under each (see config.set_dotted).
RUN_CONFIG_HOOKS = {
    ("hyperparameters",): lambda raw: hyperparameter_names(str(raw.get("algo", "ppo"))),
    ("rewards",): _reward_keys,
    ("env", "kwargs"): _env_config,
    ("env", "kwargs", "rewards"): _reward_keys,
    ("env", "kwargs", "scene_params"): _scene_params_model,
    ("intrinsic", "curiosity"): _curiosity_config,
}


def apply_override(raw: dict[str, Any], dotted: str, value: Any, where: str) -> None:
    set_dotted(raw, dotted, value, RunConfig, RUN_CONFIG_HOOKS, where)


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


# Settings of how a run executes, not of what it computes: `workers` shards the same batch and gives
# bit-identical results (tests/envs/test_workers.py), so it stays out of the run's identity and a store
# resumes across it (and across the day the field was added).
EXECUTION_ONLY = ("workers",)


def run_id(config: dict[str, Any]) -> str:
    what = {k: v for k, v in config.items() if k not in EXECUTION_ONLY}
    blob = json.dumps(what, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:12]


def expand(spec: StudySpec, base: RunConfig) -> list[Run]:
    """All runs: seeds x variants (seed-major), each config validated (dotted paths and the env's own config)."""
    variants = variant_overrides(spec, base)
    if spec.baseline not in variants:
        raise ConfigError([unknown_name_message("baseline variant", spec.baseline, list(variants))])
    bad = [why for v in variants if (why := name_problem(v)) is not None]
    if bad:
        raise ConfigError([f"generated variant: {why}" for why in bad])
    base_raw = base.model_dump(mode="json")
    configs = {}
    for name, overrides in variants.items():
        raw = copy.deepcopy(base_raw)
        for dotted, value in {**spec.overrides, **overrides}.items():
            if dotted == "rewards":
                raw["rewards"] = copy.deepcopy(value)
                continue
            apply_override(raw, dotted, value, f"variants.{name}")
        cfg = parse_model(RunConfig, raw, f"variant '{name}'")
        _check_env(cfg, name, spec.eval)
        configs[name] = cfg
    # Seed-major: a study stopped part-way has every variant at the same seeds, so it already compares.
    runs = []
    for seed in spec.seeds:
        for name, cfg in configs.items():
            seeded = cfg.model_copy(update={"seed": seed})
            runs.append(Run(run_id(seeded.model_dump(mode="json")), name, seed, seeded))
    return runs


def eval_env_kwargs(own: dict[str, Any], scene: str) -> dict[str, Any]:
    """The run's env kwargs with its scene replaced by an evaluation scene ('' keeps its own).
    Family parameters carry over only between families that share their parameter model."""
    from boxpush2d.scenes.generators import FAMILIES

    kwargs = dict(own)
    if scene:
        old = kwargs.get("scene")
        kwargs["scene"] = scene
        same_params = old in FAMILIES and scene in FAMILIES and FAMILIES[old].params is FAMILIES[scene].params
        if not same_params:
            kwargs.pop("scene_params", None)
    return kwargs


def _check_env(cfg: RunConfig, variant: str, evaluation: StudyEval) -> None:
    """Build the env, every evaluation scene, the curriculum and the curiosity config now: a bad
    value fails here (and at --dry-run), not in a worker after every run has trained."""
    from boxpush2d.multi import is_multi, parallel_env
    from boxpush2d.training.config import CuriosityConfig, load_run_curriculum

    try:
        load_run_curriculum(cfg)
        if cfg.intrinsic is not None and cfg.intrinsic.curiosity is not None:
            parse_model(CuriosityConfig, cfg.intrinsic.curiosity, "intrinsic.curiosity")
    except ConfigError as err:
        raise ConfigError([f"variant '{variant}': {p}" for p in err.problems], err.source) from None
    for scene in evaluation.scenes or [""]:
        where = f"variant '{variant}'" + (f", eval scene '{scene}'" if scene else "")
        if is_multi(cfg.env.id):
            try:
                penv = parallel_env(cfg.env.id, **eval_env_kwargs(cfg.env_kwargs(), scene))
                penv.reset(seed=evaluation.seed)
            except ConfigError as err:
                raise ConfigError([f"{where}: {p}" for p in err.problems]) from None
            continue
        try:
            env = gym.make(cfg.env.id, **eval_env_kwargs(cfg.env_kwargs(), scene))
            try:
                if not scene:
                    check_algo_action_space(cfg.algo, env.action_space, cfg.env.id)
                env.reset(seed=evaluation.seed)
            finally:
                env.close()
        except ConfigError as err:
            raise ConfigError([f"{where}: {p}" for p in err.problems]) from None
        except BoxPushError as err:
            raise ConfigError([f"{where}: {err}"]) from None

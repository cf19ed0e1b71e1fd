"""Composition: weights by name, the env's energy normaliser, and the weighted per-term values."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from boxpush2d.config import unknown_name_message
from boxpush2d.errors import ConfigError
from boxpush2d.rewards.context import StepContext
from boxpush2d.rewards.presets import PRESETS
from boxpush2d.rewards.terms import TERMS


def resolve_weights(spec: dict[str, Any] | str | None, default_preset: str) -> dict[str, float]:
    """`{"preset": name, term: weight, ...}`, a preset name, or term weights alone."""
    if spec is None:
        spec = {"preset": default_preset}
    if isinstance(spec, str):
        spec = {"preset": spec}
    spec = dict(spec)
    problems = []
    preset = spec.pop("preset", None)
    weights: dict[str, float] = {}
    if preset is not None:
        if preset not in PRESETS:
            problems.append("rewards.preset: " + unknown_name_message("preset", preset, list(PRESETS)))
        else:
            weights.update(PRESETS[preset])
    for name, w in spec.items():
        if name not in TERMS:
            problems.append("rewards: " + unknown_name_message("reward term", name, list(TERMS)))
        elif not isinstance(w, int | float) or isinstance(w, bool) or not math.isfinite(w):
            problems.append(f"rewards.{name}: weight must be a finite number, got {w!r}")
        else:
            weights[name] = float(w)
    if problems:
        raise ConfigError(problems)
    return weights


class MinMax:
    """Running min and max of a history per world, kept across episodes (the study's normalisation)."""

    def __init__(self, n: int = 1) -> None:
        self.lo = np.full(n, math.inf)
        self.hi = np.full(n, -math.inf)

    def update(self, value: np.ndarray, where: np.ndarray) -> None:
        self.lo = np.where(where, np.minimum(self.lo, value), self.lo)
        self.hi = np.where(where, np.maximum(self.hi, value), self.hi)

    def spread(self) -> np.ndarray:
        return self.hi > self.lo

    def normalise(self, value: np.ndarray) -> np.ndarray:
        """(v - min) / (max - min), and 1 where min == max (the study's convention)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            scaled = np.clip((value - self.lo) / (self.hi - self.lo), 0.0, 1.0)
        return np.where(self.spread(), scaled, 1.0)

    def reset(self, worlds: np.ndarray) -> None:
        """Forget the history of some worlds (a fresh env in that slot)."""
        self.lo[worlds], self.hi[worlds] = math.inf, -math.inf


class EnergyNormaliser:
    """c(t) over pushing decisions and the relative episode energy over successful episodes."""

    def __init__(self, n: int = 1) -> None:
        self.step_energy = MinMax(n)  # E(t) over pushing decisions
        self.episode_energy = MinMax(n)  # sum of E(t) over successful episodes

    # The histories are kept on every decision; the costs are worked out only when asked (`value`),
    # NaN otherwise: a term added later (by a curriculum) sees the history of the whole run.
    def energy_cost(self, energy: np.ndarray, pushing: np.ndarray, value: bool = True) -> np.ndarray:
        self.step_energy.update(energy, pushing)
        if not value:
            return np.full(len(energy), np.nan)
        return np.where(pushing, self.step_energy.normalise(energy), 0.0)

    def episode_energy_cost(self, episode_energy: np.ndarray, success: np.ndarray, value: bool = True) -> np.ndarray:
        self.episode_energy.update(episode_energy, success)
        if not value:
            return np.full(len(episode_energy), np.nan)
        ok = success & self.episode_energy.spread()
        return np.where(ok, self.episode_energy.normalise(episode_energy), 0.0)


def weighted_terms(weights: dict[str, float], ctx: StepContext) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(Σ weight·term, every weighted term by name), each (N,); the terms add up to the total exactly
    (summed in the weights' order from 0, as a plain Python sum would)."""
    parts = {name: w * TERMS[name].fn(ctx) for name, w in weights.items()}
    total = np.zeros(len(ctx.step))
    for value in parts.values():
        total = total + value
    return total, parts


class RewardFn:
    """Sum of weight x term for one env; `__call__` returns the total and every weighted term by name."""

    def __init__(self, weights: dict[str, float]):
        self.weights = dict(weights)
        self.energy = EnergyNormaliser(1)

    def with_weights(self, weights: dict[str, float]) -> RewardFn:
        """New weights, the same energy history (it is kept across episodes of one env)."""
        fn = RewardFn(weights)
        fn.energy = self.energy
        return fn

    def energy_cost(self, energy: float, pushing: bool) -> np.ndarray:
        return self.energy.energy_cost(np.array([energy]), np.array([pushing]))

    def episode_energy_cost(self, episode_energy: float, success: bool) -> np.ndarray:
        return self.energy.episode_energy_cost(np.array([episode_energy]), np.array([success]))

    def __call__(self, ctx: StepContext) -> tuple[float, dict[str, float]]:
        total, parts = weighted_terms(self.weights, ctx)
        return float(total[0]), {k: float(v[0]) for k, v in parts.items()}

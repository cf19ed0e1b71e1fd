"""Composition: weights by name, the env's energy normaliser, and the weighted per-term values."""

from __future__ import annotations

import math
from typing import Any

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
    """Running min and max of a history, kept across episodes (the study's normalisation)."""

    def __init__(self) -> None:
        self.lo = math.inf
        self.hi = -math.inf

    def update(self, value: float) -> None:
        self.lo = min(self.lo, value)
        self.hi = max(self.hi, value)

    def normalise(self, value: float) -> float:
        """(v - min) / (max - min), and 1 when min == max (the study's convention)."""
        if not self.hi > self.lo:
            return 1.0
        return min(max((value - self.lo) / (self.hi - self.lo), 0.0), 1.0)


class RewardFn:
    """Sum of weight x term; `__call__` returns the total and every weighted term by name."""

    def __init__(self, weights: dict[str, float]):
        self.weights = dict(weights)
        self._terms = [(name, TERMS[name].fn, w) for name, w in self.weights.items()]
        self.step_energy = MinMax()  # E(t) over pushing decisions
        self.episode_energy = MinMax()  # sum of E(t) over successful episodes

    def with_weights(self, weights: dict[str, float]) -> RewardFn:
        """New weights, the same energy history (it is kept across episodes of one env)."""
        fn = RewardFn(weights)
        fn.step_energy, fn.episode_energy = self.step_energy, self.episode_energy
        return fn

    def energy_cost(self, energy: float, pushing: bool) -> float:
        if pushing:
            self.step_energy.update(energy)
            return self.step_energy.normalise(energy)
        return 0.0

    def episode_energy_cost(self, episode_energy: float, success: bool) -> float:
        if not success:
            return 0.0
        self.episode_energy.update(episode_energy)
        return self.episode_energy.normalise(episode_energy) if self.episode_energy.hi > self.episode_energy.lo else 0.0

    def __call__(self, ctx: StepContext) -> tuple[float, dict[str, float]]:
        parts = {name: w * fn(ctx) for name, fn, w in self._terms}
        return sum(parts.values()), parts  # plain sum: the info values add up to it exactly

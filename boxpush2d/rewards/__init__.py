"""Reward terms as named pure functions, presets of weights, and their composition."""

from boxpush2d.rewards.compose import MinMax, RewardFn, resolve_weights
from boxpush2d.rewards.context import RewardParams, Snapshot, StepContext
from boxpush2d.rewards.presets import PRESETS
from boxpush2d.rewards.terms import TERMS, term

__all__ = [
    "PRESETS",
    "TERMS",
    "MinMax",
    "RewardFn",
    "RewardParams",
    "Snapshot",
    "StepContext",
    "resolve_weights",
    "term",
]

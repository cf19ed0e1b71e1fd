"""The read-only step context that every reward term reads, and the snapshot it is built from.

Both hold arrays over a batch of N worlds (N = 1 for one env): every term is one array function
that the batched core and the per-env reference alike call.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Annotated

import numpy as np
from pydantic import Field

from boxpush2d.config import Closed


@dataclass(frozen=True)
class Snapshot:
    """Poses and velocities after a decision, plus the task's goal measures, per world."""

    agent: np.ndarray  # (N, 3): x [m], y [m], angle [rad]
    agent_velocity: np.ndarray  # (N, 3): vx, vy [m/s], omega [rad/s]
    box: np.ndarray  # (N, 3): the goal box's pose (zeros where has_box is False)
    has_box: np.ndarray  # (N,) bool: the task has a goal box
    goal_distance: np.ndarray  # (N,) [m] d^t: goal box (or agent) to its goal
    orientation_error: np.ndarray  # (N,) [rad] phi^t(j, g), signed; 0 when orientation is ignored


class RewardParams(Closed):
    """Constants of the reward terms (not weights)."""

    lambda1: Annotated[float, Field(gt=0)] = 1.0  # orientation: tau = exp(-l1 (|d| / (l2 l_j))^2)
    lambda2: Annotated[float, Field(gt=0)] = 2.0
    theta_alpha: Annotated[float, Field(gt=0)] = 0.26  # [rad] "orientation matched" threshold
    penalty_offset: Annotated[float, Field(ge=0)] = 0.5  # exploration_hard: cost per collision
    penalty_growth: Annotated[float, Field(ge=0)] = 1.0  # ... plus this times the episode's count
    safe_distance: Annotated[float, Field(gt=0)] = 1.0  # [m] proximity shaping starts here


def stack_params(params: Sequence[RewardParams]) -> SimpleNamespace:
    """Per-world reward constants as (N,) arrays, one attribute per RewardParams field."""
    return SimpleNamespace(
        **{name: np.array([getattr(p, name) for p in params], dtype=float) for name in RewardParams.model_fields}
    )


def restack_params(stacked: SimpleNamespace, params: Sequence[RewardParams], rows: Sequence[int]) -> None:
    """`stack_params` redone only for `rows` (worlds that were reset), in place."""
    for name in RewardParams.model_fields:
        column = getattr(stacked, name)
        for i in rows:
            column[i] = getattr(params[i], name)


def _zeros() -> np.ndarray:
    return np.zeros(1)


@dataclass(frozen=True)
class StepContext:
    """One decision of N worlds; every field but `dt` and `params` is an (N,) array."""

    prev: Snapshot
    cur: Snapshot
    dt: float  # [s] length of the decision
    step: np.ndarray  # decision index in the episode, from 1
    params: SimpleNamespace  # RewardParams fields as (N,) arrays (stack_params)
    box_radius: np.ndarray  # [m] l_j, radius of the goal box's object field (half diagonal)
    collided: np.ndarray  # agent or goal box touched an obstacle or wall in the decision
    collisions_began: np.ndarray  # agent-obstacle/-wall and box-obstacle/-wall contacts that began
    agent_collisions_began: np.ndarray  # only the agent's
    episode_collisions: np.ndarray  # agent collisions so far this episode, this decision included
    impact_speed: np.ndarray  # [m/s] sum over begun agent collisions of impulse / agent mass
    pushing: np.ndarray  # the agent touched a box during the decision
    energy: np.ndarray  # [J] E(t): work against floor friction on the boxes in the decision
    energy_cost: np.ndarray  # c(t) in [0, 1], normalised by the env's running min and max
    episode_energy_cost: np.ndarray  # relative episode energy in [0, 1] (set on success)
    success: np.ndarray
    target_reached: np.ndarray
    action: np.ndarray  # (N, k) normalised to [-1, 1]
    nearest_obstacle: np.ndarray = field(default_factory=_zeros)  # [m] from the agent's edge (inf: none)

"""The read-only step context that every reward term reads, and the snapshot it is built from."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Annotated

import numpy as np
from pydantic import Field

from boxpush2d.config import Closed


@dataclass(frozen=True)
class Snapshot:
    """Poses and velocities after a decision, plus the task's goal measures."""

    agent: tuple[float, float, float]  # x [m], y [m], angle [rad]
    agent_velocity: tuple[float, float, float]  # vx, vy [m/s], omega [rad/s]
    box: tuple[float, float, float] | None  # the goal box, when the task has one
    goal_distance: float  # [m] d^t: goal box (or agent) to its goal
    orientation_error: float  # [rad] phi^t(j, g), signed; 0 when orientation is ignored


class RewardParams(Closed):
    """Constants of the reward terms (not weights)."""

    lambda1: Annotated[float, Field(gt=0)] = 1.0  # orientation: tau = exp(-l1 (|d| / (l2 l_j))^2)
    lambda2: Annotated[float, Field(gt=0)] = 2.0
    theta_alpha: Annotated[float, Field(gt=0)] = 0.26  # [rad] "orientation matched" threshold
    penalty_offset: Annotated[float, Field(ge=0)] = 0.5  # exploration_hard: cost per collision
    penalty_growth: Annotated[float, Field(ge=0)] = 1.0  # ... plus this times the episode's count
    safe_distance: Annotated[float, Field(gt=0)] = 1.0  # [m] proximity shaping starts here


@dataclass(frozen=True)
class StepContext:
    prev: Snapshot
    cur: Snapshot
    dt: float  # [s] length of the decision
    step: int  # decision index in the episode, from 1
    params: RewardParams
    box_radius: float = 1.0  # [m] l_j, radius of the goal box's object field (half diagonal)
    collided: bool = False  # agent or goal box touched an obstacle or wall in the decision
    collisions_began: int = 0  # agent-obstacle/-wall and box-obstacle/-wall contacts that began
    agent_collisions_began: int = 0  # only the agent's
    episode_collisions: int = 0  # agent collisions so far this episode, this decision included
    impact_speed: float = 0.0  # [m/s] sum over begun agent collisions of impulse / agent mass
    pushing: bool = False  # the agent touched a box during the decision
    energy: float = 0.0  # [J] E(t): work against floor friction on the boxes in the decision
    energy_cost: float = 0.0  # c(t) in [0, 1], normalised by the env's running min and max
    episode_energy_cost: float = 0.0  # relative episode energy in [0, 1] (set on success)
    success: bool = False
    target_reached: bool = False
    action: np.ndarray = field(default_factory=lambda: np.zeros(0))  # normalised to [-1, 1]
    nearest_obstacle: float = float("inf")  # [m] from the agent's edge, by its rays

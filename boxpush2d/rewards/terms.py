"""Reward terms: small pure functions of a StepContext, registered by name.

A term returns its unweighted value; the env multiplies by the user's weight. Progress terms are
positive when things improve; costs are positive and take a negative weight.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from boxpush2d.rewards.context import StepContext

TermFn = Callable[[StepContext], float]


@dataclass(frozen=True)
class Term:
    name: str
    fn: TermFn
    doc: str


TERMS: dict[str, Term] = {}


def term(name: str):
    def register(fn: TermFn) -> TermFn:
        if name in TERMS:
            raise ValueError(f"reward term '{name}' registered twice")
        TERMS[name] = Term(name, fn, (fn.__doc__ or "").strip())
        return fn

    return register


# --- box-manipulation study (appendix) -------------------------------------------------------
@term("forward")
def forward(c: StepContext) -> float:
    """Forward progress d^{t-1} - d^t [m] of the goal box (or agent) to its goal; 0 on a collision."""
    return 0.0 if c.collided else c.prev.goal_distance - c.cur.goal_distance


@term("orientation")
def orientation(c: StepContext) -> float:
    """Orientation progress r_o / w_2: tau when aligned within theta_alpha, else +-tau |dphi|."""
    if c.collided:
        return 0.0
    p = c.params
    tau = math.exp(-p.lambda1 * (c.cur.goal_distance / (p.lambda2 * c.box_radius)) ** 2)
    phi_prev, phi = c.prev.orientation_error, c.cur.orientation_error
    if abs(phi) <= p.theta_alpha:
        return tau
    change = abs(phi_prev - phi)
    return tau * change if abs(phi_prev) >= abs(phi) else -tau * change


@term("collision")
def collision(c: StepContext) -> float:
    """Cost dt [s] while the agent or the box touches an obstacle or wall (touching the box is free)."""
    return c.dt if c.collided else 0.0


@term("time")
def finish_time(c: StepContext) -> float:
    """Cost dt [s] every decision: finishing sooner pays."""
    return c.dt


@term("success")
def success(c: StepContext) -> float:
    """1 on the decision that finishes the goal."""
    return 1.0 if c.success else 0.0


# --- physics-aware study ---------------------------------------------------------------------
@term("energy")
def energy(c: StepContext) -> float:
    """Adaptive energy cost c(t) = (E - E_min) / (E_max - E_min) while pushing, else 0."""
    return c.energy_cost if c.pushing else 0.0


@term("raw_energy")
def raw_energy(c: StepContext) -> float:
    """Cost E(t) [J]: work against floor friction on the boxes in the decision."""
    return c.energy


@term("pushing")
def pushing(c: StepContext) -> float:
    """1 on decisions in which the agent touches a box."""
    return 1.0 if c.pushing else 0.0


@term("not_pushing")
def not_pushing(c: StepContext) -> float:
    """1 on decisions in which the agent does not touch a box (the studies' 'otherwise')."""
    return 0.0 if c.pushing or c.success else 1.0


@term("wall_collision")
def wall_collision(c: StepContext) -> float:
    """Count of agent or box contacts with obstacles or walls that began in the decision."""
    return float(c.collisions_began)


@term("success_energy")
def success_energy(c: StepContext) -> float:
    """On success, 1 - c(tau)/2: the success reward falls (to half) with the relative episode energy."""
    return 1.0 - 0.5 * c.episode_energy_cost if c.success else 0.0


# --- exploration study -----------------------------------------------------------------------
@term("target")
def target(c: StepContext) -> float:
    """1 when the agent touches the target."""
    return 1.0 if c.target_reached else 0.0


@term("collisions")
def collisions(c: StepContext) -> float:
    """Count of the agent's contacts with obstacles or walls that began in the decision."""
    return float(c.agent_collisions_began)


@term("collision_hard")
def collision_hard(c: StepContext) -> float:
    """The exploration study's harder penalty (section 6.3, Figure 4): p = offset + growth x c_o once
    the episode has had a collision (c_o its count so far, growth 1 in the study), 0 before; the term
    is p's increase in this decision, so the first collision costs offset + growth, each later one growth."""
    n, k = c.agent_collisions_began, c.episode_collisions
    p = c.params

    def penalty(count: int) -> float:
        return p.penalty_offset + p.penalty_growth * count if count > 0 else 0.0

    return penalty(k) - penalty(k - n)


@term("soft_collision")
def soft_collision(c: StepContext) -> float:
    """Cost: impact speed [m/s] of the agent's collisions that began in the decision."""
    return c.impact_speed


@term("step")
def step(c: StepContext) -> float:
    """Cost 1 per decision."""
    return 1.0


# --- common shaping --------------------------------------------------------------------------
@term("approach")
def approach(c: StepContext) -> float:
    """Progress [m] of the agent towards the goal box's centre; 0 without a box or once touching it."""
    if c.prev.box is None or c.cur.box is None or c.pushing:
        return 0.0
    before = math.dist(c.prev.agent[:2], c.prev.box[:2])
    return before - math.dist(c.cur.agent[:2], c.cur.box[:2])


@term("proximity")
def proximity(c: StepContext) -> float:
    """Cost in [0, 1]: how far inside the safe distance the nearest obstacle is."""
    d = c.nearest_obstacle
    return max(0.0, 1.0 - d / c.params.safe_distance) if math.isfinite(d) else 0.0


@term("action")
def action_magnitude(c: StepContext) -> float:
    """Cost: squared norm of the normalised action."""
    return float(np.sum(np.square(c.action)))

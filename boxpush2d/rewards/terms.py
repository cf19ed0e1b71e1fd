"""Reward terms: small pure array functions of a StepContext, registered by name.

A term returns its unweighted value for each of the N worlds of the context (an (N,) array); the
env multiplies by the user's weight. Progress terms are positive when things improve; costs are
positive and take a negative weight.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from boxpush2d.rewards.context import StepContext

TermFn = Callable[[StepContext], np.ndarray]


# StepContext fields that the batched core fills only when a term of the step's weights declares it
# reads them (NaN otherwise); tests/rewards checks that every term depends on what it declares alone
ON_DEMAND = frozenset({"energy_cost", "episode_energy_cost", "nearest_obstacle"})


@dataclass(frozen=True)
class Term:
    name: str
    fn: TermFn
    doc: str
    reads: frozenset[str] = frozenset()  # the ON_DEMAND fields it reads


TERMS: dict[str, Term] = {}


def term(name: str, reads: tuple[str, ...] = ()):
    if not set(reads) <= ON_DEMAND:
        raise ValueError(f"reward term '{name}': reads {sorted(set(reads) - ON_DEMAND)}, not on demand")

    def register(fn: TermFn) -> TermFn:
        if name in TERMS:
            raise ValueError(f"reward term '{name}' registered twice")
        TERMS[name] = Term(name, fn, (fn.__doc__ or "").strip(), frozenset(reads))
        return fn

    return register


def _flag(mask: np.ndarray) -> np.ndarray:
    return np.where(mask, 1.0, 0.0)


# --- box-manipulation study (appendix) -------------------------------------------------------
@term("forward")
def forward(c: StepContext) -> np.ndarray:
    """Forward progress d^{t-1} - d^t [m] of the goal box (or agent) to its goal; 0 on a collision."""
    return np.where(c.collided, 0.0, c.prev.goal_distance - c.cur.goal_distance)


@term("orientation")
def orientation(c: StepContext) -> np.ndarray:
    """Orientation progress r_o / w_2: tau when aligned within theta_alpha, else +-tau |dphi|."""
    p = c.params
    tau = np.exp(-p.lambda1 * (c.cur.goal_distance / (p.lambda2 * c.box_radius)) ** 2)
    phi_prev, phi = c.prev.orientation_error, c.cur.orientation_error
    change = np.abs(phi_prev - phi)
    moved = np.where(np.abs(phi_prev) >= np.abs(phi), tau * change, -tau * change)
    return np.where(c.collided, 0.0, np.where(np.abs(phi) <= p.theta_alpha, tau, moved))


@term("collision")
def collision(c: StepContext) -> np.ndarray:
    """Cost dt [s] while the agent or the box touches an obstacle or wall (touching the box is free)."""
    return np.where(c.collided, c.dt, 0.0)


@term("time")
def finish_time(c: StepContext) -> np.ndarray:
    """Cost dt [s] every decision: finishing sooner pays."""
    return np.full(len(c.step), c.dt)


@term("success")
def success(c: StepContext) -> np.ndarray:
    """1 on the decision that finishes the goal."""
    return _flag(c.success)


# --- physics-aware study ---------------------------------------------------------------------
@term("energy", reads=("energy_cost",))
def energy(c: StepContext) -> np.ndarray:
    """Adaptive energy cost c(t) = (E - E_min) / (E_max - E_min) while pushing, else 0."""
    return np.where(c.pushing, c.energy_cost, 0.0)


@term("raw_energy")
def raw_energy(c: StepContext) -> np.ndarray:
    """Cost E(t) [J]: work against floor friction on the boxes in the decision."""
    return np.asarray(c.energy, dtype=float)


@term("pushing")
def pushing(c: StepContext) -> np.ndarray:
    """1 on decisions in which the agent touches a box."""
    return _flag(c.pushing)


@term("not_pushing")
def not_pushing(c: StepContext) -> np.ndarray:
    """1 on decisions in which the agent does not touch a box (the studies' 'otherwise')."""
    return _flag(~(c.pushing | c.success))


@term("wall_collision")
def wall_collision(c: StepContext) -> np.ndarray:
    """Count of agent or box contacts with obstacles or walls that began in the decision."""
    return np.asarray(c.collisions_began, dtype=float)


@term("success_energy", reads=("episode_energy_cost",))
def success_energy(c: StepContext) -> np.ndarray:
    """On success, 1 - c(tau)/2: the success reward falls (to half) with the relative episode energy."""
    return np.where(c.success, 1.0 - 0.5 * c.episode_energy_cost, 0.0)


# --- exploration study -----------------------------------------------------------------------
@term("target")
def target(c: StepContext) -> np.ndarray:
    """1 when the agent touches the target."""
    return _flag(c.target_reached)


@term("collisions")
def collisions(c: StepContext) -> np.ndarray:
    """Count of the agent's contacts with obstacles or walls that began in the decision."""
    return np.asarray(c.agent_collisions_began, dtype=float)


@term("collision_hard")
def collision_hard(c: StepContext) -> np.ndarray:
    """The exploration study's harder penalty (section 6.3, Figure 4): p = offset + growth x c_o once
    the episode has had a collision (c_o its count so far, growth 1 in the study), 0 before; the term
    is p's increase in this decision, so the first collision costs offset + growth, each later one growth."""
    n = np.asarray(c.agent_collisions_began, dtype=float)
    k = np.asarray(c.episode_collisions, dtype=float)
    p = c.params

    def penalty(count: np.ndarray) -> np.ndarray:
        return np.where(count > 0, p.penalty_offset + p.penalty_growth * count, 0.0)

    return penalty(k) - penalty(k - n)


@term("soft_collision")
def soft_collision(c: StepContext) -> np.ndarray:
    """Cost: impact speed [m/s] of the agent's collisions that began in the decision."""
    return np.asarray(c.impact_speed, dtype=float)


@term("step")
def step(c: StepContext) -> np.ndarray:
    """Cost 1 per decision."""
    return np.ones(len(c.step))


# --- common shaping --------------------------------------------------------------------------
def _reach(s) -> np.ndarray:
    return np.hypot(s.agent[:, 0] - s.box[:, 0], s.agent[:, 1] - s.box[:, 1])


@term("approach")
def approach(c: StepContext) -> np.ndarray:
    """Progress [m] of the agent towards the goal box's centre; 0 without a box or once touching it."""
    return np.where(c.cur.has_box & ~c.pushing, _reach(c.prev) - _reach(c.cur), 0.0)


@term("proximity", reads=("nearest_obstacle",))
def proximity(c: StepContext) -> np.ndarray:
    """Cost in [0, 1]: how far inside the safe distance the nearest obstacle is."""
    d = c.nearest_obstacle
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(d), np.maximum(0.0, 1.0 - d / c.params.safe_distance), 0.0)


@term("action")
def action_magnitude(c: StepContext) -> np.ndarray:
    """Cost: squared norm of the normalised action."""
    return np.sum(np.square(c.action), axis=-1)

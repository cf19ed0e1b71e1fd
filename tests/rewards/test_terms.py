"""Each reward term against hand-computed values in constructed contexts (batches of one world,
and one batch of several worlds computed at once)."""

import math

import numpy as np
import pytest

from boxpush2d.errors import ConfigError
from boxpush2d.rewards import (
    PRESETS,
    TERMS,
    MinMax,
    RewardFn,
    RewardParams,
    Snapshot,
    StepContext,
    resolve_weights,
)
from boxpush2d.rewards.context import stack_params


def snap(d=2.0, phi=0.0, agent=(0, 0, 0), box=(1, 0, 0)):
    return Snapshot(
        agent=np.array([agent], dtype=float),
        agent_velocity=np.zeros((1, 3)),
        box=np.array([box if box is not None else (0, 0, 0)], dtype=float),
        has_box=np.array([box is not None]),
        goal_distance=np.array([d], dtype=float),
        orientation_error=np.array([phi], dtype=float),
    )


DEFAULTS = dict(collided=False, collisions_began=0, agent_collisions_began=0, episode_collisions=0,
                impact_speed=0.0, pushing=False, energy=0.0, energy_cost=0.0, episode_energy_cost=0.0,
                success=False, target_reached=False, nearest_obstacle=math.inf)  # fmt: skip


def ctx(prev=None, cur=None, params=None, action=(0.0,), dt=0.1, **kw):
    fields = {k: np.array([kw.get(k, v)]) for k, v in DEFAULTS.items()}
    return StepContext(prev=prev or snap(), cur=cur or snap(), dt=dt, step=np.array([1]),
                       params=stack_params([params or RewardParams()]), box_radius=np.array([1.0]),
                       action=np.array([action], dtype=float), **fields)  # fmt: skip


def value(name, c):
    out = TERMS[name].fn(c)
    assert out.shape == (1,), name
    return float(out[0])


def test_forward_progress_and_its_zero_on_collision():
    c = ctx(prev=snap(d=3.0), cur=snap(d=2.75))
    assert value("forward", c) == pytest.approx(0.25)
    assert value("forward", ctx(prev=snap(d=3.0), cur=snap(d=2.75), collided=True)) == 0.0
    assert value("forward", ctx(prev=snap(d=2.0), cur=snap(d=2.5))) == pytest.approx(-0.5)


def test_orientation_progress_four_cases():
    p = RewardParams(lambda1=1.0, lambda2=2.0, theta_alpha=0.2)
    tau = math.exp(-1.0 * (1.0 / (2.0 * 1.0)) ** 2)  # d^t = 1, l_j = 1
    # 1: collision
    assert value("orientation", ctx(snap(1, 0.5), snap(1, 0.3), params=p, collided=True)) == 0.0
    # 2: aligned within theta_alpha
    assert value("orientation", ctx(snap(1, 0.5), snap(1, 0.1), params=p)) == pytest.approx(tau)
    # 3: improving: |phi_prev| >= |phi|
    assert value("orientation", ctx(snap(1, 0.9), snap(1, 0.6), params=p)) == pytest.approx(tau * 0.3)
    # 4: worsening
    assert value("orientation", ctx(snap(1, -0.6), snap(1, -0.9), params=p)) == pytest.approx(-tau * 0.3)


def test_collision_and_time_are_costs_of_dt():
    assert value("collision", ctx(collided=True)) == pytest.approx(0.1)
    assert value("collision", ctx()) == 0.0
    assert value("time", ctx(dt=0.25)) == 0.25


def test_energy_min_max_normalisation_including_the_equal_case():
    mm = MinMax()
    yes = np.array([True])
    assert mm.normalise(np.array([3.0]))[0] == 1.0  # empty history: equal min and max
    mm.update(np.array([3.0]), yes)
    assert mm.normalise(np.array([3.0]))[0] == 1.0  # min == max
    mm.update(np.array([1.0]), yes)
    mm.update(np.array([5.0]), yes)
    mm.update(np.array([99.0]), np.array([False]))  # not recorded
    assert mm.normalise(np.array([2.0]))[0] == pytest.approx(0.25)
    both = MinMax(2)  # two worlds, two histories
    both.update(np.array([1.0, 10.0]), np.array([True, True]))
    both.update(np.array([3.0, 0.0]), np.array([True, False]))
    np.testing.assert_allclose(both.normalise(np.array([2.0, 10.0])), [0.5, 1.0])
    fn = RewardFn({"energy": -0.5})
    assert fn.energy_cost(2.0, pushing=True) == 1.0  # first pushing step: equal case
    assert fn.energy_cost(4.0, pushing=True) == 1.0
    assert fn.energy_cost(3.0, pushing=True) == pytest.approx(0.5)
    assert fn.energy_cost(9.0, pushing=False) == 0.0  # not pushing: no cost, history untouched
    assert fn.energy.step_energy.hi[0] == 4.0
    c = ctx(pushing=True, energy_cost=0.5)
    assert fn(c) == (pytest.approx(-0.25), {"energy": pytest.approx(-0.25)})
    assert value("energy", ctx(pushing=False, energy_cost=0.5)) == 0.0


def test_success_energy_falls_with_relative_episode_energy():
    fn = RewardFn({"success_energy": 100.0})
    assert fn.episode_energy_cost(50.0, success=True) == 0.0  # first success: nothing to compare
    assert fn.episode_energy_cost(10.0, success=True) == 0.0  # the cheapest so far
    assert fn.episode_energy_cost(30.0, success=True) == pytest.approx(0.5)
    assert value("success_energy", ctx(success=True, episode_energy_cost=0.5)) == pytest.approx(0.75)
    assert value("success_energy", ctx(success=True, episode_energy_cost=1.0)) == pytest.approx(0.5)
    assert value("success_energy", ctx(success=False, episode_energy_cost=0.0)) == 0.0


def test_exploration_terms():
    assert value("target", ctx(target_reached=True)) == 1.0
    assert value("collisions", ctx(agent_collisions_began=2)) == 2.0
    assert value("step", ctx()) == 1.0
    assert value("soft_collision", ctx(impact_speed=1.5)) == 1.5


def test_harder_penalty_is_offset_plus_collision_count():
    """Exploration study, section 6.3: p = p_offset + c_o. The term is p's increase in a decision:
    offset + 1 for the episode's first collision, 1 for each later one, 0 without a collision."""
    p = RewardParams(penalty_offset=0.5, penalty_growth=1.0)
    hard = [(n, k, value("collision_hard", ctx(agent_collisions_began=n, episode_collisions=k, params=p)))
            for n, k in ((1, 1), (1, 2), (2, 4), (0, 4), (0, 0), (3, 3))]  # fmt: skip
    assert hard == [(1, 1, 1.5), (1, 2, 1.0), (2, 4, 2.0), (0, 4, 0.0), (0, 0, 0.0), (3, 3, 3.5)]


@pytest.mark.parametrize(("offset", "allowed"), [(0.5, 5), (2.5, 3)])
def test_harder_penalty_allows_figure_4s_collisions(offset, allowed):
    """Figure 4: with the return floor at -5 (time cost left out, as in the figure) an episode ends at
    the 5th collision with offset 0.5 (Offset1) and at the 3rd with offset 2.5 (Offset2)."""
    p = RewardParams(penalty_offset=offset, penalty_growth=1.0)
    ret, k = 0.0, 0
    while ret >= -5.0:  # the env ends an episode once its return is below reward_floor
        k += 1
        ret -= value("collision_hard", ctx(agent_collisions_began=1, episode_collisions=k, params=p))
    assert k == allowed


def test_shaping_terms():
    p = RewardParams(safe_distance=2.0)
    assert value("proximity", ctx(nearest_obstacle=0.5, params=p)) == pytest.approx(0.75)
    assert value("proximity", ctx(nearest_obstacle=3.0, params=p)) == 0.0
    assert value("proximity", ctx(params=p)) == 0.0  # nothing seen
    assert value("action", ctx(action=(0.5, -1.0))) == pytest.approx(1.25)


def test_approach_is_the_agents_progress_towards_the_box():
    def at(x):
        return snap(agent=(x, 0, 0), box=(3, 4, 0))

    # from 5 m (3-4-5 triangle) to sqrt(4 + 16) m
    assert value("approach", ctx(at(0.0), at(1.0))) == pytest.approx(5.0 - math.sqrt(20.0))
    assert value("approach", ctx(at(1.0), at(0.0))) == pytest.approx(math.sqrt(20.0) - 5.0)
    assert value("approach", ctx(at(0.0), at(1.0), pushing=True)) == 0.0
    no_box = snap(box=None)
    assert value("approach", ctx(no_box, no_box)) == 0.0


def test_pushing_terms():
    assert value("pushing", ctx(pushing=True)) == 1.0 and value("not_pushing", ctx(pushing=True)) == 0.0
    assert value("not_pushing", ctx()) == 1.0
    assert value("wall_collision", ctx(collisions_began=3)) == 3.0


def test_weighted_terms_sum_to_the_reward():
    fn = RewardFn(resolve_weights({"preset": "box_manipulation", "forward": 2.0}, "box_manipulation"))
    total, parts = fn(ctx(prev=snap(3.0, 0.9), cur=snap(2.5, 0.6), success=True))
    assert parts["forward"] == pytest.approx(1.0)
    assert parts["time"] == pytest.approx(-0.1 * 0.1)
    assert sum(parts.values()) == total
    assert set(parts) == set(PRESETS["box_manipulation"])


def test_a_batch_of_worlds_gets_each_worlds_own_values():
    prev = Snapshot(agent=np.zeros((3, 3)), agent_velocity=np.zeros((3, 3)), box=np.zeros((3, 3)),
                    has_box=np.ones(3, bool), goal_distance=np.array([3.0, 3.0, 2.0]),
                    orientation_error=np.array([0.9, 0.1, -0.6]))  # fmt: skip
    cur = Snapshot(agent=np.zeros((3, 3)), agent_velocity=np.zeros((3, 3)), box=np.zeros((3, 3)),
                   has_box=np.ones(3, bool), goal_distance=np.array([2.75, 3.0, 2.5]),
                   orientation_error=np.array([0.6, 0.05, -0.9]))  # fmt: skip
    c = StepContext(prev=prev, cur=cur, dt=0.1, step=np.ones(3, int), params=stack_params([RewardParams()] * 3),
                    box_radius=np.ones(3), collided=np.array([False, True, False]), collisions_began=np.zeros(3),
                    agent_collisions_began=np.array([0, 2, 0]), episode_collisions=np.array([0, 4, 1]),
                    impact_speed=np.zeros(3), pushing=np.zeros(3, bool), energy=np.zeros(3),
                    energy_cost=np.zeros(3), episode_energy_cost=np.zeros(3), success=np.array([False, False, True]),
                    target_reached=np.zeros(3, bool), action=np.zeros((3, 2)),
                    nearest_obstacle=np.array([0.5, math.inf, 2.0]))  # fmt: skip
    for name in TERMS:  # world by world, the same as each world alone
        batch = TERMS[name].fn(c)
        for i in range(3):
            alone = StepContext(**{
                k: (v if k == "dt" else Snapshot(**{f: getattr(v, f)[i : i + 1] for f in Snapshot.__dataclass_fields__})
                    if isinstance(v, Snapshot) else type(v)(**{f: a[i : i + 1] for f, a in vars(v).items()})
                    if k == "params" else v[i : i + 1])
                for k, v in vars(c).items()
            })  # fmt: skip
            assert batch[i] == pytest.approx(TERMS[name].fn(alone)[0]), (name, i)
    np.testing.assert_allclose(TERMS["forward"].fn(c), [0.25, 0.0, -0.5])
    np.testing.assert_allclose(TERMS["collision_hard"].fn(c), [0.0, (0.5 + 4) - (0.5 + 2), 0.0])  # p(4) - p(2)


def test_unknown_terms_presets_and_bad_weights_are_named():
    with pytest.raises(ConfigError, match="unknown reward term 'forwrd' \\(did you mean 'forward'\\?\\)"):
        resolve_weights({"forwrd": 1.0}, "box_manipulation")
    with pytest.raises(ConfigError, match="unknown preset 'exploraton'"):
        resolve_weights("exploraton", "box_manipulation")
    with pytest.raises(ConfigError, match="finite number"):
        resolve_weights({"forward": float("nan")}, "box_manipulation")


def test_every_preset_names_only_registered_terms():
    for name, weights in PRESETS.items():
        assert set(weights) <= set(TERMS), name
        assert resolve_weights(name, "box_manipulation") == weights


@pytest.mark.parametrize("name", sorted(TERMS))
def test_every_term_declares_the_on_demand_fields_it_reads(name):
    # the batched core fills an on-demand field only for a term that declares it (NaN otherwise):
    # a term's value must not depend on a field it did not declare, and must on each it did
    from boxpush2d.rewards.terms import ON_DEMAND

    live = dict(pushing=True, success=True)
    for field in ON_DEMAND:
        outs = [TERMS[name].fn(ctx(**live, **{field: v})) for v in (0.3, 0.7, math.nan)]
        if field in TERMS[name].reads:
            assert outs[0] != pytest.approx(outs[1]), (name, field)
        else:
            assert np.isfinite(outs[2]).all() and outs[0] == pytest.approx(outs[1]) == outs[2], (name, field)

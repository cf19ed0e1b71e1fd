"""Study statistics against hand-computed values: means, IQM, bootstrap CIs, probability of improvement,
summaries and learning-curve bands."""

import math

import numpy as np
import pytest

from boxpush2d.ablation.stats import (
    aggregate_curves,
    better_is_higher,
    iqm,
    iqm_ci,
    mean_ci,
    probability_of_improvement,
    ratio_ci,
    summarise,
)


def test_iqm_is_the_mean_of_the_middle_half():
    assert iqm(np.arange(1, 9)) == pytest.approx(np.mean([3, 4, 5, 6]))
    assert iqm([10.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -50.0]) == pytest.approx(np.mean([2, 3, 4, 5]))  # order-free
    assert iqm([7.0]) == 7.0
    assert math.isnan(iqm([]))


def test_nan_and_none_are_dropped():
    m = mean_ci([1.0, math.nan, 3.0, None, math.inf])
    assert m.value == pytest.approx(2.0) and m.n == 2
    assert iqm([1.0, 2.0, 3.0, 4.0, math.nan]) == pytest.approx(2.5)


def test_bootstrap_ci_contains_the_estimate_and_narrows_with_more_samples():
    rng = np.random.default_rng(1)
    small, large = rng.normal(5.0, 1.0, 8), rng.normal(5.0, 1.0, 400)
    a, b = mean_ci(small), mean_ci(large)
    assert a.value == pytest.approx(small.mean()) and a.low < a.value < a.high
    assert b.low < b.value < b.high
    assert (b.high - b.low) < 0.5 * (a.high - a.low)
    q = iqm_ci(small)
    assert q.value == pytest.approx(iqm(small)) and q.low <= q.value <= q.high


def test_bootstrap_is_deterministic_under_seed():
    x = [0.1, 0.5, 0.2, 0.9, 0.4]
    assert mean_ci(x, seed=3) == mean_ci(x, seed=3)
    assert iqm_ci(x, seed=3) == iqm_ci(x, seed=3)
    assert mean_ci(x, seed=3) != mean_ci(x, seed=4)


def test_degenerate_samples_do_not_crash():
    one = mean_ci([2.5])
    assert one.value == 2.5 and one.n == 1 and math.isnan(one.low) and math.isnan(one.high)
    const = iqm_ci([1.0, 1.0, 1.0])
    assert tuple(const) == (1.0, 1.0, 1.0, 3)
    empty = mean_ci([math.nan])
    assert empty.n == 0 and all(math.isnan(v) for v in empty[:3])


def test_probability_of_improvement_small_samples():
    assert probability_of_improvement([3, 4], [1, 2]) == 1.0
    assert probability_of_improvement([1, 2], [3, 4]) == 0.0
    assert probability_of_improvement([1, 1], [1, 1]) == 0.5
    assert probability_of_improvement([3, 4], [1, 2], higher_is_better=False) == 0.0
    # pairs: (2,1) win, (2,2) tie, (2,3) loss, (3,1) win, (3,2) win, (3,3) tie -> (3 + 0.5*2) / 6
    assert probability_of_improvement([2, 3], [1, 2, 3]) == pytest.approx(4 / 6)
    assert probability_of_improvement([2, 3], [1, 2, 3], higher_is_better=False) == pytest.approx(2 / 6)
    assert math.isnan(probability_of_improvement([1.0], [math.nan]))


def test_probability_of_improvement_matches_the_pairwise_definition():
    rng = np.random.default_rng(0)
    x, y = rng.integers(0, 5, 9).astype(float), rng.integers(0, 5, 7).astype(float)
    brute = np.mean([(a > b) + 0.5 * (a == b) for a in x for b in y])
    assert probability_of_improvement(x, y) == pytest.approx(brute)
    assert probability_of_improvement(x, y, False) == pytest.approx(1 - brute)


def test_directions():
    assert better_is_higher("success_rate") and not better_is_higher("collisions_per_minute")
    assert not better_is_higher("final_position_error") and not better_is_higher("energy")
    assert better_is_higher("energy", {"energy": True})
    assert not better_is_higher("heavy_pushed_rate")  # the energy-aware mass agent should push the light box


def test_summarise_cells():
    rows = [("base", s, "", "success_rate", v) for s, v in enumerate([0.2, 0.4, 0.6])]
    rows += [("new", s, "", "success_rate", v) for s, v in enumerate([0.7, 0.8, None])]
    rows += [("base", s, "", "energy", v) for s, v in enumerate([5.0, 6.0, 7.0])]
    rows += [("new", s, "", "energy", v) for s, v in enumerate([1.0, 1.0, 1.0])]
    rows += [("base", 0, "rooms", "energy", 2.0)]
    out = summarise(rows, "base", {})
    assert list(out) == ["base", "new"] and set(out["base"]) == {"", "rooms"}
    b, n = out["base"][""]["success_rate"], out["new"][""]["success_rate"]
    assert b["mean"] == pytest.approx(0.4) and b["n"] == 3 and "p_improvement" not in b
    assert b["ci_low"] <= b["mean"] <= b["ci_high"] and b["iqm"] == pytest.approx(0.4)
    assert n["mean"] == pytest.approx(0.75) and n["n"] == 2 and n["p_improvement"] == 1.0
    e = out["new"][""]["energy"]
    assert (e["mean"], e["ci_low"], e["ci_high"]) == (1.0, 1.0, 1.0) and e["p_improvement"] == 1.0  # lower wins
    assert out["base"]["rooms"]["energy"]["n"] == 1 and math.isnan(out["base"]["rooms"]["energy"]["ci_low"])
    picked = summarise(rows, "base", {"energy": True}, variants=["new", "base"], metrics=["energy"])
    assert list(picked) == ["new", "base"] and list(picked["new"][""]) == ["energy"]
    assert picked["new"][""]["energy"]["p_improvement"] == 0.0


def test_collisions_per_target_is_the_ratio_of_the_means_over_seeds():
    """CPT = CPM / TPM of the means over seeds (the exploration study's Table 1: 4.984 / 3.96 = 1.26),
    the seed that reached no target kept in both means. Hand-computed: CPM 2, 9, 1, 4 and TPM 1, 0.5,
    0, 2 give 4 / 0.875; the mean of the per-seed ratios over the seeds with a target would be 22 / 3."""
    cpm, tpm = {0: 2.0, 1: 9.0, 2: 1.0, 3: 4.0}, {0: 1.0, 1: 0.5, 2: 0.0, 3: 2.0}  # seed 2: no target
    rows = []
    for variant, scale in (("a", 1.0), ("b", 0.5)):  # b: half the collisions at the same targets
        rows += [(variant, k, "", "collisions_per_minute", scale * v) for k, v in cpm.items()]
        rows += [(variant, k, "", "targets_per_minute", v) for k, v in tpm.items()]
        rows += [(variant, k, "", "collisions_per_target", scale * cpm[k] / tpm[k] if tpm[k] else None) for k in cpm]
    out = summarise(rows, "a", metrics=["collisions_per_target"])
    cell = out["a"][""]["collisions_per_target"]
    assert list(out["a"][""]) == ["collisions_per_target"]  # the parts are read, not reported
    assert cell["mean"] == pytest.approx(4.0 / 0.875) and cell["n"] == 4
    assert cell["ci_low"] <= cell["mean"] <= cell["ci_high"]
    assert cell["iqm"] == pytest.approx(3.0 / 0.75)  # middle halves: CPM (2, 4), TPM (0.5, 1)
    other = out["b"][""]["collisions_per_target"]
    assert other["mean"] == pytest.approx(2.0 / 0.875)
    # per-run ratios a: 2, 18, inf, 2 against b: 1, 9, inf, 1 (lower is better): 10.5 wins and ties of 16
    assert other["p_improvement"] == pytest.approx(10.5 / 16)
    # without a target at all the ratio is undefined, not infinite or dropped
    none = summarise([("c", 0, "", "collisions_per_minute", 1.0), ("c", 0, "", "targets_per_minute", 0.0),
                      ("c", 1, "", "collisions_per_minute", 2.0), ("c", 1, "", "targets_per_minute", 0.0),
                      ("c", 0, "", "collisions_per_target", None), ("c", 1, "", "collisions_per_target", None)],
                     None)["c"][""]["collisions_per_target"]  # fmt: skip
    assert math.isnan(none["mean"]) and none["n"] == 2


def test_ratio_ci_conventions():
    one, _ = ratio_ci([3.0], [2.0])
    assert one.value == 1.5 and one.n == 1 and math.isnan(one.low) and math.isnan(one.high)
    const, _ = ratio_ci([2.0, 2.0, 2.0], [1.0, 1.0, 1.0])
    assert (const.value, const.low, const.high) == (2.0, 2.0, 2.0)
    m, q = ratio_ci([1.0, 2.0, None, 3.0], [1.0, 1.0, 1.0, math.nan])  # pairs with a gap dropped
    assert m.n == 2 and m.value == 1.5 and q.value == 1.5
    with pytest.raises(ValueError, match="paired"):
        ratio_ci([1.0, 2.0], [1.0])


def test_aggregate_curves_on_a_shared_and_a_ragged_grid():
    rows = [("a", s, t, "m", float(s * t)) for s in (1, 2, 3) for t in (0, 10, 20)]
    c = aggregate_curves(rows)["a"]["m"]
    np.testing.assert_array_equal(c["timesteps"], [0, 10, 20])
    np.testing.assert_allclose(c["mean"], [0, 20, 40])
    np.testing.assert_array_equal(c["n"], [3, 3, 3])
    assert c["ci_low"][0] == c["ci_high"][0] == 0.0  # constant at t=0
    assert c["ci_low"][2] < 40 < c["ci_high"][2]
    # a fourth seed on another grid: interpolated inside its own range, never extrapolated
    rows += [("a", 4, 5, "m", 1.0), ("a", 4, 25, "m", 3.0), ("a", 4, 15, "m", math.nan)]
    c = aggregate_curves(rows)["a"]["m"]
    np.testing.assert_array_equal(c["timesteps"], [0, 5, 10, 20, 25])
    np.testing.assert_array_equal(c["n"], [3, 4, 4, 4, 1])
    assert c["mean"][2] == pytest.approx((10 + 20 + 30 + 1.5) / 4)
    assert c["mean"][4] == 3.0 and math.isnan(c["ci_low"][4])
    again = aggregate_curves(rows)["a"]["m"]
    np.testing.assert_array_equal(again["ci_low"], c["ci_low"])  # deterministic under the default seed

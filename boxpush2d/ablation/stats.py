"""Statistics of an ablation study: pure functions over numpy arrays and results rows.

The estimators follow rliable (Agarwal et al. 2021) without importing it (rliable 1.2 fails beside
pandas 3): the mean and the interquartile mean (IQM, `scipy.stats.trim_mean(x, 0.25)`) over seeds, each
with a percentile bootstrap confidence interval (`scipy.stats.bootstrap`), and the probability of
improvement P(X > Y) + 0.5 P(X = Y) over all pairs of seeds (the Mann-Whitney U statistic over n·m).

Conventions, the same in every function:

- Non-finite values (NaN: a metric undefined for a run, e.g. time to goal without a success; ±inf) are
  dropped per metric before anything is computed; `n` counts what is left.
- n = 0: the estimate and both bounds are NaN.
- n = 1: the estimate is the value and both bounds are NaN (one seed has no spread to bootstrap).
- Constant samples (every value equal, n ≥ 2): the interval collapses to the value, [v, v].
- A bootstrap is deterministic under `seed`; the same seed is used for every cell of a summary.
- A ratio metric (RATIOS) is the ratio of the means of its parts, not the mean of per-run ratios.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
N_RESAMPLES = 2000
TRIM = 0.25  # the fraction cut from each end for the IQM

#: Which way is better for the metrics the trainer writes; a study's `higher_is_better` overrides these.
HIGHER_IS_BETTER: dict[str, bool] = {
    "success_rate": True,
    "path_optimality": True,
    "targets_per_minute": True,
    "return": True,
    "min_clearance": True,
    "low_band_fraction": True,
    "collisions": False,
    "energy": False,
    "time_to_goal": False,
    "collisions_per_minute": False,
    "collisions_per_target": False,
    "final_position_error": False,
    "final_orientation_error": False,
    "smoothness": False,
    "heavy_pushed_rate": False,  # physics-aware mass task: pushing the light box is the energy-aware aim
}

#: Metrics that are a ratio of two others measured on the same runs. Their cell is the ratio of the
#: numerator's and denominator's means over seeds (the exploration study's CPT = CPM / TPM, as its
#: Table 1 is: 4.984 / 3.96 = 1.26), never the mean of per-run ratios, which would drop every run
#: without a target and let one run with a single target dominate.
RATIOS: dict[str, tuple[str, str]] = {"collisions_per_target": ("collisions_per_minute", "targets_per_minute")}


def better_is_higher(metric: str, overrides: Mapping[str, bool] | None = None) -> bool:
    """The direction of `metric`: the study's override, else HIGHER_IS_BETTER, else `final_*_error` and
    names holding 'collision' are lower-is-better and anything else is higher-is-better."""
    if overrides and metric in overrides:
        return bool(overrides[metric])
    if metric in HIGHER_IS_BETTER:
        return HIGHER_IS_BETTER[metric]
    return not ((metric.startswith("final_") and metric.endswith("_error")) or "collision" in metric)


class Estimate(NamedTuple):
    """A point estimate with the bounds of its confidence interval (NaN where undefined) and the sample size."""

    value: float
    low: float
    high: float
    n: int


def finite(x: Iterable[float | None] | np.ndarray) -> np.ndarray:
    """A 1-D float array of the finite values of `x` (None, NaN and ±inf dropped)."""
    a = np.asarray(x if isinstance(x, np.ndarray) else list(x), dtype=float).ravel()  # None becomes NaN
    return a[np.isfinite(a)]


def iqm(x) -> float:
    """Interquartile mean: the mean of the middle half, `scipy.stats.trim_mean(x, 0.25)` (which cuts
    int(0.25·n) values from each end); NaN for no finite values."""
    a = finite(x)
    return float(stats.trim_mean(a, TRIM)) if a.size else math.nan


def _iqm_axis(sample: np.ndarray, axis: int = -1) -> np.ndarray:
    return stats.trim_mean(sample, TRIM, axis=axis)


def _bootstrap(a: np.ndarray, statistic, value: float, confidence: float, n_resamples: int, seed: int) -> Estimate:
    if a.size == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    if a.size == 1:
        return Estimate(value, math.nan, math.nan, 1)
    if np.all(a == a[0]):
        return Estimate(value, value, value, int(a.size))
    res = stats.bootstrap((a,), statistic, confidence_level=confidence, n_resamples=n_resamples,
                          method="percentile", vectorized=True, rng=np.random.default_rng(seed))  # fmt: skip
    ci = res.confidence_interval
    return Estimate(value, float(ci.low), float(ci.high), int(a.size))


def mean_ci(x, confidence: float = CONFIDENCE, n_resamples: int = N_RESAMPLES, seed: int = 0) -> Estimate:
    """The mean with a percentile bootstrap CI (see the module docstring for n ≤ 1 and constant samples)."""
    a = finite(x)
    return _bootstrap(a, np.mean, float(a.mean()) if a.size else math.nan, confidence, n_resamples, seed)


def iqm_ci(x, confidence: float = CONFIDENCE, n_resamples: int = N_RESAMPLES, seed: int = 0) -> Estimate:
    """The IQM with a percentile bootstrap CI (see the module docstring for n ≤ 1 and constant samples)."""
    a = finite(x)
    return _bootstrap(a, _iqm_axis, iqm(a), confidence, n_resamples, seed)


def ratio_ci(
    num, den, confidence: float = CONFIDENCE, n_resamples: int = N_RESAMPLES, seed: int = 0
) -> tuple[Estimate, Estimate]:
    """mean(num) / mean(den) and IQM(num) / IQM(den) over paired runs (num[i], den[i] from run i; pairs
    with a non-finite value dropped), each with a percentile bootstrap CI that resamples whole runs.
    A ratio with a zero denominator is undefined (NaN) for the estimate; inside the bootstrap a resample
    with num > 0 and den = 0 counts as +inf (as bad or as good as it gets) and 0 / 0 is dropped. The
    n ≤ 1 and constant-sample conventions of the module docstring hold."""
    a, b = np.asarray(num, dtype=float).ravel(), np.asarray(den, dtype=float).ravel()
    if a.shape != b.shape:
        raise ValueError(f"ratio_ci needs paired values: {a.size} numerators against {b.size} denominators")
    keep = np.isfinite(a) & np.isfinite(b)
    a, b = a[keep], b[keep]
    out = []
    for stat in (lambda v, axis=-1: np.mean(v, axis=axis), _iqm_axis):
        if a.size == 0:
            out.append(Estimate(math.nan, math.nan, math.nan, 0))
            continue
        top, bottom = float(stat(a)), float(stat(b))
        value = top / bottom if bottom > 0 else math.nan
        if a.size == 1 or not math.isfinite(value):
            out.append(Estimate(value, math.nan, math.nan, int(a.size)))
            continue
        idx = np.random.default_rng(seed).integers(0, a.size, size=(n_resamples, a.size))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = stat(a[idx], axis=1) / stat(b[idx], axis=1)
        r = np.sort(r[~np.isnan(r)])
        alpha = (1.0 - confidence) / 2.0
        with np.errstate(invalid="ignore"):
            low, high = np.percentile(r, [100 * alpha, 100 * (1 - alpha)])
        low, high = (math.inf if math.isnan(v) else float(v) for v in (low, high))  # between two +infs
        out.append(Estimate(value, low, high, int(a.size)))
    return out[0], out[1]


def probability_of_improvement(x, y, higher_is_better: bool = True) -> float:
    """P(X > Y) + 0.5·P(X = Y) over all pairs (x_i, y_j), i.e. U / (n·m) of the Mann-Whitney test;
    with `higher_is_better=False`, P(X < Y) + 0.5·P(X = Y). NaN when either sample has no finite value."""
    return _improvement(finite(x), finite(y), higher_is_better)


def _improvement(a: np.ndarray, b: np.ndarray, higher_is_better: bool) -> float:
    b = np.sort(b)
    if a.size == 0 or b.size == 0:
        return math.nan
    below = np.searchsorted(b, a, side="left")  # y values strictly below each x
    upto = np.searchsorted(b, a, side="right")  # y values at or below each x
    ties = float(np.sum(upto - below))
    wins = float(np.sum(below)) if higher_is_better else float(np.sum(b.size - upto))
    return (wins + 0.5 * ties) / (a.size * b.size)


def summarise(
    rows: Iterable[Sequence[Any]],
    baseline: str | None,
    higher_is_better: Mapping[str, bool] | None = None,
    *,
    variants: Sequence[str] | None = None,
    metrics: Sequence[str] | None = None,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> dict[str, dict[str, dict[str, dict[str, float | int]]]]:
    """variant -> scene -> metric -> {mean, ci_low, ci_high, iqm, iqm_ci_low, iqm_ci_high, n, p_improvement}
    from results rows (variant, seed, scene, metric, value), one row per run, as `Store.metrics()` gives them.

    CIs are over seeds (runs). A RATIOS metric whose two parts are in the rows is the ratio of their
    means (`ratio_ci`), its P(improvement) from each run's own ratio. `p_improvement` is the probability of improvement of the variant over the
    baseline on the same scene and metric, in the metric's better direction (`higher_is_better` overrides
    HIGHER_IS_BETTER); it is absent for the baseline itself and NaN where the baseline has no value.
    `variants` and `metrics` select and order (default: the order of first appearance); a selected
    variant or metric without rows is left out.
    """
    wanted = None if metrics is None else set(metrics) | {m for r in metrics if r in RATIOS for m in RATIOS[r]}
    samples: dict[str, dict[str, dict[str, dict[Any, float]]]] = {}
    for variant, run_seed, scene, metric, value in rows:
        if (variants is not None and variant not in variants) or (wanted is not None and metric not in wanted):
            continue
        by_seed = samples.setdefault(variant, {}).setdefault(scene, {}).setdefault(metric, {})
        by_seed[run_seed] = math.nan if value is None else float(value)
    order = [v for v in variants if v in samples] if variants is not None else list(samples)
    base = samples.get(baseline, {}) if baseline is not None else {}
    out: dict[str, dict[str, dict[str, dict[str, float | int]]]] = {}
    for variant in order:
        out[variant] = {}
        for scene, by_metric in samples[variant].items():
            names = [m for m in metrics if m in by_metric] if metrics is not None else list(by_metric)
            out[variant][scene] = {}
            for metric in names:
                hib = better_is_higher(metric, higher_is_better)
                pair = _ratio_pair(by_metric, metric)
                if pair is not None:
                    m, q = ratio_ci(*pair, confidence, n_resamples, seed)
                    x = _per_run_ratio(*pair)
                else:
                    x = finite(list(by_metric[metric].values()))
                    m, q = mean_ci(x, confidence, n_resamples, seed), iqm_ci(x, confidence, n_resamples, seed)
                cell: dict[str, float | int] = {
                    "mean": m.value, "ci_low": m.low, "ci_high": m.high,
                    "iqm": q.value, "iqm_ci_low": q.low, "iqm_ci_high": q.high, "n": m.n,
                }  # fmt: skip
                if variant != baseline:
                    ref_pair = _ratio_pair(base.get(scene, {}), metric) if pair is not None else None
                    if ref_pair is not None:
                        cell["p_improvement"] = _improvement(x, _per_run_ratio(*ref_pair), hib)
                    else:
                        ref = base.get(scene, {}).get(metric, {})
                        cell["p_improvement"] = probability_of_improvement(x, list(ref.values()), hib)
                out[variant][scene][metric] = cell
    return out


def _ratio_pair(by_metric: Mapping[str, Mapping[Any, float]], metric: str) -> tuple[np.ndarray, np.ndarray] | None:
    """The (numerator, denominator) values of a RATIOS metric, paired by seed; None when the metric is
    not a ratio or the results lack its parts (then the per-run values stand)."""
    if metric not in RATIOS or any(part not in by_metric for part in RATIOS[metric]):
        return None
    top, bottom = (by_metric[part] for part in RATIOS[metric])
    seeds = [k for k in top if k in bottom]
    return np.array([top[k] for k in seeds], dtype=float), np.array([bottom[k] for k in seeds], dtype=float)


def _per_run_ratio(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """Each run's own ratio for P(improvement): +inf for num > 0 over den = 0 (collisions and no target,
    the worst a run can do), 0 / 0 and non-finite parts dropped."""
    with np.errstate(divide="ignore", invalid="ignore"):
        r = num / den
    return r[~np.isnan(r) & np.isfinite(num) & np.isfinite(den)]


def aggregate_curves(
    rows: Iterable[Sequence[Any]],
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> dict[str, dict[str, dict[str, np.ndarray]]]:
    """variant -> metric -> {timesteps, mean, ci_low, ci_high, n} (equal-length arrays) from curve rows
    (variant, seed, timesteps, metric, value), as `Store.curves()` gives them.

    Seeds need not share a grid: each seed's curve (NaN points dropped) is linearly interpolated onto
    the union of all the variant's timesteps for that metric, only inside its own first..last
    timestep (never extrapolated). At each grid point the mean is over the seeds that cover it (`n`
    of them) and the CI is a percentile bootstrap over those seeds, resampling whole curves; the
    n ≤ 1 and constant-sample conventions of the module docstring hold per point.
    """
    curves: dict[str, dict[str, dict[Any, list[tuple[float, float]]]]] = {}
    for variant, run_seed, t, metric, value in rows:
        if value is None or not math.isfinite(float(value)):
            continue
        curves.setdefault(variant, {}).setdefault(metric, {}).setdefault(run_seed, []).append((float(t), float(value)))
    out: dict[str, dict[str, dict[str, np.ndarray]]] = {}
    for variant, by_metric in curves.items():
        out[variant] = {}
        for metric, by_seed in by_metric.items():
            grid = np.unique(np.concatenate([np.array([p[0] for p in pts]) for pts in by_seed.values()]))
            mat = np.full((len(by_seed), grid.size), np.nan)
            for i, pts in enumerate(by_seed.values()):
                ts, vs = np.array(sorted(pts)).T
                inside = (grid >= ts[0]) & (grid <= ts[-1])
                mat[i, inside] = np.interp(grid[inside], ts, vs)
            out[variant][metric] = _band(grid, mat, confidence, n_resamples, seed)
    return out


def _band(grid: np.ndarray, mat: np.ndarray, confidence: float, n_resamples: int, seed: int) -> dict[str, np.ndarray]:
    covered = np.isfinite(mat)
    n = covered.sum(axis=0)
    mean = np.full(grid.size, np.nan)
    low, high = np.full(grid.size, np.nan), np.full(grid.size, np.nan)
    # Points covered by the same seeds are bootstrapped together (seeds usually share a grid: one call).
    patterns: dict[bytes, list[int]] = {}
    for j in range(grid.size):
        patterns.setdefault(covered[:, j].tobytes(), []).append(j)
    for cols in patterns.values():
        sub = mat[covered[:, cols[0]]][:, cols]
        if sub.shape[0] == 0:
            continue
        mean[cols] = sub.mean(axis=0)
        if sub.shape[0] == 1:
            continue
        const = np.all(sub == sub[0], axis=0)
        low[np.array(cols)[const]] = high[np.array(cols)[const]] = sub[0, const]
        vary = [c for c, k in zip(cols, const, strict=True) if not k]
        if vary:
            res = stats.bootstrap((mat[covered[:, cols[0]]][:, vary],), np.mean, axis=0, confidence_level=confidence,
                                  n_resamples=n_resamples, method="percentile", vectorized=True,
                                  rng=np.random.default_rng(seed))  # fmt: skip
            low[vary], high[vary] = res.confidence_interval.low, res.confidence_interval.high
    return {"timesteps": grid, "mean": mean, "ci_low": low, "ci_high": high, "n": n}

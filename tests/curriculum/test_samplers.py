"""Samplers draw from the distributions ML-Agents defines, reproducibly from a seeded Generator."""

import numpy as np
import pytest

from boxpush2d.config import parse_model
from boxpush2d.curriculum import Sampler

N = 20_000


def sampler(kind: str, **params) -> Sampler:
    return parse_model(Sampler, {"sampler_type": kind, "sampler_parameters": params})


def draws(s: Sampler, seed: int = 0, n: int = N) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([s.draw(rng) for _ in range(n)])


def test_plain_value_is_a_constant():
    for value in (3, 2.5, "dense", True, [1.0, 0.5]):
        s = parse_model(Sampler, value)
        assert s.is_constant
        assert s.draw(np.random.default_rng(0)) == value
    assert sampler("constant", value=7).draw(np.random.default_rng(0)) == 7


def test_uniform_mean_variance_and_bounds():
    x = draws(sampler("uniform", min_value=2.0, max_value=6.0))
    assert x.min() >= 2.0 and x.max() <= 6.0
    assert x.mean() == pytest.approx(4.0, abs=0.05)
    assert x.var() == pytest.approx(16 / 12, rel=0.05)


def test_gaussian_mean_and_std():
    x = draws(sampler("gaussian", mean=-1.0, st_dev=0.5))
    assert x.mean() == pytest.approx(-1.0, abs=0.02)
    assert x.std() == pytest.approx(0.5, rel=0.03)


def test_multirangeuniform_weights_intervals_by_length():
    x = draws(sampler("multirangeuniform", intervals=[[0.0, 1.0], [10.0, 13.0]]))
    inside = ((x >= 0) & (x <= 1)) | ((x >= 10) & (x <= 13))
    assert inside.all()
    assert (x >= 10).mean() == pytest.approx(0.75, abs=0.02)
    assert x[x >= 10].mean() == pytest.approx(11.5, abs=0.05)


def test_ml_agents_defaults_fill_missing_keys():
    x = draws(sampler("uniform", max_value=5.0), n=2000)  # min_value defaults to 0
    assert x.min() >= 0 and x.max() <= 5 and x.min() < 0.1
    g = draws(sampler("gaussian"), n=5000)  # mean 1, st_dev 1
    assert g.mean() == pytest.approx(1.0, abs=0.05)


def test_integer_rounds_draws_and_seed_key_is_accepted():
    s = parse_model(
        Sampler,
        {
            "sampler_type": "uniform",
            "integer": True,
            "sampler_parameters": {"min_value": 5, "max_value": 15, "seed": 3},
        },
    )
    x = draws(s, n=5000)
    assert all(isinstance(v, int) for v in x.tolist())
    assert set(x.tolist()) == set(range(5, 16))


def test_same_seed_same_draws():
    s = sampler("gaussian", mean=0.0, st_dev=1.0)
    assert np.array_equal(draws(s, seed=7, n=50), draws(s, seed=7, n=50))
    assert not np.array_equal(draws(s, seed=7, n=50), draws(s, seed=8, n=50))


def test_describe():
    assert sampler("uniform", min_value=0, max_value=1).describe() == "uniform(0.0, 1.0)"
    assert parse_model(Sampler, 12).describe() == "12"

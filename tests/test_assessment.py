"""Fragility curves (issue 28, item 2): the maximum-likelihood fit of the lognormal and the shifted
lognormal with the binomial likelihood, and its confidence intervals.

The oracle is synthetic data drawn from a known curve: the profile-likelihood intervals cover the
true median and beta in at least 93 % of 1,000 replicates (95 % intervals, ten stripes of twenty
analyses: a small-sample interval undercovers a little), and the shifted lognormal recovers its
shift.
"""

import math

import numpy as np
import pytest
from scipy import stats

from rocking.assessment import fit_fragility

MEDIAN, BETA = 1.0, 0.4  # [g] and [-]
STRIPES = np.geomspace(0.3, 3.0, 10)  # [g]
PER_STRIPE = np.full(10, 20)


def _probability(x, median=MEDIAN, beta=BETA, shift=0.0):
    return np.where(x > shift, stats.norm.cdf(np.log(np.clip(x - shift, 1e-300, None) / median) / beta), 0.0)


def test_the_intervals_cover_the_true_median_and_beta():
    rng = np.random.default_rng(20261224)
    p = _probability(STRIPES)
    covered = np.zeros(2)
    replicates = 1000
    for _ in range(replicates):
        fit = fit_fragility(STRIPES, rng.binomial(PER_STRIPE, p), trials=PER_STRIPE)
        (m_lo, m_hi), (b_lo, b_hi) = fit.interval(0.95)
        covered += (m_lo <= MEDIAN <= m_hi, b_lo <= BETA <= b_hi)
    share = covered / replicates
    assert np.all(share >= 0.93), share
    assert np.all(share <= 0.985), share  # and not by intervals too wide to mean anything


def test_the_fit_is_the_maximum_of_the_binomial_likelihood():
    """On one draw: no nearby (median, beta) has a larger log-likelihood, the curve is the
    lognormal's, and a larger level gives a wider interval; Wald and profile agree on much data."""
    rng = np.random.default_rng(7)
    z = rng.binomial(PER_STRIPE, _probability(STRIPES))
    fit = fit_fragility(STRIPES, z, trials=PER_STRIPE)

    def log_likelihood(median, beta):
        p = _probability(STRIPES, median, beta)
        return float(np.sum(z * np.log(p) + (PER_STRIPE - z) * np.log1p(-p)))

    assert fit.log_likelihood == pytest.approx(log_likelihood(fit.median, fit.beta), rel=1e-12)
    for dm in (-1e-3, 1e-3):
        for db in (-1e-3, 1e-3):
            assert log_likelihood(fit.median * (1 + dm), fit.beta * (1 + db)) < fit.log_likelihood
    np.testing.assert_allclose(fit.probability(STRIPES), _probability(STRIPES, fit.median, fit.beta), rtol=1e-12)
    narrow, wide = fit.interval(0.68), fit.interval(0.99)
    assert wide[0][0] < narrow[0][0] < fit.median < narrow[0][1] < wide[0][1]
    assert wide[1][0] < narrow[1][0] < fit.beta < narrow[1][1] < wide[1][1]
    many = np.full(10, 5000)
    big = fit_fragility(STRIPES, rng.binomial(many, _probability(STRIPES)), trials=many)
    for profile, wald in zip(big.interval(0.95), big.interval(0.95, method="wald")):
        np.testing.assert_allclose(profile, wald, rtol=0.02)
    assert big.median == pytest.approx(MEDIAN, rel=0.02) and big.beta == pytest.approx(BETA, rel=0.03)


def test_one_outcome_per_analysis_is_a_stripe_of_one():
    rng = np.random.default_rng(11)
    x = np.repeat(STRIPES, PER_STRIPE)
    outcomes = rng.random(x.size) < _probability(x)
    per_analysis = fit_fragility(x, outcomes)
    counts = np.array([outcomes[x == s].sum() for s in STRIPES])
    as_stripes = fit_fragility(STRIPES, counts, trials=PER_STRIPE)
    assert per_analysis.median == pytest.approx(as_stripes.median, rel=1e-9)
    assert per_analysis.beta == pytest.approx(as_stripes.beta, rel=1e-9)


def test_the_shifted_lognormal_recovers_its_shift():
    """A curve that is 0 below 0.5 g: over 40 replicates the median estimates of the shift, the
    median and beta lie within 0.05 g, 0.05 g and 0.03 of the truth; the plain lognormal fits the
    same data worse."""
    shift = 0.5
    rng = np.random.default_rng(5)
    x = np.geomspace(0.3, 4.0, 30)
    n = np.full(30, 100)
    p = _probability(x, shift=shift)
    estimates, gains = [], []
    for _ in range(40):
        z = rng.binomial(n, p)
        fit = fit_fragility(x, z, kind="shifted", trials=n)
        estimates.append((fit.shift, fit.median, fit.beta))
        gains.append(fit.log_likelihood - fit_fragility(x, z, trials=n).log_likelihood)
        assert fit.probability(np.array([0.9 * fit.shift]))[0] == 0.0
    shift_hat, median_hat, beta_hat = np.median(estimates, axis=0)
    assert abs(shift_hat - shift) <= 0.05 and abs(median_hat - MEDIAN) <= 0.05 and abs(beta_hat - BETA) <= 0.03
    assert min(gains) >= -1e-9 and np.median(gains) > 1.0


@pytest.mark.parametrize(
    "args, kwargs, message",
    [
        (([1.0, 2.0], [True]), {}, "one entry per analysis"),
        (([1.0, -2.0], [False, True]), {}, "finite and > 0"),
        (([1.0, 2.0], [0, 3]), {"trials": [2, 2]}, "counts from 0 to trials"),
        (([1.0, 2.0], [0, 1]), {"trials": [2, 1.5]}, "whole numbers"),
        (([1.0, 2.0], [False, False]), {}, "no finite median"),
        (([1.0, 2.0, 3.0], [False, True, True]), {}, "splits the outcomes exactly"),
        (([1.0, 2.0, 2.0, 3.0], [False, False, True, True]), {"kind": "shifted"}, "splits the outcomes exactly"),
        (([1.0, 2.0], [0, 1]), {"kind": "weibull", "trials": [2, 2]}, "kind must be one of"),
    ],
)
def test_bad_data_is_refused_with_a_clear_error(args, kwargs, message):
    with pytest.raises(ValueError, match=message):
        fit_fragility(*args, **kwargs)


def test_a_decreasing_fragility_and_bad_interval_options_are_refused():
    x = np.geomspace(0.3, 3.0, 6)
    with pytest.raises(ValueError, match="fall as the intensity rises"):
        fit_fragility(x, [5, 4, 4, 2, 1, 1], trials=np.full(6, 6))
    fit = fit_fragility(x, [0, 1, 2, 4, 5, 6], trials=np.full(6, 6))
    for level in (0.0, 1.0, math.nan, True):
        with pytest.raises(ValueError, match="level must be a number in"):
            fit.interval(level)
    with pytest.raises(ValueError, match="method must be"):
        fit.interval(0.9, method="bootstrap")

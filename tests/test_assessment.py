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
from scipy import optimize, stats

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
        (([1.0, 2.0], [True, False]), {"trials": [5, 5]}, "with trials, exceeded is the count"),
        (([1.0], [3]), {"trials": [10]}, "two intensities at least"),
    ],
)
def test_bad_data_is_refused_with_a_clear_error(args, kwargs, message):
    with pytest.raises(ValueError, match=message):
        fit_fragility(*args, **kwargs)


def test_a_decreasing_fragility_and_bad_interval_options_are_refused():
    x = np.geomspace(0.3, 3.0, 6)
    with pytest.raises(ValueError, match="do not rise with the intensity"):
        fit_fragility(x, [5, 4, 4, 2, 1, 1], trials=np.full(6, 6))
    fit = fit_fragility(x, [0, 1, 2, 4, 5, 6], trials=np.full(6, 6))
    for level in (0.0, 1.0, math.nan, True):
        with pytest.raises(ValueError, match="level must be a number in"):
            fit.interval(level)
    with pytest.raises(ValueError, match="method must be"):
        fit.interval(0.9, method="bootstrap")


def test_the_intervals_of_a_median_far_from_one_and_of_few_analyses():
    """(Found by a review.) Wald's delta method at a median of 10 g agrees with the profile; the
    profile's ends are found however far out they lie (beta's lower end below half its estimate
    with two stripes of ten, the median's where the unconstrained fit would turn decreasing); an
    end the likelihood never reaches is inf; the fit keeps copies of its data."""
    rng = np.random.default_rng(1)
    x, n = np.geomspace(3.0, 30.0, 10), np.full(10, 20)
    fit = fit_fragility(x, rng.binomial(n, _probability(x, median=10.0)), trials=n)
    for wald, profile in zip(fit.interval(method="wald"), fit.interval()):
        np.testing.assert_allclose(wald, profile, rtol=0.03)
    assert fit.interval()[0][0] < 10.0 < fit.interval()[0][1]

    small = fit_fragility([1.0, 2.0], [3, 7], trials=[10, 10])
    _, (b_lo, b_hi) = small.interval()
    assert 0 < b_lo < small.beta / 2 and b_hi == math.inf  # two stripes never bound beta above
    # the profile at the lower end of beta is the likelihood's drop, computed here on its own
    drop = stats.chi2.ppf(0.95, 1) / 2

    def best_given_beta(beta):
        def negative(log_median):
            p = _probability(np.array([1.0, 2.0]), math.exp(log_median), beta)
            return -float(np.sum([3, 7] * np.log(p) + [7, 3] * np.log1p(-p)))

        return -optimize.minimize_scalar(negative, bounds=(-5, 5), method="bounded", options=dict(xatol=1e-12)).fun

    assert best_given_beta(b_lo) == pytest.approx(small.log_likelihood - drop, abs=1e-6)

    x = np.array([1.006, 0.557, 1.312, 0.295, 0.995, 1.676, 0.258, 0.409, 0.88, 0.949, 0.646, 1.174])
    outcomes = np.array([1, 1, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0], dtype=bool)
    lo, hi = fit_fragility(x, outcomes).interval()[0]
    assert lo == pytest.approx(0.518, abs=1e-3) and hi == math.inf

    data = np.array([0.3, 0.5, 0.8, 1.2, 2.0])
    fit = fit_fragility(data, [1, 3, 5, 7, 9], trials=[10] * 5)
    before = fit.interval()
    data *= 100
    assert fit.interval() == before and fit.median < 5


def test_the_shifted_lognormal_gives_no_interval():
    x = np.geomspace(0.3, 4.0, 30)
    fit = fit_fragility(
        x, np.random.default_rng(2).binomial(50, _probability(x, shift=0.5)), kind="shifted", trials=np.full(30, 50)
    )
    with pytest.raises(ValueError, match="far too narrow"):
        fit.interval()

"""Fragility curves of rocking structures (issue 28, item 2), fitted by maximum likelihood.

A fragility curve is the probability that a damage state is exceeded (theta_max/alpha above a
threshold, overturning) given an intensity measure x [its own unit: g, m/s, -]. From the outcomes
of analyses at known intensities (multiple-stripe analysis: at each x_j, z_j of n_j records
exceed; an IDA read at the intensities of its runs gives the same), the curve is fitted by
maximum likelihood with the binomial likelihood (Baker 2015, Earthquake Spectra 31(1)):

    log L = sum_j [z_j ln P(x_j) + (n_j - z_j) ln(1 - P(x_j))],

* ``kind="lognormal"``: P(x) = Phi(ln(x / median) / beta);
* ``kind="shifted"``: P(x) = Phi(ln((x - shift) / median) / beta) for x > shift, 0 below
  (the shifted lognormal of Lachanas, Vamvatsikos & Dimitrakopoulos 2022: no exceedance below
  the shift, e.g. the uplift threshold of a rocking block).

The lognormal is a probit regression in ln x, P = Phi(a + b ln x) with b = 1/beta and
a = -ln(median)/beta, whose log-likelihood is concave: the fit is Newton's method on (a, b). The
shifted lognormal profiles the shift over [0, the least intensity at which an exceedance was
seen). Outcomes that the intensity splits exactly (every analysis below some intensity passes,
every one above exceeds) have no finite maximum (beta -> 0) and are refused. The confidence
intervals are profile-likelihood intervals (where twice the drop of the profile log-likelihood
reaches the chi^2_1 quantile of the level), or Wald intervals on ln(median) and ln(beta) from the
observed information (``method="wald"``); both hold the shift at its estimate.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import optimize, special, stats

__all__ = ["Fragility", "fit_fragility", "FRAGILITY_KINDS"]

#: The forms of fragility curve :func:`fit_fragility` fits.
FRAGILITY_KINDS = ("lognormal", "shifted")

#: |a| or |b| of the probit beyond which the maximum is taken to lie at infinity [-] (b = 1/beta:
#: outcomes split exactly by the intensity, beta -> 0).
_RUN_OFF = 1e6


def _probability(x, median, beta, shift):
    """P(x) of the (shifted) lognormal fragility [-]; 0 at and below the shift."""
    x = np.asarray(x, dtype=float)
    above = x > shift
    out = np.where(np.isnan(x), np.nan, 0.0)
    out[above] = stats.norm.cdf(np.log((x[above] - shift) / median) / beta)
    return out


def _mills(t):
    """phi(t) / Phi(t), computed in logs (finite far into either tail)."""
    return np.exp(stats.norm.logpdf(t) - special.log_ndtr(t))


def _probit(u, n, z, a, b):
    """log L, and its gradient and Hessian in (a, b), of P = Phi(a + b u) [-]."""
    eta = a + b * u
    value = float(np.sum(z * special.log_ndtr(eta) + (n - z) * special.log_ndtr(-eta)))
    up, down = _mills(eta), _mills(-eta)
    slope = z * up - (n - z) * down  # d log L / d eta
    curvature = -z * up * (eta + up) - (n - z) * down * (down - eta)  # d2 log L / d eta2 (< 0)
    gradient = np.array([slope.sum(), (slope * u).sum()])
    cross = (curvature * u).sum()
    hessian = np.array([[curvature.sum(), cross], [cross, (curvature * u * u).sum()]])
    return value, gradient, hessian


def _newton(objective, start, fixed=None, iterations=200):
    """The maximum of a concave log-likelihood ``objective(q) -> (value, gradient, hessian)`` by
    Newton's method with step halving; ``fixed`` (an index) holds one coordinate. Returns (q,
    value), or raises _Separated where it runs off to infinity (outcomes split by intensity)."""
    q = np.array(start, dtype=float)
    value, gradient, hessian = objective(q)
    free = [i for i in range(len(q)) if i != fixed]
    for _ in range(iterations):
        g, h = gradient[free], hessian[np.ix_(free, free)]
        try:
            step = -np.linalg.solve(h, g)
        except np.linalg.LinAlgError:
            raise _Separated from None
        size = 1.0
        while True:
            trial = q.copy()
            trial[free] = q[free] + size * step
            t_value, t_gradient, t_hessian = objective(trial)
            if t_value >= value - 1e-12 * abs(value) or size < 1e-10:
                break
            size /= 2
        converged = abs(t_value - value) <= 1e-13 * max(1.0, abs(value)) and np.max(np.abs(size * step)) < 1e-10
        q, value, gradient, hessian = trial, t_value, t_gradient, t_hessian
        if not np.all(np.isfinite(q)) or np.max(np.abs(q)) > _RUN_OFF:
            raise _Separated
        if converged:
            return q, value
    return q, value


class _Separated(Exception):
    """The outcomes are split by intensity: the likelihood has no finite maximum (beta -> 0)."""


def _fit_probit(x, n, z, shift, start=None):
    """(a, b, log L) of P = Phi(a + b ln(x - shift)) at its maximum likelihood."""
    above = x > shift  # the shift lies below every exceedance: the analyses at or below it all pass
    u = np.log(x[above] - shift)
    if start is None:
        start = (-np.average(u, weights=n[above]) / max(float(np.std(u)), 0.1), 1.0 / max(float(np.std(u)), 0.1))
    (a, b), value = _newton(lambda q: _probit(u, n[above], z[above], q[0], q[1]), start)
    return a, b, value


@dataclass(frozen=True, eq=False)  # arrays inside: identity, not element-wise comparison
class Fragility:
    """A fitted fragility curve (see the module docstring).

    kind : "lognormal" or "shifted"
    median : the intensity at which P = 1/2 above the shift, theta [the intensity's unit]
    beta : the logarithmic standard deviation [-]
    shift : the intensity below which P = 0 [the intensity's unit] (0 for "lognormal")
    log_likelihood : log L at the optimum [-]
    intensities, trials, exceeded : the data fitted: x_j [the intensity's unit], n_j and z_j [-]
    """

    kind: str
    median: float
    beta: float
    shift: float
    log_likelihood: float
    intensities: NDArray[np.float64]
    trials: NDArray[np.float64]
    exceeded: NDArray[np.float64]

    def probability(self, im: ArrayLike) -> NDArray[np.float64]:
        """P(exceedance | intensity ``im``) [-] (``im`` in the intensity's unit)."""
        return _probability(im, self.median, self.beta, self.shift)

    def interval(self, level: float = 0.95, method: str = "profile") -> tuple[tuple[float, float], tuple[float, float]]:
        """((lo, hi) of the median [the intensity's unit], (lo, hi) of beta [-]) at confidence
        ``level`` [-] of the lognormal: by ``method`` "profile" (where twice the drop of the
        profile log-likelihood reaches the chi^2_1 quantile of the level; an end the likelihood
        never reaches is 0 or inf) or "wald" (on ln median and ln beta, from the observed
        information). ValueError for the shifted lognormal: its intervals with the shift held at
        its estimate cover the truth far too seldom (20-40 % for 95 % intervals, measured)."""
        if not (isinstance(level, numbers.Real) and not isinstance(level, bool) and 0 < level < 1):
            raise ValueError(f"level must be a number in (0, 1), got {level!r}")
        if method not in ("profile", "wald"):
            raise ValueError(f"method must be 'profile' or 'wald', got {method!r}")
        if self.kind != "lognormal":
            raise ValueError(
                "the shifted lognormal has no interval here: holding its shift at the estimate makes them "
                "far too narrow; fit kind='lognormal' for intervals"
            )
        u, n, z = np.log(self.intensities), self.trials, self.exceeded
        b, log_median = 1.0 / self.beta, math.log(self.median)
        if method == "wald":
            # (a, b) = (-b ln theta, 1/beta): the covariance of (ln theta, ln beta) by the delta method
            _, _, hessian = _probit(u, n, z, -b * log_median, b)
            covariance = np.linalg.inv(-hessian)
            jacobian = np.array([[-1 / b, -log_median / b], [0.0, -1 / b]])  # d(ln theta, ln beta)/d(a, b)
            spread = float(stats.norm.ppf(0.5 + level / 2)) * np.sqrt(np.diag(jacobian @ covariance @ jacobian.T))
            median = (float(math.exp(log_median - spread[0])), float(math.exp(log_median + spread[0])))
            return median, (float(self.beta * math.exp(-spread[1])), float(self.beta * math.exp(spread[1])))
        floor = self.log_likelihood - float(stats.chi2.ppf(level, 1)) / 2
        flat = float(np.sum(n) * math.log(0.5))  # log L of P = 1/2 everywhere: b -> 0

        def given_median(log_theta):  # log L maximised over b > 0, theta held (concave in b)
            (slope,), value = _newton(lambda q: _theta_probit(u, n, z, log_theta, q[0]), (b,))
            return value if slope > 0 else flat

        def given_beta(log_beta):  # log L maximised over a, b = 1/beta held (concave in a)
            bb = math.exp(-log_beta)
            return _newton(lambda q: _probit(u, n, z, q[0], q[1]), (-bb * log_median, bb), fixed=1)[1]

        m_lo, m_hi = _crossings(given_median, log_median, floor)
        b_lo, b_hi = _crossings(given_beta, math.log(self.beta), floor)
        return (math.exp(m_lo), math.exp(m_hi)), (math.exp(b_lo), math.exp(b_hi))


#: The outward scan of a profile for its crossings of the threshold: steps [-] (in ln median or
#: ln beta) and how many, up to e^(+-40): beyond that an end is taken to be unbounded.
_SCAN_STEP, _SCAN_STEPS = 0.05, 800


def _crossings(profile, centre, floor):
    """(lo, hi) around ``centre`` where ``profile`` (a log-likelihood of one coordinate, the others
    maximised) first falls to ``floor``, scanning outward then refining by Brent's method;
    -inf or inf where it never does within the scan."""
    ends = []
    for direction in (-1.0, 1.0):
        inner, end = centre, direction * math.inf
        for k in range(1, _SCAN_STEPS + 1):
            outer = centre + direction * _SCAN_STEP * k * (1 + k / 20)  # steps that widen outward
            if profile(outer) < floor:
                end = optimize.brentq(lambda v: profile(v) - floor, inner, outer, xtol=1e-10)
                break
            inner = outer
            if abs(outer - centre) > 40:
                break
        ends.append(end)
    return ends[0], ends[1]


def _theta_probit(u, n, z, log_theta, b):
    """log L, gradient and Hessian in b of P = Phi(b (u - ln theta)), theta held."""
    value, gradient, hessian = _probit(u - log_theta, n, z, 0.0, b)
    return value, gradient[1:], hessian[1:, 1:]


def _as_data(im_values, exceeded, trials):
    """The stripes (x_j, n_j, z_j) of the input, checked; ValueError that says what is wrong."""
    x = np.array(im_values, dtype=float).ravel()  # copies: the fit keeps them
    if trials is not None and np.asarray(exceeded).dtype == bool:
        raise ValueError(
            "fit_fragility: with trials, exceeded is the count of each stripe's exceedances, not True/False"
        )
    z = np.array(exceeded, dtype=float).ravel()
    n = np.ones_like(x) if trials is None else np.array(trials, dtype=float).ravel()
    if not (x.shape == z.shape == n.shape) or x.size == 0:
        raise ValueError(
            f"fit_fragility: im_values, exceeded (and trials) need one entry per analysis or stripe, got "
            f"{x.size}, {z.size} and {n.size}"
        )
    if not np.all(np.isfinite(x) & (x > 0)):
        raise ValueError("fit_fragility: the intensities must be finite and > 0 (in the intensity measure's unit)")
    if not np.all(np.isfinite(n) & (n >= 1) & (n == np.round(n))):
        raise ValueError("fit_fragility: trials must be whole numbers >= 1 (records per stripe)")
    if not np.all(np.isfinite(z) & (z >= 0) & (z <= n) & (z == np.round(z))):
        raise ValueError("fit_fragility: exceeded must be True/False per analysis, or counts from 0 to trials")
    if z.sum() == 0 or z.sum() == n.sum():
        raise ValueError(
            "fit_fragility: the data need both outcomes (some analyses exceed, some do not): with "
            f"{'none' if z.sum() == 0 else 'all'} exceeding there is no finite median"
        )
    if len(np.unique(x)) < 2:
        raise ValueError("fit_fragility: the analyses need two intensities at least to fit a curve")
    if x[z < n].max() <= x[z > 0].min():  # (quasi-)complete separation: the sup lies at beta -> 0
        raise _Separated
    return x, n, z


#: Shifts tried before the bounded search of the shifted lognormal's best shift [-] (fractions of
#: the least intensity at which an exceedance was seen): its profile likelihood need not be concave.
_SHIFT_GRID = np.linspace(0.0, 0.98, 50)


def _fit_shifted(x, n, z):
    """(shift, (a, b, log L)) of the shifted lognormal: the probit fit at each shift of a grid
    below the least intensity at which an exceedance was seen, the best refined by a bounded
    search around it [the intensity's unit]."""
    lowest = float(x[z > 0].min())

    def fit(fraction):
        try:
            return _fit_probit(x, n, z, fraction * lowest)
        except _Separated:
            return None

    tried = [(f, fit(f)) for f in _SHIFT_GRID]
    tried = [(f, result) for f, result in tried if result is not None]
    if not tried:
        raise _Separated
    fraction, best = max(tried, key=lambda item: item[1][2])
    step = _SHIFT_GRID[1] - _SHIFT_GRID[0]
    refined = optimize.minimize_scalar(
        lambda f: -(fit(f) or (0.0, 0.0, -math.inf))[2],
        bounds=(max(fraction - step, 0.0), min(fraction + step, 0.999)),
        method="bounded",
        options=dict(xatol=1e-10),
    )
    better = fit(refined.x)
    if better is not None and better[2] > best[2]:
        fraction, best = float(refined.x), better
    return fraction * lowest, best


def fit_fragility(
    im_values: ArrayLike, exceeded: ArrayLike, kind: str = "lognormal", *, trials: ArrayLike | None = None
) -> Fragility:
    """The maximum-likelihood fragility curve of analyses' outcomes (see the module docstring).

    Parameters
    ----------
    im_values : array_like
        The intensity of each analysis, or of each stripe [the intensity measure's unit, > 0].
    exceeded : array_like
        Whether each analysis exceeded the damage state (bool), or, with ``trials``, how many of
        a stripe's analyses did [-].
    kind : str
        "lognormal" or "shifted" (:data:`FRAGILITY_KINDS`).
    trials : array_like, optional
        The analyses of each stripe [-] (default one each).

    Returns
    -------
    Fragility

    Raises
    ------
    ValueError
        For an unknown kind, inputs of different lengths, intensities that are not positive,
        counts that are not whole numbers, booleans with trials, one intensity only, data with
        only one outcome (no finite median), outcomes that the intensity splits exactly (beta ->
        0: no finite maximum), or exceedances that do not rise with the intensity.
    """
    if kind not in FRAGILITY_KINDS:
        raise ValueError(f"kind must be one of {FRAGILITY_KINDS}, got {kind!r}")
    try:
        x, n, z = _as_data(im_values, exceeded, trials)
        shift, fitted = (0.0, _fit_probit(x, n, z, 0.0)) if kind == "lognormal" else _fit_shifted(x, n, z)
    except _Separated:
        raise ValueError(
            "fit_fragility: the intensity splits the outcomes exactly (every analysis below some intensity "
            "passes, every one above it exceeds): the likelihood has no finite maximum (beta -> 0); "
            "add analyses near the boundary"
        ) from None
    a, b, value = fitted
    if b <= 0:
        raise ValueError(
            "fit_fragility: the exceedances do not rise with the intensity (the fit's slope 1/beta is not "
            "positive): these outcomes are not those of a fragility"
        )
    return Fragility(kind, math.exp(-a / b), 1.0 / b, float(shift), float(value), x, n, z)

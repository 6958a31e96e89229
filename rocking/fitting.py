"""Fitting the M&P wavelet (Eq. 3) to the velocity pulse of a record (paper Sect. 3.2.2).

The procedure, its grid search and its measured limits are on the docs page docs/api/fitting.md.
"""

from __future__ import annotations

import hashlib
import math
import threading
from collections import OrderedDict
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import least_squares

from .bins import pulse_bin, reduce_phase
from .intensity import _velocity_pulse_period
from .records import Record
from .wavelet import mp_support, mp_velocity, validate_mp

__all__ = ["WaveletFit", "fit_wavelet", "fit_velocity", "outside_record", "quality_of_fit"]


_GRID_GAMMA = np.arange(1.0, 4.01, 0.5)
_GRID_OMEGA_FACTOR = np.array([0.7, 1.0, 1.4])
_GRID_T0_SHIFT = np.linspace(-0.75, 0.75, 13)  # [T_p]
#: Least-squares starts: the best grid wavelets of this many gammas [-].
_GRID_STARTS = 3


@dataclass(frozen=True)
class WaveletFit:
    """A fitted M&P wavelet and its quality of fit.

    Attributes
    ----------
    A : float
        Velocity amplitude; carries the sign [m/s].
    omega : float
        Circular frequency [rad/s].
    gamma : float
        Oscillatory character [-].
    phi : float
        Phase, in [-pi/8, 7 pi/8) [rad].
    t0 : float
        Time of the envelope's peak [s].
    Ep : float
        Eq. 4: residual energy inside the pulse window over the record's energy there [-].
    Eth : float
        Eq. 5: pulse energy over the record's energy, both over the whole record [-].
    bin : str or None
        The Table 3 bin ("1B", ...), or None outside the 20 bins.
    good_fit : bool
        The paper's criterion, Ep < 0.15 and Eth > 0.6.
    window : tuple of float
        The final fitting window, the pulse's support [s].
    iterations : int
        Window refits made.
    converged : bool
        Whether the window stopped moving.
    second : WaveletFit or None
        The fit of a second pulse to the residual, or None.
    outside_record : str or None
        Why the pulse is not a pulse of this record (its centre outside the record, most of its
        window outside, or a period longer than the record), or None; such a fit is never
        ``good_fit``, whatever Ep and Eth say.
    """

    A: float
    omega: float
    gamma: float
    phi: float
    t0: float
    Ep: float
    Eth: float
    bin: str | None
    good_fit: bool
    window: tuple[float, float]
    iterations: int
    converged: bool
    second: WaveletFit | None = None
    outside_record: str | None = None

    @property
    def period(self) -> float:
        """2 pi / omega [s], the M&P period (an approximate measure of the pulse period)."""
        return 2 * math.pi / self.omega

    def velocity(self, t: ArrayLike) -> NDArray[np.float64]:
        """The fitted pulse's velocity.

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        numpy.ndarray
            Velocity at ``t`` [m/s].
        """
        return mp_velocity(t, self.A, self.omega, self.gamma, self.phi, self.t0)

    def as_dict(self) -> dict[str, Any]:
        """The fields as plain Python values (for JSON); second as a nested dict or None."""
        d = asdict(self)
        d["window"] = list(self.window)
        return d


def quality_of_fit(
    t: NDArray[np.float64], v: NDArray[np.float64], A: float, omega: float, gamma: float, phi: float, t0: float
) -> tuple[float, float]:
    """The quality of fit (Eqs. 4, 5) of an M&P pulse against a sampled velocity.

    Ep = int (v - v_p)^2 / int v^2 over the pulse window [t0 -/+ pi gamma / omega]
    (clipped to the record); Eth = int v_p^2 / int v^2 over the whole record.
    Integrals by the trapezoidal rule over the samples.

    Parameters
    ----------
    t : numpy.ndarray
        Uniform sample times [s].
    v : numpy.ndarray
        Velocity at those times [m/s].
    A, omega, gamma, phi, t0 : float
        The pulse: A [m/s], omega [rad/s], gamma [-], phi [rad], t0 [s].

    Returns
    -------
    tuple of float
        (Ep [-], Eth [-]).

    Raises
    ------
    ValueError
        When the velocity is zero over the pulse window or the record.
    """
    v_p = mp_velocity(t, A, omega, gamma, phi, t0)
    lo, hi = mp_support(omega, gamma, t0)
    inside = (t >= lo) & (t <= hi)
    record_in = np.trapezoid(v[inside] ** 2, t[inside]) if inside.sum() > 1 else 0.0
    total = np.trapezoid(v**2, t)
    if total <= 0 or record_in <= 0:
        raise ValueError(
            "quality_of_fit: the velocity is zero over the pulse window or the record; Ep and Eth are undefined"
        )
    ep = np.trapezoid((v[inside] - v_p[inside]) ** 2, t[inside]) / record_in
    eth = np.trapezoid(v_p**2, t) / total
    return float(ep), float(eth)


def _grid_search(t, v, omega_p, t_peak, t_p):
    """(gamma, phi, omega, t0, sign of A) of the best coarse-grid wavelet of each gamma of the
    grid over the samples (t, v), the best first."""
    omegas = omega_p * _GRID_OMEGA_FACTOR
    t0s = t_peak + t_p * _GRID_T0_SHIFT
    found = []
    for gamma in _GRID_GAMMA:
        # Shapes (omega, t0, sample): v_wavelet = c cos(w x) - s sin(w x) times the envelope,
        # with c = A cos(phi), s = A sin(phi) solved for by linear least squares.
        x = t[None, None, :] - t0s[None, :, None]
        wx = omegas[:, None, None] * x
        envelope = np.where(np.abs(wx) < np.pi * gamma, 0.5 * (1 + np.cos(wx / gamma)), 0.0)
        basis_c, basis_s = envelope * np.cos(wx), -envelope * np.sin(wx)
        cc, ss, cs = (basis_c**2).sum(-1), (basis_s**2).sum(-1), (basis_c * basis_s).sum(-1)
        vc, vs = (basis_c * v).sum(-1), (basis_s * v).sum(-1)
        det = cc * ss - cs**2
        ok = det > 1e-12 * np.maximum(cc * ss, 1e-300)
        det = np.where(ok, det, 1.0)
        c = np.where(ok, (ss * vc - cs * vs) / det, 0.0)
        s = np.where(ok, (cc * vs - cs * vc) / det, 0.0)
        # Residual sum of squares = |v|^2 - (explained part).
        rss = np.where(ok, (v**2).sum() - (c * vc + s * vs), np.inf)
        i, j = np.unravel_index(np.argmin(rss), rss.shape)
        if np.isfinite(rss[i, j]):
            found.append(
                (
                    rss[i, j],
                    (
                        gamma,
                        math.atan2(s[i, j], c[i, j]),
                        omegas[i],
                        t0s[j],
                        math.copysign(1.0, math.hypot(c[i, j], s[i, j])),
                    ),
                )
            )
    if not found:
        raise ValueError("wavelet fit: the grid search found no wavelet that fits the velocity window")
    return [candidate for _, candidate in sorted(found, key=lambda item: item[0])]


def _least_squares(t, v, p, t_range):
    """Eq. 3 fitted to (t, v) from the parameters p = (A, omega, gamma, phi, t0)."""

    def residual(q):
        return mp_velocity(t, *q) - v

    scale = max(np.max(np.abs(v)), 1e-12)
    lower = [-np.inf, 0.1 * p[1], 0.5, -np.inf, t_range[0]]
    upper = [np.inf, 10 * p[1], 8.0, np.inf, t_range[1]]
    p = np.clip(p, np.nextafter(lower, np.inf), np.nextafter(upper, -np.inf))
    sol = least_squares(
        residual,
        p,
        bounds=(lower, upper),
        x_scale=[scale, p[1], 1.0, 1.0, 1.0 / p[1]],
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
        max_nfev=2000,
    )
    return sol.x


def _refine(t, v, p, t_range, max_iterations):
    """(parameters, refits made, whether the window stopped moving) of Eq. 3 refitted from ``p``
    over the window of the fitted pulse itself until that window stops moving (to 1e-3 of a
    sample) or ``max_iterations`` refits were made."""
    dt = (t[-1] - t[0]) / (t.size - 1)
    for iteration in range(1, max_iterations + 1):
        lo, hi = mp_support(p[1], p[2], p[4])
        inside = (t >= lo) & (t <= hi)
        if inside.sum() < 8:
            raise ValueError(
                f"fit_velocity: the fitted pulse shrank to [{lo:.3f}, {hi:.3f}] s, fewer than "
                "8 samples; try another window or initial estimates"
            )
        p = _least_squares(t[inside], v[inside], p, t_range)
        lo_new, hi_new = mp_support(p[1], p[2], p[4])
        if abs(lo_new - lo) < 1e-3 * dt and abs(hi_new - hi) < 1e-3 * dt:
            return p, iteration, True
    return p, max_iterations, False


def fit_velocity(
    t: ArrayLike,
    v: ArrayLike,
    *,
    window: tuple[float, float] | None = None,
    window_factor: float = 2.0,
    initial: dict[str, float] | None = None,
    max_iterations: int = 50,
) -> WaveletFit:
    """Fit the M&P wavelet (Eq. 3) to a sampled velocity (procedure: docs, *rocking.fitting*).

    Parameters
    ----------
    t : array_like
        Uniform, increasing sample times (at least 8) [s].
    v : array_like
        Velocity at those times [m/s].
    window : tuple of float, optional
        (t1, t2), the broad first window [s]; by default t_PGV -/+ window_factor T_p.
    window_factor : float
        The half width of the default first window [T_p].
    initial : dict of str to float, optional
        Overrides any of the initial estimates A [m/s], omega [rad/s], gamma [-], phi [rad],
        t0 [s]; with both gamma and phi given the grid search is skipped (the paper's initial
        values "by inspection").
    max_iterations : int
        The most window refits before giving up (converged=False).

    Returns
    -------
    WaveletFit
        The fitted wavelet and its quality of fit.

    Raises
    ------
    ValueError
        For bad samples or initial estimates, or a fitted pulse that shrinks below 8 samples.
    """
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if t.ndim != 1 or t.shape != v.shape or t.size < 8:
        raise ValueError(f"fit_velocity: t and v must be 1-D arrays of one length >= 8, got {t.shape}, {v.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
        raise ValueError("fit_velocity: t and v must be finite")
    dt = (t[-1] - t[0]) / (t.size - 1)
    k_peak = int(np.argmax(np.abs(v)))
    pgv, t_peak = abs(v[k_peak]), t[k_peak]
    if pgv == 0:
        raise ValueError("fit_velocity: the velocity is identically zero; there is no pulse to fit")
    t_p = _velocity_pulse_period(v, dt) if initial is None or "omega" not in initial else 2 * math.pi / initial["omega"]
    omega_p = 2 * math.pi / t_p
    initial = dict(initial or {})
    unknown = set(initial) - {"A", "omega", "gamma", "phi", "t0"}
    if unknown:
        raise ValueError(f"fit_velocity: unknown initial estimates {sorted(unknown)}; use A, omega, gamma, phi, t0")

    lo, hi = window if window is not None else (t_peak - window_factor * t_p, t_peak + window_factor * t_p)
    lo, hi = max(lo, t[0]), min(hi, t[-1])
    if hi - lo < 4 * dt:
        raise ValueError(f"fit_velocity: the window [{lo}, {hi}] s holds too few samples")
    inside = (t >= lo) & (t <= hi)

    if "gamma" in initial and "phi" in initial:
        starts = [(initial["gamma"], initial["phi"], initial.get("omega", omega_p), initial.get("t0", t_peak), 1.0)]
    else:  # the best grid wavelets of a few gammas: one start can fall into the valley of a twin
        starts = _grid_search(t[inside], v[inside], initial.get("omega", omega_p), initial.get("t0", t_peak), t_p)
        starts = starts[:_GRID_STARTS]
    t_range = (t[0], t[-1])
    fits, refused = [], None
    for gamma, phi, omega, t0, sign in starts:
        start = np.array(
            [
                initial.get("A", sign * pgv),
                initial.get("omega", omega),
                initial.get("gamma", gamma),
                initial.get("phi", phi),
                initial.get("t0", t0),
            ],
            dtype=float,
        )
        validate_mp(*start)
        try:
            fits.append(_refine(t, v, _least_squares(t[inside], v[inside], start, t_range), t_range, max_iterations))
        except ValueError as error:  # this start's pulse shrank below 8 samples: the others may not
            refused = error
    if not fits:
        raise refused if refused is not None else ValueError("fit_velocity: no start to fit from")
    if len(fits) > 1:  # the fit that explains the samples best where any of them is a pulse
        windows = [mp_support(f[0][1], f[0][2], f[0][4]) for f in fits]
        union = (t >= min(w[0] for w in windows)) & (t <= max(w[1] for w in windows))
        rss = [float(np.sum((mp_velocity(t[union], *f[0]) - v[union]) ** 2)) for f in fits]
        fits = [fits[int(np.argmin(rss))]]
    p, iteration, converged = fits[0]
    A, phi = reduce_phase(p[0], p[3])
    omega, gamma, t0 = p[1], p[2], p[4]
    ep, eth = quality_of_fit(t, v, A, omega, gamma, phi, t0)
    outside = outside_record(t_range, omega, gamma, t0)
    return WaveletFit(
        A=float(A),
        omega=float(omega),
        gamma=float(gamma),
        phi=float(phi),
        t0=float(t0),
        Ep=ep,
        Eth=eth,
        bin=pulse_bin(gamma, phi),
        good_fit=bool(ep < 0.15 and eth > 0.6 and outside is None),
        window=mp_support(omega, gamma, t0),
        iterations=iteration,
        converged=converged,
        outside_record=outside,
    )


def outside_record(t_range: tuple[float, float], omega: float, gamma: float, t0: float) -> str | None:
    """Why a fitted M&P pulse is not a pulse of the record spanning ``t_range``, or None: its centre
    lies outside the record, less than half its window lies inside, or its period is longer
    than the record (a fit that then explains the record's energy by a pulse it does not hold).

    Parameters
    ----------
    t_range : tuple of float
        The record's first and last times [s].
    omega, gamma, t0 : float
        The pulse's circular frequency [rad/s], oscillatory character [-] and centre [s].

    Returns
    -------
    str or None
    """
    start, end = (float(x) for x in t_range)
    lo, hi = mp_support(omega, gamma, t0)
    period, duration = 2 * math.pi / omega, end - start
    inside = max(0.0, min(hi, end) - max(lo, start)) / (hi - lo)
    if not start <= t0 <= end:
        return f"its centre t0 = {t0:.4g} s lies outside the record [{start:.4g}, {end:.4g}] s"
    if inside < 0.5:
        return f"only {inside:.0%} of its window [{lo:.4g}, {hi:.4g}] s lies in the record [{start:.4g}, {end:.4g}] s"
    if period > duration:
        return f"its period {period:.4g} s is longer than the record ({duration:.4g} s)"
    return None


def fit_wavelet(record: Record, *, n_pulses: int = 1, **options: Any) -> WaveletFit:
    """Fit the M&P wavelet to the velocity pulse of a record, as in the paper's Sect. 3.2.2.

    With n_pulses=2, a second wavelet is fitted to the residual velocity (record
    minus the first pulse) and returned as ``.second``; its Ep is against that
    residual, its Eth against the original record's energy (so the Eth of the two
    pulses add up).

    Parameters
    ----------
    record : rocking.records.Record
        The record; its velocity [m/s] is fitted.
    n_pulses : int
        1 or 2.
    **options
        Passed to :func:`fit_velocity` (window [s], window_factor [T_p], initial,
        max_iterations).

    Returns
    -------
    WaveletFit
        The fit (with ``.second`` when n_pulses=2).
    """
    if not isinstance(record, Record):
        raise ValueError("fit_wavelet needs a Record (see rocking.records.load)")
    if n_pulses not in (1, 2):
        raise ValueError(f"fit_wavelet: n_pulses must be 1 or 2, got {n_pulses!r}")
    # a fit depends on the samples, their clock and the options only; Record and WaveletFit are
    # immutable, so one fit serves every caller (the paper's figures fit the same records)
    key = (
        hashlib.sha256(record.acceleration.tobytes()).hexdigest(),
        record.acceleration.size,
        record.dt,
        record.t_start,
        n_pulses,
        repr(sorted(options.items())),
    )
    with _FITS_LOCK:
        if key in _FITS:
            _FITS.move_to_end(key)
            return _FITS[key]
    fit = _fit_wavelet(record, n_pulses, options)
    with _FITS_LOCK:
        _FITS[key] = fit
        while len(_FITS) > _FITS_KEPT:
            _FITS.popitem(last=False)
    return fit


#: fit_wavelet's fits in this process, least recently used first (a few hundred bytes each)
_FITS: OrderedDict[tuple, WaveletFit] = OrderedDict()
_FITS_KEPT = 512
_FITS_LOCK = threading.Lock()


def _fit_wavelet(record: Record, n_pulses: int, options: dict[str, Any]) -> WaveletFit:
    """fit_wavelet's work, without its memory."""
    t, v = record.time, record.velocity()
    first = fit_velocity(t, v, **options)
    if n_pulses == 1:
        return first
    residual = v - first.velocity(t)
    second = fit_velocity(t, residual, **options)
    total = np.trapezoid(v**2, t)
    eth = float(np.trapezoid(second.velocity(t) ** 2, t) / total)
    good = bool(second.Ep < 0.15 and eth > 0.6 and second.outside_record is None)
    second = WaveletFit(**{**second.__dict__, "Eth": eth, "good_fit": good})
    return WaveletFit(**{**first.__dict__, "second": second})

"""Ground-motion intensity measures: the paper's Table 2 and its footnotes, plus Arias intensity.

Every function takes a :class:`rocking.records.Record`, or an acceleration array
[m/s^2] and its sampling interval dt [s]. Integrals use the trapezoidal rule
(exact for the piecewise-linear acceleration between samples); the velocity is
the record's trapezoidal integral from rest, without baseline correction.

Where a definition leaves a choice (the window of the r.m.s. acceleration, the
damping and kind of the velocity spectrum, how the pulse period is read off the
velocity), the choice is a keyword argument with the default documented.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import expm
from scipy.signal import lfilter, lfiltic

from .constants import G
from .records import Record, _cumulative_trapezoid

__all__ = [
    "pga",
    "pgv",
    "rms_acceleration",
    "miv",
    "mean_period",
    "response_spectrum",
    "velocity_spectrum_period",
    "pulse_period",
    "arias_intensity",
    "significant_duration",
    "intensity_measures",
    "IntensityMeasures",
    "DEFAULT_PERIODS",
    "PULSE_EDGE_LEVELS",
    "BAKER_2007_PULSE_PERIODS",
    "pulse_period_comparison",
]

#: Oscillator periods of the velocity spectrum [s]: 400 log-spaced from 0.05 to 15 s (1.4 % apart).
DEFAULT_PERIODS = np.geomspace(0.05, 15.0, 400)


def _signal(record: Record | ArrayLike, dt: float | None) -> tuple[NDArray[np.float64], float]:
    """(acceleration [m/s^2], dt [s]) from a Record or from an array and dt."""
    if isinstance(record, Record):
        if dt is not None:
            raise ValueError("give either a Record or (acceleration [m/s^2], dt [s]), not a Record and dt")
        return record.acceleration, record.dt
    a = np.asarray(record, dtype=float)
    if dt is None:
        raise ValueError("an acceleration array needs its sampling interval: pass dt [s]")
    if a.ndim != 1 or a.size < 2 or not np.all(np.isfinite(a)):
        raise ValueError("acceleration must be a 1-D array of at least two finite samples [m/s^2]")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a finite number > 0 [s], got {dt!r}")
    return a, float(dt)


def pga(record: Record | ArrayLike, dt: float | None = None) -> float:
    """Peak ground acceleration max |a(t)| (Table 2, 'PGA', there in g).

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.

    Returns
    -------
    float
        PGA [m/s^2].
    """
    a, _ = _signal(record, dt)
    return float(np.max(np.abs(a)))


def pgv(record: Record | ArrayLike, dt: float | None = None) -> float:
    """Peak ground velocity max |v(t)|, v the trapezoidal integral of a from rest (Table 2, 'PGV').

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.

    Returns
    -------
    float
        PGV [m/s].
    """
    a, dt = _signal(record, dt)
    return float(np.max(np.abs(_cumulative_trapezoid(a, dt))))


def _husid(a, dt):
    """Normalised cumulative integral of a^2 (the Husid plot) [-], from 0 to 1."""
    energy = _cumulative_trapezoid(a * a, dt)
    if energy[-1] <= 0:
        raise ValueError("the acceleration is identically zero: Arias-based measures are undefined")
    return energy / energy[-1]


def _husid_times(a, dt, fractions):
    """Times [s from the first sample] at which the Husid plot reaches `fractions`, linearly interpolated."""
    h = _husid(a, dt)
    # h is non-decreasing; np.interp needs strictly increasing abscissae, so drop flat stretches.
    keep = np.concatenate(([True], np.diff(h) > 0))
    return np.interp(fractions, h[keep], dt * np.flatnonzero(keep))


def arias_intensity(record: Record | ArrayLike, dt: float | None = None) -> float:
    """Arias intensity I_a = pi / (2 g) * integral of a(t)^2 dt (Arias 1970); g = rocking.structures.G.

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.

    Returns
    -------
    float
        I_a [m/s].
    """
    a, dt = _signal(record, dt)
    return float(np.pi / (2 * G) * _cumulative_trapezoid(a * a, dt)[-1])


def significant_duration(
    record: Record | ArrayLike, dt: float | None = None, *, start: float = 0.05, end: float = 0.95
) -> float:
    """Significant duration (Trifunac & Brady 1975): the time between ``start`` and ``end`` of I_a.

    The times at which the Husid plot (normalised cumulative integral of a^2)
    reaches ``start`` and ``end`` are interpolated linearly between samples.
    Default: the 5-95 % duration D5-95.

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.
    start, end : float
        Fractions of I_a, 0 <= start < end <= 1 [-].

    Returns
    -------
    float
        The duration [s].
    """
    a, dt = _signal(record, dt)
    if not 0 <= start < end <= 1:
        raise ValueError(f"significant_duration: need 0 <= start < end <= 1, got {start!r}, {end!r}")
    t1, t2 = _husid_times(a, dt, [start, end])
    return float(t2 - t1)


def rms_acceleration(
    record: Record | ArrayLike,
    dt: float | None = None,
    *,
    window: str | tuple[float, float] = "significant",
    bounds: tuple[float, float] = (0.05, 0.95),
) -> float:
    """Root-mean-square acceleration sqrt(1/(t2 - t1) integral_t1^t2 a^2 dt) (Table 2, footnote b).

    The paper does not say over which interval; see ``window``.

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.
    window : str or tuple of float
        "significant" (default): between the times at which the Husid plot reaches ``bounds``
        (the 5-95 % significant-duration window, so that the quiet tail of a record does not
        dilute the measure); "full": the whole record; or a pair (t1, t2), measured from the
        first sample [s].
    bounds : tuple of float
        The Husid levels of the "significant" window [-].

    Returns
    -------
    float
        a_rms [m/s^2].
    """
    a, dt = _signal(record, dt)
    if isinstance(window, str) and window == "significant":
        t1, t2 = _husid_times(a, dt, list(bounds))
    elif isinstance(window, str) and window == "full":
        t1, t2 = 0.0, dt * (a.size - 1)
    elif not isinstance(window, str) and np.size(window) == 2:
        t1, t2 = (float(x) for x in window)
    else:
        raise ValueError(f"rms_acceleration: window must be 'significant', 'full' or (t1, t2) [s], got {window!r}")
    if not 0 <= t1 < t2 <= dt * (a.size - 1) + 1e-9 * dt:
        raise ValueError(
            f"rms_acceleration: window [{t1}, {t2}] s must lie inside the record "
            f"[0, {dt * (a.size - 1)}] s with t1 < t2"
        )
    # The integral of the piecewise-linear a^2 over [t1, t2], via its running integral.
    t = dt * np.arange(a.size)
    energy = _cumulative_trapezoid(a * a, dt)
    inside = np.interp([t1, t2], t, energy)
    return float(np.sqrt((inside[1] - inside[0]) / (t2 - t1)))


def _zero_crossings(y):
    """(k, f): y changes sign between samples k and k + 1, at k + f by linear interpolation (y >= 0 is positive)."""
    positive = y >= 0
    k = np.flatnonzero(positive[1:] != positive[:-1])
    return k, y[k] / (y[k] - y[k + 1])  # never 0/0: the two samples lie on either side of 0


def miv(record: Record | ArrayLike, dt: float | None = None) -> float:
    """Maximum incremental velocity (Anderson & Bertero 1987; Table 2, footnote c).

    The largest |area| under the acceleration between two successive zero
    crossings, i.e. the largest velocity change of one acceleration half cycle;
    the pieces before the first and after the last crossing count too. The
    acceleration is taken piecewise linear between samples, so the crossings
    and the areas are exact for that interpolation.

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.

    Returns
    -------
    float
        MIV [m/s].
    """
    a, dt = _signal(record, dt)
    v = _cumulative_trapezoid(a, dt)
    k, fraction = _zero_crossings(a)
    v_cross = v[k] + a[k] * fraction * dt / 2  # v at the crossing (a linear there)
    v_marks = np.concatenate(([0.0], v_cross, [v[-1]]))
    return float(np.max(np.abs(np.diff(v_marks))))


def mean_period(
    record: Record | ArrayLike, dt: float | None = None, *, f_min: float = 0.25, f_max: float = 20.0
) -> float:
    """Mean period T_m = sum(C_i^2 / f_i) / sum(C_i^2) (Rathje et al. 1998; Table 2, footnote d).

    C_i are the Fourier amplitudes of the acceleration at the discrete
    frequencies f_i with f_min <= f_i <= f_max (Rathje's 0.25-20 Hz; the
    upper limit is cut at the Nyquist frequency if that is lower). No zero
    padding, no smoothing (Rathje et al. use the raw FFT amplitudes).

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.
    f_min, f_max : float
        The frequency band [Hz].

    Returns
    -------
    float
        T_m [s].
    """
    a, dt = _signal(record, dt)
    f = np.fft.rfftfreq(a.size, dt)
    c2 = np.abs(np.fft.rfft(a)) ** 2
    band = (f >= f_min) & (f <= f_max)
    if not np.any(band) or c2[band].sum() == 0:
        raise ValueError(
            f"mean_period: no Fourier amplitude between {f_min} and {f_max} Hz "
            f"(record of {a.size} samples at dt = {dt} s)"
        )
    return float(np.sum(c2[band] / f[band]) / np.sum(c2[band]))


def _oscillator_filters(periods, damping, dt):
    """IIR coefficients (b_u, b_v, a) of the exact piecewise-linear SDOF recurrence, one row per period.

    The oscillator u'' + 2 zeta w u' + w^2 u = -a_g(t) with a_g linear between
    samples advances exactly as x_{k+1} = Phi x_k + G0 a_k + G1 a_{k+1}
    (x = [u, u']; Nigam & Jennings 1969). As a 2nd-order linear filter of the
    input samples, it runs in scipy.signal.lfilter (compiled) instead of a Python
    loop over samples. Also returned: the states x_{-1}, x_{-2} [m, m/s] of a
    past with a_g = a_0 [per m/s^2 of a_0] that leads to rest at the first sample
    (x_0 = 0), from which lfiltic sets the filters' initial conditions.
    """
    w = 2 * np.pi / periods
    n = periods.size
    # Augmented system [u, u', a_g, slope]: its exponential holds Phi and the hold terms.
    m = np.zeros((n, 4, 4))
    m[:, 0, 1] = 1.0
    m[:, 1, 0] = -(w**2)
    m[:, 1, 1] = -2 * damping * w
    m[:, 1, 2] = -1.0
    m[:, 2, 3] = 1.0
    e = expm(m * dt)
    phi = e[:, :2, :2]
    hold_value, hold_slope = e[:, :2, 2], e[:, :2, 3] / dt
    g0, g1 = hold_value - hold_slope, hold_slope  # x_{k+1} = phi x_k + g0 a_k + g1 a_{k+1}
    p11, p12, p21, p22 = phi[:, 0, 0], phi[:, 0, 1], phi[:, 1, 0], phi[:, 1, 1]
    den = np.stack([np.ones(n), -(p11 + p22), p11 * p22 - p12 * p21], axis=1)
    # Numerators from C adj(zI - Phi) (g0 + z g1), C = [1, 0] (u) and [0, 1] (u').
    b_u = np.stack([g1[:, 0], g0[:, 0] - p22 * g1[:, 0] + p12 * g1[:, 1], -p22 * g0[:, 0] + p12 * g0[:, 1]], axis=1)
    b_v = np.stack([g1[:, 1], p21 * g1[:, 0] + g0[:, 1] - p11 * g1[:, 1], p21 * g0[:, 0] - p11 * g0[:, 1]], axis=1)
    # x_0 = 0 = Phi x_{-1} + (G0 + G1) a_0, and likewise one step further back.
    phi_inv = np.linalg.inv(phi)
    x_m1 = -np.einsum("nij,nj->ni", phi_inv, g0 + g1)
    x_m2 = np.einsum("nij,nj->ni", phi_inv, x_m1 - (g0 + g1))
    return b_u, b_v, den, x_m1, x_m2


def response_spectrum(
    record: Record | ArrayLike, dt: float | None = None, *, periods: ArrayLike | None = None, damping: float = 0.05
) -> dict[str, NDArray[np.float64]]:
    """Elastic response spectra of a linear oscillator, exact for piecewise-linear ground acceleration.

    The oscillator is at rest at the first sample (as in eqsig and a direct integration),
    whatever the first acceleration sample.

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.
    periods : array_like, optional
        Oscillator periods [s]; by default :data:`DEFAULT_PERIODS`.
    damping : float
        Ratio of critical damping [-].

    Returns
    -------
    dict of str to numpy.ndarray
        periods [s], sd (relative displacement) [m], sv (relative velocity) [m/s],
        psv = w sd [m/s] and psa = w^2 sd [m/s^2], each the peak over the samples.
    """
    a, dt = _signal(record, dt)
    periods = DEFAULT_PERIODS if periods is None else np.atleast_1d(np.asarray(periods, dtype=float))
    if np.any(~np.isfinite(periods) | (periods <= 0)):
        raise ValueError("response_spectrum: periods must be finite and > 0 [s]")
    if not 0 <= damping < 1:
        raise ValueError(f"response_spectrum: damping must be in [0, 1) [-], got {damping!r}")
    b_u, b_v, den, x_m1, x_m2 = _oscillator_filters(periods, damping, dt)
    sd = np.empty(periods.size)
    sv = np.empty(periods.size)
    past_input = [a[0], a[0]]
    for i in range(periods.size):  # a loop over periods; each filter runs over the samples in C
        for out, b, row in ((sd, b_u, 0), (sv, b_v, 1)):
            zi = lfiltic(b[i], den[i], a[0] * np.array([x_m1[i, row], x_m2[i, row]]), past_input)
            out[i] = np.max(np.abs(lfilter(b[i], den[i], a, zi=zi)[0]))
    w = 2 * np.pi / periods
    return {"periods": periods, "sd": sd, "sv": sv, "psv": w * sd, "psa": w * w * sd}


def velocity_spectrum_period(
    record: Record | ArrayLike,
    dt: float | None = None,
    *,
    damping: float = 0.05,
    kind: str = "psv",
    periods: ArrayLike | None = None,
) -> float:
    """T_vs: the period at which the elastic velocity spectrum peaks (Baker 2007; Table 2, footnote e).

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.
    damping : float
        Ratio of critical damping [-].
    kind : str
        "psv" (pseudo-velocity w * S_d, default) or "sv" (peak relative velocity).
    periods : array_like, optional
        Oscillator periods [s]; by default :data:`DEFAULT_PERIODS`, so that T_vs is resolved to
        1.4 % between 0.05 and 15 s.

    Returns
    -------
    float
        T_vs [s].
    """
    if kind not in ("psv", "sv"):
        raise ValueError(f"velocity_spectrum_period: kind must be 'psv' or 'sv', got {kind!r}")
    spectrum = response_spectrum(record, dt, periods=periods, damping=damping)
    return float(spectrum["periods"][np.argmax(spectrum[kind])])


#: Published pulse periods T_p [s] of the FEMA P695 near-field pulse records (fault normal,
#: ``p695:nearfield_pulse:<id>:a``), by record id: Baker (2007), Table 4 (wavelet-based pulse
#: periods), as FEMA P695 (2009) lists them for its pulse set (Table A-4), to 0.1 s. They come from
#: a different definition (the period of Baker's largest Daubechies wavelet), so they are a
#: reference for the order of magnitude and the outliers, not a target to match exactly.
#: Unchecked against the primary source, which no source open to this project holds: the one
#: value found in a public source, TCU102's (a third-party script's 9.632 s for RSN1529, perhaps
#: the later Shahi & Baker value), agrees with the 9.6 here.
BAKER_2007_PULSE_PERIODS = {
    1: 3.8,
    2: 4.2,
    3: 3.3,
    4: 2.3,
    5: 4.5,
    6: 2.7,
    7: 3.0,
    8: 5.1,
    9: 1.2,
    10: 3.1,
    11: 5.4,
    12: 5.7,
    13: 9.6,
    14: 5.9,
}

#: Levels [-, of the PGV] of the robust pulse period: each end of the half cycle is the straight
#: line through its points at these levels of |v|, extrapolated to v = 0 (see pulse_period).
PULSE_EDGE_LEVELS = (0.2, 0.5)


def pulse_period(
    record: Record | ArrayLike,
    dt: float | None = None,
    *,
    method: str = "robust",
    levels: tuple[float, float] = PULSE_EDGE_LEVELS,
) -> float:
    """T_p: the velocity pulse period of Bray & Rodriguez-Marek (2004) (Table 2, footnote f).

    Twice the duration of the velocity's largest-amplitude half cycle: the stretch between the
    two zero crossings of v(t) (interpolated linearly between samples) that encloses the PGV;
    where the PGV lies before the first or after the last crossing, the record's start or end
    bounds it.

    Parameters
    ----------
    record : Record or array_like
        A record, or a ground acceleration [m/s^2] sampled every ``dt``.
    dt : float, optional
        Sampling interval of an acceleration array [s]; None for a Record.
    method : str
        "half-cycle" takes the half cycle from crossing to crossing, literally. "robust"
        (default) ends it where the pulse itself does: at each end, the straight line through
        the outermost points inside the half cycle where |v| reaches levels[0] and levels[1]
        of the PGV (default 20 % and 50 %) is extrapolated to v = 0, and the end is that point
        or the zero crossing, whichever is nearer the peak. For a sinusoidal half cycle both
        give its period (the robust ends to 0.4 % of the half period); where a long stretch of
        low velocity precedes or follows the pulse without crossing zero (Landers, Lucerne
        FN: 15.9 s literally, 5.2 s robust against 5.1 s published by Baker 2007), the robust
        rule leaves it out. Compared with published periods on the docs' intensity-measures page
        (:data:`BAKER_2007_PULSE_PERIODS`, :func:`pulse_period_comparison`).
    levels : tuple of float
        The two levels (lo < hi, in (0, 1)) of the robust rule [-].

    Returns
    -------
    float
        T_p [s].
    """
    a, dt = _signal(record, dt)
    return _velocity_pulse_period(_cumulative_trapezoid(a, dt), dt, method=method, levels=levels)


def _velocity_pulse_period(v, dt, *, method="half-cycle", levels=PULSE_EDGE_LEVELS):
    """T_p [s] of a velocity v [m/s] sampled at dt [s] (see pulse_period)."""
    if method not in ("robust", "half-cycle"):
        raise ValueError(f"pulse_period: method must be 'robust' or 'half-cycle', got {method!r}")
    lo, hi = (float(x) for x in levels)
    if not 0 < lo < hi < 1:
        raise ValueError(f"pulse_period: levels must be two fractions of the PGV with 0 < lo < hi < 1, got {levels!r}")
    k, fraction = _zero_crossings(v)
    t_cross = dt * (k + fraction)
    i_peak = int(np.argmax(np.abs(v)))
    t_peak = dt * i_peak
    bounds = np.concatenate(([0.0], t_cross, [dt * (v.size - 1)]))
    k = np.searchsorted(bounds, t_peak)
    k = min(max(k, 1), bounds.size - 1)
    start, end = bounds[k - 1], bounds[k]
    if method == "half-cycle" or v[i_peak] == 0:
        return float(2 * (end - start))
    y = np.abs(v) / abs(v[i_peak])
    t = dt * np.arange(v.size)
    inside = np.flatnonzero((t >= start) & (t <= end))
    for seq, sign in ((inside, -1.0), (inside[::-1], 1.0)):
        t_lo, t_hi = (_first_reaching(t, y, seq, level) for level in (lo, hi))
        edge = t_lo + sign * abs(t_hi - t_lo) * lo / (hi - lo)  # the line through both, at v = 0
        if sign < 0:
            start = max(start, edge)
        else:
            end = min(end, edge)
    return float(2 * (end - start))


def _first_reaching(t, y, order, level):
    """The time [s] at which y first reaches ``level`` walking through the sample indices ``order``,
    interpolated linearly with the sample before (y reaches 1 at the peak, so it always does)."""
    j = int(np.argmax(y[order] >= level))
    i = order[j]
    if j == 0:
        return float(t[i])
    h = order[j - 1]
    return float(t[h] + (t[i] - t[h]) * (level - y[h]) / (y[i] - y[h]))


def pulse_period_comparison() -> list[dict[str, Any]]:
    """T_p of each P695 near-field pulse record by both rules of :func:`pulse_period`, beside
    :data:`BAKER_2007_PULSE_PERIODS`.

    Returns
    -------
    list of dict
        One per record: address, record, published [s], half_cycle [s], robust [s].
    """
    from . import records

    rows = []
    for rid, published in BAKER_2007_PULSE_PERIODS.items():
        address = f"p695:nearfield_pulse:{rid}:a"
        rec = records.load(address)
        rows.append(
            {
                "address": address,
                "record": rec.name,
                "published": published,
                "half_cycle": pulse_period(rec, method="half-cycle"),
                "robust": pulse_period(rec),
            }
        )
    return rows


def intensity_measures(
    record: Record,
    *,
    rms_window: str | tuple[float, float] = "significant",
    tvs_damping: float = 0.05,
    tvs_kind: str = "psv",
    tm_band: tuple[float, float] = (0.25, 20.0),
    periods: ArrayLike | None = None,
    tp_method: str = "robust",
) -> IntensityMeasures:
    """All the Table 2 measures of a record, plus Arias intensity and D5-95.

    Parameters
    ----------
    record : Record
        The record.
    rms_window : str or tuple of float
        :func:`rms_acceleration`'s window ("significant", "full" or (t1, t2) [s]).
    tvs_damping : float
        :func:`velocity_spectrum_period`'s damping ratio [-].
    tvs_kind : str
        :func:`velocity_spectrum_period`'s kind ("psv" or "sv").
    tm_band : tuple of float
        :func:`mean_period`'s band (f_min, f_max) [Hz].
    periods : array_like, optional
        Oscillator periods of the velocity spectrum [s].
    tp_method : str
        :func:`pulse_period`'s method ("robust" or "half-cycle").

    Returns
    -------
    IntensityMeasures
        A read-only mapping with units and labels: pga_g [g], a_rms_g [g], miv [m/s],
        pgv [m/s], tm [s], tvs [s], tp [s], arias [m/s], d5_95 [s].
    """
    if not isinstance(record, Record):
        raise ValueError("intensity_measures needs a Record; build one with Record.from_arrays(dt, a)")
    a, dt = record.acceleration, record.dt
    return IntensityMeasures(
        {
            "pga_g": pga(a, dt) / G,
            "a_rms_g": rms_acceleration(a, dt, window=rms_window) / G,
            "miv": miv(a, dt),
            "pgv": pgv(a, dt),
            "tm": mean_period(a, dt, f_min=tm_band[0], f_max=tm_band[1]),
            "tvs": velocity_spectrum_period(a, dt, damping=tvs_damping, kind=tvs_kind, periods=periods),
            "tp": pulse_period(a, dt, method=tp_method),
            "arias": arias_intensity(a, dt),
            "d5_95": significant_duration(a, dt),
        },
        record=record.name,
    )


class IntensityMeasures(Mapping):
    """The intensity measures of one record, labelled and with units (what
    :func:`intensity_measures` returns).

    A read-only mapping of name to value, so ``ims["pgv"]``, ``dict(ims)`` and ``{**ims}`` work as
    for a dict; also ``ims.pgv``, :meth:`unit`, :meth:`label`, :attr:`units` and :meth:`as_dict`.

    Parameters
    ----------
    values : mapping of str to float
        Measure name -> value, in the unit of :attr:`UNITS`.
    record : str
        The record's name, for reports.
    """

    #: The unit of each measure.
    UNITS: ClassVar[dict[str, str]] = {
        "pga_g": "g",
        "a_rms_g": "g",
        "miv": "m/s",
        "pgv": "m/s",
        "tm": "s",
        "tvs": "s",
        "tp": "s",
        "arias": "m/s",
        "d5_95": "s",
    }
    #: What each measure is, for tables and plots.
    LABELS: ClassVar[dict[str, str]] = {
        "pga_g": "PGA",
        "a_rms_g": "a_rms (5-95 % window)",
        "miv": "MIV",
        "pgv": "PGV",
        "tm": "T_m (Rathje 1998)",
        "tvs": "T_vs (5 % PSV peak)",
        "tp": "T_p (Bray & Rodriguez-Marek 2004)",
        "arias": "Arias intensity",
        "d5_95": "D5-95",
    }

    def __init__(self, values: Mapping[str, float], record: str = "") -> None:
        unknown = sorted(set(values) - set(self.UNITS))
        if unknown:
            raise ValueError(f"IntensityMeasures: unknown measure(s) {unknown}; known: {sorted(self.UNITS)}")
        self._values = {name: float(value) for name, value in values.items()}
        self.record = record

    def __getitem__(self, name: str) -> float:
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __getattr__(self, name: str) -> float:
        values = self.__dict__.get("_values", {})
        if name in values:
            return values[name]
        raise AttributeError(f"IntensityMeasures has no measure or attribute {name!r}; measures: {sorted(values)}")

    @property
    def units(self) -> dict[str, str]:
        """name -> unit of the measures present."""
        return {name: self.UNITS[name] for name in self._values}

    def unit(self, name: str) -> str:
        """The unit of a measure.

        Parameters
        ----------
        name : str
            A measure's name, e.g. "pgv".

        Returns
        -------
        str
            Its unit, e.g. "m/s".
        """
        return self.UNITS[name]

    def label(self, name: str) -> str:
        """What a measure is.

        Parameters
        ----------
        name : str
            A measure's name, e.g. "tp".

        Returns
        -------
        str
            Its label, e.g. "T_p (Bray & Rodriguez-Marek 2004)".
        """
        return self.LABELS[name]

    def as_dict(self) -> dict[str, float]:
        """The values as a plain dict (for JSON)."""
        return dict(self._values)

    def __repr__(self) -> str:
        rows = ", ".join(f"{name}={value:.4g} {self.UNITS[name]}" for name, value in self._values.items())
        return f"IntensityMeasures({self.record!r}: {rows})"

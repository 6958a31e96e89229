"""Rocking spectra and the spectral demand measure (the paper's Sect. 3.1.2, Eq. 2, Fig. 3 and
Table 2), and dimensionless spectra of scaled records against their fitted wavelets
(Sect. 3.3.2, Figs. 7-9).

A rocking spectrum is theta_max/alpha of one structure geometry (p, alpha) and damping zeta
over a range of natural frequencies omega_n. Every spectrum is one sweep of
:mod:`rocking.sweep` (compiled, cached, parallel); nothing here loops over simulations.

Choices where the paper is silent (each a parameter):

- Eq. 2 is integrated by the trapezoidal rule over the computed grid. The capped spectrum
  has kinks (where theta_max reaches alpha) and jumps with omega_n (uplift starts or not),
  so a higher-order rule that assumes smoothness gains nothing; the trapezoidal rule is
  exact for the piecewise-linear interpolant of the computed points, and converges as the
  grid is refined. The default grid, 49 points 1 rad/s apart on [2, 50] rad/s, is the
  paper's range.
- The SDM bounds default to the ends of the computed grid (the paper's 2 and 50 rad/s for
  the default grid).
- The linear oscillator's spectrum (drawn beside the rocking spectrum) is the peak |u| over
  the excitation's samples followed by one period of the slowest oscillator of free
  vibration (its free-vibration peak comes within half a period).
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from . import sweep
from .excitations import Excitation, GroundAcceleration, MPWavelet
from .fitting import fit_wavelet
from .intensity import intensity_measures, response_spectrum
from .records import Record
from .scaling import scale_record
from ._engine.encoder import check_impact_law, excitation_extent, excitation_terms
from .structures import G

__all__ = [
    "RockingSpectrum", "rocking_spectrum", "spectral_demand_measure", "capped_demand", "linear_spectrum",
    "RankCorrelation", "kendall_table", "RecordWaveletSpectra", "record_wavelet_spectra",
    "DEFAULT_OMEGA_N", "DEFAULT_OMEGA_N_OVER_P", "TABLE2_IMS",
]

#: Natural frequencies of the paper's Fig. 3 [rad/s]: 2 to 50, 1 rad/s apart.
DEFAULT_OMEGA_N = np.linspace(2.0, 50.0, 49)
#: omega_n/p of the dimensionless spectra [-]: 2 to 30 (covers the paper's 4, 10 and 24), steps of 0.5.
DEFAULT_OMEGA_N_OVER_P = np.linspace(2.0, 30.0, 57)
#: The intensity measures of Table 2, as named by :func:`rocking.intensity.intensity_measures`.
TABLE2_IMS = ("pga_g", "a_rms_g", "miv", "pgv", "tm", "tvs", "tp")

# Cases per compiled call and cache file: a spectrum has tens of points, so the sweep's default
# (256) would make it one chunk on one worker; 16 lets a few workers share it.
_CHUNK_SIZE = 16

# A bound of Eq. 2 may sit this fraction of the grid's span outside the grid (a grid parsed
# from text, e.g. "2:50:49") and still count as covered.
_BOUND_TOLERANCE = 1e-9


# ---- Eq. 2 --------------------------------------------------------------------------------

def capped_demand(theta_max_over_alpha, overturned=None):
    """The ordinate of Eq. 2 [-]: theta_max/alpha, set to 1 where theta_max >= alpha or the
    structure overturned (a bool array, optional); NaN (a failed case) stays NaN."""
    ratio = np.asarray(theta_max_over_alpha, dtype=float)
    capped = np.where(ratio >= 1.0, 1.0, ratio)
    if overturned is not None:
        capped = np.where(np.asarray(overturned, dtype=bool), 1.0, capped)
    return capped


def _value_at(x, y, x0):
    """y at x0 by linear interpolation between the neighbouring grid points (x increasing)."""
    k = int(np.searchsorted(x, x0))
    if k < len(x) and x[k] == x0:
        return y[k]
    k = min(max(k, 1), len(x) - 1)
    w = (x0 - x[k - 1]) / (x[k] - x[k - 1])
    return (1 - w) * y[k - 1] + w * y[k]


def spectral_demand_measure(omega_n, theta_max_over_alpha, omega_n0=2.0, omega_nf=50.0, *, overturned=None):
    """The spectral demand measure SDM of Eq. 2 [-].

    SDM = 1/(omega_nf - omega_n0) * integral from omega_n0 to omega_nf of theta_max/alpha
    d(omega_n), with the ordinate set to 1 where theta_max >= alpha or the structure
    overturned (:func:`capped_demand`), so that 0 <= SDM <= 1.

    Parameters
    ----------
    omega_n : natural frequencies [rad/s], strictly increasing, covering [omega_n0, omega_nf]
    theta_max_over_alpha : the raw spectrum theta_max/alpha [-] at omega_n
    omega_n0, omega_nf : the bounds of Eq. 2 [rad/s] (the paper's 2 and 50)
    overturned : bool array, the cases that overturned (optional)

    Notes
    -----
    The integral is the trapezoidal rule over the grid points inside the bounds, with the
    ordinate at a bound that falls between grid points linearly interpolated (the same
    piecewise-linear spectrum). A NaN ordinate used by the integral (a failed case) makes
    the SDM NaN.
    """
    w = np.asarray(omega_n, dtype=float)
    capped = capped_demand(theta_max_over_alpha, overturned)
    if w.ndim != 1 or capped.shape != w.shape or w.size < 2:
        raise ValueError(f"spectral_demand_measure: omega_n and theta_max_over_alpha must be 1-D arrays of one "
                         f"length >= 2, got shapes {w.shape} and {capped.shape}")
    if not np.all(np.isfinite(w)) or np.any(np.diff(w) <= 0):
        raise ValueError("spectral_demand_measure: omega_n must be finite and strictly increasing [rad/s]")
    if not (math.isfinite(omega_n0) and math.isfinite(omega_nf) and omega_n0 < omega_nf):
        raise ValueError(f"spectral_demand_measure: need finite bounds omega_n0 < omega_nf [rad/s], "
                         f"got {omega_n0!r}, {omega_nf!r}")
    slack = _BOUND_TOLERANCE * (w[-1] - w[0])
    if w[0] > omega_n0 + slack or w[-1] < omega_nf - slack:
        raise ValueError(f"spectral_demand_measure: the grid [{w[0]:g}, {w[-1]:g}] rad/s does not cover the "
                         f"bounds [{omega_n0:g}, {omega_nf:g}] rad/s of Eq. 2; extend the grid or change "
                         "omega_n0/omega_nf")
    lo, hi = max(omega_n0, w[0]), min(omega_nf, w[-1])     # inside the grid (within the slack)
    inside = (w > lo) & (w < hi)
    x = np.concatenate(([lo], w[inside], [hi]))
    y = np.concatenate(([_value_at(w, capped, lo)], capped[inside], [_value_at(w, capped, hi)]))
    return float(np.trapezoid(y, x) / (hi - lo))


# ---- rocking spectra --------------------------------------------------------------------------

def _label(excitation):
    if isinstance(excitation, MPWavelet):
        return (f"M&P wavelet (A = {excitation.A:g} m/s, omega = {excitation.omega:g} rad/s, "
                f"gamma = {excitation.gamma:g}, phi = {excitation.phi:g} rad)")
    return getattr(excitation, "name", type(excitation).__name__)


def _grid(values, name, unit):
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size < 1 or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} must be a 1-D array of finite numbers > 0 [{unit}]")
    if np.any(np.diff(arr) <= 0):
        raise ValueError(f"{name} must be strictly increasing [{unit}] (the SDM integrates over it)")
    return arr


@dataclass(frozen=True)
class RockingSpectrum:
    """A rocking spectrum: theta_max/alpha of one structure geometry over omega_n.

    omega_n : natural frequencies [rad/s]
    theta_max_over_alpha : the raw maximum rocking angle over slenderness [-] (above 1, up to
        overturn_angle/alpha, where the structure rocked beyond alpha or overturned; NaN where
        a case failed)
    overturned : whether each case overturned [bool]
    failed : whether each case failed to integrate [bool]
    p [rad/s], alpha [rad], zeta [-], impact, restitution [-] or None, g [m/s^2]: the structure
        and the impact law
    excitation : what was applied (an excitation or a Record); label : its name
    sdm_bounds : (omega_n0, omega_nf) [rad/s] of :attr:`sdm`
    result : the underlying rocking.sweep.SweepResult
    """

    omega_n: np.ndarray
    theta_max_over_alpha: np.ndarray
    overturned: np.ndarray
    failed: np.ndarray
    p: float
    alpha: float
    zeta: float
    impact: str
    restitution: float | None
    g: float
    excitation: object
    label: str
    sdm_bounds: tuple
    result: sweep.SweepResult

    @property
    def capped(self):
        """The ordinate of Eq. 2: theta_max/alpha capped at 1, 1 where overturned [-]."""
        return capped_demand(self.theta_max_over_alpha, self.overturned)

    @property
    def sdm(self):
        """The spectral demand measure (Eq. 2) over :attr:`sdm_bounds` [-]."""
        return self.demand(*self.sdm_bounds)

    def demand(self, omega_n0, omega_nf):
        """The spectral demand measure (Eq. 2) [-] between omega_n0 and omega_nf [rad/s]."""
        return spectral_demand_measure(self.omega_n, self.theta_max_over_alpha, omega_n0, omega_nf,
                                       overturned=self.overturned)

    def linear(self):
        """Peak |u| [m] of the linear elastic oscillator (omega_n, zeta) under the same excitation."""
        return linear_spectrum(self.excitation, self.omega_n, self.zeta)

    def to_dataset(self):
        """An xarray Dataset on omega_n [rad/s] (omega_n/p as a second coordinate): the sweep's fields,
        the capped ordinate, and the SDM in the attributes."""
        ds = self.result.to_dataset()
        ds = ds.assign_coords(omega_n=("omega_n_over_p", self.omega_n)).swap_dims(omega_n_over_p="omega_n")
        ds["omega_n"].attrs.update(units="rad/s", long_name="natural frequency in full contact")
        ds["theta_max_over_alpha_capped"] = ("omega_n", self.capped,
                                             {"units": "1", "long_name": "ordinate of Eq. 2 (capped at 1)"})
        ds.attrs.update(sdm=self.sdm, sdm_omega_n0=self.sdm_bounds[0], sdm_omega_nf=self.sdm_bounds[1],
                        excitation=self.label)
        return ds

    def as_dict(self):
        """Plain Python values, as ``rocking spectrum --json`` prints them: NaN (a failed case) as
        None, and theta_max_over_alpha None where the structure overturned (its angle there is the
        overturning angle, not a rocking amplitude; ``overturned`` says so and ``demand``, the
        capped ordinate of Eq. 2, is 1)."""
        def clean(values):
            return [None if not math.isfinite(v) else float(v) for v in np.asarray(values, dtype=float)]

        sdm = self.sdm
        rocking = np.where(self.overturned, np.nan, self.theta_max_over_alpha)
        return {
            "excitation": self.label, "p": self.p, "alpha": self.alpha, "zeta": self.zeta,
            "impact": self.impact, "restitution": self.restitution, "g": self.g,
            "omega_n": clean(self.omega_n), "theta_max_over_alpha": clean(rocking),
            "overturned": [bool(v) for v in self.overturned], "demand": clean(self.capped),
            "sdm": sdm if math.isfinite(sdm) else None, "sdm_bounds": list(self.sdm_bounds),
            "n_failed": int(np.sum(self.failed)),
        }

    def plot(self, path=None, *, linear=True, title=None):
        """Draw this spectrum in the style of Fig. 3 (see :func:`rocking.plot_spectra.plot_rocking_spectra`)."""
        from .plot_spectra import plot_rocking_spectra

        return plot_rocking_spectra([self], path, linear=linear, title=title)


def rocking_spectrum(excitation, *, p, alpha, zeta, omega_n=DEFAULT_OMEGA_N, impact="rigid", restitution=None,
                     workers=None, cache_dir=None, use_cache=True, progress=False, g=G, sdm_bounds=None,
                     **options):
    """The rocking spectrum of `excitation` for structures (p, alpha, zeta) over omega_n.

    Parameters
    ----------
    excitation : a rocking.excitations object or a rocking.records.Record
    p : frequency parameter sqrt(g/R0) [rad/s]
    alpha : slenderness [rad]
    zeta : damping ratio [-]
    omega_n : natural frequencies [rad/s], strictly increasing (default DEFAULT_OMEGA_N, the
        paper's 2-50 rad/s)
    impact, restitution : the impact law and its coefficient [-] (as in :func:`rocking.simulate`)
    workers, cache_dir, use_cache, progress : as in :func:`rocking.sweep.run_sweep`
    g : gravitational acceleration [m/s^2]
    sdm_bounds : (omega_n0, omega_nf) [rad/s] of the SDM; default the ends of omega_n
    options : passed to :func:`rocking.sweep.excitation_cases` (t_end [s], rtol,
        overturn_angle [rad], return_ratio, clearance_ratio)

    Returns
    -------
    RockingSpectrum
    """
    if excitation is None or not (isinstance(excitation, Excitation) or hasattr(excitation, "as_ground_acceleration")):
        raise ValueError(f"rocking_spectrum: excitation must be a rocking.excitations object or a Record, "
                         f"got {type(excitation).__name__}")
    check_impact_law(impact, restitution)
    if not (isinstance(zeta, numbers.Real) and 0 <= zeta < 1):
        raise ValueError(f"rocking_spectrum: zeta must be a damping ratio in [0, 1), got {zeta!r}")
    if not (isinstance(p, numbers.Real) and math.isfinite(p) and p > 0):
        raise ValueError(f"rocking_spectrum: p must be a finite number > 0 [rad/s], got {p!r}")
    omega_n = _grid(omega_n, "omega_n", "rad/s")
    bounds = (float(omega_n[0]), float(omega_n[-1])) if sdm_bounds is None else tuple(map(float, sdm_bounds))
    cases = sweep.excitation_cases(excitation, p=p, alpha=alpha, omega_n_over_p=omega_n / p, zeta=zeta,
                                   impact=impact, restitution=restitution, g=g, **options)
    result = sweep.run_sweep(cases, workers=workers, cache_dir=cache_dir, use_cache=use_cache, progress=progress,
                             chunk_size=_CHUNK_SIZE, description=f"rocking spectrum of {_label(excitation)}")
    spectrum = RockingSpectrum(
        omega_n=omega_n, theta_max_over_alpha=result.field("theta_max") / alpha,
        overturned=result.field("overturned") == 1, failed=result.failed.reshape(omega_n.shape),
        p=float(p), alpha=float(alpha), zeta=float(zeta), impact=impact, restitution=restitution, g=float(g),
        excitation=excitation, label=_label(excitation), sdm_bounds=bounds, result=result)
    spectrum.demand(*bounds)              # bad bounds fail here, not later at .sdm
    return spectrum


# ---- the linear oscillator beside it ------------------------------------------------------------

def _samples(excitation, omega_n):
    """(acceleration [m/s^2], dt [s]) of the excitation from t = 0, followed by zeros for one period
    of the slowest oscillator (its free-vibration peak follows within half a period)."""
    if isinstance(excitation, Record):
        a, dt = excitation.acceleration, excitation.dt
    elif isinstance(excitation, GroundAcceleration):
        a, dt = excitation.a, excitation.dt
    elif isinstance(excitation, Excitation):
        end = excitation.end
        if not end > 0:
            raise ValueError(f"linear_spectrum: {_label(excitation)} ends at t = {end!r} s, before it starts")
        # The excitation's own resolution (its engine step limit for p = 1 rad/s, where tau = t [s])
        # and 40 steps per period of the fastest oscillator, each refined fivefold: the
        # piecewise-linear samples then follow a smooth pulse to about 1e-4 (a jump of a
        # rectangular pulse is smeared over one step, about 1e-3 of its duration).
        dt = min(excitation_extent(excitation_terms(excitation, 1.0, G))[1], 2 * math.pi / omega_n.max() / 40) / 5
        n = int(math.ceil(end / dt))
        dt = end / n
        a = excitation.acceleration(dt * np.arange(n + 1))
    else:
        raise ValueError(f"linear_spectrum: excitation must be a rocking.excitations object or a Record, "
                         f"got {type(excitation).__name__}")
    tail = np.zeros(int(math.ceil(2 * math.pi / omega_n.min() / dt)) + 1)
    return np.concatenate([a, tail]), dt


def linear_spectrum(excitation, omega_n, zeta):
    """Peak |u| [m] of the linear elastic oscillator u'' + 2 zeta omega_n u' + omega_n^2 u = -ug''
    at each natural frequency omega_n [rad/s] (damping ratio zeta [-]), from rest at t = 0.

    Computed with :func:`rocking.intensity.response_spectrum` (the exact recurrence for
    piecewise-linear ground acceleration, in compiled filters): exact at the samples of a
    record; a pulse given by a formula is sampled finely first (see :func:`_samples`).
    """
    omega_n = np.atleast_1d(np.asarray(omega_n, dtype=float))
    if omega_n.ndim != 1 or not np.all(np.isfinite(omega_n)) or np.any(omega_n <= 0):
        raise ValueError("linear_spectrum: omega_n must be finite numbers > 0 [rad/s]")
    a, dt = _samples(excitation, omega_n)
    return response_spectrum(a, dt, periods=2 * np.pi / omega_n, damping=zeta)["sd"]


# ---- Kendall's tau (Table 2) ------------------------------------------------------------------

@dataclass(frozen=True)
class RankCorrelation:
    """Kendall's rank correlation tau (tau-b, which allows ties) [-], its two-sided p-value [-]
    under no association, and the number of records n."""

    tau: float
    p_value: float
    n: int


def kendall_table(records, sdm_values, ims=None, **im_options):
    """Kendall's rank correlation between each intensity measure and the SDM over a set of records
    (the bottom lines of Table 2).

    Parameters
    ----------
    records : a sequence of Records, or of mappings from IM names to values (e.g. the dicts of
        :func:`rocking.intensity.intensity_measures`)
    sdm_values : the SDM of each record [-]
    ims : names of the intensity measures (default TABLE2_IMS: PGA, a_rms, MIV, PGV, T_m, T_vs, T_p)
    im_options : passed to :func:`rocking.intensity.intensity_measures` for Records

    Returns
    -------
    dict from IM name to RankCorrelation. An IM that is the same for every record has no
    ranking: its tau is NaN.
    """
    from scipy.stats import kendalltau

    ims = TABLE2_IMS if ims is None else tuple(ims)
    records = list(records)
    sdm = np.asarray(sdm_values, dtype=float)
    if sdm.shape != (len(records),):
        raise ValueError(f"kendall_table: {len(records)} records but sdm_values of shape {sdm.shape}")
    if len(records) < 2:
        raise ValueError("kendall_table: a rank correlation needs at least two records")
    if not np.all(np.isfinite(sdm)):
        raise ValueError("kendall_table: every SDM must be finite (a failed spectrum has a NaN SDM)")
    table = []
    for k, r in enumerate(records):
        if isinstance(r, Record):
            table.append(intensity_measures(r, **im_options))
        elif isinstance(r, Mapping):
            table.append(r)
        else:
            raise ValueError(f"kendall_table: record {k} is a {type(r).__name__}, not a Record or a mapping of IMs")
    out = {}
    for name in ims:
        missing = [k for k, row in enumerate(table) if name not in row]
        if missing:
            raise ValueError(f"kendall_table: no intensity measure {name!r} for record {missing[0]}; "
                             f"known: {sorted(table[missing[0]])}")
        values = np.array([row[name] for row in table], dtype=float)
        if np.all(values == values[0]):
            out[name] = RankCorrelation(math.nan, math.nan, len(values))
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)   # a constant SDM: scipy warns and gives NaN
            res = kendalltau(values, sdm)
        out[name] = RankCorrelation(float(res.statistic), float(res.pvalue), len(values))
    return out


# ---- scaled record against its wavelet (Figs. 7-9) -------------------------------------------------

@dataclass(frozen=True)
class RecordWaveletSpectra:
    """Dimensionless spectra theta_max/alpha over omega_n/p of a record scaled to target intensities
    and of the M&P wavelet with the same groups.

    omega_n_over_p : the grid [-]
    targets : ((omega/p [-], A p/(g tan alpha) [-]), ...), one row of the arrays each
    record, wavelet : raw theta_max/alpha [-], shape (n_targets, n_points)
    record_overturned, wavelet_overturned : bool arrays of that shape
    scaled : the ScaledRecord of each target (the scaled record, its p [rad/s] and factor [-])
    gamma [-], phi [rad] : the wavelet's shape (the fit's, or a bin's representative)
    alpha [rad], zeta [-], impact : the structure and impact law
    """

    omega_n_over_p: np.ndarray
    targets: tuple
    record: np.ndarray
    wavelet: np.ndarray
    record_overturned: np.ndarray
    wavelet_overturned: np.ndarray
    scaled: tuple
    gamma: float
    phi: float
    alpha: float
    zeta: float
    impact: str

    @property
    def record_capped(self):
        """The record's spectra capped at 1 (1 where overturned) [-]."""
        return capped_demand(self.record, self.record_overturned)

    @property
    def wavelet_capped(self):
        """The wavelet's spectra capped at 1 (1 where overturned) [-]."""
        return capped_demand(self.wavelet, self.wavelet_overturned)

    def to_dataset(self):
        """An xarray Dataset on (target, omega_n_over_p) with the targets, p [rad/s] and factors as coordinates."""
        import xarray as xr

        dims = ("target", "omega_n_over_p")
        w, a = np.array(self.targets, dtype=float).T
        return xr.Dataset(
            {"record_theta_max_over_alpha": (dims, self.record, {"units": "1"}),
             "wavelet_theta_max_over_alpha": (dims, self.wavelet, {"units": "1"}),
             "record_overturned": (dims, self.record_overturned),
             "wavelet_overturned": (dims, self.wavelet_overturned)},
            coords={"omega_n_over_p": ("omega_n_over_p", self.omega_n_over_p, {"units": "1"}),
                    "omega_over_p": ("target", w, {"units": "1"}), "amplitude": ("target", a, {"units": "1"}),
                    "p": ("target", [s.p for s in self.scaled], {"units": "rad/s"}),
                    "factor": ("target", [s.factor for s in self.scaled], {"units": "1"})},
            attrs=dict(gamma=self.gamma, phi=self.phi, alpha=self.alpha, zeta=self.zeta, impact=self.impact,
                       record=self.scaled[0].record.name if self.scaled else ""))

    def plot(self, path=None, *, title=None):
        """Draw the spectra in the style of Figs. 7-9 (see :func:`rocking.plot_spectra.plot_record_wavelet_spectra`)."""
        from .plot_spectra import plot_record_wavelet_spectra

        return plot_record_wavelet_spectra(self, path, title=title)


def record_wavelet_spectra(record, targets, *, alpha=0.15, zeta=0.05, omega_n_over_p=DEFAULT_OMEGA_N_OVER_P,
                           fit=None, shape=None, impact="rigid", restitution=None, g=G, p_max=None,
                           workers=None, cache_dir=None, use_cache=True, progress=False):
    """Dimensionless rocking spectra of `record`, scaled to each target intensity, and of the M&P
    wavelet with the same groups (the paper's Figs. 7-9).

    For each target (omega/p, A p/(g tan alpha)) the record is scaled and the structure
    sized by :func:`rocking.scaling.scale_record` from its fitted wavelet; the record's
    spectrum is a sweep over omega_n/p at that p. The wavelet's spectrum is a sweep of the
    dimensionless wavelet (rocking.sweep.wavelet_cases) with the target groups, the fit's
    sign of A and the given shape.

    Parameters
    ----------
    record : rocking.records.Record
    targets : a sequence of (omega/p [-], A p/(g tan alpha) [-]) pairs
    alpha [rad], zeta [-] : the structure's slenderness and damping (the paper's 0.15 and 0.05)
    omega_n_over_p : the grid [-] (default DEFAULT_OMEGA_N_OVER_P)
    fit : the record's WaveletFit (default: fitted here)
    shape : (gamma [-], phi [rad]) of the wavelet, e.g. a bin's representative (Fig. 8);
        default the fit's
    impact, restitution, g [m/s^2] : as in :func:`rocking_spectrum`
    p_max : largest acceptable p [rad/s] (see :func:`rocking.scaling.scale_record`)
    workers, cache_dir, use_cache, progress : as in :func:`rocking.sweep.run_sweep`

    Returns
    -------
    RecordWaveletSpectra
    """
    if not isinstance(record, Record):
        raise ValueError(f"record_wavelet_spectra needs a Record, got {type(record).__name__}")
    check_impact_law(impact, restitution)
    grid = _grid(omega_n_over_p, "omega_n_over_p", "-")
    try:
        targets = tuple((float(w), float(a)) for w, a in targets)
    except (TypeError, ValueError):
        raise ValueError("record_wavelet_spectra: targets must be (omega/p, A p/(g tan alpha)) pairs") from None
    if not targets:
        raise ValueError("record_wavelet_spectra: give at least one target (omega/p, A p/(g tan alpha))")
    fit = fit_wavelet(record) if fit is None else fit
    gamma, phi = (fit.gamma, fit.phi) if shape is None else (float(shape[0]), float(shape[1]))
    run = dict(workers=workers, cache_dir=cache_dir, use_cache=use_cache, progress=progress,
               chunk_size=_CHUNK_SIZE)
    law = dict(zeta=zeta, impact=impact, restitution=restitution)
    rows = []
    for omega_over_p, amplitude in targets:     # one compiled sweep per target (each its own scaled record)
        scaled = scale_record(record, omega_over_p=omega_over_p, amplitude=amplitude, alpha=alpha, fit=fit,
                              g=g, p_max=p_max)
        rec = sweep.run_sweep(sweep.excitation_cases(scaled.record, p=scaled.p, alpha=alpha, omega_n_over_p=grid,
                                                     g=g, **law),
                              description=f"{record.name} at omega/p = {omega_over_p:g}, "
                                          f"A p/(g tan alpha) = {amplitude:g}", **run)
        coords = dict(omega_n_over_p=grid, omega_over_p=omega_over_p,
                      amplitude=math.copysign(amplitude, fit.A), gamma=gamma, phi=phi)
        wav = sweep.run_sweep(sweep.wavelet_cases(coords, alpha=alpha, **law),
                              description=f"wavelet at omega/p = {omega_over_p:g}", **run)
        rows.append((scaled, rec, wav))
    field = lambda results, name: np.array([r.field(name) for r in results])  # noqa: E731
    recs, wavs = [r[1] for r in rows], [r[2] for r in rows]
    return RecordWaveletSpectra(
        omega_n_over_p=grid, targets=targets,
        record=field(recs, "theta_max") / alpha, wavelet=field(wavs, "theta_max") / alpha,
        record_overturned=field(recs, "overturned") == 1, wavelet_overturned=field(wavs, "overturned") == 1,
        scaled=tuple(r[0] for r in rows), gamma=gamma, phi=phi, alpha=float(alpha), zeta=float(zeta),
        impact=impact)

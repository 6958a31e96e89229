"""Rocking spectra and the spectral demand measure (the paper's Sect. 3.1.2, Eq. 2, Fig. 3), and
the linear oscillator's spectrum beside them. The comparisons built on them (Table 2's rank
correlations, records against their wavelets) are in :mod:`rocking.comparisons`.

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

import dataclasses
import math
import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike

from . import sweep
from ._caller import warn_the_caller
from ._engine.encoder import excitation_extent, excitation_terms
from .constants import DEFAULT_ZETA, SDM_OMEGA_N0, SDM_OMEGA_NF, G
from .excitations import Excitation, GroundAcceleration, MPWavelet
from .impact import ImpactLaw
from .intensity import response_spectrum
from .multimass import MultiMassStructure
from .options import Execution, IntegratorOptions
from .records import Record
from .structures import FlexibleStructure

if TYPE_CHECKING:
    from collections.abc import Sequence

    import xarray as xr
    from matplotlib.figure import Figure

    from .usermodel import UserStructure

__all__ = [
    "RockingSpectrum",
    "rocking_spectrum",
    "structure_spectrum",
    "with_first_frequency",
    "spectral_demand_measure",
    "capped_demand",
    "linear_spectrum",
    "DEFAULT_OMEGA_N",
]

#: Natural frequencies of the paper's Fig. 3 [rad/s]: 2 to 50, 1 rad/s apart.
DEFAULT_OMEGA_N = np.linspace(SDM_OMEGA_N0, SDM_OMEGA_NF, 49)

# Cases per compiled call and cache file: a spectrum has tens of points, so the sweep's default
# (256) would make it one chunk on one worker; 16 lets a few workers share it.
_CHUNK_SIZE = 16


def _small_chunks(execution):
    """``execution`` with _CHUNK_SIZE cases per chunk unless it names its own."""
    execution = Execution.of(execution)
    return execution if execution.chunk_size is not None else dataclasses.replace(execution, chunk_size=_CHUNK_SIZE)


# A bound of Eq. 2 may sit this fraction of the grid's span outside the grid (a grid parsed
# from text, e.g. "2:50:49") and still count as covered.
_BOUND_TOLERANCE = 1e-9


# ---- Eq. 2 --------------------------------------------------------------------------------


def capped_demand(theta_max_over_alpha: ArrayLike, overturned: ArrayLike | None = None) -> np.ndarray:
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


def spectral_demand_measure(
    omega_n: ArrayLike,
    theta_max_over_alpha: ArrayLike,
    omega_n0: float = 2.0,
    omega_nf: float = 50.0,
    *,
    overturned: ArrayLike | None = None,
) -> float:
    """The spectral demand measure SDM of Eq. 2 [-].

    SDM = 1/(omega_nf - omega_n0) * integral from omega_n0 to omega_nf of theta_max/alpha
    d(omega_n), with the ordinate set to 1 where theta_max >= alpha or the structure
    overturned (:func:`capped_demand`), so that 0 <= SDM <= 1.

    Parameters
    ----------
    omega_n : array_like
        Natural frequencies [rad/s], strictly increasing, covering [omega_n0, omega_nf].
    theta_max_over_alpha : array_like
        The raw spectrum theta_max/alpha [-] at omega_n.
    omega_n0, omega_nf : float
        The bounds of Eq. 2 [rad/s] (the paper's 2 and 50).
    overturned : array_like of bool, optional
        The cases that overturned.

    Returns
    -------
    float
        The SDM [-], in [0, 1].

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
        raise ValueError(
            f"spectral_demand_measure: omega_n and theta_max_over_alpha must be 1-D arrays of one "
            f"length >= 2, got shapes {w.shape} and {capped.shape}"
        )
    if not np.all(np.isfinite(w)) or np.any(np.diff(w) <= 0):
        raise ValueError("spectral_demand_measure: omega_n must be finite and strictly increasing [rad/s]")
    if not (math.isfinite(omega_n0) and math.isfinite(omega_nf) and omega_n0 < omega_nf):
        raise ValueError(
            f"spectral_demand_measure: need finite bounds omega_n0 < omega_nf [rad/s], got {omega_n0!r}, {omega_nf!r}"
        )
    slack = _BOUND_TOLERANCE * (w[-1] - w[0])
    if w[0] > omega_n0 + slack or w[-1] < omega_nf - slack:
        raise ValueError(
            f"spectral_demand_measure: the grid [{w[0]:g}, {w[-1]:g}] rad/s does not cover the "
            f"bounds [{omega_n0:g}, {omega_nf:g}] rad/s of Eq. 2; extend the grid or change "
            "omega_n0/omega_nf"
        )
    lo, hi = max(omega_n0, w[0]), min(omega_nf, w[-1])  # inside the grid (within the slack)
    inside = (w > lo) & (w < hi)
    x = np.concatenate(([lo], w[inside], [hi]))
    y = np.concatenate(([_value_at(w, capped, lo)], capped[inside], [_value_at(w, capped, hi)]))
    return float(np.trapezoid(y, x) / (hi - lo))


# ---- rocking spectra --------------------------------------------------------------------------


def _label(excitation):
    if isinstance(excitation, MPWavelet):
        return (
            f"M&P wavelet (A = {excitation.A:g} m/s, omega = {excitation.omega:g} rad/s, "
            f"gamma = {excitation.gamma:g}, phi = {excitation.phi:g} rad)"
        )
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
    p [rad/s], alpha [rad], zeta [-], impact (an ImpactLaw), g [m/s^2]: the structure and the
        impact law
    excitation : what was applied (an excitation or a Record); label : its name
    sdm_bounds : (omega_n0, omega_nf) [rad/s] of :attr:`sdm`
    result : the underlying rocking.sweep.SweepResult
    structure : the structure whose family the spectrum runs over (:func:`structure_spectrum`),
        or None for the paper's single-mass structures of (p, alpha, zeta)
    vertical : the vertical excitation applied with ``excitation`` (upwards), or None
    """

    omega_n: np.ndarray
    theta_max_over_alpha: np.ndarray
    overturned: np.ndarray
    failed: np.ndarray
    p: float
    alpha: float
    zeta: float
    impact: ImpactLaw
    g: float
    excitation: Excitation | Record
    label: str
    sdm_bounds: tuple
    result: sweep.SweepResult
    structure: Any = None
    vertical: Excitation | Record | None = None

    @property
    def free_flight(self) -> np.ndarray:
        """Whether each run ended where the vertical ground motion first fell at g [bool]: its
        theta_max/alpha is the demand up to :attr:`t_free_flight`, a lower bound (all False
        without a vertical motion)."""
        return self.result.field("free_flight").reshape(self.omega_n.shape) == 1

    @property
    def t_free_flight(self) -> float:
        """Where the vertical ground acceleration first reaches -g [s], whether or not a run got
        there (:attr:`free_flight` says which did: a run may overturn first or end before);
        NaN without a vertical motion or where it never does."""
        t = self.result.cases.attrs.get("t_free_flight", math.nan)
        return float(t) if isinstance(t, (int, float)) else math.nan

    @property
    def capped(self) -> np.ndarray:
        """The ordinate of Eq. 2: theta_max/alpha capped at 1, 1 where overturned [-]."""
        return capped_demand(self.theta_max_over_alpha, self.overturned)

    @property
    def sdm(self) -> float:
        """The spectral demand measure (Eq. 2) over :attr:`sdm_bounds` [-]."""
        return self.demand(*self.sdm_bounds)

    def demand(self, omega_n0: float, omega_nf: float) -> float:
        """The spectral demand measure (Eq. 2) [-] between omega_n0 and omega_nf [rad/s]."""
        return spectral_demand_measure(
            self.omega_n, self.theta_max_over_alpha, omega_n0, omega_nf, overturned=self.overturned
        )

    @property
    def sdm_is_lower_bound(self) -> bool:
        """Whether :attr:`sdm` is a lower bound: a run it integrates (over :attr:`sdm_bounds`,
        with the neighbours its ends are interpolated from) ended at free flight."""
        return self.demand_is_lower_bound(*self.sdm_bounds)

    def demand_is_lower_bound(self, omega_n0: float, omega_nf: float) -> bool:
        """Whether :meth:`demand` between omega_n0 and omega_nf [rad/s] is a lower bound (see
        :attr:`sdm_is_lower_bound`); ValueError for bounds :meth:`demand` refuses."""
        self.demand(omega_n0, omega_nf)  # the same bounds, checked alike
        first = max(int(np.searchsorted(self.omega_n, omega_n0, side="right")) - 1, 0)
        last = int(np.searchsorted(self.omega_n, omega_nf, side="left"))
        return bool(np.any(self.free_flight[first : last + 1]))

    def linear(self) -> np.ndarray:
        """Peak |u| [m] of the linear elastic oscillator (omega_n, zeta) under the same excitation."""
        return linear_spectrum(self.excitation, self.omega_n, self.zeta)

    def to_dataset(self) -> xr.Dataset:
        """An xarray Dataset on omega_n [rad/s] (omega_n/p as a second coordinate): the sweep's fields,
        the capped ordinate, and the SDM in the attributes."""
        ds = self.result.to_dataset()
        ds = ds.assign_coords(omega_n=("omega_n_over_p", self.omega_n)).swap_dims(omega_n_over_p="omega_n")
        ds["omega_n"].attrs.update(units="rad/s", long_name="natural frequency in full contact")
        ds["theta_max_over_alpha_capped"] = (
            "omega_n",
            self.capped,
            {"units": "1", "long_name": "ordinate of Eq. 2 (capped at 1)"},
        )
        ds.attrs.update(
            sdm=self.sdm, sdm_omega_n0=self.sdm_bounds[0], sdm_omega_nf=self.sdm_bounds[1], excitation=self.label
        )
        return ds

    def as_dict(self) -> dict[str, Any]:
        """Plain Python values, as ``rocking spectrum --json`` prints them: NaN (a failed case) as
        None, and theta_max_over_alpha None where the structure overturned (its angle there is the
        overturning angle, not a rocking amplitude; ``overturned`` says so and ``demand``, the
        capped ordinate of Eq. 2, is 1)."""

        def clean(values):
            return [None if not math.isfinite(v) else float(v) for v in np.asarray(values, dtype=float)]

        sdm = self.sdm
        rocking = np.where(self.overturned, np.nan, self.theta_max_over_alpha)
        return {
            "excitation": self.label,
            "p": self.p,
            "alpha": self.alpha,
            "zeta": self.zeta,
            "impact": self.impact.name,
            "restitution": self.impact.restitution,
            "g": self.g,
            "omega_n": clean(self.omega_n),
            "theta_max_over_alpha": clean(rocking),
            "overturned": [bool(v) for v in self.overturned],
            "demand": clean(self.capped),
            "sdm": sdm if math.isfinite(sdm) else None,
            "sdm_bounds": list(self.sdm_bounds),
            "n_failed": int(np.sum(self.failed)),
            **(
                {}
                if self.vertical is None
                else {
                    "vertical": _label(self.vertical),
                    "t_free_flight": self.t_free_flight if math.isfinite(self.t_free_flight) else None,
                    "free_flight": [bool(v) for v in self.free_flight],
                    "sdm_lower_bound": self.sdm_is_lower_bound,
                }
            ),
        }

    def plot(self, path: str | Path | None = None, *, linear: bool = True, title: str | None = None) -> Figure:
        """Draw this spectrum in the style of Fig. 3 (see :func:`rocking.plots.spectra.plot_rocking_spectra`)."""
        from .plots.spectra import plot_rocking_spectra

        return plot_rocking_spectra([self], path, linear=linear, title=title)


def rocking_spectrum(
    excitation: Excitation | Record,
    *,
    p: float,
    alpha: float,
    zeta: float = DEFAULT_ZETA,
    omega_n: ArrayLike = DEFAULT_OMEGA_N,
    impact: ImpactLaw | str = "rigid",
    g: float = G,
    sdm_bounds: tuple[float, float] | None = None,
    t_end: float | None = None,
    options: IntegratorOptions | None = None,
    execution: Execution | None = None,
    vertical: Excitation | Record | None = None,
) -> RockingSpectrum:
    """The rocking spectrum of `excitation` for structures (p, alpha, zeta) over omega_n.

    Parameters
    ----------
    excitation : Excitation or Record
        A rocking.excitations object or a rocking.records.Record.
    p : float
        Frequency parameter sqrt(g/R0) [rad/s].
    alpha : float
        Slenderness [rad].
    zeta : float
        Damping ratio [-].
    omega_n : array_like
        Natural frequencies [rad/s], strictly increasing (default DEFAULT_OMEGA_N, the paper's
        2-50 rad/s).
    impact : ImpactLaw or str
        The impact law (as in :func:`rocking.simulate`).
    g : float
        Gravitational acceleration [m/s^2].
    sdm_bounds : tuple of float, optional
        (omega_n0, omega_nf) [rad/s] of the SDM; default the ends of omega_n.
    t_end : float, optional
        End of each run [s]; default the end of the excitation plus 20/p.
    options : IntegratorOptions, optional
        As in :func:`rocking.simulate`.
    execution : Execution, optional
        Workers, cache and progress, as in :func:`rocking.sweep.run_sweep`.
    vertical : Excitation or Record, optional
        The vertical ground acceleration [m/s^2], upwards, applied with ``excitation`` (as in
        :func:`rocking.simulate`); where it first falls at g every run ends, which
        :attr:`RockingSpectrum.free_flight` marks and a warning says.

    Returns
    -------
    RockingSpectrum
    """
    if excitation is None or not (isinstance(excitation, Excitation) or hasattr(excitation, "as_ground_acceleration")):
        raise ValueError(
            f"rocking_spectrum: excitation must be a rocking.excitations object or a Record, "
            f"got {type(excitation).__name__}"
        )
    impact = ImpactLaw.of(impact)
    if not (isinstance(zeta, numbers.Real) and 0 <= zeta < 1):
        raise ValueError(f"rocking_spectrum: zeta must be a damping ratio in [0, 1), got {zeta!r}")
    if not (isinstance(p, numbers.Real) and math.isfinite(p) and p > 0):
        raise ValueError(f"rocking_spectrum: p must be a finite number > 0 [rad/s], got {p!r}")
    omega_n = _grid(omega_n, "omega_n", "rad/s")
    bounds = (float(omega_n[0]), float(omega_n[-1])) if sdm_bounds is None else tuple(map(float, sdm_bounds))
    cases = sweep.excitation_cases(
        excitation,
        p=p,
        alpha=alpha,
        omega_n_over_p=omega_n / p,
        zeta=zeta,
        impact=impact,
        g=g,
        t_end=t_end,
        options=sweep.summary_options(options),
        vertical=vertical,
    )
    result = sweep.run_sweep(cases, _small_chunks(execution), description=f"rocking spectrum of {_label(excitation)}")
    spectrum = RockingSpectrum(
        omega_n=omega_n,
        theta_max_over_alpha=result.field("theta_max") / alpha,
        overturned=result.field("overturned") == 1,
        failed=result.failed.reshape(omega_n.shape),
        p=float(p),
        alpha=float(alpha),
        zeta=float(zeta),
        impact=impact,
        g=float(g),
        excitation=excitation,
        label=_label(excitation),
        sdm_bounds=bounds,
        result=result,
        vertical=vertical,
    )
    spectrum.demand(*bounds)  # bad bounds fail here, not later at .sdm
    _warn_free_flight(spectrum)
    return spectrum


def _warn_free_flight(spectrum):
    """A RuntimeWarning where runs of ``spectrum`` ended at the vertical motion's free flight."""
    ended = int(np.sum(spectrum.free_flight))
    if ended:
        warn_the_caller(
            f"rocking spectrum of {spectrum.label}: {ended} of {spectrum.omega_n.size} runs end at "
            f"t = {spectrum.t_free_flight:.6g} s, where the vertical ground acceleration ({_label(spectrum.vertical)}) "
            f"reaches -{spectrum.g:g} m/s^2 (free flight is not modelled); their theta_max/alpha is the "
            "demand up to then, a lower bound"
        )


def with_first_frequency(
    structure: FlexibleStructure | MultiMassStructure | UserStructure,
    omega_n: float,
    *,
    stiffness: str | Sequence[str] | None = None,
    damping: str | Sequence[str] | None = None,
) -> FlexibleStructure | MultiMassStructure | UserStructure:
    """``structure`` with its stiffnesses scaled by one factor so that its first natural frequency in
    full contact is ``omega_n`` [rad/s]; geometry, masses, the distribution of stiffness and the
    damping ratios are kept (and so p [rad/s] and alpha [rad]).

    A user model's structure (:mod:`rocking.usermodel`) scales the parameters it declares as
    stiffnesses, and its dashpots with the square root of the factor, or those named by
    ``stiffness`` and ``damping`` (:meth:`rocking.usermodel.UserStructure.with_first_frequency`);
    its first frequency comes from the linearisation of its generated full-contact equations.
    """
    scaled = getattr(structure, "with_first_frequency", None)
    if scaled is None:
        raise ValueError(
            "a structure family needs a structure with a natural frequency in full contact (a FlexibleStructure, "
            f"a MultiMassStructure or a user model's structure), got {type(structure).__name__}"
        )
    return scaled(omega_n, stiffness=stiffness, damping=damping)


def structure_spectrum(
    excitation: Excitation | Record,
    structure: FlexibleStructure | MultiMassStructure | UserStructure,
    *,
    omega_n: ArrayLike = DEFAULT_OMEGA_N,
    impact: ImpactLaw | str = "rigid",
    sdm_bounds: tuple[float, float] | None = None,
    t_end: float | None = None,
    options: IntegratorOptions | None = None,
    execution: Execution | None = None,
    stiffness: str | Sequence[str] | None = None,
    damping: str | Sequence[str] | None = None,
    vertical: Excitation | Record | None = None,
) -> RockingSpectrum:
    """The rocking spectrum of a family of structures: ``structure`` with its first natural
    frequency in full contact set to each of ``omega_n`` (:func:`with_first_frequency`).

    For a FlexibleStructure this is :func:`rocking_spectrum` of its p, alpha and zeta; for a
    MultiMassStructure it is the spectrum of its dimensionless groups with the stiffness
    distribution, mass and height ratios and modal damping kept, over its first-mode frequency;
    for a user model's structure, the family scales its stiffness parameters (and its dashpots)
    as :meth:`rocking.usermodel.UserStructure.with_first_frequency` says.

    Parameters
    ----------
    excitation : Excitation or Record
        The ground motion.
    structure : FlexibleStructure, MultiMassStructure or UserStructure
        The family's geometry, masses, stiffness distribution and damping.
    omega_n : array_like
        First natural frequencies [rad/s], strictly increasing (default the paper's 2-50 rad/s).
    impact, sdm_bounds, t_end, options, execution
        As in :func:`rocking_spectrum`.
    stiffness, damping : str or sequence of str, optional
        A user model's parameters to scale (:func:`with_first_frequency`); not for the others.
    vertical : Excitation or Record, optional
        The vertical ground acceleration, as in :func:`rocking_spectrum`.

    Returns
    -------
    RockingSpectrum
        ``zeta`` is the first mode's damping ratio [-]; ``structure`` the family's structure.
    """
    if excitation is None or not (isinstance(excitation, Excitation) or hasattr(excitation, "as_ground_acceleration")):
        raise ValueError(
            f"structure_spectrum: excitation must be a rocking.excitations object or a Record, "
            f"got {type(excitation).__name__}"
        )
    impact = ImpactLaw.of(impact)
    grid = _grid(omega_n, "omega_n", "rad/s")
    family = [with_first_frequency(structure, float(w), stiffness=stiffness, damping=damping) for w in grid]
    bounds = (float(grid[0]), float(grid[-1])) if sdm_bounds is None else (float(sdm_bounds[0]), float(sdm_bounds[1]))
    cases = sweep.structure_cases(
        cast(list, family),
        excitation,
        impact=impact,
        t_end=t_end,
        options=sweep.summary_options(options),
        dim="omega_n",
        coords=grid,
        vertical=vertical,
    )
    # the first mode's damping ratio, as the family keeps it (a user model: of its linearisation)
    zeta = structure.first_mode_damping_ratio()
    what = f"the {structure.model_terms().name} model"
    result = sweep.run_sweep(
        cases, _small_chunks(execution), description=f"rocking spectrum of {_label(excitation)} ({what})"
    )
    spectrum = RockingSpectrum(
        omega_n=grid,
        theta_max_over_alpha=result.field("theta_max") / structure.alpha,
        overturned=result.field("overturned") == 1,
        failed=result.failed.reshape(grid.shape),
        p=float(structure.p),
        alpha=float(structure.alpha),
        zeta=float(zeta),
        impact=impact,
        g=float(structure.g),
        excitation=excitation,
        label=_label(excitation),
        sdm_bounds=bounds,
        result=result,
        structure=structure,
        vertical=vertical,
    )
    spectrum.demand(*bounds)
    _warn_free_flight(spectrum)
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
        n = math.ceil(end / dt)
        dt = end / n
        a = excitation.acceleration(dt * np.arange(n + 1))
    else:
        raise ValueError(
            f"linear_spectrum: excitation must be a rocking.excitations object or a Record, "
            f"got {type(excitation).__name__}"
        )
    tail = np.zeros(math.ceil(2 * math.pi / omega_n.min() / dt) + 1)
    return np.concatenate([a, tail]), dt


def linear_spectrum(excitation: Excitation | Record, omega_n: ArrayLike, zeta: float) -> np.ndarray:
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

"""Scaling a record to target dimensionless pulse intensities (the paper's Sect. 3.3.2).

By Eq. 7 the response to an M&P wavelet depends on the wavelet only through
omega/p, A p/(g tan alpha), gamma and phi. A pulse-type record is treated as if
it were its fitted wavelet (A, omega, gamma, phi): for a target pair
(omega/p, A p/(g tan alpha)) the structure's size follows from the frequency,

    p = omega / (omega/p)_target,

and the record's amplitude scale factor from the amplitude,

    factor = (A p/(g tan alpha))_target * g tan(alpha) / (|A| p).

The factor is positive: the target amplitude is a magnitude and the record keeps
its sign (the structure is symmetric, so the sign of the ground motion does not
change theta_max); the scaled wavelet carries the sign of the fitted A. The
structure is then built from (p, alpha, omega_n/p, zeta) with
:meth:`rocking.FlexibleStructure.from_dimensionless`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from .constants import DEFAULT_ZETA, G
from .excitations import MPWavelet
from .fitting import WaveletFit, fit_wavelet
from .records import Record
from .structures import FlexibleStructure

__all__ = ["ScaledRecord", "scale_record", "pulse_groups"]


def pulse_groups(A: float, omega: float, p: float, alpha: float, g: float = G) -> tuple[float, float]:
    """The intensity groups of a pulse on a structure.

    Parameters
    ----------
    A : float
        Wavelet velocity amplitude, signed (the amplitude group keeps its sign) [m/s].
    omega : float
        Wavelet frequency [rad/s].
    p : float
        Frequency parameter of the structure [rad/s].
    alpha : float
        Slenderness [rad].
    g : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    tuple of float
        (omega/p [-], A p/(g tan alpha) [-]).
    """
    return omega / p, A * p / (g * math.tan(alpha))


@dataclass(frozen=True)
class ScaledRecord:
    """A record scaled, with the structure sized, to reach target pulse intensities.

    Attributes
    ----------
    record : Record
        The scaled record (accelerations [m/s^2] times ``factor``).
    wavelet : MPWavelet
        The fitted wavelet scaled by the same factor, with the fitted t0 [s], so that it
        overlays the scaled record's velocity pulse.
    p : float
        The frequency parameter for which the scaled record's pulse has the target groups [rad/s].
    structure : FlexibleStructure or None
        The structure of that p at the requested omega_n/p (None when no omega_n/p was given,
        e.g. for a spectrum over omega_n/p).
    factor : float
        The amplitude scale factor applied to the record, > 0 [-].
    fit : WaveletFit
        The wavelet fitted to the unscaled record.
    omega_over_p : float
        The target omega/p [-].
    amplitude : float
        The target A p/(g tan alpha), a magnitude (the wavelet's own amplitude group is
        sign(A) * amplitude) [-].
    alpha : float
        Slenderness [rad].
    g : float
        Gravitational acceleration [m/s^2].
    """

    record: Record
    wavelet: MPWavelet
    p: float
    structure: FlexibleStructure | None
    factor: float
    fit: WaveletFit
    omega_over_p: float
    amplitude: float
    alpha: float
    g: float = G

    @property
    def groups(self) -> tuple[float, float]:
        """(omega/p [-], A p/(g tan alpha) [-]) of the scaled wavelet, on the structure as built
        when there is one; equal to the targets to round-off (the amplitude group signed as A)."""
        if self.structure is not None:
            s = self.structure
            return pulse_groups(self.wavelet.A, self.wavelet.omega, s.p, s.alpha, s.g)
        return pulse_groups(self.wavelet.A, self.wavelet.omega, self.p, self.alpha, self.g)


def _positive(name: str, value: object) -> None:
    if not (isinstance(value, numbers.Real) and math.isfinite(value) and float(value) > 0):
        raise ValueError(f"scale_record: {name} must be a finite number > 0, got {value!r}")


def scale_record(
    record: Record,
    *,
    omega_over_p: float,
    amplitude: float,
    alpha: float,
    omega_n_over_p: float | None = None,
    zeta: float = DEFAULT_ZETA,
    fit: WaveletFit | None = None,
    g: float = G,
    p_max: float | None = None,
) -> ScaledRecord:
    """Scale `record` and size the structure so that its fitted pulse has the target groups.

    Parameters
    ----------
    record : rocking.records.Record
        The record to scale.
    omega_over_p : float
        Target omega/p [-].
    amplitude : float
        Target |A| p / (g tan alpha) [-].
    alpha : float
        Slenderness of the structure [rad].
    omega_n_over_p : float, optional
        omega_n/p of the structure [-]; None builds no structure (p and the factor do not
        depend on it).
    zeta : float
        Damping ratio of the structure [-].
    fit : WaveletFit, optional
        The record's fit; by default :func:`rocking.fitting.fit_wavelet` (record).
    g : float
        Gravitational acceleration [m/s^2].
    p_max : float, optional
        Largest acceptable p [rad/s] (the paper keeps to large structures with p <= 1); None
        for no limit.

    Returns
    -------
    ScaledRecord
        The scaled record, its wavelet, p, the structure and the factor.

    Raises
    ------
    ValueError
        For a bad target, a record without a velocity pulse, or a p above ``p_max``.
    """
    if not isinstance(record, Record):
        raise ValueError(f"scale_record needs a Record (see rocking.records.load), got {type(record).__name__}")
    _positive("omega_over_p", omega_over_p)
    _positive("amplitude", amplitude)
    if omega_n_over_p is not None:
        _positive("omega_n_over_p", omega_n_over_p)
    _positive("g", g)
    if not (isinstance(alpha, numbers.Real) and 0 < alpha < math.pi / 2):
        raise ValueError(f"scale_record: alpha must be in (0, pi/2) [rad], got {alpha!r}")
    fit = fit_wavelet(record) if fit is None else fit
    if not isinstance(fit, WaveletFit):
        raise ValueError(f"scale_record: fit must be a WaveletFit, got {type(fit).__name__}")
    if not (math.isfinite(fit.A) and fit.A != 0):
        raise ValueError(
            f"scale_record: the fitted wavelet of {record.name!r} has amplitude A = {fit.A!r}; "
            "a record without a velocity pulse cannot be scaled to pulse intensities"
        )
    p = fit.omega / omega_over_p
    if p_max is not None and p > p_max:
        raise ValueError(
            f"scale_record: omega/p = {omega_over_p:g} needs p = {p:.4g} rad/s for {record.name!r} "
            f"(omega = {fit.omega:.4g} rad/s), above p_max = {p_max:g} rad/s; choose omega/p >= "
            f"{fit.omega / p_max:.4g} or raise p_max"
        )
    factor = amplitude * g * math.tan(alpha) / (abs(fit.A) * p)
    structure = (
        None
        if omega_n_over_p is None
        else FlexibleStructure.from_dimensionless(p, float(alpha), float(omega_n_over_p), zeta, g)
    )
    wavelet = MPWavelet(fit.A * factor, fit.omega, fit.gamma, fit.phi, fit.t0)
    return ScaledRecord(
        record.scaled(factor),
        wavelet,
        p,
        structure,
        factor,
        fit,
        float(omega_over_p),
        float(amplitude),
        float(alpha),
        g,
    )

"""Ground motions as excitations: sampled records and pulses with closed forms.

Each excitation gives its ground acceleration [m/s^2] (positive towards +x) as a
NumPy function of time. The engine never sees these objects: rocking._engine.encoder maps
each to its dimensionless terms, and the engine evaluates pulses with the formulas
derived in derive/excitation.py and stops its steps at every kink or jump of the
excitation (the ends of a pulse, from its generated support, and every sample of a
record).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import wavelet
from ._engine.terms import ExcitationTerms
from .structures import is_real

__all__ = ["GroundAcceleration", "MPWavelet", "SinePulse", "CosinePulse", "RectangularPulse"]


def _finite(name: str, value: Any, what: str) -> float:
    """``value`` as a Python float [same unit], or ValueError unless it is a finite real number."""
    if not (is_real(value) and math.isfinite(value)):
        raise ValueError(f"{what}: {name} must be a finite number, got {value!r}")
    return float(value)


def _set_finite(obj: Any, names: tuple[str, ...]) -> None:
    """Check the fields ``names`` of a frozen dataclass with :func:`_finite` and store them as
    floats (a numpy float32 would otherwise carry its precision into every later product)."""
    for name in names:
        object.__setattr__(obj, name, _finite(name, getattr(obj, name), type(obj).__name__))


class Excitation:
    """Base class: a ground acceleration history."""

    name = "excitation"

    def acceleration(self, t: ArrayLike) -> NDArray[np.float64]:
        """Ground acceleration, positive towards +x.

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        numpy.ndarray
            Ground acceleration at ``t`` [m/s^2].
        """
        raise NotImplementedError

    @property
    def end(self) -> float:
        """Time after which the ground is at rest [s]."""
        raise NotImplementedError

    def engine_terms(self, p: float, g: float) -> ExcitationTerms:
        """The excitation as the engine sees it for a structure of frequency ``p`` [rad/s] under
        gravity ``g`` [m/s^2]: dimensionless, tau = p t, accelerations over g."""
        raise ValueError(f"excitation must be one of rocking.excitations, got {type(self).__name__}")


def as_excitation(excitation: Any) -> Excitation:
    """An excitation for the engine, from an Excitation or a Record.

    Parameters
    ----------
    excitation : Excitation or Record
        An Excitation (returned as it is) or an object with an ``as_ground_acceleration()``
        method (a :class:`rocking.records.Record`: its ground acceleration [m/s^2]).

    Returns
    -------
    Excitation
        The excitation.

    Raises
    ------
    ValueError
        For anything else, saying what is accepted.
    """
    if isinstance(excitation, Excitation):
        return excitation
    if hasattr(excitation, "as_ground_acceleration"):
        return excitation.as_ground_acceleration()
    raise ValueError(
        f"excitation must be an Excitation (rocking.excitations) or a Record, got {type(excitation).__name__}"
    )


class GroundAcceleration(Excitation):
    """A sampled ground acceleration, linearly interpolated, zero outside the samples.

    Parameters
    ----------
    t : array_like
        Sample times, uniformly spaced and increasing [s].
    a : array_like
        Ground acceleration at those times [m/s^2].
    name : str
        A label for plots and reports.
    metadata : dict, optional
        What is known of the record it came from (address, file, scale, units, station, ...:
        rocking.records.Record.metadata), carried into the exports.
    """

    def __init__(
        self, t: ArrayLike, a: ArrayLike, name: str = "record", metadata: dict[str, Any] | None = None
    ) -> None:
        t = np.asarray(t, dtype=float)
        a = np.asarray(a, dtype=float)
        if t.ndim != 1 or a.ndim != 1 or len(t) != len(a):
            raise ValueError(
                f"GroundAcceleration: t and a must be 1-D arrays of one length, got shapes {t.shape} and {a.shape}"
            )
        if len(t) < 2:
            raise ValueError("GroundAcceleration: needs at least two samples")
        bad = np.flatnonzero(~np.isfinite(t) | ~np.isfinite(a))
        if bad.size:
            raise ValueError(
                f"GroundAcceleration: non-finite value at sample {bad[0]} (t = {t[bad[0]]!r}, a = {a[bad[0]]!r})"
            )
        dt = np.diff(t)
        if np.any(dt <= 0):
            k = int(np.flatnonzero(dt <= 0)[0])
            raise ValueError(f"GroundAcceleration: t must increase, but t[{k + 1}] = {t[k + 1]!r} <= t[{k}] = {t[k]!r}")
        step = (t[-1] - t[0]) / (len(t) - 1)
        if np.max(np.abs(dt - step)) > 1e-6 * step:
            raise ValueError(
                "GroundAcceleration: t must be uniformly spaced (the engine steps from "
                "sample to sample); resample the record, e.g. with numpy.interp"
            )
        self.t, self.a, self.name, self.dt = t, a, name, step
        self.metadata = dict(metadata or {})

    def acceleration(self, t: ArrayLike) -> NDArray[np.float64]:
        return np.interp(np.asarray(t, dtype=float), self.t, self.a, left=0.0, right=0.0)

    @property
    def end(self) -> float:
        return float(self.t[-1])

    def engine_terms(self, p: float, g: float) -> ExcitationTerms:
        return ExcitationTerms("table", table=self.a / g, table_tau0=p * self.t[0], table_dtau=p * self.dt)

    def __repr__(self) -> str:
        start = f", from t = {self.t[0]:g} s" if self.t[0] else ""  # so that shifted copies print apart
        return f"GroundAcceleration({self.name!r}, {len(self.t)} samples, dt = {self.dt:g} s{start})"


@dataclass(frozen=True)
class MPWavelet(Excitation):
    """The M&P wavelet (the paper's Eq. 3) as a ground velocity pulse.

    Parameters
    ----------
    A : float
        Velocity amplitude; its sign is the sign of the pulse [m/s].
    omega : float
        Frequency of the harmonic [rad/s].
    gamma : float
        Number of half cycles, > 0 [-].
    phi : float
        Phase [rad].
    t0 : float, optional
        Centre of the envelope [s]; by default pi gamma / omega, so that the pulse starts at t = 0.
    """

    A: float
    omega: float
    gamma: float
    phi: float
    t0: float = None  # type: ignore[assignment]  # None: filled in by __post_init__

    def __post_init__(self) -> None:
        _set_finite(self, ("A", "omega", "gamma", "phi") + (("t0",) if self.t0 is not None else ()))
        if self.t0 is None:
            object.__setattr__(self, "t0", math.pi * self.gamma / self.omega if self.omega > 0 else 0.0)
        wavelet.validate_mp(self.A, self.omega, self.gamma, self.phi, self.t0)

    @classmethod
    def from_groups(
        cls,
        structure: Any,
        omega_over_p: float,
        strength: float,
        gamma: float = 1.0,
        phi: float = 0.0,
        t0: float | None = None,
    ) -> MPWavelet:
        """The wavelet of the dimensionless groups of the paper's maps for ``structure``.

        Parameters
        ----------
        structure : FlexibleStructure, RigidBlock or MultiMassStructure
            Gives p [rad/s], alpha [rad] and g [m/s^2].
        omega_over_p : float
            The pulse's frequency over the structure's frequency parameter, omega/p [-].
        strength : float
            The amplitude group A p/(g tan alpha) [-]; its sign is the pulse's.
        gamma : float
            Number of half cycles [-].
        phi : float
            Phase [rad].
        t0 : float, optional
            Centre of the envelope [s]; default: the pulse starts at t = 0.
        """
        p, alpha, g = (getattr(structure, name, None) for name in ("p", "alpha", "g"))
        if p is None or alpha is None or g is None:
            raise ValueError(
                f"MPWavelet.from_groups needs a rocking structure (with p, alpha and g), got {type(structure).__name__}"
            )
        A, omega = strength * g * math.tan(alpha) / p, omega_over_p * p
        return cls(A, omega, gamma, phi) if t0 is None else cls(A, omega, gamma, phi, t0)

    name = "M&P wavelet"

    def velocity(self, t: ArrayLike) -> NDArray[np.float64]:
        """Ground velocity.

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        numpy.ndarray
            Ground velocity at ``t`` [m/s].
        """
        return wavelet.mp_velocity(t, self.A, self.omega, self.gamma, self.phi, self.t0)

    def acceleration(self, t: ArrayLike) -> NDArray[np.float64]:
        return wavelet.mp_acceleration(t, self.A, self.omega, self.gamma, self.phi, self.t0)

    def displacement(self, t: ArrayLike) -> NDArray[np.float64]:
        """Ground displacement, zero before the pulse.

        Parameters
        ----------
        t : array_like
            Times [s].

        Returns
        -------
        numpy.ndarray
            Ground displacement at ``t`` [m].
        """
        return wavelet.mp_displacement(t, self.A, self.omega, self.gamma, self.phi, self.t0)

    @property
    def support(self) -> tuple[float, float]:
        """(start, end) of the pulse [s]."""
        return wavelet.mp_support(self.omega, self.gamma, self.t0)

    @property
    def end(self) -> float:
        return self.support[1]

    def engine_terms(self, p: float, g: float) -> ExcitationTerms:
        return ExcitationTerms("mp_wavelet", (self.A * p / g, self.omega / p, self.gamma, self.phi, p * self.t0))


@dataclass(frozen=True)
class _OnePeriodPulse(Excitation):
    amplitude: float
    omega: float

    def __post_init__(self) -> None:
        _set_finite(self, ("amplitude", "omega"))
        if self.omega <= 0:
            raise ValueError(f"{type(self).__name__}: omega must be > 0 [rad/s], got {self.omega!r}")

    @property
    def end(self) -> float:
        return 2 * math.pi / self.omega

    _kind = ""  # the engine's table of the pulse

    def _shape(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        raise NotImplementedError

    def engine_terms(self, p: float, g: float) -> ExcitationTerms:
        return ExcitationTerms(self._kind, (self.amplitude / g, self.omega / p))

    def acceleration(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        inside = (t >= 0) & (t <= self.end)
        return np.where(inside, self.amplitude * self._shape(self.omega * t), 0.0)


class SinePulse(_OnePeriodPulse):
    """One period of a sine, a_p sin(omega t) for 0 <= t <= 2 pi / omega.

    Parameters
    ----------
    amplitude : float
        a_p [m/s^2].
    omega : float
        Circular frequency, > 0 [rad/s].
    """

    _kind = "sine_pulse"
    name = "sine pulse"

    def _shape(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.sin(x)


class CosinePulse(_OnePeriodPulse):
    """One period of a cosine, a_p cos(omega t) for 0 <= t <= 2 pi / omega.

    Parameters
    ----------
    amplitude : float
        a_p [m/s^2].
    omega : float
        Circular frequency, > 0 [rad/s].
    """

    _kind = "cosine_pulse"
    name = "cosine pulse"

    def _shape(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.cos(x)


@dataclass(frozen=True)
class RectangularPulse(Excitation):
    """A constant ground acceleration for 0 <= t < ``duration``.

    Parameters
    ----------
    amplitude : float
        Ground acceleration [m/s^2].
    duration : float
        Duration, > 0 [s].
    """

    amplitude: float
    duration: float

    def __post_init__(self) -> None:
        _set_finite(self, ("amplitude", "duration"))
        if self.duration <= 0:
            raise ValueError(f"RectangularPulse: duration must be > 0 [s], got {self.duration!r}")

    name = "rectangular pulse"

    @property
    def end(self) -> float:
        return self.duration

    def engine_terms(self, p: float, g: float) -> ExcitationTerms:
        return ExcitationTerms("rectangular_pulse", (self.amplitude / g, p * self.duration))

    def acceleration(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        return np.where((t >= 0) & (t < self.duration), self.amplitude, 0.0)

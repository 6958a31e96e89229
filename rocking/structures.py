"""The structures: the flexible rocking structure, Housner's rigid blocks, the linear oscillator.

Each holds its dimensional parameters and knows the scales of the dimensionless
form the engine integrates: the frequency parameter p [rad/s] (tau = p t) and the
length scale [m] (R0, or R for a block).
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import sys
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

import numpy as np

from ._engine.terms import ModelTerms
from .constants import G

__all__ = ["FlexibleStructure", "RigidBlock", "LinearOscillator"]


def is_real(value: object) -> bool:
    """Whether ``value`` is a real number.

    Parameters
    ----------
    value : object
        Anything.

    Returns
    -------
    bool
        True for Python's int and float and numpy's real scalars; False for a bool (True is no
        height), a complex number, an array, or an integer beyond the float range.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    # an integer beyond the float range is no number the toolkit can compute with
    return not isinstance(value, numbers.Integral) or abs(int(value)) <= sys.float_info.max


def _positive(name: str, value: Any, what: str) -> float:
    """``value`` as a float, or ValueError unless it is a finite real number > 0."""
    if not (is_real(value) and math.isfinite(value) and value > 0):
        raise ValueError(f"{what}: {name} must be a finite number > 0, got {value!r}")
    return float(value)


def _slenderness(alpha: Any, what: str) -> float:
    """``alpha`` [rad] as a float, or ValueError unless it is in (0, pi/2)."""
    if not (is_real(alpha) and 0 < alpha < math.pi / 2):
        raise ValueError(f"{what}: alpha must be in (0, pi/2) [rad], got {alpha!r}")
    return float(alpha)


def _damping(value: Any, what: str) -> float:
    """``value`` [-] as a float, or ValueError unless it is a damping ratio in [0, 1)."""
    if not (is_real(value) and math.isfinite(value) and 0 <= value < 1):
        raise ValueError(f"{what}: zeta must be a damping ratio in [0, 1), got {value!r}")
    return float(value)


def _representable(length: float, p: float, what: str) -> None:
    """ValueError unless a structure of size ``length`` [m] and frequency parameter p [rad/s]
    has representable scales: its squared length times p (the scale of angular momenta,
    [m^2/s]) must be a finite number > 0 (H = 1e300 m overflows it, 1e-170 m underflows it)."""
    scale = length * length * p
    if not (math.isfinite(scale) and scale > 0):
        raise ValueError(
            f"{what}: a size of {length!r} m with p = {p!r} rad/s is out of the range of floating "
            "point numbers (its angular momentum scale R^2 p is not a finite number > 0); use "
            "physical sizes"
        )


class PointMasses(NamedTuple):
    """The point masses of a structure, for its force resultants (rocking.resultants): the
    masses [kg, or 1 per unit mass], their heights above the base [m] (None: no overturning
    moment, as for the linear oscillator), the base's half width B [m], and whether the
    resultants are per unit of the total mass (a structure that gives no mass)."""

    masses: np.ndarray
    heights: np.ndarray | None
    B: float
    per_unit_mass: bool


def _no_parameters_to_name(stiffness: object, damping: object) -> None:
    """ValueError where a family scaling of a shipped structure is given parameters to scale."""
    if stiffness is not None or damping is not None:
        raise ValueError("stiffness= and damping= name the parameters of a user model's structure to scale")


def _store(obj: object, name: str, value: float) -> None:
    object.__setattr__(obj, name, value)  # frozen dataclasses: store the checked float


def _length_scale(p: float, g: float, factor: float, what: str) -> float:
    """factor g / p^2 [m], the length of a structure of frequency parameter p [rad/s], or a
    ValueError when p and g give no representable length (p = 1e200 underflows it to 0)."""
    g = _positive("g", g, what)
    length = factor * g / p / p  # not p**2, which overflows
    # its square (in R0 = hypot(H, B) and the energies) must be a finite number > 0 too
    if not (math.isfinite(length * length) and length * length > 0):
        raise ValueError(
            f"{what}: p = {p!r} rad/s with g = {g!r} m/s^2 gives a length {factor:g} g/p^2 = "
            f"{length!r} m that cannot be represented; use p and g in physical ranges"
        )
    return length


@dataclass(frozen=True)
class FlexibleStructure:
    """The flexible rocking structure of the paper (docs: *Model and derivation*).

    Parameters
    ----------
    H : float
        Height of the lumped mass above the base [m].
    B : float
        Half width of the rigid base [m].
    omega_n : float
        Natural frequency of the elastic translation in full contact [rad/s].
    zeta : float
        Damping ratio of the elastic translation, in [0, 1) [-].
    g : float
        Gravitational acceleration [m/s^2].
    """

    H: float
    B: float
    omega_n: float
    zeta: float
    g: float = G

    def __post_init__(self) -> None:
        for name in ("H", "B", "omega_n", "g"):
            _store(self, name, _positive(name, getattr(self, name), "FlexibleStructure"))
        _store(self, "zeta", _damping(self.zeta, "FlexibleStructure"))
        _representable(self.R0, self.p, "FlexibleStructure")

    @classmethod
    def from_dimensionless(
        cls, p: float, alpha: float, omega_n_over_p: float, zeta: float, g: float = G
    ) -> FlexibleStructure:
        """The structure of the given dimensionless groups.

        Parameters
        ----------
        p : float
            Frequency parameter sqrt(g/R0) [rad/s].
        alpha : float
            Slenderness atan(B/H), in (0, pi/2) [rad].
        omega_n_over_p : float
            omega_n / p [-].
        zeta : float
            Damping ratio [-].
        g : float
            Gravitational acceleration [m/s^2].

        Returns
        -------
        FlexibleStructure
            The structure, H = R0 cos(alpha), B = R0 sin(alpha) with R0 = g/p^2.
        """
        p = _positive("p", p, "FlexibleStructure.from_dimensionless")
        omega_n_over_p = _positive("omega_n_over_p", omega_n_over_p, "FlexibleStructure.from_dimensionless")
        alpha = _slenderness(alpha, "FlexibleStructure.from_dimensionless")
        R0 = _length_scale(p, g, 1.0, "FlexibleStructure.from_dimensionless")
        return cls(R0 * math.cos(alpha), R0 * math.sin(alpha), omega_n_over_p * p, zeta, g)

    @property
    def alpha(self) -> float:
        """Slenderness atan(B/H) [rad]."""
        return math.atan2(self.B, self.H)

    @property
    def R0(self) -> float:
        """Distance from a base corner to the mass at u = 0, sqrt(H^2 + B^2) [m]."""
        return math.hypot(self.H, self.B)

    @property
    def p(self) -> float:
        """Frequency parameter sqrt(g/R0) [rad/s]."""
        return math.sqrt(self.g / self.R0)

    @property
    def omega_n_over_p(self) -> float:
        """omega_n / p [-]."""
        return self.omega_n / self.p

    def model_terms(self) -> ModelTerms:
        """The structure as the engine sees it: the ``flexible`` table of (alpha [rad],
        omega_n/p [-], zeta [-]), tau = p t, lengths over R0 [m]."""
        return ModelTerms("flexible", (self.alpha, self.omega_n_over_p, self.zeta), self.p, self.R0)

    def with_first_frequency(
        self, omega_n: float, *, stiffness: object = None, damping: object = None
    ) -> FlexibleStructure:
        """This structure with the natural frequency ``omega_n`` [rad/s] (the family of a rocking
        spectrum: rocking.spectra.structure_spectrum); H, B and zeta are kept. ``stiffness`` and
        ``damping`` name a user model's parameters to scale: not for this structure."""
        _no_parameters_to_name(stiffness, damping)
        return dataclasses.replace(self, omega_n=float(omega_n))

    def first_mode_damping_ratio(self) -> float:
        """The damping ratio of its mode in full contact, zeta [-]."""
        return self.zeta

    def point_masses(self) -> PointMasses:
        """Its one mass, at height H [m], per unit mass."""
        return PointMasses(np.ones(1), np.array([self.H]), self.B, True)


_KINDS = {"point-mass": "point_mass", "rectangular": "rectangular_block"}
#: p^2 R / g of each kind, as derive/rigid.py derives it: g R / (R^2 + I_c) with I_c = 0 or R^2/3.
_P_SQUARED_R_OVER_G = {"point-mass": 1.0, "rectangular": 0.75}


@dataclass(frozen=True)
class RigidBlock:
    """Housner's rigid rocking block (Housner 1963; docs: *Model and derivation*).

    Parameters
    ----------
    H : float
        Height of the centre of mass above the base (half the height of a rectangular block) [m].
    B : float
        Half width of the base [m].
    kind : str
        "point-mass" (the inverted pendulum, the rigid limit of the flexible model: p^2 = g/R,
        restitution cos(2 alpha)) or "rectangular" (a uniform block 2H x 2B: p^2 = 3g/(4R),
        restitution 1 - 1.5 sin^2(alpha)).
    g : float
        Gravitational acceleration [m/s^2].
    """

    H: float
    B: float
    kind: str = "point-mass"
    g: float = G

    def __post_init__(self) -> None:
        for name in ("H", "B", "g"):
            _store(self, name, _positive(name, getattr(self, name), "RigidBlock"))
        if self.kind not in _KINDS:
            raise ValueError(f"RigidBlock: kind must be one of {sorted(_KINDS)}, got {self.kind!r}")
        _representable(self.R, self.p, "RigidBlock")

    @classmethod
    def from_dimensionless(cls, p: float, alpha: float, kind: str = "point-mass", g: float = G) -> RigidBlock:
        """The block of the given frequency parameter and slenderness.

        Parameters
        ----------
        p : float
            Frequency parameter [rad/s].
        alpha : float
            Slenderness atan(B/H), in (0, pi/2) [rad].
        kind : str
            "point-mass" or "rectangular" (see the class).
        g : float
            Gravitational acceleration [m/s^2].

        Returns
        -------
        RigidBlock
            The block.
        """
        p = _positive("p", p, "RigidBlock.from_dimensionless")
        alpha = _slenderness(alpha, "RigidBlock.from_dimensionless")
        if kind not in _KINDS:
            raise ValueError(f"RigidBlock: kind must be one of {sorted(_KINDS)}, got {kind!r}")
        R = _length_scale(p, g, _P_SQUARED_R_OVER_G[kind], "RigidBlock.from_dimensionless")
        return cls(R * math.cos(alpha), R * math.sin(alpha), kind, g)

    @property
    def alpha(self) -> float:
        """Slenderness atan(B/H) [rad]."""
        return math.atan2(self.B, self.H)

    @property
    def R(self) -> float:
        """Distance from a base corner to the centre of mass [m]."""
        return math.hypot(self.H, self.B)

    @property
    def p(self) -> float:
        """Frequency parameter [rad/s]: sqrt(g/R) (point mass) or sqrt(3g/(4R)) (rectangular)."""
        return math.sqrt(_P_SQUARED_R_OVER_G[self.kind] * self.g / self.R)

    def model_terms(self) -> ModelTerms:
        """The block as the engine sees it: Housner's table of its kind with (alpha [rad],),
        tau = p t, lengths over R [m]."""
        return ModelTerms(_KINDS[self.kind], (self.alpha,), self.p, self.R)

    def point_masses(self) -> PointMasses:
        """Housner's point mass at height H [m], per unit mass; ValueError for the rectangular
        block, whose mass is distributed."""
        if self.kind != "point-mass":
            raise ValueError(
                "base shear, overturning moment and absolute accelerations are defined for point masses "
                "(MultiMassStructure, FlexibleStructure, a point-mass RigidBlock, LinearOscillator), not for "
                "the rectangular block (a distributed mass)"
            )
        return PointMasses(np.ones(1), np.array([self.H]), self.B, True)


@dataclass(frozen=True)
class LinearOscillator:
    """The linear elastic oscillator u'' + 2 zeta omega_n u' + omega_n^2 u = -ug''.

    Parameters
    ----------
    omega_n : float
        Natural frequency [rad/s].
    zeta : float
        Damping ratio, in [0, 1) [-].
    g : float
        Gravitational acceleration, used only to scale the engine's variables [m/s^2].
    """

    omega_n: float
    zeta: float
    g: float = G

    def __post_init__(self) -> None:
        _store(self, "omega_n", _positive("omega_n", self.omega_n, "LinearOscillator"))
        _store(self, "g", _positive("g", self.g, "LinearOscillator"))
        _store(self, "zeta", _damping(self.zeta, "LinearOscillator"))

    #: The reference frequency of its dimensionless form [rad/s]: tau = p t, lengths over g/p^2.
    p: ClassVar[float] = 1.0

    def model_terms(self) -> ModelTerms:
        """The oscillator as the engine sees it: the ``linear`` table of (omega_n/p [-], zeta [-]),
        tau = p t, lengths over g/p^2 [m]."""
        return ModelTerms("linear", (self.omega_n / self.p, self.zeta), self.p, self.g / self.p**2)

    def point_masses(self) -> PointMasses:
        """Its one mass, per unit mass, with no height (no overturning moment) and no base."""
        return PointMasses(np.ones(1), None, 0.0, True)

"""The ground-motion bins of Table 3: 20 bins of the M&P wavelet's shape (gamma, phi).

Five ranges of the number of half cycles gamma [-] (1..5) times four of the phase phi [rad]
(A..D) make the bins 1A ... 5D; each bin's representative wavelet (Sect. 3.2.3) has the middle
gamma and phi of its ranges. The fits of :mod:`rocking.fitting` are binned here, and the demand
maps of :mod:`rocking.maps` are computed per bin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "GAMMA_BINS",
    "PHI_BINS",
    "PHI_RANGE",
    "PulseBin",
    "BINS",
    "BIN_NAMES",
    "get_bin",
    "wavelet_shape",
    "pulse_bin",
    "reduce_phase",
]

#: gamma ranges of bins 1..5 (Table 3, footnote a): [lo, hi), the last one closed.
GAMMA_BINS = ((0.75, 1.25), (1.25, 1.75), (1.75, 2.25), (2.25, 2.75), (2.75, 4.0))
#: phi ranges [rad] of bins A..D: [lo, hi).
PHI_BINS = tuple((math.pi * (2 * k - 1) / 8, math.pi * (2 * k + 1) / 8) for k in range(4))
#: The interval [rad] fitted phases are reported in, [-pi/8, 7 pi/8).
PHI_RANGE = (-math.pi / 8, 7 * math.pi / 8)


@dataclass(frozen=True)
class PulseBin:
    """A ground-motion bin of Table 3: a range of gamma [-] and of phi [rad].

    Its representative wavelet (Sect. 3.2.3) has the mean gamma and phi of the ranges.
    """

    name: str
    gamma_range: tuple[float, float]
    phi_range: tuple[float, float]

    @property
    def gamma(self) -> float:
        """Representative number of half cycles: the middle of the gamma range [-]."""
        return 0.5 * (self.gamma_range[0] + self.gamma_range[1])

    @property
    def phi(self) -> float:
        """Representative phase: the middle of the phi range [rad]."""
        return 0.5 * (self.phi_range[0] + self.phi_range[1])


#: The 20 bins 1A ... 5D, gamma (number) major.
BINS = tuple(
    PulseBin(f"{i + 1}{letter}", g, f) for i, g in enumerate(GAMMA_BINS) for letter, f in zip("ABCD", PHI_BINS)
)
BIN_NAMES = tuple(b.name for b in BINS)
_BY_NAME = {b.name: b for b in BINS}


def get_bin(name: str) -> PulseBin:
    """The :class:`PulseBin` called ``name`` ("1A" ... "5D", case-insensitive)."""
    try:
        return _BY_NAME[str(name).upper()]
    except KeyError:
        raise ValueError(f"unknown bin {name!r}; the bins are {', '.join(BIN_NAMES)}") from None


def wavelet_shape(shape: str | tuple[float, float]) -> tuple[float, float]:
    """(gamma [-], phi [rad]) of a bin name or of a (gamma, phi) pair."""
    if isinstance(shape, str):
        b = get_bin(shape)
        return b.gamma, b.phi
    try:
        gamma, phi = (float(v) for v in shape)
    except (TypeError, ValueError):
        raise ValueError(f"a wavelet shape is a bin name ('1B') or a (gamma, phi) pair, got {shape!r}") from None
    if not (math.isfinite(gamma) and math.isfinite(phi) and gamma > 0):
        raise ValueError(f"a wavelet shape needs finite gamma > 0 and phi [rad], got {shape!r}")
    return gamma, phi


def reduce_phase(A: float, phi: float) -> tuple[float, float]:
    """(A [m/s], phi [rad]) with phi in [-pi/8, 7 pi/8): phi + pi with -A is the same pulse."""
    lo = PHI_RANGE[0]
    phi = (phi - lo) % (2 * math.pi) + lo  # [-pi/8, 15 pi/8)
    if phi >= PHI_RANGE[1]:
        A, phi = -A, phi - math.pi
    return A, phi


def pulse_bin(gamma: float, phi: float) -> str | None:
    """The bin label ("1A" ... "5D", Table 3 footnote a) of (gamma [-], phi [rad]), or None outside the bins.

    phi is first brought into [-pi/8, 7 pi/8) modulo pi (a sign change of A).
    """
    phi = reduce_phase(1.0, phi)[1]
    number = next(
        (
            k + 1
            for k, (lo, hi) in enumerate(GAMMA_BINS)
            if lo <= gamma < hi or (k == len(GAMMA_BINS) - 1 and gamma == hi)
        ),
        None,
    )
    letter = next(("ABCD"[k] for k, (lo, hi) in enumerate(PHI_BINS) if lo <= phi < hi), None)
    return None if number is None or letter is None else f"{number}{letter}"

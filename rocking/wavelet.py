"""The Mavroeidis & Papageorgiou (2003) wavelet, the paper's Eq. 3, as vectorised NumPy functions.

v(t) = (A/2) [1 + cos(omega (t - t0) / gamma)] cos(omega (t - t0) + phi)  for |t - t0| < pi gamma / omega,
0 elsewhere. The acceleration is its exact derivative; the displacement its exact
integral from the start of the pulse (gamma = 1 is a removable singularity,
handled by a sinc form that is exact and stable for every gamma). The same
formulas are derived symbolically in derive/excitation.py and generated for the
engine; the tests check that the two agree.
"""

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["mp_velocity", "mp_acceleration", "mp_displacement", "mp_support", "validate_mp"]


def validate_mp(A: float, omega: float, gamma: float, phi: float, t0: float = 0.0) -> None:
    """Raise ValueError naming the first bad M&P parameter.

    Parameters
    ----------
    A : float
        Velocity amplitude [m/s].
    omega : float
        Circular frequency, > 0 [rad/s].
    gamma : float
        Oscillatory character (number of half cycles), > 0 [-].
    phi : float
        Phase [rad].
    t0 : float
        Time of the envelope's peak [s].

    Raises
    ------
    ValueError
        When a parameter is not finite, or omega or gamma is not > 0.
    """
    for name, value in (("A", A), ("omega", omega), ("gamma", gamma), ("phi", phi), ("t0", t0)):
        if not np.isfinite(value):
            raise ValueError(f"M&P wavelet: {name} must be a finite number, got {value!r}")
    if omega <= 0:
        raise ValueError(f"M&P wavelet: omega must be > 0 [rad/s], got {omega!r}")
    if gamma <= 0:
        raise ValueError(f"M&P wavelet: gamma must be > 0 (number of half cycles), got {gamma!r}")


def mp_support(omega: float, gamma: float, t0: float = 0.0) -> tuple[float, float]:
    """The support of the pulse, t0 -/+ pi gamma / omega.

    Taken from the generated support of the wavelet (derive/excitation.py's Piecewise), with
    p = 1 rad/s so that tau = t.

    Parameters
    ----------
    omega : float
        Circular frequency [rad/s].
    gamma : float
        Oscillatory character [-].
    t0 : float
        Time of the envelope's peak [s].

    Returns
    -------
    tuple of float
        (start, end) of the pulse [s].
    """
    from ._engine.encoder import pulse_support

    start, end = pulse_support("mp_wavelet", [[1.0, omega, gamma, 0.0, t0]])[0]
    return float(start), float(end)


def mp_velocity(t: ArrayLike, A: float, omega: float, gamma: float, phi: float, t0: float = 0.0) -> NDArray[np.float64]:
    """Ground velocity of the M&P wavelet (Eq. 3).

    Parameters
    ----------
    t : array_like
        Times [s].
    A : float
        Velocity amplitude [m/s].
    omega : float
        Circular frequency [rad/s].
    gamma : float
        Oscillatory character [-].
    phi : float
        Phase [rad].
    t0 : float
        Time of the envelope's peak [s].

    Returns
    -------
    numpy.ndarray
        Ground velocity at ``t`` [m/s], 0 outside the pulse.
    """
    x = np.asarray(t, dtype=float) - t0
    inside = np.abs(x) < np.pi * gamma / omega
    v = A / 2 * (1 + np.cos(omega * x / gamma)) * np.cos(omega * x + phi)
    return np.where(inside, v, 0.0)


def mp_acceleration(
    t: ArrayLike, A: float, omega: float, gamma: float, phi: float, t0: float = 0.0
) -> NDArray[np.float64]:
    """Ground acceleration of the M&P wavelet: the exact time derivative of the velocity.

    Parameters
    ----------
    t : array_like
        Times [s].
    A : float
        Velocity amplitude [m/s].
    omega : float
        Circular frequency [rad/s].
    gamma : float
        Oscillatory character [-].
    phi : float
        Phase [rad].
    t0 : float
        Time of the envelope's peak [s].

    Returns
    -------
    numpy.ndarray
        Ground acceleration at ``t`` [m/s^2], 0 outside the pulse.
    """
    x = np.asarray(t, dtype=float) - t0
    inside = np.abs(x) < np.pi * gamma / omega
    a = (
        -A
        * omega
        / 2
        * (
            np.sin(omega * x / gamma) / gamma * np.cos(omega * x + phi)
            + (1 + np.cos(omega * x / gamma)) * np.sin(omega * x + phi)
        )
    )
    return np.where(inside, a, 0.0)


def _int_cos(k, phi, x0, x):
    """Exact integral of cos(k s + phi) ds from x0 to x, stable as k -> 0 [s]."""
    half = (x - x0) / 2
    return np.cos(k * (x + x0) / 2 + phi) * (x - x0) * np.sinc(k * half / np.pi)


def mp_displacement(
    t: ArrayLike, A: float, omega: float, gamma: float, phi: float, t0: float = 0.0
) -> NDArray[np.float64]:
    """Ground displacement of the M&P wavelet: the exact integral of the velocity.

    Parameters
    ----------
    t : array_like
        Times [s].
    A : float
        Velocity amplitude [m/s].
    omega : float
        Circular frequency [rad/s].
    gamma : float
        Oscillatory character [-].
    phi : float
        Phase [rad].
    t0 : float
        Time of the envelope's peak [s].

    Returns
    -------
    numpy.ndarray
        Ground displacement at ``t`` [m]: zero before the pulse, constant after it.
    """
    x = np.asarray(t, dtype=float) - t0
    half = np.pi * gamma / omega
    xc = np.clip(x, -half, half)
    # (1 + cos(w x / g)) cos(w x + phi) = cos(w x + phi) + cos((w + w/g) x + phi)/2 + cos((w - w/g) x + phi)/2
    return (
        A
        / 2
        * (
            _int_cos(omega, phi, -half, xc)
            + 0.5 * _int_cos(omega * (1 + 1 / gamma), phi, -half, xc)
            + 0.5 * _int_cos(omega * (1 - 1 / gamma), phi, -half, xc)
        )
    )

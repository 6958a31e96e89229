"""The Mavroeidis & Papageorgiou (2003) wavelet, the paper's Eq. 3, as vectorised NumPy functions.

v(t) = (A/2) [1 + cos(omega (t - t0) / gamma)] cos(omega (t - t0) + phi)  for |t - t0| < pi gamma / omega,
0 elsewhere. The acceleration is its exact derivative; the displacement its exact
integral from the start of the pulse (gamma = 1 is a removable singularity,
handled by a sinc form that is exact and stable for every gamma). The same
formulas are derived symbolically in derive/excitation.py and generated for the
engine; the tests check that the two agree.
"""

import numpy as np

__all__ = ["mp_velocity", "mp_acceleration", "mp_displacement", "mp_support", "validate_mp"]


def validate_mp(A, omega, gamma, phi, t0=0.0):
    """Raise ValueError naming the first bad M&P parameter."""
    for name, value in (("A", A), ("omega", omega), ("gamma", gamma), ("phi", phi), ("t0", t0)):
        if not np.isfinite(value):
            raise ValueError(f"M&P wavelet: {name} must be a finite number, got {value!r}")
    if omega <= 0:
        raise ValueError(f"M&P wavelet: omega must be > 0 [rad/s], got {omega!r}")
    if gamma <= 0:
        raise ValueError(f"M&P wavelet: gamma must be > 0 (number of half cycles), got {gamma!r}")


def mp_support(omega, gamma, t0=0.0):
    """(start, end) of the pulse [s]: t0 -/+ pi gamma / omega, from the generated support of the
    wavelet (derive/excitation.py's Piecewise), taken with p = 1 rad/s so that tau = t."""
    from ._engine.encoder import pulse_support

    start, end = pulse_support("mp_wavelet", [[1.0, omega, gamma, 0.0, t0]])[0]
    return float(start), float(end)


def mp_velocity(t, A, omega, gamma, phi, t0=0.0):
    """Ground velocity of the M&P wavelet [m/s] at times t [s]; A [m/s], omega [rad/s], phi [rad]."""
    x = np.asarray(t, dtype=float) - t0
    inside = np.abs(x) < np.pi * gamma / omega
    v = A / 2 * (1 + np.cos(omega * x / gamma)) * np.cos(omega * x + phi)
    return np.where(inside, v, 0.0)


def mp_acceleration(t, A, omega, gamma, phi, t0=0.0):
    """Ground acceleration of the M&P wavelet [m/s^2]: the exact time derivative of the velocity."""
    x = np.asarray(t, dtype=float) - t0
    inside = np.abs(x) < np.pi * gamma / omega
    a = -A * omega / 2 * (np.sin(omega * x / gamma) / gamma * np.cos(omega * x + phi)
                          + (1 + np.cos(omega * x / gamma)) * np.sin(omega * x + phi))
    return np.where(inside, a, 0.0)


def _int_cos(k, phi, x0, x):
    """Exact integral of cos(k s + phi) ds from x0 to x, stable as k -> 0 [s]."""
    half = (x - x0) / 2
    return np.cos(k * (x + x0) / 2 + phi) * (x - x0) * np.sinc(k * half / np.pi)


def mp_displacement(t, A, omega, gamma, phi, t0=0.0):
    """Ground displacement of the M&P wavelet [m], zero before the pulse, constant after it."""
    x = np.asarray(t, dtype=float) - t0
    half = np.pi * gamma / omega
    xc = np.clip(x, -half, half)
    # (1 + cos(w x / g)) cos(w x + phi) = cos(w x + phi) + cos((w + w/g) x + phi)/2 + cos((w - w/g) x + phi)/2
    return A / 2 * (_int_cos(omega, phi, -half, xc)
                    + 0.5 * _int_cos(omega * (1 + 1 / gamma), phi, -half, xc)
                    + 0.5 * _int_cos(omega * (1 - 1 / gamma), phi, -half, xc))

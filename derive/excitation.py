"""Ground motions with closed forms, in the engine's dimensionless form.

With tau = p t, a velocity over g/p and an acceleration over g, every pulse keeps
its formula: the M&P wavelet (Mavroeidis & Papageorgiou 2003, the paper's Eq. 3)
has v/(g/p) = (A p/g)/2 [1 + cos(w (tau - tau0)/gamma)] cos(w (tau - tau0) + phi)
with w = omega/p, and its acceleration over g is the exact tau-derivative of
that. Each pulse is zero outside its support (a Piecewise).
"""

from dataclasses import dataclass

import sympy as sp

tau = sp.Symbol("tau", real=True)
A, phi, tau0 = sp.symbols("A phi tau0", real=True)
w, gamma = sp.symbols("w gamma", positive=True)
amp, dur = sp.symbols("amp duration", real=True)


@dataclass(frozen=True)
class Pulse:
    """A dimensionless pulse: acceleration/g and velocity/(g/p) as functions of tau."""

    name: str
    title: str
    params: tuple
    params_doc: str
    acceleration: sp.Expr
    velocity: sp.Expr


def mp_wavelet() -> Pulse:
    """The M&P wavelet, velocity from Eq. 3 and acceleration as its exact derivative.

    Returns
    -------
    Pulse
        Acceleration/g [-] and velocity/(g/p) [-] as functions of tau = p t.
    """
    arg = w * (tau - tau0)
    envelope_vel = A / 2 * (1 + sp.cos(arg / gamma)) * sp.cos(arg + phi)
    inside = sp.Abs(tau - tau0) < sp.pi * gamma / w
    acc = sp.diff(envelope_vel, tau)
    return Pulse(
        "mp_wavelet",
        "M&P wavelet",
        (A, w, gamma, phi, tau0),
        "(A p/g [-], omega/p [-], gamma [-], phi [rad], p t0 [-])",
        sp.Piecewise((acc, inside), (0, True)),
        sp.Piecewise((envelope_vel, inside), (0, True)),
    )


def _one_period(shape):
    period = 2 * sp.pi / w
    inside = sp.And(tau >= 0, tau <= period)
    acc = amp * shape(w * tau)
    x = sp.Dummy("x")
    vel = sp.integrate(acc.subs(tau, x), (x, 0, tau))
    final = vel.subs(tau, period)
    return sp.Piecewise((acc, inside), (0, True)), sp.Piecewise(
        (0, tau < 0), (vel, tau <= period), (sp.simplify(final), True)
    )


def sine_pulse() -> Pulse:
    """One period of a sine, a_p sin(omega t) for 0 <= t <= 2 pi / omega, dimensionless.

    Returns
    -------
    Pulse
        Acceleration/g [-] and velocity/(g/p) [-] as functions of tau = p t.
    """
    acc, vel = _one_period(sp.sin)
    return Pulse("sine_pulse", "one-period sine pulse", (amp, w), "(a_p/g [-], omega/p [-])", acc, vel)


def cosine_pulse() -> Pulse:
    """One period of a cosine, a_p cos(omega t) for 0 <= t <= 2 pi / omega, dimensionless.

    Returns
    -------
    Pulse
        Acceleration/g [-] and velocity/(g/p) [-] as functions of tau = p t.
    """
    acc, vel = _one_period(sp.cos)
    return Pulse("cosine_pulse", "one-period cosine pulse", (amp, w), "(a_p/g [-], omega/p [-])", acc, vel)


def rectangular_pulse() -> Pulse:
    """A constant acceleration a_p for 0 <= t < t1, dimensionless.

    Returns
    -------
    Pulse
        Acceleration/g [-] and velocity/(g/p) [-] as functions of tau = p t.
    """
    inside = sp.And(tau >= 0, tau < dur)
    return Pulse(
        "rectangular_pulse",
        "rectangular acceleration pulse",
        (amp, dur),
        "(a_p/g [-], p t1 [-])",
        sp.Piecewise((amp, inside), (0, True)),
        sp.Piecewise((0, tau < 0), (amp * tau, tau < dur), (amp * dur, True)),
    )


def pulses() -> list[Pulse]:
    """Every pulse with a closed form, in the engine's order.

    Returns
    -------
    list of Pulse
        The M&P wavelet, the sine, cosine and rectangular pulses.
    """
    return [mp_wavelet(), sine_pulse(), cosine_pulse(), rectangular_pulse()]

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
    #: the pulse's normal form a(tau) = scale f(rate (tau - shift)), with f a function of the
    #: ``shape`` parameters alone: scale and rate as products of parameters, ((name, power), ...),
    #: shift a parameter or None (derive.model checks it on the formula)
    normal_form: "NormalForm"


@dataclass(frozen=True)
class NormalForm:
    """How a pulse's acceleration scales: a(tau) = scale f(rate (tau - shift); shape), so that one
    sampling of f per shape gives where every pulse of that shape crosses a level."""

    scale: tuple  # ((parameter, power), ...): their product
    rate: tuple  # the same, the rate [1/tau] at which the pulse runs
    shift: sp.Symbol | None  # the parameter that moves it in time (None: it starts at tau = 0)
    shape: tuple  # the parameters f depends on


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
        NormalForm(((A, 1), (w, 1)), ((w, 1),), tau0, (gamma, phi)),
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


#: One period of a_p shape(w tau): a_p scales it, w sets its rate.
_PERIODIC = NormalForm(((amp, 1),), ((w, 1),), None, ())


def sine_pulse() -> Pulse:
    """One period of a sine, a_p sin(omega t) for 0 <= t <= 2 pi / omega, dimensionless.

    Returns
    -------
    Pulse
        Acceleration/g [-] and velocity/(g/p) [-] as functions of tau = p t.
    """
    acc, vel = _one_period(sp.sin)
    return Pulse("sine_pulse", "one-period sine pulse", (amp, w), "(a_p/g [-], omega/p [-])", acc, vel, _PERIODIC)


def cosine_pulse() -> Pulse:
    """One period of a cosine, a_p cos(omega t) for 0 <= t <= 2 pi / omega, dimensionless.

    Returns
    -------
    Pulse
        Acceleration/g [-] and velocity/(g/p) [-] as functions of tau = p t.
    """
    acc, vel = _one_period(sp.cos)
    return Pulse("cosine_pulse", "one-period cosine pulse", (amp, w), "(a_p/g [-], omega/p [-])", acc, vel, _PERIODIC)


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
        NormalForm(((amp, 1),), ((dur, -1),), None, ()),
    )


def pulses() -> list[Pulse]:
    """Every pulse with a closed form, in the engine's order.

    Returns
    -------
    list of Pulse
        The M&P wavelet, the sine, cosine and rectangular pulses.
    """
    return [mp_wavelet(), sine_pulse(), cosine_pulse(), rectangular_pulse()]

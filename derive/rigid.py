"""The rigid benchmarks: Housner's rocking models and the linear oscillator (model.md section 4).

One derivation covers both Housner models: a rigid body with its centre of mass
at height H over a base of half width B (R = sqrt(H^2 + B^2)) and moment of
inertia I_c about the centre of mass, per unit mass. The point mass is I_c = 0,
the rectangular block of half diagonal R is I_c = R^2 / 3.
"""

from dataclasses import dataclass

import sympy as sp

from . import symbols as S
from .mechanics import lagrange_equations, mass_matrix_form, reduce_pivot_sign, tidy, time_derivative

_xg, _xg_d = sp.symbols("x_g x_g_d", real=True)

#: Moment of inertia about the centre of mass per unit mass, over R^2, of each model.
INERTIA_OVER_R2 = {"point_mass": sp.Integer(0), "rectangular_block": sp.Rational(1, 3)}


@dataclass
class HousnerModel:
    """Dimensional and dimensionless pieces of one Housner model."""

    name: str
    p_squared: sp.Expr  # frequency parameter squared [rad^2/s^2]
    theta_dd: sp.Expr  # dimensional theta'' while rocking on s [rad/s^2]
    rhs: sp.Matrix  # d(theta, dtheta/dtau)/dtau, dimensionless with this model's p
    restitution: sp.Expr  # theta'+ / theta'- from angular momentum about the new corner
    uplift_guards: sp.Matrix  # (rock on right, rock on left), reaction / g of the lifting corner
    energy: sp.Matrix  # (kinetic, gravitational) / (g R), rocking on s
    ground_power: sp.Expr  # -ug'' X_cm' / (g R p), rocking on s


def _rigid_body(I_over_R2):
    """Lagrangian derivation of a rigid block rocking on corner s."""
    I_c = I_over_R2 * (S.H**2 + S.B**2)
    X = _xg + S.s * S.B - S.s * S.B * sp.cos(S.theta) + S.H * sp.sin(S.theta)
    Y = S.s * S.B * sp.sin(S.theta) + S.H * sp.cos(S.theta)
    coords, rates, accels = (S.theta,), (S.theta_d,), (S.theta_dd,)
    ground = ((_xg, _xg_d), (_xg_d, S.ug_dd))
    Xd = time_derivative(X, coords, rates, accels, ground[:1])
    Yd = time_derivative(Y, coords, rates, accels, ground[:1])
    T = sp.Rational(1, 2) * (Xd**2 + Yd**2) + sp.Rational(1, 2) * I_c * S.theta_d**2
    (res,) = lagrange_equations(T - S.g * Y, 0, coords, rates, accels, ground)
    res = sp.expand(res)
    if res.has(_xg) or res.has(_xg_d):
        raise AssertionError("ground displacement left in the rigid-block equation")
    M, F = mass_matrix_form([res], accels)
    return I_c, X.subs(_xg, 0), Y, Xd.subs({_xg_d: 0}), Yd, reduce_pivot_sign(M[0]), tidy(F[0])


def derive_housner(name: str) -> HousnerModel:
    """Derive one of Housner's rigid-block models from its Lagrangian.

    Parameters
    ----------
    name : str
        'point_mass' or 'rectangular_block' (a key of ``INERTIA_OVER_R2``).

    Returns
    -------
    HousnerModel
        Its equation of motion, p^2 [rad^2/s^2], restitution [-], guards and energies.
    """
    I_c, _X, Y, Xd, Yd, M, F = _rigid_body(INERTIA_OVER_R2[name])
    R = sp.sqrt(S.H**2 + S.B**2)
    M = tidy(M)
    theta_dd = tidy(F / M)
    # p^2 is the coefficient that makes the linearised equation theta'' = p^2 (theta - s alpha)
    # for small theta: the gravity stiffness g R over the moment of inertia about the corner.
    p_squared = tidy(S.g * R / M)

    # Restitution: angular momentum about the new corner (-s B, 0) is conserved.
    tp = sp.Symbol("theta_d_plus", real=True)

    def ang_mom(rate, pivot):
        """z-component about the new corner, rotating at ``rate`` about ``pivot`` at theta = 0."""
        vx, vy = rate * S.H, pivot * S.B * rate  # centre-of-mass velocity
        dx, dy = S.s * S.B, S.H  # centre of mass (0, H) minus the new corner (-s B, 0)
        # theta > 0 turns the body clockwise: its spin about the centre of mass is -I_c theta'.
        return -I_c * rate + (dx * vy - dy * vx)

    restitution = tidy(sp.solve(ang_mom(tp, -S.s) - ang_mom(S.theta_d, S.s), tp)[0] / S.theta_d)
    restitution = tidy(restitution.subs(S.B, S.H * sp.tan(S.alpha)))

    # Uplift: in rocking coordinates about corner -k, corner k is held down by a
    # multiplier at theta = theta' = theta'' = 0.
    lam = sp.Symbol("lam", real=True)
    guards = []
    for k in (-1, 1):  # the lifting corner for rocking on +1 (right) is -1 (left)
        pivot = -k
        phi = -(k * S.B - pivot * S.B) * sp.sin(S.theta)
        eq = (-F.subs(S.s, pivot) - lam * sp.diff(phi, S.theta)).subs({S.theta: 0, S.theta_d: 0})
        guards.append(sp.solve(eq, lam)[0] / S.g)

    # Dimensionless form with this model's own p: tau = p t, accelerations over g.
    p = sp.Symbol("p", positive=True)
    Rs = sp.Symbol("Rs", positive=True)
    to_dimless = {S.H: Rs * sp.cos(S.alpha), S.B: Rs * sp.sin(S.alpha), S.theta_d: p * S.th_d, S.ug_dd: S.g * S.a}

    def dimless(expr, scale):
        out = sp.expand(expr.subs(to_dimless, simultaneous=True) / scale)
        out = tidy(out.subs(S.g, p**2 * M.subs(to_dimless, simultaneous=True) / Rs))
        if out.has(Rs) or out.has(p):
            raise AssertionError(f"{expr} is not made dimensionless by {scale}")
        return out

    rhs = sp.Matrix([S.th_d, dimless(theta_dd, p**2)])
    guard_vec = sp.Matrix([tidy(gd.subs(to_dimless, simultaneous=True)) for gd in guards])
    g_R = S.g * Rs
    kinetic = sp.Rational(1, 2) * (Xd**2 + Yd**2) + sp.Rational(1, 2) * I_c * S.theta_d**2
    energy = sp.Matrix([dimless(reduce_pivot_sign(sp.expand(kinetic)), g_R), dimless(S.g * Y, g_R)])
    ground_power = dimless(-S.ug_dd * Xd, g_R * p)
    return HousnerModel(name, p_squared, theta_dd, rhs, restitution, guard_vec, energy, ground_power)


@dataclass
class LinearOscillator:
    """The linear elastic oscillator (the full-contact phase on its own), dimensional."""

    rhs: sp.Matrix  # d(u, u')/dt [m/s, m/s^2]


def derive_linear_oscillator() -> LinearOscillator:
    """u'' + 2 zeta omega_n u' + omega_n^2 u = -ug'' from its Lagrangian.

    Returns
    -------
    LinearOscillator
        d(u, u')/dt [m/s, m/s^2].
    """
    X = _xg + S.u
    coords, rates, accels = (S.u,), (S.u_d,), (S.u_dd,)
    ground = ((_xg, _xg_d), (_xg_d, S.ug_dd))
    Xd = time_derivative(X, coords, rates, accels, ground[:1])
    L = sp.Rational(1, 2) * Xd**2 - sp.Rational(1, 2) * S.omega_n**2 * S.u**2
    rayleigh = S.zeta * S.omega_n * S.u_d**2
    (res,) = lagrange_equations(L, rayleigh, coords, rates, accels, ground)
    u_dd = sp.solve(sp.expand(res), S.u_dd)[0]
    return LinearOscillator(sp.Matrix([S.u_d, u_dd]))

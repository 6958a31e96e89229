"""The flexible rocking structure of Acikgoz & DeJong (2014), derived from its Lagrangian.

A point mass on an axially rigid strut of height H over a massless rigid base
of width 2B; elastic translation u of the mass (omega_n, zeta) and rigid
rotation theta of the base (model.md section 1). Everything here is per unit
mass. The pivot sign s is +1 while rocking on the right corner (theta > 0) and
-1 on the left corner (theta < 0); the results hold for both with s**2 = 1.

The dimensional pieces are derived first, then mapped to the dimensionless form
the runtime integrates (tau = p t, lengths over R0, accelerations over g).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from . import symbols as S
from .mechanics import lagrange_equations, mass_matrix_form, reduce_pivot_sign, tidy, time_derivative

# Ground displacement and velocity appear in the kinematics and must drop out.
_xg, _xg_d = sp.symbols("x_g x_g_d", real=True)
_COORDS = (S.u, S.theta)
_RATES = (S.u_d, S.theta_d)
_ACCELS = (S.u_dd, S.theta_dd)
_GROUND = ((_xg, _xg_d), (_xg_d, S.ug_dd))


def rocking_position(s: sp.Expr = S.s) -> sp.Matrix:
    """The position of the mass while rocking.

    Parameters
    ----------
    s : sympy.Expr
        The pivot sign, +1 (right corner) or -1 (left) [-].

    Returns
    -------
    sympy.Matrix
        Absolute position (X, Y) of the mass [m].
    """
    X = _xg + s * S.B + (S.u - s * S.B) * sp.cos(S.theta) + S.H * sp.sin(S.theta)
    Y = -(S.u - s * S.B) * sp.sin(S.theta) + S.H * sp.cos(S.theta)
    return X, Y


def base_point_height(x_body: sp.Expr, s: sp.Expr = S.s) -> sp.Expr:
    """The height of a point of the base while rocking.

    Parameters
    ----------
    x_body : sympy.Expr
        The point's abscissa in the body frame [m].
    s : sympy.Expr
        The pivot sign [-].

    Returns
    -------
    sympy.Expr
        Its height above the ground [m].
    """
    return -(x_body - s * S.B) * sp.sin(S.theta)


def _velocity(position):
    return [time_derivative(c, _COORDS, _RATES, _ACCELS, _GROUND[:1]) for c in position]


def _no_ground(expr):
    return sp.expand(expr).subs({_xg: 0, _xg_d: 0})


@dataclass
class DimensionalFlexible:
    """The dimensional pieces of the flexible model [SI units, per unit mass]."""

    mass_matrix: sp.Matrix  # M(q) in M q'' = F while rocking on s
    forcing: sp.Matrix  # F(q, q', ug'')
    contact_forcing: sp.Expr  # u'' in full contact
    reactions: dict  # corner k -> vertical reaction in full contact [m/s^2]
    kinetic: sp.Expr  # kinetic energy relative to the ground, rocking [m^2/s^2]
    gravitational: sp.Expr  # g Y [m^2/s^2]
    elastic: sp.Expr  # omega_n^2 u^2 / 2 [m^2/s^2]
    angular_momentum: dict  # corner k -> angular momentum about it, rocking on s [m^2/s]
    ground_power: sp.Expr  # -ug'' X_rel' [m^2/s^3]
    damping_power: sp.Expr  # 2 zeta omega_n u'^2 [m^2/s^3]
    mass_velocity: tuple  # (X_rel', Y') at theta = 0 while rocking on s [m/s]
    residuals: list = field(default_factory=list)


def derive_dimensional() -> DimensionalFlexible:
    """Derive every dimensional piece from the Lagrangian (model.md section 1).

    Returns
    -------
    DimensionalFlexible
        Mass matrix, forcing, reactions, energies, powers (per unit mass, SI units).
    """
    X, Y = rocking_position()
    Xd, Yd = _velocity((X, Y))
    T = sp.Rational(1, 2) * (Xd**2 + Yd**2)
    V = S.g * Y + sp.Rational(1, 2) * S.omega_n**2 * S.u**2
    rayleigh = sp.Rational(1, 2) * 2 * S.zeta * S.omega_n * S.u_d**2
    residuals = lagrange_equations(T - V, rayleigh, _COORDS, _RATES, _ACCELS, _GROUND)
    residuals = [sp.expand(res) for res in residuals]
    if any(res.has(_xg) or res.has(_xg_d) for res in residuals):
        raise AssertionError("ground displacement or velocity left in the equations of motion")
    M, F = mass_matrix_form(residuals, _ACCELS)
    M = M.applyfunc(tidy)
    F = F.applyfunc(tidy)

    # Full contact: X = x_g + u, Y = H; a linear oscillator.
    Xc = _xg + S.u
    Tc = sp.Rational(1, 2) * time_derivative(Xc, _COORDS, _RATES, _ACCELS, _GROUND[:1]) ** 2
    Vc = S.g * S.H + sp.Rational(1, 2) * S.omega_n**2 * S.u**2
    (res_c,) = lagrange_equations(Tc - Vc, rayleigh, (S.u,), (S.u_d,), (S.u_dd,), _GROUND)
    contact_u_dd = sp.solve(sp.expand(res_c), S.u_dd)[0]

    # Contact reactions: in rocking coordinates about corner s, the other corner
    # (-s) stays down by the constraint phi = its height = 0, enforced by a
    # Lagrange multiplier lam (the upward force on that corner, per unit mass):
    # M q'' = F + lam d(phi)/dq with theta = theta' = theta'' = 0.
    lam = sp.Symbol("lam", real=True)
    reactions = {}
    for k in (1, -1):  # reaction at corner k, from rocking coordinates about -k
        pivot = -k
        phi = base_point_height(k * S.B, s=pivot)
        Mk = M.subs(S.s, pivot)
        Fk = F.subs(S.s, pivot)
        grad = sp.Matrix([sp.diff(phi, q) for q in _COORDS])
        eqs = Mk * sp.Matrix([S.u_dd, 0]) - Fk - lam * grad
        eqs = eqs.subs({S.theta: 0, S.theta_d: 0})
        sol = sp.solve(list(eqs), [S.u_dd, lam], dict=True)[0]
        if sp.simplify(sol[S.u_dd] - contact_u_dd) != 0:
            raise AssertionError("constrained rocking equations disagree with full contact")
        reactions[k] = sp.simplify(sol[lam])

    X_rel, Y_abs = X.subs(_xg, 0), Y
    Xd_rel, Yd_rel = _no_ground(Xd), Yd
    kinetic = sp.Rational(1, 2) * (Xd_rel**2 + Yd_rel**2)
    angular_momentum = {}
    for k in (1, -1):
        # z-component of (r - c_k) x v_rel about corner k at (k B, 0)
        angular_momentum[k] = reduce_pivot_sign((X_rel - k * S.B) * Yd_rel - Y_abs * Xd_rel)

    at_impact = {S.theta: 0}
    return DimensionalFlexible(
        mass_matrix=M,
        forcing=F,
        contact_forcing=contact_u_dd,
        reactions=reactions,
        kinetic=reduce_pivot_sign(kinetic),
        gravitational=S.g * Y_abs,
        elastic=sp.Rational(1, 2) * S.omega_n**2 * S.u**2,
        angular_momentum=angular_momentum,
        ground_power=-S.ug_dd * Xd_rel,
        damping_power=2 * S.zeta * S.omega_n * S.u_d**2,
        mass_velocity=(Xd_rel.subs(at_impact), Yd_rel.subs(at_impact)),
        residuals=residuals,
    )


# --- Impact maps (model.md section 3), each solved from its assumption ---------


@dataclass
class ImpactMap:
    """Post-impact rates of one law, as functions of the pre-impact state at theta = 0.

    ``u_d``/``theta_d`` are the post-impact rates; ``full_contact`` says whether the
    structure lands on both corners; ``assumption`` is the sentence it was derived from.
    """

    name: str
    assumption: str
    u_d: sp.Expr
    theta_d: sp.Expr
    full_contact: bool


def _mass_velocity_rocking(u_rate, theta_rate, pivot):
    """Mass velocity (X', Y') relative to the ground at theta = 0, rocking on ``pivot`` [m/s]."""
    return sp.Matrix([u_rate + S.H * theta_rate, -(S.u - pivot * S.B) * theta_rate])


def derive_impact_maps() -> list[ImpactMap]:
    """Derive the four impact laws; the pre-impact pivot is s, the new one -s.

    Returns
    -------
    list of ImpactMap
        rigid, momentum, sticking, restitution: post-impact rates u' [m/s], theta' [rad/s].
    """
    up, tp, mu = sp.symbols("u_d_plus theta_d_plus mu", real=True)
    v_minus = _mass_velocity_rocking(S.u_d, S.theta_d, S.s)
    new_pivot = -S.s
    v_plus = _mass_velocity_rocking(up, tp, new_pivot)
    # Line from the new corner (-s B, 0) to the mass (u, H).
    d = sp.Matrix([S.u - new_pivot * S.B, S.H])

    def ang_mom_new_corner(v):
        return d[0] * v[1] - d[1] * v[0]

    maps = []
    # rigid: an impulse along the corner-to-mass line removes the mass's velocity
    # component along that line (v+ = v- - mu d, v+ . d = 0).
    eqs = [*(v_plus - (v_minus - mu * d)), v_plus.dot(d)]
    sol = sp.solve(eqs, [up, tp, mu], dict=True)[0]
    maps.append(
        ImpactMap(
            "rigid",
            "the structure acts rigidly during the impulse: an impulse through the new corner "
            "removes the component of the mass velocity along the corner-to-mass line",
            sol[up],
            sol[tp],
            False,
        )
    )
    # momentum: angular momentum about the new corner conserved, u' unchanged.
    eq = ang_mom_new_corner(v_plus.subs(up, S.u_d)) - ang_mom_new_corner(v_minus)
    maps.append(
        ImpactMap(
            "momentum",
            "angular momentum about the new corner is conserved and the elastic rate u' is unchanged",
            S.u_d,
            sp.solve(eq, tp)[0],
            False,
        )
    )
    # sticking: both corners land (full contact, X' = u', Y' = 0); with a massless
    # base the impulse on the mass is vertical (along the strut): v+ = v- + (0, mu).
    v_contact = sp.Matrix([up, 0])
    sol = sp.solve(list(v_contact - (v_minus + sp.Matrix([0, mu]))), [up, mu], dict=True)[0]
    maps.append(
        ImpactMap(
            "sticking",
            "both corners land and stay down (massless base): the impulse on the mass is vertical "
            "and destroys its vertical velocity",
            sol[up],
            sp.Integer(0),
            True,
        )
    )
    # restitution: a user coefficient r on the rotation rate.
    maps.append(
        ImpactMap(
            "restitution",
            "a user coefficient r on the rotation rate (theta'+ = r theta'-), u' unchanged",
            S.u_d,
            S.r * S.theta_d,
            False,
        )
    )
    return [ImpactMap(m.name, m.assumption, tidy(m.u_d), tidy(m.theta_d), m.full_contact) for m in maps]


def impact_energy_change(law: ImpactMap, dim: Any) -> sp.Expr:
    """The change of kinetic energy at an impact.

    Parameters
    ----------
    law : ImpactMap
        The impact law.
    dim : DimensionalFlexible or None
        Unused (the change follows from the law's rates); kept for the callers.

    Returns
    -------
    sympy.Expr
        Kinetic energy after minus before, per unit mass [m^2/s^2].
    """
    v_minus = _mass_velocity_rocking(S.u_d, S.theta_d, S.s)
    if law.full_contact:
        v_plus = sp.Matrix([law.u_d, 0])
    else:
        v_plus = _mass_velocity_rocking(law.u_d, law.theta_d, -S.s)
    return tidy((v_plus.dot(v_plus) - v_minus.dot(v_minus)) / 2)


def momentum_energy_gain_indicator() -> tuple[sp.Expr, sp.Expr]:
    """The exact region where the `momentum` law adds energy, and the proof of it.

    ``delta_E = -positive_factor * indicator`` where positive_factor > 0 for every state inside
    the model (|u| < B); the law adds energy iff indicator < 0, i.e.
    theta'- [u'- (B + s u) + B H theta'-] < 0.

    Returns
    -------
    tuple of sympy.Expr
        (indicator [m^2/s^2], positive_factor [-]).
    """
    law = next(m for m in derive_impact_maps() if m.name == "momentum")
    dE = impact_energy_change(law, None)
    indicator = S.theta_d * (S.u_d * (S.B + S.s * S.u) + S.B * S.H * S.theta_d)
    positive_factor = 2 * S.B * S.H / (S.H**2 + (S.u + S.s * S.B) ** 2)
    residual = reduce_pivot_sign(sp.together(dE + positive_factor * indicator))
    if sp.simplify(residual) != 0:
        raise AssertionError("momentum energy-gain factorisation does not hold")
    return indicator, positive_factor


# --- Dimensionless form ---------------------------------------------------------

_R0, _p = sp.symbols("R0 p", positive=True)

#: Dimensional symbol -> dimensionless expression (tau = p t, lengths over R0, g = p^2 R0).
TO_DIMENSIONLESS = {
    S.H: _R0 * sp.cos(S.alpha),
    S.B: _R0 * sp.sin(S.alpha),
    S.g: _p**2 * _R0,
    S.omega_n: S.Omega * _p,
    S.u: _R0 * S.uh,
    S.u_d: _R0 * _p * S.uh_d,
    S.theta_d: _p * S.th_d,
    S.u_dd: _R0 * _p**2 * S.uh_dd,
    S.theta_dd: _p**2 * S.th_dd,
    S.ug_dd: _p**2 * _R0 * S.a,
}

#: Scale of each kind of quantity, in powers of (R0, p): value / scale is dimensionless.
SCALES = {
    "length": _R0,
    "acceleration": _R0 * _p**2,
    "rotational_acceleration_row": _R0**2 * _p**2,  # row 2 of M q'' = F
    "energy": _R0**2 * _p**2,
    "angular_momentum": _R0**2 * _p,
    "power": _R0**2 * _p**3,
    "speed": _R0 * _p,
    "rate": _p,
}


def to_dimensionless(expr: sp.Expr, scale: str) -> sp.Expr:
    """Map a dimensional expression to its dimensionless form.

    Parameters
    ----------
    expr : sympy.Expr
        A dimensional expression.
    scale : str
        A key of ``SCALES`` (e.g. "acceleration", "energy"): the expression is divided by it.

    Returns
    -------
    sympy.Expr
        The dimensionless expression [-].
    """
    out = sp.expand(sp.sympify(expr).subs(TO_DIMENSIONLESS, simultaneous=True) / SCALES[scale])
    out = tidy(out)
    if out.has(_R0) or out.has(_p):
        raise AssertionError(f"scale {scale!r} does not make {expr} dimensionless")
    return out


@dataclass
class DimensionlessFlexible:
    """The dimensionless pieces the runtime integrates (state order symbols.STATE)."""

    mass_matrix: sp.Matrix
    forcing: sp.Matrix
    determinant: sp.Expr
    rhs: sp.Matrix  # d(state)/dtau while rocking on s
    contact_rhs: sp.Matrix  # d(uh, uh_d)/dtau in full contact
    uplift_guards: sp.Matrix  # (rock on right, rock on left): reaction / g of the corner that lifts
    impact: dict  # law -> (uh_d+, th_d+) at theta = 0
    impact_full_contact: dict  # law -> bool
    energy: sp.Matrix  # (kinetic, gravitational, elastic) / (g R0), rocking on s
    contact_energy: sp.Matrix  # the same in full contact
    angular_momentum: sp.Matrix  # about (right, left) corner / (R0^2 p), rocking on s
    power: sp.Matrix  # (ground, damping) / (g R0 p), rocking on s
    contact_power: sp.Matrix  # the same in full contact
    momentum_gain_indicator: sp.Expr


def derive_dimensionless(
    dim: DimensionalFlexible | None = None, impacts: list[ImpactMap] | None = None
) -> DimensionlessFlexible:
    """Map the dimensional derivation to the runtime's dimensionless form.

    Parameters
    ----------
    dim : DimensionalFlexible, optional
        The dimensional derivation; by default :func:`derive_dimensional`.
    impacts : list of ImpactMap, optional
        The impact laws; by default :func:`derive_impact_maps`.

    Returns
    -------
    DimensionlessFlexible
        The pieces the runtime integrates (tau = p t, lengths over R0, accelerations over g).
    """
    dim = dim or derive_dimensional()
    impacts = impacts or derive_impact_maps()
    # Row 1 of M q'' = F is an acceleration; row 2 has an extra length.
    M = sp.Matrix(
        [
            [
                to_dimensionless(dim.mass_matrix[0, 0] * S.u_dd, "acceleration").coeff(S.uh_dd),
                to_dimensionless(dim.mass_matrix[0, 1] * S.theta_dd, "acceleration").coeff(S.th_dd),
            ],
            [
                to_dimensionless(dim.mass_matrix[1, 0] * S.u_dd, "rotational_acceleration_row").coeff(S.uh_dd),
                to_dimensionless(dim.mass_matrix[1, 1] * S.theta_dd, "rotational_acceleration_row").coeff(S.th_dd),
            ],
        ]
    )
    F = sp.Matrix(
        [
            to_dimensionless(dim.forcing[0], "acceleration"),
            to_dimensionless(dim.forcing[1], "rotational_acceleration_row"),
        ]
    )
    # det M = (sin(alpha) - s u/R0)^2: zero when the mass is over the pivot.
    det = (sp.sin(S.alpha) - S.s * S.uh) ** 2
    if tidy(reduce_pivot_sign(sp.expand(M.det() - det))) != 0:
        raise AssertionError("mass-matrix determinant is not (sin(alpha) - s u)^2")
    # Solved by the adjugate, left unexpanded so that the generated code reads as
    # M and F followed by the 2x2 solve.
    accel = M.adjugate() * F / det
    rhs = sp.Matrix([S.uh_d, S.th_d, accel[0], accel[1]])
    contact_u_dd = to_dimensionless(dim.contact_forcing, "acceleration")
    contact_rhs = sp.Matrix([S.uh_d, contact_u_dd])
    guards = sp.Matrix(
        [
            to_dimensionless(dim.reactions[-1], "acceleration"),  # left corner lifts: rock on right
            to_dimensionless(dim.reactions[1], "acceleration"),  # right corner lifts: rock on left
        ]
    )
    impact = {}
    full = {}
    for law in impacts:
        impact[law.name] = (to_dimensionless(law.u_d, "speed"), to_dimensionless(law.theta_d, "rate"))
        full[law.name] = law.full_contact
    energy = sp.Matrix(
        [
            to_dimensionless(dim.kinetic, "energy"),
            to_dimensionless(dim.gravitational, "energy"),
            to_dimensionless(dim.elastic, "energy"),
        ]
    )
    contact_energy = sp.Matrix(
        [
            to_dimensionless(S.u_d**2 / 2, "energy"),
            to_dimensionless(S.g * S.H, "energy"),
            to_dimensionless(dim.elastic, "energy"),
        ]
    )
    ang = sp.Matrix([to_dimensionless(dim.angular_momentum[k], "angular_momentum") for k in (1, -1)])
    power = sp.Matrix(
        [
            to_dimensionless(dim.ground_power, "power"),
            to_dimensionless(dim.damping_power, "power"),
        ]
    )
    contact_power = sp.Matrix(
        [
            to_dimensionless(-S.ug_dd * S.u_d, "power"),
            to_dimensionless(dim.damping_power, "power"),
        ]
    )
    indicator, _ = momentum_energy_gain_indicator()
    return DimensionlessFlexible(
        mass_matrix=M,
        forcing=F,
        determinant=det,
        rhs=rhs,
        contact_rhs=contact_rhs,
        uplift_guards=guards,
        impact=impact,
        impact_full_contact=full,
        energy=energy,
        contact_energy=contact_energy,
        angular_momentum=ang,
        power=power,
        contact_power=contact_power,
        momentum_gain_indicator=to_dimensionless(indicator, "energy"),
    )

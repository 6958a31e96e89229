"""Small, explicit helpers of Lagrangian mechanics used by the model derivations.

The derivations work with plain symbols for coordinates and rates (not
``dynamicsymbols``) so that every expression prints the same way under any hash
seed; time derivatives along the motion are formed with :func:`time_derivative`.
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from .symbols import alpha, s, theta


def time_derivative(
    expr: sp.Expr,
    coords: Sequence[sp.Symbol],
    rates: Sequence[sp.Symbol],
    accels: Sequence[sp.Symbol],
    extra: Sequence[tuple[sp.Symbol, sp.Expr]] = (),
) -> sp.Expr:
    """d(expr)/dt along the motion.

    Parameters
    ----------
    expr : sympy.Expr
        An expression of the coordinates and rates.
    coords, rates, accels : sequence of sympy.Symbol
        Matching tuples of symbols (q, q', q'').
    extra : sequence of (sympy.Symbol, sympy.Expr)
        Further (symbol, derivative) pairs, e.g. the ground displacement and velocity.

    Returns
    -------
    sympy.Expr
        The time derivative, in the units of ``expr`` per second.
    """
    out = sp.Integer(0)
    for q, qd, qdd in zip(coords, rates, accels):
        out += sp.diff(expr, q) * qd + sp.diff(expr, qd) * qdd
    for sym, dsym in extra:
        out += sp.diff(expr, sym) * dsym
    return out


def lagrange_equations(
    lagrangian: sp.Expr,
    rayleigh: sp.Expr,
    coords: Sequence[sp.Symbol],
    rates: Sequence[sp.Symbol],
    accels: Sequence[sp.Symbol],
    extra: Sequence[tuple[sp.Symbol, sp.Expr]] = (),
) -> list[sp.Expr]:
    """Lagrange's equations with Rayleigh damping, as residuals.

    Parameters
    ----------
    lagrangian : sympy.Expr
        L = T - V.
    rayleigh : sympy.Expr
        The Rayleigh dissipation function R.
    coords, rates, accels : sequence of sympy.Symbol
        Matching tuples of symbols (q, q', q'').
    extra : sequence of (sympy.Symbol, sympy.Expr)
        As in :func:`time_derivative`.

    Returns
    -------
    list of sympy.Expr
        d/dt(dL/dq') - dL/dq + dR/dq', one per coordinate, = 0 on the motion.
    """
    return [
        time_derivative(sp.diff(lagrangian, qd), coords, rates, accels, extra)
        - sp.diff(lagrangian, q)
        + sp.diff(rayleigh, qd)
        for q, qd in zip(coords, rates)
    ]


def mass_matrix_form(residuals: Sequence[sp.Expr], accels: Sequence[sp.Symbol]) -> tuple[sp.Matrix, sp.Matrix]:
    """Split residuals linear in the accelerations into M q'' = F.

    Parameters
    ----------
    residuals : sequence of sympy.Expr
        Residuals linear in the accelerations.
    accels : sequence of sympy.Symbol
        The accelerations q''.

    Returns
    -------
    tuple of sympy.Matrix
        (M, F).
    """
    M = sp.Matrix([[sp.diff(res, qdd) for qdd in accels] for res in residuals])
    zero = dict.fromkeys(accels, 0)
    F = sp.Matrix([-res.subs(zero) for res in residuals])
    return M, F


def reduce_pivot_sign(expr: sp.Expr) -> sp.Expr:
    """Use s**2 = 1 (the pivot sign is +1 or -1) to bring an expression to degree <= 1 in s.

    Parameters
    ----------
    expr : sympy.Expr
        An expression of the pivot sign s.

    Returns
    -------
    sympy.Expr
        The same expression on s = +/-1, of degree <= 1 in s.
    """
    expr = sp.expand(expr)
    if not expr.has(s):
        return expr
    num, den = sp.fraction(sp.together(expr))
    num = sp.rem(sp.expand(num), s**2 - 1, s) if sp.Poly(num, s).degree() > 1 else num
    den = sp.rem(sp.expand(den), s**2 - 1, s) if den.has(s) and sp.Poly(den, s).degree() > 1 else den
    return num / den


def polynomial_normal(expr: sp.Expr) -> sp.Expr:
    """A deterministic form of polynomials, far cheaper than :func:`tidy` for large models:
    expanded, sin(theta)^2 written as 1 - cos(theta)^2 (and so for alpha) and the pivot sign
    reduced with s^2 = 1. Not a canonical form: odd powers of a sine (sin^3) are left as they are,
    so two equal expressions may compare unequal (compare such at points).

    Parameters
    ----------
    expr : sympy.Expr
        An expression, polynomial in the sines and cosines of theta and alpha.

    Returns
    -------
    sympy.Expr
        Its expanded normal form.
    """
    expr = sp.expand(expr)
    expr = sp.expand(
        expr.subs({sp.sin(theta) ** 2: 1 - sp.cos(theta) ** 2, sp.sin(alpha) ** 2: 1 - sp.cos(alpha) ** 2})
    )
    return reduce_pivot_sign(expr)


def tidy(expr: sp.Expr) -> sp.Expr:
    """A deterministic, compact normal form for generated code and LaTeX.

    Parameters
    ----------
    expr : sympy.Expr
        An expression.

    Returns
    -------
    sympy.Expr
        Its normal form (pivot sign reduced, simplified, common factors taken out).
    """
    expr = reduce_pivot_sign(expr)
    expr = sp.trigsimp(sp.factor_terms(sp.simplify(expr)))
    return expr

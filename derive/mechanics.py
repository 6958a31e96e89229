"""Small, explicit helpers of Lagrangian mechanics used by the model derivations.

The derivations work with plain symbols for coordinates and rates (not
``dynamicsymbols``) so that every expression prints the same way under any hash
seed; time derivatives along the motion are formed with :func:`time_derivative`.
"""

import sympy as sp

from .symbols import s


def time_derivative(expr, coords, rates, accels, extra=()):
    """d(expr)/dt along the motion.

    ``coords``/``rates``/``accels`` are matching tuples of symbols (q, q', q'');
    ``extra`` holds further (symbol, derivative) pairs, e.g. the ground
    displacement and velocity.
    """
    out = sp.Integer(0)
    for q, qd, qdd in zip(coords, rates, accels):
        out += sp.diff(expr, q) * qd + sp.diff(expr, qd) * qdd
    for sym, dsym in extra:
        out += sp.diff(expr, sym) * dsym
    return out


def lagrange_equations(lagrangian, rayleigh, coords, rates, accels, extra=()):
    """Residuals d/dt(dL/dq') - dL/dq + dR/dq' (one per coordinate, = 0 on the motion)."""
    return [
        time_derivative(sp.diff(lagrangian, qd), coords, rates, accels, extra)
        - sp.diff(lagrangian, q)
        + sp.diff(rayleigh, qd)
        for q, qd in zip(coords, rates)
    ]


def mass_matrix_form(residuals, accels):
    """Split residuals linear in the accelerations into M q'' = F; returns (M, F)."""
    M = sp.Matrix([[sp.diff(res, qdd) for qdd in accels] for res in residuals])
    zero = dict.fromkeys(accels, 0)
    F = sp.Matrix([-res.subs(zero) for res in residuals])
    return M, F


def reduce_pivot_sign(expr):
    """Use s**2 = 1 (the pivot sign is +1 or -1) to bring ``expr`` to degree <= 1 in s."""
    expr = sp.expand(expr)
    if not expr.has(s):
        return expr
    num, den = sp.fraction(sp.together(expr))
    num = sp.rem(sp.expand(num), s**2 - 1, s) if sp.Poly(num, s).degree() > 1 else num
    den = sp.rem(sp.expand(den), s**2 - 1, s) if den.has(s) and sp.Poly(den, s).degree() > 1 else den
    return num / den


def tidy(expr):
    """A deterministic, compact normal form for generated code and LaTeX."""
    expr = reduce_pivot_sign(expr)
    expr = sp.trigsimp(sp.factor_terms(sp.simplify(expr)))
    return expr

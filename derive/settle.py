"""The certificate that a run's demand is settled: the pieces derived for it.

Once the ground is at rest for good, with damping that only dissipates and an impact law that
never adds energy, the total mechanical energy E of the model never increases. Two bounds turn
that into a certificate that the largest |theta| of a run is final (docs: *Phases and
transitions*, "Settled demand"):

* **the least potential at an angle.** To exceed the running maximum theta_m the motion must
  pass |theta| = theta_m, where E >= V(theta, q) >= V*_s(theta_m) = min over the flexible
  coordinates q of V on corner s (the kinetic energy is >= 0). For an elastic energy quadratic
  in q with a constant positive definite Hessian K and a gravity linear in q,
  V = c(theta) + b(theta)^T q + q^T K q / 2 and the minimum is V* = c - b^T K^-1 b / 2 (at
  q* = -K^-1 b). So E < min_s V*_s(theta_m) certifies that theta_max is final, and that the
  structure cannot overturn (theta_m is below the overturning angle).
* **the reach of an uplift guard in full contact.** In contact the state x_c (coordinates and
  rates, theta = 0) has the energy E_el = x_c^T P x_c / 2 above rest, which does not increase,
  and each uplift guard is affine at rest of the ground, c0 + G x_c. Over the ellipsoid
  x_c^T P x_c <= 2 E_el the least value of G x_c is -sqrt(2 E_el G P^-1 G^T) (Cauchy-Schwarz
  in the metric P), so while sqrt(2 E_el G P^-1 G^T) < c0 the guard cannot reach 0: the
  structure never lifts again and theta stays 0.

:func:`settle_pieces` derives both from a model's potential, energy and guards, checking every
assumption on the way (quadratic, positive definite, affine, c0 > 0) and returning None when one
fails (the model then never settles). Nothing here is numerical.
"""

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from . import symbols as S


@dataclass(frozen=True)
class SettlePieces:
    """What the engine's settled-demand certificate reads for one model (dimensionless).

    ``potential``: (V*_+(theta_m), V*_-(-theta_m)), the least potential energy over the
    flexible coordinates with |theta| = theta_m on the right and on the left corner, in the
    symbol ``theta`` standing for theta_m >= 0. ``uplift_margin``: for each uplift guard,
    1 - sqrt(2 E_el G P^-1 G^T) / c0 (> 0: that guard cannot reach 0 while the energy above rest
    does not grow). ``minimiser``: q*(theta) on each corner (for the tests).
    """

    potential: tuple
    uplift_margin: tuple
    minimiser: tuple


def _expand(expr):
    return sp.expand(expr)


def _is_positive(expr):
    """Whether SymPy proves ``expr`` > 0 under the symbols' assumptions (None counts as no)."""
    return bool(sp.factor_terms(sp.cancel(expr)).is_positive)


def _positive_definite(matrix):
    """Whether a symmetric matrix is provably positive definite: every pivot of its L D L^T
    factorisation (the ratios of its leading principal minors, Sylvester) is > 0."""
    if matrix != matrix.T:
        return False
    _, D = matrix.LDLdecomposition(hermitian=False)
    return all(_is_positive(D[i, i]) for i in range(D.shape[0]))


def _quadratic(expr, x):
    """(c, b, K) with expr = c + b.x + x.K.x/2 exactly and K constant in x, or None."""
    zero = dict.fromkeys(x, 0)
    K = sp.hessian(expr, x).applyfunc(_expand)
    if any(entry.has(*x) for entry in K):
        return None
    b = sp.Matrix([_expand(sp.diff(expr, xi).subs(zero)) for xi in x])
    c = expr.subs(zero)
    xv = sp.Matrix(x)
    if sp.cancel(_expand(expr - (c + (b.T * xv)[0] + (xv.T * K * xv)[0] / 2))) != 0:
        return None
    return c, b, K


def _energy_form(energy_above_rest, contact_state):
    """(P, x_c^T P x_c / 2) with E_el = x_c^T P x_c / 2 exactly and P provably positive definite
    ((None, 0) for an empty contact state and E_el = 0), or None."""
    x = list(contact_state)
    if not x:
        return (None, sp.Integer(0)) if _expand(energy_above_rest) == 0 else None
    parts = _quadratic(_expand(energy_above_rest), x)
    if parts is None or parts[0] != 0 or any(e != 0 for e in parts[1]) or not _positive_definite(parts[2]):
        return None
    P, xv = parts[2], sp.Matrix(x)
    return P, (xv.T * P * xv)[0] / 2  # E_el from the state itself: no cancellation of energies


def least_potential(
    potential: sp.Expr, coordinates: Sequence[sp.Symbol], theta: sp.Symbol = S.theta, s: sp.Symbol = S.s
) -> tuple[tuple, tuple] | None:
    """V*_s(theta_m) = min over the flexible coordinates of the potential, on each corner, or None.

    Parameters
    ----------
    potential : sympy.Expr
        V(theta, q) on corner s: the energy at zero rates [-].
    coordinates : sequence of sympy.Symbol
        The flexible coordinates q (every generalised coordinate but theta); may be empty.
    theta, s : sympy.Symbol
        The rocking angle and the pivot sign in ``potential``.

    Returns
    -------
    tuple or None
        ((V*_+(theta), V*_-(-theta)), (q*_+(theta), q*_-(-theta))) with ``theta`` standing for
        theta_m >= 0, or None where V is not quadratic in q with a constant Hessian that is
        provably positive definite (then the minimum over q need not exist in this form).
    """
    q = list(coordinates)
    values, minimisers = [], []
    for corner in (1, -1):
        v = potential.subs({s: corner, theta: corner * theta})
        if not q:
            values.append(v)
            minimisers.append(())
            continue
        parts = _quadratic(_expand(v), q)
        if parts is None or not _positive_definite(parts[2]):
            return None
        c, b, K = parts
        q_star = -K.LUsolve(b)
        values.append(c + (b.T * q_star)[0] / 2)  # c - b^T K^-1 b / 2
        minimisers.append(tuple(q_star))
    return tuple(values), tuple(minimisers)


def uplift_margins(
    energy_above_rest: sp.Expr, guards: Sequence[sp.Expr], contact_state: Sequence[sp.Symbol]
) -> tuple[sp.Expr, ...] | None:
    """1 - sqrt(2 E_el G P^-1 G^T) / c0 of each uplift guard in full contact, or None.

    Parameters
    ----------
    energy_above_rest : sympy.Expr
        E_el: the energy in full contact less the energy at rest [-].
    guards : sequence of sympy.Expr
        The uplift guards in full contact with the ground at rest (a = 0).
    contact_state : sequence of sympy.Symbol
        The entries of the state that move in full contact (empty for a rigid body).

    Returns
    -------
    tuple of sympy.Expr or None
        One margin per guard, or None where E_el is not a quadratic form of the contact state
        whose matrix P is provably positive definite, a guard is not affine in it, or its value
        at rest c0 is not provably > 0.
    """
    x = list(contact_state)
    form = _energy_form(energy_above_rest, x)
    if form is None:
        return None
    P, e_form = form
    margins = []
    for guard in guards:
        zero = dict.fromkeys(x, 0)
        c0 = sp.factor_terms(sp.cancel(guard.subs(zero)))
        if not _is_positive(c0):
            return None
        G = sp.Matrix([[sp.diff(guard, xi).subs(zero) for xi in x]])
        if sp.cancel(guard - c0 - (G * sp.Matrix(x))[0] if x else guard - c0) != 0:
            return None  # not affine in the contact state
        if not x or all(sp.cancel(entry) == 0 for entry in G):
            margins.append(sp.Integer(1))
            continue
        weight = (G * P.LDLsolve(G.T))[0]
        margins.append(1 - sp.sqrt(2 * e_form * weight) / c0)
    return tuple(margins)


def settle_pieces(
    potential: sp.Expr,
    coordinates: Sequence[sp.Symbol],
    energy_above_rest: sp.Expr,
    guards: Sequence[sp.Expr],
    contact_state: Sequence[sp.Symbol],
) -> SettlePieces | None:
    """Both bounds of the certificate for one model (see the module docstring), or None.

    Parameters
    ----------
    potential, coordinates
        As in :func:`least_potential`.
    energy_above_rest, guards, contact_state
        As in :func:`uplift_margins`.

    Returns
    -------
    SettlePieces or None
        None when either bound does not apply to the model: it then never settles.
    """
    least = least_potential(potential, coordinates)
    margins = uplift_margins(energy_above_rest, guards, contact_state)
    if least is None or margins is None:
        return None
    return SettlePieces(least[0], margins, least[1])


@dataclass(frozen=True)
class FreeContact:
    """The free vibration in full contact with the ground at rest, for the engine's closed-form
    finish of a run (docs: *Phases and transitions*, "The free vibration in full contact").

    ``matrix``: the entries of the constant A with d(x)/dtau = A x, row by row over the state.
    ``reach``: for each coordinate q_i, the largest |q_i| over the ellipsoid
    x_c^T P x_c <= 2 E_el of the present contact state x_c: sqrt(2 E_el (P^-1)_ii) for a
    coordinate that moves in contact, 0 for one held at 0 (theta). While E_el does not grow, q_i
    never again exceeds its reach.
    """

    matrix: tuple
    reach: tuple


def free_contact(
    xdot: Sequence[sp.Expr],
    state: Sequence[sp.Symbol],
    coordinates: Sequence[sp.Symbol],
    energy_above_rest: sp.Expr,
    contact_state: Sequence[sp.Symbol],
) -> FreeContact | None:
    """A and the coordinates' reach of a model in full contact with the ground at rest, or None.

    Parameters
    ----------
    xdot : sequence of sympy.Expr
        d(x)/dtau in full contact with the ground at rest (a = 0), one entry per state entry [-].
    state : sequence of sympy.Symbol
        The model's state x.
    coordinates : sequence of sympy.Symbol
        Its generalised coordinates (the first entries of the state).
    energy_above_rest, contact_state
        As in :func:`uplift_margins`.

    Returns
    -------
    FreeContact or None
        None where xdot is not linear in the state with constant coefficients (or not 0 at
        x = 0), or E_el is not a quadratic form of the contact state with a provably positive
        definite matrix.
    """
    x = list(state)
    zero = dict.fromkeys(x, 0)
    J = sp.Matrix([[_expand(sp.diff(f, xi)) for xi in x] for f in xdot])
    if any(entry.has(*x) for entry in J) or any(sp.cancel(_expand(f.subs(zero))) != 0 for f in xdot):
        return None
    xc = list(contact_state)
    form = _energy_form(energy_above_rest, xc)
    if form is None:
        return None
    P, e_form = form
    reach = []
    for q in coordinates:
        if q not in xc:  # held at 0 in full contact
            reach.append(sp.Integer(0))
            continue
        unit = sp.Matrix([1 if xi == q else 0 for xi in xc])
        reach.append(sp.sqrt(2 * e_form * P.LDLsolve(unit)[xc.index(q)]))  # (P^-1)_ii
    return FreeContact(tuple(J), tuple(reach))

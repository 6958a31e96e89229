"""The one table writer: a model derived from its Lagrangian (derive.user) -> its kernels and table.

Every rocking model the engine runs, shipped or user-defined, is written here from a
:class:`derive.user.DerivedUserModel`: the kernels of each role (derive.model's docstring lists
them), the four impact laws of derive.user (each written once there), the guards, the energies
and the settled-demand certificate where derive.settle proves it. What differs between models is
data, a :class:`TableForm`:

* the table's own names, inputs and parameters, and the substitution that writes the
  definition's parameters in them (the paper's (alpha, omega_n/p, zeta) for the flexible
  structure, say);
* hand-chosen forms, each checked against the derivation before it is used: the rocking mass
  matrix solved by its adjugate over a factored determinant, a clearance guard, and closed forms
  of an impact's energy change that show its sign;
* the normal form of the outputs (``normal``): derive.mechanics.tidy's, so that two derivations
  of one model give the same expressions, term for term (the catalogue's tables equal those of
  the independent derivations in derive/flexible.py and derive/rigid.py); the expanded
  polynomial form, with the substitutions put in unexpanded at the end (the towers: short
  kernels, where tidy's simplification is far too slow); or the derivation's own (user
  models);
* for an arrow mass matrix (diagonal over the coordinates beside theta), its Schur complement:
  the solve is then explicit for any number of coordinates.
"""

from __future__ import annotations

import dataclasses
import functools
import random
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import sympy as sp

from . import settle
from . import symbols as S
from .mechanics import polynomial_normal, reduce_pivot_sign, tidy
from .tables import (
    A_IN,
    AV_IN,
    LIM_IN,
    POWER_DOC,
    R_IN,
    S_IN,
    SETTLE_POTENTIAL_DOC,
    SNEW_IN,
    THM_IN,
    UPLIFT_GUARDS,
    X_PLUS_DOC,
    Arg,
    FunctionSpec,
    ModelSpec,
    energy_change,
    free_contact_functions,
    never_gains,
    return_estimate,
    rocking_guards,
    suffixed_kernels,
    uplift_margin_function,
)

if TYPE_CHECKING:
    from .user import DerivedUserModel

#: The impact laws, in the engine's order.
LAWS = ("rigid", "momentum", "sticking", "restitution")
#: The normal forms a table's outputs may take (TableForm.normal).
NORMAL_FORMS = ("tidy", "polynomial", "as-derived")


@dataclass(frozen=True)
class TableForm:
    """How one derived model is written as a model table (see the module docstring).

    ``substitutions`` maps the definition's symbols (parameters, coordinates, rates and g) to
    the table's; ``alpha`` is the slenderness atan(B/h_c) in the table's parameters. Energies and
    powers are over M R^2 p^2 (M R^2 p^3) of the rigid body of the same bodies (derive.user),
    divided further by ``energy_scale``. ``determinant`` (det M in a factored form) has the
    rocking equations solved by the adjugate; ``clearance`` is the (Guard, expression) of the
    clearance guard, or None for none. ``energy_changes`` are closed forms (law -> E after - E
    before), checked against the change of the derived energies; ``proved`` the laws among them
    that provably never add energy. ``docs`` overrides the docstring of a function by its suffix.
    ``extra`` adds test-only functions: extra(form, out, dm) -> FunctionSpecs, with out(expr) the
    definition's expression in the table's symbols.

    ``normal`` (one of NORMAL_FORMS) is the form of the outputs: "tidy" (derive.mechanics.tidy,
    substitutions first); "polynomial" (derive.mechanics.polynomial_normal of the derivation's
    expressions, impact rates as ratios of such, the substitutions put in unexpanded at the end:
    gravity J stays one symbol while the kernels are formed, as in derive/multimass.py, and the
    hints are in the definition's symbols); or
    "as-derived" (user models: the derivation's expressions as they are, no substitutions or
    energy scale, and ``energy_changes`` gives every law's change). Closed forms of the energy
    changes are checked in the tidy form only; in the others the derivation's own (Carnot forms
    for the laws of derive.user.NEVER_GAINING_LAWS) are written. ``schur``: the rocking mass
    matrix is an arrow matrix (diagonal over the coordinates beside theta), and this is its Schur
    complement in a factored form (checked): theta'' = (F_theta - sum_i M_theta,i F_i / M_ii) /
    schur and q_i'' = (F_i - M_theta,i theta'') / M_ii. ``total_mass``: the total mass in the
    table's parameters where a relation among them fixes it (1 for mass ratios m_i/M), which the
    uplift guards (reactions over M g) then use.
    """

    name: str
    module: str
    title: str
    x_in: Arg
    p_in: Arg
    substitutions: Mapping = field(default_factory=dict)
    alpha: object = None
    normal: str = "tidy"
    energy_scale: object = 1
    energy_unit: str = "M R^2 p^2"
    determinant: object = None
    schur: object = None
    total_mass: object = None
    clearance: tuple | None = None
    energy_changes: Mapping = field(default_factory=dict)
    proved: tuple = ()
    docs: Mapping = field(default_factory=dict)
    extra: Callable | None = None
    prefix: str = ""  # of the generated functions' names (default: the table's name)
    #: a shipped model must get the settled-demand certificate and the closed-form finish:
    #: their absence is then an error of the derivation, not a model that never settles
    must_settle: bool = False


def _normal(expr):
    """The normal form of an expression of the pivot sign s (s^2 = 1), for exact comparisons."""
    return tidy(reduce_pivot_sign(sp.expand(expr)))


def write(dm: DerivedUserModel, form: TableForm) -> tuple[tuple[FunctionSpec, ...], ModelSpec]:
    """The FunctionSpecs and the ModelSpec of a derived model in the given form.

    Parameters
    ----------
    dm : derive.user.DerivedUserModel
        The model derived from its Lagrangian.
    form : TableForm
        The table's names, parameters and hand-chosen forms.

    Returns
    -------
    tuple
        (FunctionSpecs in generated order, ModelSpec).
    """
    n = len(dm.coordinates)
    subs = dict(form.substitutions)
    _check_form(form)

    tidy_form, polynomial = form.normal == "tidy", form.normal == "polynomial"

    def out(expr, scale=1):
        """An output of the table: the definition's expression in the table's symbols (in the
        polynomial form, the substitutions are put in at the end, by _substituted)."""
        expr = sp.sympify(expr)
        if polynomial:
            return polynomial_normal(expr / scale)
        if not tidy_form:
            return expr
        return tidy(sp.expand(expr.subs(subs, simultaneous=True) / scale))

    def outs(exprs, scale=1):
        return tuple(out(e, scale) for e in exprs)

    def ratio(expr):
        """An output that is a ratio (an impact's rate): in the polynomial form, numerator and
        denominator each in that form, common factors taken out."""
        if not polynomial:
            return out(expr)
        num, den = sp.fraction(sp.sympify(expr))
        return sp.factor_terms(polynomial_normal(num)) / sp.factor_terms(polynomial_normal(den))

    x_in, p_in, module = form.x_in, form.p_in, form.module
    name = form.prefix or form.name  # of the functions
    state = x_in.entries
    q, rates = state[:n], state[n + 1 : 2 * n + 1]  # the coordinates beside theta and their rates
    theta, th_d = state[n], state[-1]
    if (theta, th_d) != (S.theta, S.th_d):
        raise AssertionError("a table's rocking angle and its rate are symbols.theta and symbols.th_d")
    energy_scale = form.energy_scale
    energy = outs(dm.energy, energy_scale)
    contact_energy = outs(dm.contact_energy, energy_scale)
    has_elastic = n > 0
    if not has_elastic:  # a rigid body: no elastic energy to report
        if any(sp.sympify(e) != 0 for e in (energy[2], contact_energy[2])):
            raise AssertionError("a model with no coordinate beside theta stores elastic energy")
        energy, contact_energy = energy[:2], contact_energy[:2]
    energy_doc = "(kinetic, gravitational, elastic) [-]" if has_elastic else "(kinetic, gravitational) [-]"
    mass_matrix, forcing = outs(dm.mass_matrix), outs(dm.forcing)
    if form.determinant is not None:  # the hand-chosen solve: adjugate over a factored determinant
        M, F = sp.Matrix(n + 1, n + 1, mass_matrix), sp.Matrix(forcing)
        if _normal(M.det() - form.determinant) != 0:
            raise AssertionError(f"{name}: the rocking mass matrix's determinant is not {form.determinant}")
        adjugate = M.adjugate()
        accel = adjugate * F / form.determinant
        rhs = (*rates, th_d, *accel)
        forcing_v = sp.Matrix(outs(dm.vertical["forcing"]))
        rhs_v = (*rates, th_d, *(adjugate * forcing_v / form.determinant))
    elif form.schur is not None:  # the arrow solve by the Schur complement
        M = sp.Matrix(n + 1, n + 1, mass_matrix)
        rhs = (*rates, th_d, *_arrow_solve(M, forcing, form.schur, name))
        rhs_v = (*rates, th_d, *_arrow_solve(M, outs(dm.vertical["forcing"]), form.schur, name))
    else:
        rhs = outs(dm.rhs)
        rhs_v = outs(dm.vertical["rhs"])
    contact_rhs = outs(dm.contact_rhs)
    power, contact_power = outs(dm.power, energy_scale), outs(dm.contact_power, energy_scale)
    total_mass = dm.scales["total_mass"] / form.total_mass if form.total_mass is not None else 1
    uplift = tuple(ratio(g * total_mass) for g in dm.uplift_guards)
    # under vertical ground motion (gravity g (1 + a_v), derive.user._under_total_gravity)
    contact_rhs_v = outs(dm.vertical["contact_rhs"])
    power_v = outs(dm.vertical["power"], energy_scale)
    contact_power_v = outs(dm.vertical["contact_power"], energy_scale)
    uplift_v = tuple(ratio(g * total_mass) for g in dm.vertical["uplift_guards"])
    angular_momentum = outs(dm.angular_momentum)
    if form.clearance is not None and form.schur is not None:  # det M = prod(M_ii) schur, M_ii > 0
        if polynomial_normal(form.clearance[1].subs(S.clearance_ratio, 0) - form.schur) != 0:
            raise AssertionError(f"{name}: the clearance guard is not the Schur complement at zero clearance")
    elif form.clearance is not None and tidy_form:  # it must vanish where det M does
        at_zero = form.clearance[1].subs(S.clearance_ratio, 0)
        det_m = reduce_pivot_sign(sp.expand(sp.Matrix(n + 1, n + 1, mass_matrix).det()))
        ratios = [tidy(reduce_pivot_sign(sp.expand(at_zero**k)) / det_m) for k in (1, 2)]
        if not any(r != 0 and not r.has(*state) for r in ratios):
            raise AssertionError(f"{name}: the clearance guard does not vanish where det M does")
    guard_exprs, guards = rocking_guards(x_in, theta, th_d, extra=[form.clearance] if form.clearance else ())

    def doc(suffix, default):
        return form.docs.get(suffix, default)

    def spec(suffix, default_doc, inputs, outputs, test_only=False):
        return FunctionSpec(module, f"{name}_{suffix}", doc(suffix, default_doc), inputs, outputs, test_only)

    eu = form.energy_unit
    fns = [
        spec(
            "mass_matrix",
            "The rocking mass matrix M of M q'' = F on corner s, row by row.",
            (x_in, S_IN, p_in),
            (Arg("M", mass_matrix, "M row by row [-]"),),
            True,
        ),
        spec(
            "forcing",
            "The rocking forcing F of M q'' = F on corner s.",
            (x_in, S_IN, p_in, A_IN),
            (Arg("F", forcing, "F [-]"),),
            True,
        ),
        spec(
            "rhs",
            f"d(x)/dtau rocking on corner s, and the power over {eu} p of the ground motion and of the damping.",
            (x_in, S_IN, p_in, A_IN),
            (Arg("xdot", tuple(rhs), "d(x)/dtau [-]"), Arg("power", power, POWER_DOC)),
        ),
        spec(
            "contact_rhs",
            "d(x)/dtau in full contact (theta stays 0), and the powers.",
            (x_in, p_in, A_IN),
            (Arg("xdot", contact_rhs, "d(x)/dtau [-]"), Arg("power", contact_power, POWER_DOC)),
        ),
        spec(
            "rhs_vertical",
            f"d(x)/dtau rocking on corner s under vertical ground motion too (gravity g (1 + a_v)), and the "
            f"power over {eu} p of the ground motion (both components) and of the damping.",
            (x_in, S_IN, p_in, A_IN, AV_IN),
            (Arg("xdot", tuple(rhs_v), "d(x)/dtau [-]"), Arg("power", power_v, POWER_DOC)),
        ),
        spec(
            "contact_rhs_vertical",
            "d(x)/dtau in full contact under vertical ground motion too (gravity g (1 + a_v)), and the powers.",
            (x_in, p_in, A_IN, AV_IN),
            (Arg("xdot", contact_rhs_v, "d(x)/dtau [-]"), Arg("power", contact_power_v, POWER_DOC)),
        ),
        spec(
            "guards",
            "The guards of rocking on corner s: s theta (impact), overturning angle - s theta, "
            "s dtheta/dtau (peak)" + (f" and the clearance ({form.clearance[0].doc})" if form.clearance else "") + ".",
            (x_in, S_IN, p_in, A_IN, LIM_IN),
            (Arg("guards", guard_exprs, "[-]"),),
        ),
        spec(
            "uplift_guards",
            "Vertical reaction over M g of the corner that lifts, in full contact: entry 0 for "
            "rocking on the right corner (the left corner lifts), entry 1 on the left.",
            (x_in, p_in, A_IN),
            (Arg("guards", uplift, "[-]"),),
        ),
        spec(
            "uplift_guards_vertical",
            "The uplift guards under vertical ground motion too (gravity g (1 + a_v)): the corner's "
            "reaction over the nominal M g.",
            (x_in, p_in, A_IN, AV_IN),
            (Arg("guards", uplift_v, "[-]"),),
        ),
    ]
    impact, changes, full_contact_laws, coefficient_laws = {}, {}, [], []
    for law in LAWS:
        q_plus, rate_plus = dm.impact[law]
        q_plus, rate_plus = outs(q_plus), ratio(rate_plus)
        full = bool(dm.impact_full_contact[law])
        if full:
            full_contact_laws.append(law)
        if any(sp.sympify(e).has(S.r) for e in (*q_plus, rate_plus)):
            coefficient_laws.append(law)
        if tidy_form:  # the change of the derived energies, and the closed form checked against it
            plus = {**dict(zip(rates, q_plus)), th_d: rate_plus}
            d_e = energy_change(sp.Matrix(energy), {}, plus, sp.Matrix(contact_energy) if full else None)
            closed = form.energy_changes.get(law)
            if closed is not None:
                if _normal(sp.together(closed - d_e)) != 0:
                    raise AssertionError(f"{name}: the energy change of the {law!r} law is not {closed}")
                d_e = closed
        elif polynomial:  # the derivation's own (Carnot forms where derive.user proves them), checked
            d_e = sp.sympify(dm.impact_energy_change[law]) / energy_scale
            after = contact_energy if full else tuple(e.subs(S.s, -S.s) for e in energy)
            plus = {S.theta: 0, **dict(zip(rates, q_plus)), th_d: rate_plus}
            direct = _total(after).subs(plus, simultaneous=True) - _total(energy).subs(S.theta, 0)
            if not agree_at_points(d_e, direct, (*state, *dm.params, S.r)):
                raise AssertionError(f"{name}: the energy change of the {law!r} law is not E(after) - E(before)")
        else:
            d_e = form.energy_changes[law]
        changes[law] = d_e
        impact[law] = f"{name}_impact_{law}"
        fns.append(
            spec(
                f"impact_{law}",
                f"Impact at theta = 0 under the `{law}` law ({dm.assumptions[law]}); the pre-impact pivot is s, "
                f"the new one -s{' (full contact)' if full else ''}; and the change of energy over {eu}.",
                (x_in, S_IN, p_in, R_IN),
                (
                    Arg("x_plus", (*q, sp.Integer(0), *q_plus, rate_plus), X_PLUS_DOC),
                    Arg("energy_change", (d_e,), "E after - E before [-]"),
                ),
            )
        )
    alpha = form.alpha if form.alpha is not None else dm.alpha
    fns += [
        spec(
            "impact_admissibility",
            "s_new dtheta/dtau after an impact: rocking on the new pivot s_new is admissible only where "
            "this is > 0 (else the lifted corner would be driven into the ground).",
            (x_in, SNEW_IN),
            (Arg("admissibility", (S.s * th_d,), "[-]"),),
        ),
        spec(
            "return_estimate",
            "The rocking amplitude over alpha that the rigid point mass of the same p and alpha would "
            "reach from theta = 0 at the rate dtheta/dtau: the engine returns to full contact after an "
            "impact when it is below the return ratio.",
            (x_in, p_in),
            (Arg("amplitude", (point_mass_return_estimate().subs(S.alpha, alpha),), "[-]"),),
        ),
        *(form.extra(form, out, dm) if form.extra else ()),
        spec(
            "energy",
            f"Energies over {eu} while rocking on corner s, in the frame of the ground.",
            (x_in, S_IN, p_in),
            (Arg("energy", energy, energy_doc),),
        ),
        spec(
            "contact_energy",
            f"Energies over {eu} in full contact, in the frame of the ground.",
            (x_in, p_in),
            (Arg("energy", contact_energy, energy_doc),),
        ),
    ]
    rest = {**dict.fromkeys(q, 0), **dict.fromkeys(rates, 0)}
    rest_energy = dm.rest_energy if form.normal == "as-derived" else _total(contact_energy).subs(rest)
    if tidy_form:
        rest_energy = tidy(rest_energy)
    fns.append(
        spec(
            "rest_energy",
            f"Energy over {eu} at rest in full contact.",
            (p_in,),
            (Arg("energy", (rest_energy,), "[-]"),),
        )
    )
    kernels = suffixed_kernels(name)
    if n > 0:
        fns.append(
            spec(
                "angular_momentum",
                "Angular momentum about the right and the left corner while rocking on corner s, in the "
                "frame of the ground.",
                (x_in, S_IN, p_in),
                (Arg("angular_momentum", angular_momentum, "(right, left) [-]"),),
            )
        )
    else:
        del kernels["angular_momentum"]

    # The settled-demand certificate and the closed-form finish in full contact (derive.settle).
    contact = (*q, *rates)
    energy_above_rest = _total(contact_energy) - _total(contact_energy).subs(rest)
    contact_at_rest = [e.subs(S.a, 0) for e in contact_rhs]
    margins = settle.uplift_margins(energy_above_rest, [g.subs(S.a, 0) for g in uplift], contact)
    free = (
        None
        if margins is None
        else settle.free_contact(contact_at_rest, state, (*q, theta), energy_above_rest, contact)
    )
    least = None
    if free is not None and _weights_nonnegative(dm):
        potential = _total(energy[1:]).subs(dict.fromkeys((*rates, th_d), 0))
        found = settle.least_potential(potential, q)
        least = None if found is None else found[0]
    settle_laws: tuple[str, ...] = ()
    if least is not None:
        fns.append(
            spec(
                "settle_potential",
                "The least potential energy over the coordinates beside theta with |theta| = theta_m, "
                "on each corner (derive.settle): while the energy is below both, |theta| can never "
                "again reach theta_m once the energy cannot grow.",
                (THM_IN, p_in),
                (Arg("potential", least, SETTLE_POTENTIAL_DOC),),
            )
        )
        kernels["settle_potential"] = f"{name}_settle_potential"
        kinetic = energy[0]
        proved = {  # (a user model's unsimplified energies prove nothing more: not tried)
            law
            for law in LAWS
            if law in form.proved or (tidy_form and never_gains(changes[law], kinetic, (*rates, th_d)))
        }
        if "sticking" in proved:  # the map to full contact must never gain either
            settle_laws = tuple(law for law in LAWS if law in proved)
    if form.must_settle and (least is None or free is None or not settle_laws):
        raise AssertionError(f"{name}: derive.settle proves no certificate or no closed-form finish for it")
    if free is not None and margins is not None:
        fns.append(uplift_margin_function(module, name, x_in, p_in, margins, "model"))
        fns += free_contact_functions(module, name, x_in, p_in, free, "model")
        kernels.update(
            uplift_margin=f"{name}_uplift_margin",
            contact_matrix=f"{name}_contact_matrix",
            coordinate_reach=f"{name}_coordinate_reach",
        )
    if polynomial:
        fns = [_substituted(f, subs) for f in fns]
    table = ModelSpec(
        form.name,
        form.title,
        tuple(str(e) for e in state),
        x_in.doc,
        n,
        tuple(str(e) for e in p_in.entries),
        p_in.doc,
        kernels=kernels,
        contact_guards=UPLIFT_GUARDS,
        rocking_guards=guards,
        impact=impact,
        full_contact_laws=tuple(full_contact_laws),
        contact_map=f"{name}_impact_sticking",
        energy_terms=("kinetic", "gravitational", "elastic") if has_elastic else ("kinetic", "gravitational"),
        settle_laws=settle_laws,
        coefficient_laws=tuple(coefficient_laws),
    )
    return tuple(fns), table


def _check_form(form: TableForm) -> None:
    """Refuse a form whose hints cannot be what they say (a misspelt law, a proof without its form,
    a substitution that the derivation's own form would silently skip, a hint its form does not
    check)."""
    from .user import NEVER_GAINING_LAWS  # imported here: derive.user writes its tables with this module

    if form.normal not in NORMAL_FORMS:
        raise AssertionError(f"{form.name}: normal must be one of {NORMAL_FORMS}, got {form.normal!r}")
    unknown = set(form.energy_changes) - set(LAWS)
    if unknown:
        raise AssertionError(f"{form.name}: energy_changes of unknown laws {sorted(unknown)}")
    if form.normal == "tidy" and not set(form.proved) <= set(form.energy_changes):
        raise AssertionError(f"{form.name}: a law is proved never to gain energy without its closed form")
    if form.determinant is not None and form.schur is not None:
        raise AssertionError(f"{form.name}: give the adjugate's determinant or the arrow's Schur complement, not both")
    if form.normal == "polynomial":
        if form.energy_changes or form.determinant is not None:
            raise AssertionError(
                f"{form.name}: the polynomial form checks no closed energy change or determinant: give none"
            )
        if form.clearance is not None and form.schur is None:
            raise AssertionError(f"{form.name}: the polynomial form checks a clearance guard against schur only")
        if not set(form.proved) <= set(NEVER_GAINING_LAWS):
            raise AssertionError(f"{form.name}: only the laws of derive.user.NEVER_GAINING_LAWS are proved here")
    if form.normal == "as-derived" and (
        form.substitutions or form.energy_scale != 1 or set(form.energy_changes) != set(LAWS)
    ):
        raise AssertionError(
            f"{form.name}: without a normal form the derivation's expressions are written as they are: "
            "no substitutions or energy scale, and every law's energy change given"
        )


def _arrow_solve(M: sp.Matrix, F: Sequence, schur: sp.Expr, name: str) -> list[sp.Expr]:
    """(q_1''..q_n'', theta'') of M q'' = F for an arrow matrix M (diagonal over q_1..q_n, dense
    in theta's row and column) whose Schur complement is ``schur`` (both checked)."""
    n = M.rows - 1
    if any(M[i, j] != 0 for i in range(n) for j in range(n) if i != j):
        raise AssertionError(f"{name}: the rocking mass matrix is not an arrow matrix")
    if not all(M[i, i].is_positive for i in range(n)):  # det M = prod(M_ii) schur needs them > 0
        raise AssertionError(f"{name}: the arrow's diagonal {[M[i, i] for i in range(n)]} is not provably > 0")
    arms = [M[n, i] / M[i, i] for i in range(n)]
    if polynomial_normal(M[n, n] - sum(a * M[n, i] for a, i in zip(arms, range(n))) - schur) != 0:
        raise AssertionError(f"{name}: the rocking mass matrix's Schur complement is not {schur}")
    th_dd = (F[n] - sum(a * F[i] for i, a in enumerate(arms))) / schur
    return [*(F[i] / M[i, i] - arms[i] * th_dd for i in range(n)), th_dd]


def agree_at_points(a: sp.Expr, b: sp.Expr, symbols: Sequence[sp.Symbol], points: int = 3, digits: int = 30) -> bool:
    """Whether two expressions agree as functions: at random points of ``symbols`` in (0, 1) on
    both pivots (s = +-1), evaluated to ``digits`` digits with mpmath (the check of forms whose
    symbolic proof would take minutes; a wrong form differs at almost every point)."""
    import mpmath  # type: ignore[import-untyped]  # a dependency of SymPy

    rng = random.Random(20261224)
    names = (*(x for x in symbols if x != S.s), S.s)
    difference = sp.lambdify(names, sp.sympify(a) - sp.sympify(b), modules="mpmath")
    size = sp.lambdify(names, sp.sympify(a), modules="mpmath")
    with mpmath.workdps(digits):
        for _ in range(points):
            point = [mpmath.mpf(rng.randint(1, 999)) / 1000 for _ in names[:-1]]
            for pivot in (1, -1):
                if abs(difference(*point, pivot)) > mpmath.mpf(10) ** (5 - digits) * max(1, abs(size(*point, pivot))):
                    return False
    return True


def _substituted(fn: FunctionSpec, subs: Mapping) -> FunctionSpec:
    """A function with the substitutions put into its outputs, unexpanded."""
    if not subs:
        return fn
    outputs = tuple(
        dataclasses.replace(a, entries=tuple(sp.sympify(e).subs(subs, simultaneous=True) for e in a.entries))
        for a in fn.outputs
    )
    return dataclasses.replace(fn, outputs=outputs)


def _total(terms) -> sp.Expr:
    """The sum of energy terms, as a SymPy expression [-]."""
    return sp.Add(*terms)


def _weights_nonnegative(dm):
    """Whether every body's mass and rotational inertia is provably >= 0: only then do the Carnot
    forms of derive.user (minus a kinetic energy in the bodies' metric) prove anything."""
    weights = [sp.sympify(b.mass) for b in dm.model.bodies] + [sp.sympify(b.inertia) for b in dm.model.bodies]
    return all(w == 0 or w.is_nonnegative for w in weights)


@functools.lru_cache(maxsize=1)
def point_mass_return_estimate() -> sp.Expr:
    """theta_max/alpha that Housner's point mass reaches from theta = 0 at the rate th_d
    (tables.return_estimate), from the catalogue's own point mass: its derived energies in the
    table's symbols, derived once [-]."""
    from . import catalogue  # imported here: the catalogue writes its tables with this module
    from .user import derive

    entry = catalogue.housner("point_mass")
    dm = derive(entry.definition, shipped=True)
    subs, scale = entry.form.substitutions, entry.form.energy_scale
    energy = [tidy(sp.expand(sp.sympify(e).subs(subs, simultaneous=True) / scale)) for e in dm.energy[:2]]
    return return_estimate(energy)

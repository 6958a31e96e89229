"""The one symbolic model object: every derived piece, named, with fixed input orders.

``build()`` runs the derivations once and returns a :class:`DerivedModel`. Its
``functions`` are the specifications from which generated/ is written, and which
the tests evaluate against SymPy; its ``models`` and ``excitations`` are the tables
that tell the engine which function plays which part for each model (the state
layout, the kernels of each phase, the guards as data, the impact maps of each law),
so that the compiled engine holds no physics of its own. Nothing here integrates
anything numerically.

The tables of the flexible structure and of Housner's models come from their Lagrangian
definitions in derive.catalogue, written by the one builder (derive.builder); the independent
derivations of derive/flexible.py and derive/rigid.py are kept for the tests and the LaTeX
(tests/test_catalogue.py compares them term for term). The n-mass towers (``_multi_mass``) and the
linear oscillator (``_linear``, which never rocks) are still written here.

Every engine kernel of a role has the same signature for every model (all
dimensionless, tau = p t):

==================  =====================================  ==========================
role                inputs                                 outputs
==================  =====================================  ==========================
rocking_rhs         x, s, params, a                        xdot, power (ground, damping)
contact_rhs         x, params, a                           xdot, power (ground, damping)
rocking_energy      x, s, params                           energy terms
contact_energy      x, params                              energy terms
rest_energy         params                                 energy at rest in full contact
rocking_guards      x, s, params, a, limits                guards (table ``rocking_guards``)
contact_guards      x, params, a                           guards (table ``contact_guards``)
impact (each law)   x, s, params, r                        x_plus, energy change
admissibility       x, s_new                               > 0 where rocking on s_new may go on
return_estimate     x, params                              reachable amplitude over alpha
angular_momentum    x, s, params                           about the (right, left) corner
settle_potential    theta_m, params                        least potential at +-theta_m
uplift_margin       x, params                              reach of each uplift guard
contact_matrix      params                                 A of d(x)/dtau = A x in contact
coordinate_reach    x, params                              reach of each coordinate
==================  =====================================  ==========================

The last four are optional: without the first two (NULL) the model never settles, without the
last two its free vibration in full contact is integrated step by step; see derive.settle.
"""

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from . import builder, catalogue, excitation, flexible, multimass, rigid, settle
from . import symbols as S
from .mechanics import tidy
from .tables import (
    A_IN,
    LIM_IN,
    POWER_DOC,
    R_IN,
    S_IN,
    SNEW_IN,
    UPLIFT_GUARDS,
    X_PLUS_DOC,
    Arg,
    ExcitationSpec,
    FunctionSpec,
    Guard,
    ModelSpec,
    free_contact_functions,
    rocking_guards,
    settle_functions,
    suffixed_kernels,
)


@dataclass(frozen=True)
class DerivedModel:
    """Everything derive/ produces, with the derivation objects kept for tests and LaTeX."""

    dimensional: flexible.DimensionalFlexible
    impact_maps: tuple
    dimensionless: flexible.DimensionlessFlexible
    housner: dict
    linear_oscillator: rigid.LinearOscillator
    functions: tuple
    models: tuple  # ModelSpec of every model the engine runs
    excitations: tuple  # ExcitationSpec of every pulse with a closed form
    laws: tuple  # the impact laws, in the engine's order
    multi_mass: dict | None = None  # n -> multimass.MultiMass of every generated n
    coefficient_laws: tuple = ()  # the laws that take the user's coefficient r


# --- Inputs of the tables written here ------------------------------------------
XR_IN = Arg("x", S.RIGID_STATE, "state (theta [rad], dtheta/dtau [-]), tau = p t with the model's own p")
AL_IN = Arg("params", (S.alpha,), "(alpha [rad],)")
XL_IN = Arg("x", S.LINEAR_STATE, "state (u p^2/g [-], du/dtau p^2/g [-]), tau = p t")
PL_IN = Arg("params", S.LINEAR_PARAMS, "(omega_n/p [-], zeta [-])")


def _linear(lo):
    """The linear oscillator, dimensionless with a reference frequency p: tau = p t, lengths over
    g/p^2, accelerations over g (the structure object chooses p)."""
    L, p = sp.symbols("L p", positive=True)  # L = g / p^2
    to_dimless = {S.u: L * S.uh, S.u_d: L * p * S.uh_d, S.ug_dd: L * p**2 * S.a, S.omega_n: S.Omega * p}
    u_dd = tidy(sp.expand(lo.rhs[1].subs(to_dimless, simultaneous=True) / (L * p**2)))
    if u_dd.has(L) or u_dd.has(p):
        raise AssertionError("the linear oscillator is not made dimensionless")
    energy = (S.uh_d**2 / 2, S.Omega**2 * S.uh**2 / 2)
    power = (-S.a * S.uh_d, 2 * S.zeta * S.Omega * S.uh_d**2)
    fns = [
        FunctionSpec(
            "linear",
            "linear_oscillator_rhs",
            "d(x)/dtau of the linear elastic oscillator u'' + 2 zeta omega_n u' + "
            "omega_n^2 u = -ug'' (tau = p t, u over g/p^2), and the powers over g^2/p^3.",
            (XL_IN, PL_IN, A_IN),
            (Arg("xdot", (S.uh_d, u_dd), "d(x)/dtau [-]"), Arg("power", power, POWER_DOC)),
        ),
        FunctionSpec(
            "linear",
            "linear_oscillator_energy",
            "Energies of the linear oscillator over g^2/p^2.",
            (XL_IN, PL_IN),
            (Arg("energy", energy, "(kinetic, elastic) [-]"),),
        ),
        FunctionSpec(
            "linear",
            "linear_oscillator_rest_energy",
            "Energy of the linear oscillator at rest.",
            (PL_IN,),
            (Arg("energy", (sp.Integer(0),), "[-]"),),
        ),
    ]
    free = settle.free_contact(
        [e.subs(S.a, 0) for e in (S.uh_d, u_dd)], S.LINEAR_STATE, (S.uh,), sum(energy), S.LINEAR_STATE
    )
    if free is None:
        raise AssertionError("the linear oscillator's free motion is not a linear free vibration")
    fns += free_contact_functions("linear", "linear_oscillator", XL_IN, PL_IN, free, "linear oscillator")
    spec = ModelSpec(
        "linear",
        "the linear elastic oscillator",
        tuple(str(e) for e in S.LINEAR_STATE),
        XL_IN.doc,
        None,
        tuple(str(e) for e in S.LINEAR_PARAMS),
        PL_IN.doc,
        kernels=dict(
            contact_rhs="linear_oscillator_rhs",
            contact_energy="linear_oscillator_energy",
            rest_energy="linear_oscillator_rest_energy",
            contact_matrix="linear_oscillator_contact_matrix",
            coordinate_reach="linear_oscillator_coordinate_reach",
        ),
        contact_guards=(),
        rocking_guards=(),
        impact={},
        full_contact_laws=(),
        contact_map="",
        energy_terms=("kinetic", "elastic"),
    )
    return fns, spec


#: The numbers of masses of the multi-mass models written into generated/ (n = 1 is `flexible`).
MULTI_MASS_COUNTS = (2, 3, 4)


def multi_mass_model_name(n: int) -> str:
    """The model table name of the n-mass structure.

    Parameters
    ----------
    n : int
        The number of masses.

    Returns
    -------
    str
        ``multi_mass_<n>``.
    """
    return f"multi_mass_{n}"


#: The laws whose energy change derive/ writes as minus a square over a positive (the closed forms
#: of derive.catalogue._flexible_energy_changes and of derive.multimass): `rigid` removes the velocity component
#: along the corner-to-mass line, `sticking` the vertical velocity. `momentum` can add energy and
#: `restitution` takes the user's r: neither is ever proved.
NON_POSITIVE_LAWS = ("rigid", "sticking")


def _proved_laws(laws, contact_law):
    """The laws under which the settled-demand certificate holds for a flexible model: those of
    NON_POSITIVE_LAWS, provided the map to full contact (that of ``contact_law``) is one too."""
    if contact_law not in NON_POSITIVE_LAWS:
        return ()
    return tuple(law for law in laws if law in NON_POSITIVE_LAWS)


def _multi_mass_settle(mm):
    """derive.settle's pieces of the n-mass structure, derived with gravity J as the symbol
    GRAVITY (short forms) and J substituted unexpanded at the end."""
    sym = mm.sym
    K = sym.stiffness_matrix()
    u = sp.Matrix(sym.uh)
    rocking, _ = multimass._positions(sym, S.s)
    potential = multimass.GRAVITY * sum(m * Y for m, (_, Y) in zip(sym.mu, rocking)) + (u.T * K * u)[0] / 2
    at_rest = {**dict.fromkeys(sym.uh_d, 0), S.th_d: 0}
    difference = sp.expand(potential.subs(multimass.GRAVITY, mm.gravity) - sum(mm.energy[1:]).subs(at_rest))
    if sp.expand(difference.subs(sp.sin(S.alpha) ** 2, 1 - sp.cos(S.alpha) ** 2)) != 0:
        raise AssertionError("the multi-mass potential is not the derived energy at rest")
    contact = (*sym.uh, *sym.uh_d)
    energy_above_rest = sum(mm.contact_energy) - sum(mm.contact_energy).subs(dict.fromkeys(contact, 0))
    guards = [g.subs(S.a, 0) for g in mm.compact["uplift_guards"]]
    pieces = settle.settle_pieces(potential, sym.uh, energy_above_rest, guards, contact)
    if pieces is None:
        raise AssertionError("the settled-demand certificate does not apply to the multi-mass model")

    def full(e):
        return e.subs(multimass.GRAVITY, mm.gravity)

    return settle.SettlePieces(
        tuple(full(v) for v in pieces.potential),
        tuple(full(v) for v in pieces.uplift_margin),
        tuple(tuple(full(q) for q in qs) for qs in pieces.minimiser),
    )


def _multi_mass(mm, laws):
    """The function specifications and the table of the n-mass structure (derive.multimass)."""
    sym, n = mm.sym, mm.sym.n
    name = multi_mass_model_name(n)
    module = "multimass"
    zero = sp.Integer(0)
    x_in = Arg(
        "x",
        sym.state,
        f"state (u_1/R .. u_{n}/R [-], theta [rad], their rates d/dtau [-]), "
        "tau = p t with p of the rigid body of the same masses, R its half diagonal",
    )
    p_in = Arg(
        "params",
        sym.params,
        f"(alpha [rad], m_i/M (i = 1..{n}), h_i/h_c, k_i/(M p^2), the damping matrix C/(M p) "
        "row by row, upper triangle) [-]",
    )
    clearance = mm.schur - (S.clearance_ratio * sp.sin(S.alpha)) ** 2
    guard_exprs, guards = rocking_guards(
        x_in,
        S.theta,
        S.th_d,
        extra=[
            (
                Guard(
                    "clearance",
                    "sum m_i/M (distance of mass i from the vertical through the pivot over R)^2 "
                    "less (clearance_ratio B/R)^2; det M is prod(m_i/M) times the sum",
                ),
                clearance,
            )
        ],
    )
    energy, contact_energy = mm.energy, mm.contact_energy
    fns = [
        FunctionSpec(
            module,
            f"{name}_rhs",
            f"d(x)/dtau of the {n}-mass structure rocking on corner s (the arrow mass matrix "
            "solved by its Schur complement), and the power over M R^2 p^3 of the ground "
            "motion and of the damping.",
            (x_in, S_IN, p_in, A_IN),
            (
                Arg("xdot", tuple(mm.kernel_form("rhs")), "d(x)/dtau [-]"),
                Arg("power", tuple(mm.kernel_form("power")), POWER_DOC),
            ),
        ),
        FunctionSpec(
            module,
            f"{name}_contact_rhs",
            f"d(x)/dtau of the {n}-mass structure in full contact: the linear shear building "
            "M u'' + C u' + K u = -M 1 ug'' (theta stays 0), and the powers.",
            (x_in, p_in, A_IN),
            (
                Arg("xdot", tuple(mm.kernel_form("contact_rhs")), "d(x)/dtau [-]"),
                Arg("power", tuple(mm.kernel_form("contact_power")), POWER_DOC),
            ),
        ),
        FunctionSpec(
            module,
            f"{name}_guards",
            "The guards of rocking on corner s: s theta (impact), overturning angle - s theta, "
            "s dtheta/dtau (peak) and the pivot clearance of the masses.",
            (x_in, S_IN, p_in, A_IN, LIM_IN),
            (Arg("guards", guard_exprs, "[-]"),),
        ),
        FunctionSpec(
            module,
            f"{name}_uplift_guards",
            "Vertical reaction over M g of the corner that lifts, in full contact: entry 0 for "
            "rocking on the right corner (the left corner lifts), entry 1 on the left.",
            (x_in, p_in, A_IN),
            (Arg("guards", tuple(mm.kernel_form("uplift_guards")), "[-]"),),
        ),
    ]
    impact = {}
    for law in laws:
        ud_plus, td_plus = mm.impact[law]
        full = mm.impact_full_contact[law]
        impact[law] = f"{name}_impact_{law}"
        fns.append(
            FunctionSpec(
                module,
                impact[law],
                f"Impact at theta = 0 under the `{law}` law ({mm.assumptions[law]}); the pre-impact "
                f"pivot is s, the new one -s{' (full contact)' if full else ''}; and the change of energy "
                "over M R^2 p^2.",
                (x_in, S_IN, p_in, R_IN),
                (
                    Arg("x_plus", (*sym.uh, zero, *ud_plus, td_plus), X_PLUS_DOC),
                    Arg("energy_change", (mm.impact_energy_change[law],), "E after - E before [-]"),
                ),
            )
        )
    fns += [
        FunctionSpec(
            module,
            f"{name}_impact_admissibility",
            "s_new dtheta/dtau after an impact: rocking on s_new goes on only where > 0.",
            (x_in, SNEW_IN),
            (Arg("admissibility", (S.s * S.th_d,), "[-]"),),
        ),
        FunctionSpec(
            module,
            f"{name}_return_estimate",
            "The rocking amplitude over alpha that the rigid body of the same masses (whose "
            "dimensionless equation is the point mass's, tau = p t) would reach from theta = 0 "
            "at the rate dtheta/dtau.",
            (x_in, p_in),
            (Arg("amplitude", (builder.point_mass_return_estimate(),), "[-]"),),
        ),
        FunctionSpec(
            module,
            f"{name}_energy",
            "Energies over M R^2 p^2 while rocking on corner s, in the frame of the ground.",
            (x_in, S_IN, p_in),
            (Arg("energy", tuple(energy), "(kinetic, gravitational, elastic) [-]"),),
        ),
        FunctionSpec(
            module,
            f"{name}_contact_energy",
            "Energies over M R^2 p^2 in full contact, in the frame of the ground.",
            (x_in, p_in),
            (Arg("energy", tuple(contact_energy), "(kinetic, gravitational, elastic) [-]"),),
        ),
        FunctionSpec(
            module,
            f"{name}_rest_energy",
            "Energy over M R^2 p^2 at rest in full contact.",
            (p_in,),
            (
                Arg(
                    "energy",
                    (sum(contact_energy).subs({**dict.fromkeys(sym.uh, 0), **dict.fromkeys(sym.uh_d, 0)}),),
                    "[-]",
                ),
            ),
        ),
        FunctionSpec(
            module,
            f"{name}_angular_momentum",
            "Angular momentum of the masses about the right and the left corner over M R^2 p, "
            "while rocking on corner s, in the frame of the ground.",
            (x_in, S_IN, p_in),
            (Arg("angular_momentum", tuple(mm.angular_momentum), "(right, left) [-]"),),
        ),
    ]
    contact = (*sym.uh, *sym.uh_d)
    free = settle.free_contact(
        [e.subs(S.a, 0) for e in mm.kernel_form("contact_rhs")],
        sym.state,
        (*sym.uh, S.theta),
        sum(contact_energy) - sum(contact_energy).subs(dict.fromkeys(contact, 0)),
        contact,
    )
    if free is None:
        raise AssertionError(f"the {n}-mass structure's full contact is not a linear free vibration")
    free = settle.FreeContact(tuple(e.subs(multimass.GRAVITY, mm.gravity) for e in free.matrix), free.reach)
    fns += settle_functions(module, name, x_in, p_in, _multi_mass_settle(mm), f"{n}-mass structure", free)
    spec = ModelSpec(
        name,
        f"the {n}-mass flexible rocking structure",
        tuple(str(e) for e in sym.state),
        x_in.doc,
        sym.state.index(S.theta),
        tuple(str(e) for e in sym.params),
        p_in.doc,
        kernels={
            **suffixed_kernels(name),
            "settle_potential": f"{name}_settle_potential",
            "uplift_margin": f"{name}_uplift_margin",
            "contact_matrix": f"{name}_contact_matrix",
            "coordinate_reach": f"{name}_coordinate_reach",
        },
        contact_guards=UPLIFT_GUARDS,
        rocking_guards=guards,
        impact=impact,
        full_contact_laws=tuple(law for law in laws if mm.impact_full_contact[law]),
        contact_map=f"{name}_impact_sticking",
        energy_terms=("kinetic", "gravitational", "elastic"),
        settle_laws=_proved_laws(laws, "sticking"),
        coefficient_laws=tuple(
            law for law in laws if any(sp.sympify(e).has(S.r) for e in (*mm.impact[law][0], mm.impact[law][1]))
        ),
    )
    return fns, spec


def _support(pulse):
    """(start, end) of a pulse in tau, from the condition of its acceleration's Piecewise."""
    condition = pulse.acceleration.args[0][1]
    parts = condition.args if isinstance(condition, sp.And) else (condition,)
    intervals = [sp.solve_univariate_inequality(c, excitation.tau, relational=False) for c in parts]
    start = sp.Max(*(i.start for i in intervals))
    end = sp.Min(*(i.end for i in intervals))
    if start.has(sp.oo, -sp.oo) or end.has(sp.oo, -sp.oo):
        raise AssertionError(f"the support of {pulse.name} is not bounded")
    return start, end


def _excitations():
    fns, specs = [], []
    for pulse in excitation.pulses():
        params = Arg("params", pulse.params, pulse.params_doc)
        kernel, support = f"excitation_{pulse.name}", f"excitation_{pulse.name}_support"
        fns += [
            FunctionSpec(
                "excitation",
                kernel,
                f"The {pulse.title}: ground acceleration over g and ground velocity over "
                f"g/p at tau = p t, zero outside the pulse.",
                (Arg("tau", (excitation.tau,), "tau = p t [-]"), params),
                (Arg("a", (pulse.acceleration,), "ug''/g [-]"), Arg("v", (pulse.velocity,), "ug' p/g [-]")),
            ),
            FunctionSpec(
                "excitation",
                support,
                f"Where the {pulse.title} acts: (start, end) in tau = p t, from the "
                f"condition of its Piecewise (the kinks at which steps must stop).",
                (params,),
                (Arg("support", _support(pulse), "(start, end) [-]"),),
            ),
        ]
        specs.append(
            ExcitationSpec(
                pulse.name, pulse.title, tuple(str(p) for p in pulse.params), pulse.params_doc, kernel, support
            )
        )
    return fns, tuple(specs)


@functools.lru_cache(maxsize=1)
def build() -> DerivedModel:
    """Run every derivation (tens of seconds); cached.

    Returns
    -------
    DerivedModel
        Every derived piece, the function specifications and the model tables.
    """
    dim = flexible.derive_dimensional()
    impacts = tuple(flexible.derive_impact_maps())
    laws = builder.LAWS
    if tuple(m.name for m in impacts) != laws:  # derived twice: derive.user's and derive.flexible's
        raise AssertionError(f"derive.flexible's impact laws are not {laws}")
    dl = flexible.derive_dimensionless(dim, list(impacts))
    housner = {name: rigid.derive_housner(name) for name in rigid.INERTIA_OVER_R2}
    lo = rigid.derive_linear_oscillator()
    multi = {n: multimass.derive(n) for n in MULTI_MASS_COUNTS}
    functions: list[FunctionSpec] = []
    models: list[ModelSpec] = []
    for fns, spec in [
        *(catalogue.written(name) for name in catalogue.NAMES),
        _linear(lo),
        *(_multi_mass(mm, laws) for mm in multi.values()),
    ]:
        functions += fns
        models.append(spec)
    coefficient_laws = coefficient_laws_of(models)
    pulse_fns, excitations = _excitations()
    return DerivedModel(
        dim,
        impacts,
        dl,
        housner,
        lo,
        tuple(functions + pulse_fns),
        tuple(models),
        excitations,
        laws,
        multi,
        coefficient_laws,
    )


def coefficient_laws_of(models: Sequence[ModelSpec]) -> tuple[str, ...]:
    """The laws that take the user's coefficient r, which every table must agree on (a law is one
    thing for every model): the union of the tables' ``coefficient_laws``, in the engine's order."""
    laws = builder.LAWS
    takes = {law: {law in m.coefficient_laws for m in models if law in m.impact} for law in laws}
    split = [law for law, values in takes.items() if len(values) > 1]
    if split:
        raise AssertionError(f"the tables disagree on whether {split} take a coefficient")
    return tuple(law for law in laws if True in takes[law])

"""The one symbolic model object: every derived piece, named, with fixed input orders.

``build()`` runs the derivations once and returns a :class:`DerivedModel`. Its
``functions`` are the specifications from which generated/ is written, and which
the tests evaluate against SymPy; its ``models`` and ``excitations`` are the tables
that tell the engine which function plays which part for each model (the state
layout, the kernels of each phase, the guards as data, the impact maps of each law),
so that the compiled engine holds no physics of its own. Nothing here integrates
anything numerically.

Every rocking model's table (the flexible structure, Housner's models, the n-mass towers) comes
from its Lagrangian definition in derive.catalogue, written by the one builder (derive.builder);
the independent derivations of derive/flexible.py, derive/rigid.py and derive/multimass.py are
kept for the tests and the LaTeX (tests/test_catalogue.py compares them with the tables). Only
the linear oscillator (``_linear``, which never rocks) is written here.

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

from . import builder, catalogue, excitation, flexible, rigid, settle
from . import symbols as S
from .mechanics import tidy
from .tables import (
    A_IN,
    POWER_DOC,
    Arg,
    ExcitationSpec,
    FunctionSpec,
    ModelSpec,
    free_contact_functions,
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


def _normal_form(pulse, support):
    """A pulse's normal form (derive.excitation.NormalForm) as the engine's data, checked on the
    formula: with tau = shift + s/rate, a/scale and the support in s depend on s and the shape
    parameters alone (AssertionError otherwise)."""
    form = pulse.normal_form
    s = sp.Dummy("s", real=True)
    scale = sp.Mul(*(p**e for p, e in form.scale))
    rate = sp.Mul(*(p**e for p, e in form.rate))
    shift = form.shift if form.shift is not None else sp.S.Zero
    allowed = {s, *form.shape}
    acc = pulse.acceleration.args[0][0]  # the pulse inside its support
    shaped = [sp.simplify(acc.subs(excitation.tau, shift + s / rate) / scale)]
    shaped += [sp.simplify(rate * (edge - shift)) for edge in support]
    for expr in shaped:
        if not expr.free_symbols <= allowed:
            raise AssertionError(
                f"the normal form of {pulse.name} does not hold: {expr} depends on more than the shape"
            )
    return {
        "scale": tuple((str(p), e) for p, e in form.scale),
        "rate": tuple((str(p), e) for p, e in form.rate),
        "shift": None if form.shift is None else str(form.shift),
        "shape": tuple(str(p) for p in form.shape),
    }


def _angles(pulse):
    """The angles of a pulse's acceleration inside its support: every argument of a sin or cos,
    each linear in tau. Returns (the angles, their rates d(angle)/dtau, the symbols cos and sin
    of each angle, the acceleration with those symbols for the cosines and sines); no angles for
    a pulse without trigonometric functions of tau."""
    acc = pulse.acceleration.args[0][0]
    arguments = sorted(
        {f.args[0] for f in acc.atoms(sp.sin, sp.cos) if f.args[0].has(excitation.tau)}, key=sp.default_sort_key
    )
    rates, trig, replace = [], [], {}
    for k, argument in enumerate(arguments):
        rate = sp.simplify(sp.diff(argument, excitation.tau))
        if rate.has(excitation.tau):
            raise AssertionError(f"{pulse.name}: the angle {argument} is not linear in tau")
        c, s = sp.symbols(f"cos_theta{k} sin_theta{k}", real=True)
        rates.append(rate)
        trig += [c, s]
        replace[sp.cos(argument)] = c
        replace[sp.sin(argument)] = s
    of_angles = acc.xreplace(replace)
    if any(f.args[0].has(excitation.tau) for f in of_angles.atoms(sp.sin, sp.cos)):
        raise AssertionError(f"{pulse.name}: a sin or cos of tau is left after its angles")
    condition = pulse.acceleration.args[0][1]
    return tuple(arguments), tuple(rates), tuple(trig), sp.Piecewise((of_angles, condition), (0, True))


def _excitations():
    fns, specs = [], []
    for pulse in excitation.pulses():
        params = Arg("params", pulse.params, pulse.params_doc)
        kernel, support = f"excitation_{pulse.name}", f"excitation_{pulse.name}_support"
        edges = _support(pulse)
        angles, rates, trig, acc_of_angles = _angles(pulse)
        n_angles = len(angles)
        names = [f"{kernel}_{part}" for part in ("rates", "trig", "of_angles")] if n_angles else ["", "", ""]
        tau_in = Arg("tau", (excitation.tau,), "tau = p t [-]")
        trig_doc = "(cos theta_k, sin theta_k) for each angle theta_k [-]"
        fns += [
            FunctionSpec(
                "excitation",
                kernel,
                f"The {pulse.title}: ground acceleration over g and ground velocity over "
                f"g/p at tau = p t, zero outside the pulse.",
                (tau_in, params),
                (Arg("a", (pulse.acceleration,), "ug''/g [-]"), Arg("v", (pulse.velocity,), "ug' p/g [-]")),
            ),
            FunctionSpec(
                "excitation",
                support,
                f"Where the {pulse.title} acts: (start, end) in tau = p t, from the "
                f"condition of its Piecewise (the kinks at which steps must stop).",
                (params,),
                (Arg("support", edges, "(start, end) [-]"),),
            ),
        ]
        if n_angles:
            fns += [
                FunctionSpec(
                    "excitation",
                    names[0],
                    f"The rates d(theta_k)/dtau of the {pulse.title}'s angles theta_k, every argument of a "
                    "sin or cos in its acceleration (each linear in tau).",
                    (params,),
                    (Arg("rates", rates, "d(theta_k)/dtau for each angle theta_k [-]"),),
                ),
                FunctionSpec(
                    "excitation",
                    names[1],
                    f"The cosines and sines of the {pulse.title}'s angles at tau = p t.",
                    (tau_in, params),
                    (Arg("trig", tuple(f(a) for a in angles for f in (sp.cos, sp.sin)), trig_doc),),
                ),
                FunctionSpec(
                    "excitation",
                    names[2],
                    f"The {pulse.title}'s ground acceleration over g at tau = p t from the cosines and "
                    "sines of its angles, zero outside the pulse (the engine moves the angles through a "
                    "step by angle addition).",
                    (tau_in, Arg("trig", trig, trig_doc), params),
                    (Arg("a", (acc_of_angles,), "ug''/g [-]"),),
                ),
            ]
        specs.append(
            ExcitationSpec(
                pulse.name,
                pulse.title,
                tuple(str(p) for p in pulse.params),
                pulse.params_doc,
                kernel,
                support,
                _normal_form(pulse, edges),
                *names,
                n_angles,
            )
        )
    return fns, tuple(specs)


@functools.lru_cache(maxsize=1)
def build() -> DerivedModel:
    """Run every derivation (about 2.5 minutes on two cores); cached.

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
    written = [catalogue.written(name) for name in catalogue.NAMES]
    # the linear oscillator after Housner's models: the engine numbers the models in this order
    written.insert(catalogue.NAMES.index("rectangular_block") + 1, _linear(lo))
    functions: list[FunctionSpec] = []
    models: list[ModelSpec] = []
    for fns, spec in written:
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

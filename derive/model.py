"""The one symbolic model object: every derived piece, named, with fixed input orders.

``build()`` runs the derivations once and returns a :class:`DerivedModel`. Its
``functions`` are the specifications from which generated/ is written, and which
the tests evaluate against SymPy; its ``models`` and ``excitations`` are the tables
that tell the engine which function plays which part for each model (the state
layout, the kernels of each phase, the guards as data, the impact maps of each law),
so that the compiled engine holds no physics of its own. Nothing here integrates
anything numerically.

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
from dataclasses import dataclass

import sympy as sp

from . import excitation, flexible, multimass, rigid, settle
from . import symbols as S
from .mechanics import reduce_pivot_sign, tidy


@dataclass(frozen=True)
class Arg:
    """One input or output vector of a generated function."""

    name: str
    entries: tuple  # symbols (inputs) or expressions (outputs), in order
    doc: str  # meaning and units of each entry


@dataclass(frozen=True)
class FunctionSpec:
    """A generated CasADi function: ``module.name(inputs) -> outputs``."""

    module: str
    name: str
    doc: str
    inputs: tuple
    outputs: tuple
    test_only: bool = False  # a derivation piece that tests and docs check; no engine kernel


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


# --- Model tables: what the engine reads ----------------------------------------

#: The guard kinds the engine's phase machine knows, and what each does when it fires.
GUARD_KINDS = {
    "uplift": "full contact ends: rocking starts on the guard's pivot",
    "impact": "theta returns to 0: the pivot switches and the law's impact map applies",
    "overturn": "|theta| passes the overturning angle: the run ends, flagged",
    "peak": "s theta' falls through 0: a maximum of |theta|, recorded exactly",
    "clearance": "the mass reaches the vertical through the pivot: the model ends (an error)",
}


@dataclass(frozen=True)
class Guard:
    """One event guard of a phase: the engine acts when its value falls from > 0 to <= 0.

    ``pivot`` is the corner an uplift guard starts rocking on (+1 right, -1 left). When
    ``state_index`` >= 0 the guard is s * x[state_index] (the pivot sign times one entry of
    the state), which the engine reads straight off the dense output.
    """

    kind: str
    doc: str
    pivot: int = 0
    state_index: int = -1


@dataclass(frozen=True)
class ModelSpec:
    """What the engine needs to know of one model, all of it data.

    The state is x = (q, q'), the generalised coordinates then their rates, each
    dimensionless; ``theta_index`` is the entry of x that is the rocking angle (None for a
    model that never rocks). ``kernels`` names the generated function of each role (see the
    module docstring), ``impact`` the map of each law, and ``contact_map`` the map used when
    the structure goes to full contact (an inadmissible impact, rocking that never developed).
    """

    name: str
    title: str
    state: tuple  # names of the entries of x, in order
    state_doc: str
    theta_index: object  # int or None
    params: tuple  # names of the entries of params, in order
    params_doc: str
    kernels: dict  # role -> generated function name
    contact_guards: tuple  # Guard entries of the contact_guards kernel's output, in order
    rocking_guards: tuple  # the same for rocking_guards
    impact: dict  # law -> generated function name
    full_contact_laws: tuple
    contact_map: str
    energy_terms: tuple  # names of the entries of the energy kernels
    #: the laws under which the settled-demand certificate holds: their impact maps, and the
    #: contact map, provably never add energy (derive.settle; empty: the model never settles)
    settle_laws: tuple = ()

    @property
    def n_coordinates(self) -> int:
        """The number of generalised coordinates (half the state) [-]."""
        return len(self.state) // 2

    def functions(self) -> tuple[str, ...]:
        """Every generated function the engine calls for this model."""
        return tuple(self.kernels.values()) + tuple(self.impact.values())


@dataclass(frozen=True)
class ExcitationSpec:
    """A pulse with a closed form: its kernel (a, v at tau) and its support (start, end)."""

    name: str
    title: str
    params: tuple
    params_doc: str
    kernel: str
    support: str


# --- Inputs shared by the generated functions ------------------------------------
X_IN = Arg("x", S.STATE, "state (u/R0 [-], theta [rad], d(u/R0)/dtau [-], dtheta/dtau [-]), tau = p t")
S_IN = Arg("s", (S.s,), "pivot sign: +1 rocking on the right corner, -1 on the left [-]")
SNEW_IN = Arg("s_new", (S.s,), "the new pivot sign [-]")
P_IN = Arg("params", S.PARAMS, "(alpha [rad], omega_n/p [-], zeta [-])")
A_IN = Arg("a", (S.a,), "ground acceleration ug''/g [-]")
R_IN = Arg("r", (S.r,), "coefficient of restitution on the rotation rate, used by `restitution` only [-]")
LIM_IN = Arg(
    "limits",
    (S.theta_over, S.clearance_ratio),
    "(overturning angle [rad], least distance of the mass from the vertical through the pivot over B [-])",
)
THM_IN = Arg("theta_m", (S.theta,), "the largest |theta| so far, theta_m >= 0 [rad]")
XR_IN = Arg("x", S.RIGID_STATE, "state (theta [rad], dtheta/dtau [-]), tau = p t with the model's own p")
AL_IN = Arg("params", (S.alpha,), "(alpha [rad],)")
XL_IN = Arg("x", S.LINEAR_STATE, "state (u p^2/g [-], du/dtau p^2/g [-]), tau = p t")
PL_IN = Arg("params", S.LINEAR_PARAMS, "(omega_n/p [-], zeta [-])")

POWER_DOC = "(ground, damping) [-]"
X_PLUS_DOC = (
    "the state after the impact, same order as x; theta is 0 and, after a full-contact law, so is the rotation rate"
)


def _rocking_guards(x_in, theta, rate, extra=()):
    """The guards of rocking on corner s: impact, overturning, peak (and the model's own)."""
    i_theta, i_rate = x_in.entries.index(theta), x_in.entries.index(rate)
    exprs = [S.s * theta, S.theta_over - S.s * theta, S.s * rate] + [e for _, e in extra]
    guards = (
        Guard("impact", "s theta: theta returns to 0", state_index=i_theta),
        Guard("overturn", "overturning angle - s theta"),
        Guard("peak", "s dtheta/dtau: a maximum of |theta|", state_index=i_rate),
        *(g for g, _ in extra),
    )
    return tuple(exprs), guards


UPLIFT_GUARDS = (
    Guard("uplift", "reaction of the left corner: rocking starts on the right", pivot=1),
    Guard("uplift", "reaction of the right corner: rocking starts on the left", pivot=-1),
)


def _return_estimate(point_mass):
    """theta_max/alpha that a rigid point mass leaving theta = 0 at rate th_d would reach.

    From its energy: cos(alpha - theta_1) = E(theta = 0, th_d) at the peak theta_1 (1 where
    the rate suffices to reach the vertical through the pivot).
    """
    e0 = sp.expand(sum(point_mass.energy).subs({S.theta: 0, S.s: 1}))
    theta_1 = S.alpha - sp.acos(e0)
    gravitational = point_mass.energy[1].subs({S.s: 1, S.theta: theta_1})
    if sp.simplify(gravitational - e0) != 0:
        raise AssertionError("the reachable amplitude does not follow from the point-mass energy")
    return sp.Piecewise((1, e0 >= 1), (theta_1 / S.alpha, True))


def _energy_change(energy, x_minus_subs, x_plus_subs, contact_energy=None):
    """E(after) - E(before) of an impact at theta = 0, reduced with s^2 = 1."""
    before = sum(energy).subs(S.theta, 0)
    after_energy = contact_energy if contact_energy is not None else energy.subs(S.s, -S.s)
    after = sum(after_energy).subs(S.theta, 0).subs(x_plus_subs, simultaneous=True)
    return tidy(reduce_pivot_sign(sp.expand(after - before.subs(x_minus_subs))))


def _flexible_energy_changes(dl):
    """Energy change over g R0 of the laws whose sign is proved, in the form that shows it.

    With v- the pre-impact mass velocity and d the line from the new corner to the mass (over
    R0 p and R0): `rigid` removes the component of v- along d, -(v-.d)^2 / (2 d.d) <= 0;
    `sticking` destroys the vertical velocity, -(u/R0 - s sin alpha)^2 th_d^2 / 2 <= 0;
    `momentum` is -(positive factor) x (the derived indicator).
    """
    sa, ca_ = sp.sin(S.alpha), sp.cos(S.alpha)
    v = sp.Matrix([S.uh_d + ca_ * S.th_d, -(S.uh - S.s * sa) * S.th_d])
    d = sp.Matrix([S.uh + S.s * sa, ca_])
    return {
        "rigid": -(v.dot(d) ** 2) / (2 * d.dot(d)),
        "sticking": -((S.uh - S.s * sa) ** 2) * S.th_d**2 / 2,
        "momentum": -2 * sa * ca_ / (ca_**2 + (S.uh + S.s * sa) ** 2) * dl.momentum_gain_indicator,
    }


SETTLE_POTENTIAL_DOC = (
    "(on the right corner at theta = theta_m, on the left at theta = -theta_m): the least "
    "potential energy over the flexible coordinates [-]"
)


def _settle_functions(module, prefix, x_in, p_in, pieces, what, free=None):
    """The two kernels of the settled-demand certificate (derive.settle) of one model, and the
    two of its free vibration in full contact where ``free`` (a settle.FreeContact) is given."""
    fns = [
        FunctionSpec(
            module,
            f"{prefix}_settle_potential",
            f"The least potential energy of the {what} over its flexible coordinates with "
            "|theta| = theta_m, on each corner (derive.settle): while the energy is below both, "
            "|theta| can never again reach theta_m once the energy cannot grow.",
            (THM_IN, p_in),
            (Arg("potential", pieces.potential, SETTLE_POTENTIAL_DOC),),
        ),
        _uplift_margin_function(module, prefix, x_in, p_in, pieces.uplift_margin, what),
    ]
    return fns + (_free_contact_functions(module, prefix, x_in, p_in, free, what) if free is not None else [])


def _uplift_margin_function(module, prefix, x_in, p_in, margins, what):
    """The kernel of the uplift margins (derive.settle.uplift_margins) of one model."""
    return FunctionSpec(
        module,
        f"{prefix}_uplift_margin",
        f"For each uplift guard of the {what} in full contact with the ground at rest, "
        "1 - sqrt(2 E_el G P^-1 G^T) / c0 (derive.settle): where > 0 that guard cannot "
        "reach 0 while the energy above rest does not grow.",
        (x_in, p_in),
        (Arg("margin", margins, "(one per uplift guard) [-]"),),
    )


def _free_contact_functions(module, prefix, x_in, p_in, free, what):
    """The two kernels of the free vibration in full contact (derive.settle.free_contact)."""
    return [
        FunctionSpec(
            module,
            f"{prefix}_contact_matrix",
            f"The constant matrix A of the {what} in full contact with the ground at rest, "
            "d(x)/dtau = A x (derive.settle.free_contact): the engine's closed-form free "
            "vibration.",
            (p_in,),
            (Arg("matrix", free.matrix, "A, row by row over the state [-]"),),
        ),
        FunctionSpec(
            module,
            f"{prefix}_coordinate_reach",
            f"For each coordinate of the {what} in full contact, the largest |q_i| over the "
            "ellipsoid of its energy above rest (derive.settle.free_contact): q_i never "
            "exceeds it again while that energy does not grow.",
            (x_in, p_in),
            (Arg("reach", free.reach, "(one per coordinate, in the units of x) [-]"),),
        ),
    ]


def _never_gains(d_e, kinetic, rates):
    """Whether an impact's energy change d_e is provably <= 0: d_e = (rho^2 - 1) kinetic with rho
    free of the state and rho^2 <= 1 for alpha in [0, pi/2], or for the user's r in [0, 1] (the
    range rocking.ImpactLaw accepts) (the rigid models: the law scales the rate by rho)."""
    ratio = sp.cancel(d_e / kinetic) if kinetic != 0 else None
    if ratio is None or ratio.has(*rates):
        return False
    free = ratio.free_symbols
    if free <= {S.alpha}:
        return bool(sp.maximum(ratio, S.alpha, sp.Interval(0, sp.pi / 2)) <= 0)
    if free == {S.r}:
        return bool(sp.maximum(ratio, S.r, sp.Interval(0, 1)) <= 0)
    return False


def _flexible(dl, laws, point_mass):
    x, zero = S.STATE, sp.Integer(0)
    clearance = sp.sin(S.alpha) - S.s * S.uh  # horizontal distance of the mass from the pivot / R0
    guard_exprs, guards = _rocking_guards(
        X_IN,
        S.theta,
        S.th_d,
        extra=[
            (
                Guard(
                    "clearance",
                    "distance of the mass from the vertical through the pivot, less "
                    "clearance_ratio B (over R0); det M is the square of that distance",
                ),
                clearance - S.clearance_ratio * sp.sin(S.alpha),
            )
        ],
    )
    contact_energy = dl.contact_energy
    fns = [
        FunctionSpec(
            "flexible",
            "flexible_mass_matrix",
            "Mass matrix M of M q'' = F while rocking on corner s, q = (u/R0, theta), "
            "row 1 over R0 p^2 and row 2 over R0^2 p^2.",
            (X_IN, S_IN, P_IN),
            (Arg("M", tuple(dl.mass_matrix), "M row by row [-]"),),
            True,
        ),
        FunctionSpec(
            "flexible",
            "flexible_forcing",
            "Forcing F of M q'' = F while rocking on corner s.",
            (X_IN, S_IN, P_IN, A_IN),
            (Arg("F", tuple(dl.forcing), "F [-]"),),
            True,
        ),
        FunctionSpec(
            "flexible",
            "flexible_rhs",
            "d(x)/dtau while rocking on corner s (M q'' = F solved by its adjugate), and "
            "the power over g R0 p of the ground motion (-ug'' X_rel') and of the damping "
            "(2 zeta omega_n u'^2).",
            (X_IN, S_IN, P_IN, A_IN),
            (Arg("xdot", tuple(dl.rhs), "d(x)/dtau [-]"), Arg("power", tuple(dl.power), POWER_DOC)),
        ),
        FunctionSpec(
            "flexible",
            "flexible_contact_rhs",
            "d(x)/dtau in full contact: the linear oscillator u'' + 2 zeta omega_n u' + "
            "omega_n^2 u = -ug'' (theta stays 0), and the powers.",
            (X_IN, P_IN, A_IN),
            (
                Arg("xdot", (S.uh_d, zero, dl.contact_rhs[1], zero), "d(x)/dtau [-]"),
                Arg("power", tuple(dl.contact_power), POWER_DOC),
            ),
        ),
        FunctionSpec(
            "flexible",
            "flexible_guards",
            "The guards of rocking on corner s: s theta (impact), overturning angle - s "
            "theta, s dtheta/dtau (peak) and the pivot clearance.",
            (X_IN, S_IN, P_IN, A_IN, LIM_IN),
            (Arg("guards", guard_exprs, "[-]"),),
        ),
        FunctionSpec(
            "flexible",
            "flexible_uplift_guards",
            "Vertical reaction over g of the corner that lifts, in full contact: entry 0 "
            "for rocking on the right corner (the left corner lifts), entry 1 for rocking "
            "on the left. Uplift when an entry falls to 0 from above.",
            (X_IN, P_IN, A_IN),
            (Arg("guards", tuple(dl.uplift_guards), "[-]"),),
        ),
    ]
    energy = dl.energy
    impact = {}
    closed = _flexible_energy_changes(dl)
    for law in laws:
        ud_plus, td_plus = dl.impact[law]
        full = dl.impact_full_contact[law]
        plus = {S.uh_d: ud_plus, S.th_d: td_plus}
        d_e = _energy_change(energy, {}, plus, contact_energy if full else None)
        if law in closed:  # the proved form, whose sign shows without cancellation
            if tidy(reduce_pivot_sign(sp.together(closed[law] - d_e))) != 0:
                raise AssertionError(f"the energy change of the {law!r} law is not {closed[law]}")
            d_e = closed[law]
        impact[law] = f"flexible_impact_{law}"
        fns.append(
            FunctionSpec(
                "flexible",
                impact[law],
                f"Impact at theta = 0 under the `{law}` law; the pre-impact pivot is s, the new one "
                f"-s{' (full contact)' if full else ''}; and the change of energy over g R0.",
                (X_IN, S_IN, P_IN, R_IN),
                (
                    Arg("x_plus", (S.uh, zero, ud_plus, td_plus), X_PLUS_DOC),
                    Arg("energy_change", (d_e,), "E after - E before [-]"),
                ),
            )
        )
    fns += [
        FunctionSpec(
            "flexible",
            "flexible_impact_admissibility",
            "s_new dtheta/dtau after an impact: rocking on the new pivot s_new is "
            "admissible only where this is > 0 (else the lifted corner would be driven "
            "into the ground).",
            (X_IN, SNEW_IN),
            (Arg("admissibility", (S.s * S.th_d,), "[-]"),),
        ),
        FunctionSpec(
            "flexible",
            "flexible_return_estimate",
            "The rocking amplitude over alpha that a rigid point mass of the same p and "
            "alpha would reach from theta = 0 at the rate dtheta/dtau: the engine returns "
            "to full contact after an impact when it is below the return ratio.",
            (X_IN, P_IN),
            (Arg("amplitude", (_return_estimate(point_mass),), "[-]"),),
        ),
        FunctionSpec(
            "flexible",
            "flexible_momentum_energy_gain",
            "theta'- [u'- (B + s u) + B H theta'-] over (R0 p)^2 at theta = 0: the "
            "`momentum` law adds energy exactly where this is < 0 (derived in "
            "derive.flexible.momentum_energy_gain_indicator).",
            (X_IN, S_IN, P_IN),
            (Arg("indicator", (dl.momentum_gain_indicator,), "[-]"),),
            True,
        ),
        FunctionSpec(
            "flexible",
            "flexible_energy",
            "Energies over g R0 while rocking on corner s, in the frame of the ground.",
            (X_IN, S_IN, P_IN),
            (Arg("energy", tuple(energy), "(kinetic, gravitational g Y, elastic) [-]"),),
        ),
        FunctionSpec(
            "flexible",
            "flexible_contact_energy",
            "Energies over g R0 in full contact, in the frame of the ground.",
            (X_IN, P_IN),
            (Arg("energy", tuple(contact_energy), "(kinetic, gravitational g H, elastic) [-]"),),
        ),
        FunctionSpec(
            "flexible",
            "flexible_rest_energy",
            "Energy over g R0 at rest in full contact.",
            (P_IN,),
            (Arg("energy", (tidy(sum(contact_energy).subs({S.uh: 0, S.uh_d: 0})),), "[-]"),),
        ),
        FunctionSpec(
            "flexible",
            "flexible_angular_momentum",
            "Angular momentum of the mass about the right and the left corner over "
            "R0^2 p, while rocking on corner s, in the frame of the ground.",
            (X_IN, S_IN, P_IN),
            (Arg("angular_momentum", tuple(dl.angular_momentum), "(right, left) [-]"),),
        ),
    ]
    pieces = settle.settle_pieces(
        sum(energy[1:]).subs({S.uh_d: 0, S.th_d: 0}),
        (S.uh,),
        sum(contact_energy) - sum(contact_energy).subs({S.uh: 0, S.uh_d: 0}),
        [g.subs(S.a, 0) for g in dl.uplift_guards],
        S.CONTACT_STATE,
    )
    if pieces is None:
        raise AssertionError("the settled-demand certificate does not apply to the flexible model")
    free = settle.free_contact(
        [e.subs(S.a, 0) for e in (S.uh_d, zero, dl.contact_rhs[1], zero)],
        S.STATE,
        (S.uh, S.theta),
        sum(contact_energy) - sum(contact_energy).subs({S.uh: 0, S.uh_d: 0}),
        S.CONTACT_STATE,
    )
    if free is None:
        raise AssertionError("the flexible model's full contact is not a linear free vibration")
    fns += _settle_functions("flexible", "flexible", X_IN, P_IN, pieces, "flexible structure", free)
    spec = ModelSpec(
        "flexible",
        "the flexible rocking structure of the paper",
        tuple(str(e) for e in x),
        X_IN.doc,
        x.index(S.theta),
        tuple(str(e) for e in S.PARAMS),
        P_IN.doc,
        kernels=dict(
            rocking_rhs="flexible_rhs",
            contact_rhs="flexible_contact_rhs",
            rocking_energy="flexible_energy",
            contact_energy="flexible_contact_energy",
            rest_energy="flexible_rest_energy",
            rocking_guards="flexible_guards",
            contact_guards="flexible_uplift_guards",
            admissibility="flexible_impact_admissibility",
            return_estimate="flexible_return_estimate",
            angular_momentum="flexible_angular_momentum",
            settle_potential="flexible_settle_potential",
            uplift_margin="flexible_uplift_margin",
            contact_matrix="flexible_contact_matrix",
            coordinate_reach="flexible_coordinate_reach",
        ),
        contact_guards=UPLIFT_GUARDS,
        rocking_guards=guards,
        impact=impact,
        full_contact_laws=tuple(law for law in laws if dl.impact_full_contact[law]),
        contact_map="flexible_impact_sticking",
        energy_terms=("kinetic", "gravitational", "elastic"),
        settle_laws=_proved_laws(laws, "sticking"),
    )
    return fns, spec


def _housner(name, m, laws):
    what = name.replace("_", " ")
    prefix = f"housner_{name}"
    zero = sp.Integer(0)
    guard_exprs, guards = _rocking_guards(XR_IN, S.theta, S.th_d)
    contact_energy = sp.Matrix(list(m.energy)).subs({S.theta: 0, S.th_d: 0})
    fns = [
        FunctionSpec(
            "housner",
            f"{prefix}_rhs",
            f"d(x)/dtau of Housner's {what} rocking on corner s; tau = p t with "
            f"p^2 = {m.p_squared}; and the power of the ground motion over m g R p "
            f"(-ug'' times the horizontal velocity of the centre of mass; no damping).",
            (XR_IN, S_IN, AL_IN, A_IN),
            (Arg("xdot", tuple(m.rhs), "d(x)/dtau [-]"), Arg("power", (m.ground_power, zero), POWER_DOC)),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_contact_rhs",
            f"d(x)/dtau of the {what} at rest in full contact (nothing moves).",
            (XR_IN, AL_IN, A_IN),
            (Arg("xdot", (zero, zero), "d(x)/dtau [-]"), Arg("power", (zero, zero), POWER_DOC)),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_guards",
            f"The guards of the {what} rocking on corner s: s theta (impact), overturning "
            f"angle - s theta, s dtheta/dtau (peak).",
            (XR_IN, S_IN, AL_IN, A_IN, LIM_IN),
            (Arg("guards", guard_exprs, "[-]"),),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_uplift_guards",
            f"Reaction over g of the corner that lifts, {what} at rest: entry 0 for "
            f"rocking on the right corner, entry 1 on the left.",
            (XR_IN, AL_IN, A_IN),
            (Arg("guards", tuple(m.uplift_guards), "[-]"),),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_restitution",
            f"Housner's coefficient of restitution theta'+/theta'- of the {what} "
            f"(angular momentum about the new corner).",
            (AL_IN,),
            (Arg("r", (m.restitution,), "[-]"),),
            True,
        ),
    ]
    # rigid and momentum: Housner's angular momentum about the new corner; sticking: the
    # block lands on both corners and stays; restitution: the user's r.
    rates = {
        "rigid": m.restitution * S.th_d,
        "momentum": m.restitution * S.th_d,
        "sticking": zero,
        "restitution": S.r * S.th_d,
    }
    impact, _energy_of_law = {}, {}
    for law in laws:
        impact[law] = f"{prefix}_impact_{law}"
        d_e = _energy_of_law[law] = _energy_change(
            m.energy, {}, {S.th_d: rates[law]}, contact_energy if law == "sticking" else None
        )
        fns.append(
            FunctionSpec(
                "housner",
                impact[law],
                f"Impact of the {what} at theta = 0 under the `{law}` law; the pre-impact pivot is "
                f"s, the new one -s{' (full contact)' if law == 'sticking' else ''}; and the change "
                f"of energy over m g R.",
                (XR_IN, S_IN, AL_IN, R_IN),
                (Arg("x_plus", (zero, rates[law]), X_PLUS_DOC), Arg("energy_change", (d_e,), "E after - E before [-]")),
            )
        )
    fns += [
        FunctionSpec(
            "housner",
            f"{prefix}_impact_admissibility",
            "s_new dtheta/dtau after an impact: rocking on s_new goes on only where > 0.",
            (XR_IN, SNEW_IN),
            (Arg("admissibility", (S.s * S.th_d,), "[-]"),),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_return_estimate",
            f"The rocking amplitude over alpha the {what} reaches from theta = 0 at the "
            f"rate dtheta/dtau (its dimensionless equation is the point mass's).",
            (XR_IN, AL_IN),
            (Arg("amplitude", (_return_estimate(m),), "[-]"),),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_energy",
            f"Energies of the {what} over m g R while rocking on corner s.",
            (XR_IN, S_IN, AL_IN),
            (Arg("energy", tuple(m.energy), "(kinetic, gravitational) [-]"),),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_contact_energy",
            f"Energies of the {what} over m g R at rest in full contact.",
            (XR_IN, AL_IN),
            (Arg("energy", tuple(contact_energy), "(kinetic, gravitational) [-]"),),
        ),
        FunctionSpec(
            "housner",
            f"{prefix}_rest_energy",
            f"Energy of the {what} over m g R at rest in full contact.",
            (AL_IN,),
            (Arg("energy", (tidy(sum(contact_energy)),), "[-]"),),
        ),
    ]
    pieces = settle.settle_pieces(m.energy[1], (), sp.Integer(0), [g.subs(S.a, 0) for g in m.uplift_guards], ())
    if pieces is None:
        raise AssertionError(f"the settled-demand certificate does not apply to the {what}")
    free = settle.free_contact((zero, zero), S.RIGID_STATE, (S.theta,), sp.Integer(0), ())
    fns += _settle_functions("housner", prefix, XR_IN, AL_IN, pieces, what, free)
    kinetic = m.energy[0]
    never_gains = {law: _never_gains(_energy_of_law[law], kinetic, (S.th_d,)) for law in laws}
    spec = ModelSpec(
        name,
        f"Housner's {what}",
        tuple(str(e) for e in S.RIGID_STATE),
        XR_IN.doc,
        0,
        ("alpha",),
        AL_IN.doc,
        kernels=dict(
            rocking_rhs=f"{prefix}_rhs",
            contact_rhs=f"{prefix}_contact_rhs",
            rocking_energy=f"{prefix}_energy",
            contact_energy=f"{prefix}_contact_energy",
            rest_energy=f"{prefix}_rest_energy",
            rocking_guards=f"{prefix}_guards",
            contact_guards=f"{prefix}_uplift_guards",
            admissibility=f"{prefix}_impact_admissibility",
            return_estimate=f"{prefix}_return_estimate",
            settle_potential=f"{prefix}_settle_potential",
            uplift_margin=f"{prefix}_uplift_margin",
            contact_matrix=f"{prefix}_contact_matrix",
            coordinate_reach=f"{prefix}_coordinate_reach",
        ),
        contact_guards=UPLIFT_GUARDS,
        rocking_guards=guards,
        impact=impact,
        full_contact_laws=("sticking",),
        contact_map=f"{prefix}_impact_sticking",
        energy_terms=("kinetic", "gravitational"),
        settle_laws=tuple(law for law in laws if never_gains[law]) if never_gains["sticking"] else (),
    )
    return fns, spec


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
    fns += _free_contact_functions("linear", "linear_oscillator", XL_IN, PL_IN, free, "linear oscillator")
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


#: The kernel of each role of the models whose generated functions are named ``<model>_<suffix>``
#: by phase-free suffixes (the multi-mass and the user-defined models): role -> suffix.
SUFFIX_OF_ROLE = {
    "rocking_rhs": "rhs",
    "contact_rhs": "contact_rhs",
    "rocking_energy": "energy",
    "contact_energy": "contact_energy",
    "rest_energy": "rest_energy",
    "rocking_guards": "guards",
    "contact_guards": "uplift_guards",
    "admissibility": "impact_admissibility",
    "return_estimate": "return_estimate",
    "angular_momentum": "angular_momentum",
}


def suffixed_kernels(name: str) -> dict[str, str]:
    """The ``kernels`` of a ModelSpec whose functions are ``<name>_<suffix>`` (:data:`SUFFIX_OF_ROLE`)."""
    return {role: f"{name}_{suffix}" for role, suffix in SUFFIX_OF_ROLE.items()}


#: The laws whose energy change derive/ writes as minus a square over a positive (the closed forms
#: of _flexible_energy_changes and of derive.multimass): `rigid` removes the velocity component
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


def _multi_mass(mm, laws, point_mass):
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
    guard_exprs, guards = _rocking_guards(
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
            (Arg("amplitude", (_return_estimate(point_mass),), "[-]"),),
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
    fns += _settle_functions(module, name, x_in, p_in, _multi_mass_settle(mm), f"{n}-mass structure", free)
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
    laws = tuple(m.name for m in impacts)
    dl = flexible.derive_dimensionless(dim, list(impacts))
    housner = {name: rigid.derive_housner(name) for name in rigid.INERTIA_OVER_R2}
    lo = rigid.derive_linear_oscillator()
    multi = {n: multimass.derive(n) for n in MULTI_MASS_COUNTS}
    functions, models = [], []
    for fns, spec in [
        _flexible(dl, laws, housner["point_mass"]),
        *(_housner(name, m, laws) for name, m in housner.items()),
        _linear(lo),
        *(_multi_mass(mm, laws, housner["point_mass"]) for mm in multi.values()),
    ]:
        functions += fns
        models.append(spec)
    pulse_fns, excitations = _excitations()
    return DerivedModel(
        dim, impacts, dl, housner, lo, tuple(functions + pulse_fns), tuple(models), excitations, laws, multi
    )

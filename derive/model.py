"""The one symbolic model object: every derived piece, named, with fixed input orders.

``build()`` runs the derivations once and returns a :class:`DerivedModel`. Its
``functions`` are the specifications from which generated/ is written, and which
the tests evaluate against SymPy; nothing here integrates anything numerically.
"""

import functools
from dataclasses import dataclass

import sympy as sp

from . import excitation, flexible, rigid
from . import symbols as S


@dataclass(frozen=True)
class Arg:
    """One input or output vector of a generated function."""

    name: str
    entries: tuple   # symbols (inputs) or expressions (outputs), in order
    doc: str         # meaning and units of each entry


@dataclass(frozen=True)
class FunctionSpec:
    """A generated CasADi function: ``module.name(inputs) -> outputs``."""

    module: str
    name: str
    doc: str
    inputs: tuple
    outputs: tuple


@dataclass(frozen=True)
class DerivedModel:
    """Everything derive/ produces, with the derivation objects kept for tests and LaTeX."""

    dimensional: flexible.DimensionalFlexible
    impact_maps: tuple
    dimensionless: flexible.DimensionlessFlexible
    housner: dict
    linear_oscillator: rigid.LinearOscillator
    functions: tuple


# --- Inputs shared by the flexible functions ----------------------------------
X_IN = Arg("x", S.STATE,
           "state (u/R0 [-], theta [rad], d(u/R0)/dtau [-], dtheta/dtau [-]), tau = p t")
S_IN = Arg("s", (S.s,), "pivot sign: +1 rocking on the right corner, -1 on the left [-]")
P_IN = Arg("params", S.PARAMS, "(alpha [rad], omega_n/p [-], zeta [-])")
A_IN = Arg("a", (S.a,), "ground acceleration ug''/g [-]")
R_IN = Arg("r", (S.r,), "coefficient of restitution on the rotation rate, used by `restitution` only [-]")
XC_IN = Arg("x", S.CONTACT_STATE, "full-contact state (u/R0 [-], d(u/R0)/dtau [-])")
XR_IN = Arg("x", S.RIGID_STATE, "state (theta [rad], dtheta/dtau [-]), tau = p t with the model's own p")
AL_IN = Arg("params", (S.alpha,), "(alpha [rad],)")


def _flexible_functions(dl):
    state_dims = ("the state after the impact, same order as x; theta is set to 0 and, after a "
                  "full-contact law, the rotation rate to 0")
    fns = [
        FunctionSpec("flexible", "flexible_mass_matrix",
                     "Mass matrix M of M q'' = F while rocking on corner s, q = (u/R0, theta), "
                     "row 1 over R0 p^2 and row 2 over R0^2 p^2.",
                     (X_IN, S_IN, P_IN), (Arg("M", tuple(dl.mass_matrix), "M row by row [-]"),)),
        FunctionSpec("flexible", "flexible_forcing",
                     "Forcing F of M q'' = F while rocking on corner s.",
                     (X_IN, S_IN, P_IN, A_IN), (Arg("F", tuple(dl.forcing), "F [-]"),)),
        FunctionSpec("flexible", "flexible_rhs",
                     "d(x)/dtau while rocking on corner s (M q'' = F solved by its adjugate).",
                     (X_IN, S_IN, P_IN, A_IN), (Arg("xdot", tuple(dl.rhs), "d(x)/dtau [-]"),)),
        FunctionSpec("flexible", "flexible_pivot_clearance",
                     "sin(alpha) - s u/R0: horizontal distance of the mass from the pivot over R0; "
                     "det M is its square, so the model ends where it reaches 0.",
                     (X_IN, S_IN, P_IN),
                     (Arg("clearance", (sp.sin(S.alpha) - S.s * S.uh,), "[-]"),)),
        FunctionSpec("flexible", "flexible_contact_rhs",
                     "d(x)/dtau in full contact: the linear oscillator u'' + 2 zeta omega_n u' + "
                     "omega_n^2 u = -ug''.",
                     (XC_IN, P_IN, A_IN), (Arg("xdot", tuple(dl.contact_rhs), "d(x)/dtau [-]"),)),
        FunctionSpec("flexible", "flexible_uplift_guards",
                     "Vertical reaction over g of the corner that lifts, in full contact: entry 0 "
                     "for rocking on the right corner (the left corner lifts), entry 1 for rocking "
                     "on the left. Uplift when an entry falls to 0 from above.",
                     (XC_IN, P_IN), (Arg("guards", tuple(dl.uplift_guards), "[-]"),)),
    ]
    for law, (ud_plus, td_plus) in dl.impact.items():
        fns.append(FunctionSpec(
            "flexible", f"flexible_impact_{law}",
            f"Impact at theta = 0 under the `{law}` law; the pre-impact pivot is s, the new one "
            f"-s{' (full contact)' if dl.impact_full_contact[law] else ''}.",
            (X_IN, S_IN, P_IN, R_IN),
            (Arg("x_plus", (S.uh, sp.Integer(0), ud_plus, td_plus), state_dims),)))
    fns += [
        FunctionSpec("flexible", "flexible_impact_admissibility",
                     "s_new dtheta/dtau after an impact: rocking on the new pivot s_new is "
                     "admissible only where this is > 0 (else the lifted corner would be driven "
                     "into the ground).",
                     (X_IN, Arg("s_new", (S.s,), "the new pivot sign [-]")),
                     (Arg("admissibility", (S.s * S.th_d,), "[-]"),)),
        FunctionSpec("flexible", "flexible_momentum_energy_gain",
                     "theta'- [u'- (B + s u) + B H theta'-] over (R0 p)^2 at theta = 0: the "
                     "`momentum` law adds energy exactly where this is < 0 (derived in "
                     "derive.flexible.momentum_energy_gain_indicator).",
                     (X_IN, S_IN, P_IN),
                     (Arg("indicator", (dl.momentum_gain_indicator,), "[-]"),)),
        FunctionSpec("flexible", "flexible_energy",
                     "Energies over g R0 while rocking on corner s, in the frame of the ground.",
                     (X_IN, S_IN, P_IN),
                     (Arg("energy", tuple(dl.energy), "(kinetic, gravitational g Y, elastic) [-]"),)),
        FunctionSpec("flexible", "flexible_contact_energy",
                     "Energies over g R0 in full contact, in the frame of the ground.",
                     (XC_IN, P_IN),
                     (Arg("energy", tuple(dl.contact_energy),
                          "(kinetic, gravitational g H, elastic) [-]"),)),
        FunctionSpec("flexible", "flexible_angular_momentum",
                     "Angular momentum of the mass about the right and the left corner over "
                     "R0^2 p, while rocking on corner s, in the frame of the ground.",
                     (X_IN, S_IN, P_IN),
                     (Arg("angular_momentum", tuple(dl.angular_momentum), "(right, left) [-]"),)),
        FunctionSpec("flexible", "flexible_power",
                     "Power over g R0 p of the ground motion (-ug'' X_rel') and of the damping "
                     "(2 zeta omega_n u'^2) while rocking on corner s.",
                     (X_IN, S_IN, P_IN, A_IN),
                     (Arg("power", tuple(dl.power), "(ground, damping) [-]"),)),
        FunctionSpec("flexible", "flexible_contact_power",
                     "Power over g R0 p of the ground motion and of the damping in full contact.",
                     (XC_IN, P_IN, A_IN),
                     (Arg("power", tuple(dl.contact_power), "(ground, damping) [-]"),)),
    ]
    return fns


def _housner_functions(models):
    fns = []
    for name, m in models.items():
        what = name.replace("_", " ")
        fns += [
            FunctionSpec("housner", f"housner_{name}_rhs",
                         f"d(x)/dtau of Housner's {what} rocking on corner s; tau = p t with "
                         f"p^2 = {m.p_squared}.",
                         (XR_IN, S_IN, AL_IN, A_IN), (Arg("xdot", tuple(m.rhs), "d(x)/dtau [-]"),)),
            FunctionSpec("housner", f"housner_{name}_restitution",
                         f"Housner's coefficient of restitution theta'+/theta'- of the {what} "
                         f"(angular momentum about the new corner).",
                         (AL_IN,), (Arg("r", (m.restitution,), "[-]"),)),
            FunctionSpec("housner", f"housner_{name}_uplift_guards",
                         f"Reaction over g of the corner that lifts, {what} at rest: entry 0 for "
                         f"rocking on the right corner, entry 1 on the left.",
                         (AL_IN, A_IN), (Arg("guards", tuple(m.uplift_guards), "[-]"),)),
            FunctionSpec("housner", f"housner_{name}_energy",
                         f"Energies of the {what} over m g R while rocking on corner s.",
                         (XR_IN, S_IN, AL_IN),
                         (Arg("energy", tuple(m.energy), "(kinetic, gravitational) [-]"),)),
            FunctionSpec("housner", f"housner_{name}_power",
                         f"Power of the ground motion over m g R p on the {what} rocking on "
                         f"corner s (-ug'' times the horizontal velocity of the centre of mass).",
                         (XR_IN, S_IN, AL_IN, A_IN), (Arg("power", (m.ground_power,), "[-]"),)),
        ]
    return fns


def _linear_functions(lo):
    return [FunctionSpec(
        "linear", "linear_oscillator_rhs",
        "d(x)/dt of the linear elastic oscillator u'' + 2 zeta omega_n u' + omega_n^2 u = -ug'' "
        "(dimensional).",
        (Arg("x", (S.u, S.u_d), "(u [m], u' [m/s])"),
         Arg("params", (S.omega_n, S.zeta), "(omega_n [rad/s], zeta [-])"),
         Arg("ug_dd", (S.ug_dd,), "ground acceleration [m/s^2]")),
        (Arg("xdot", tuple(lo.rhs), "(u' [m/s], u'' [m/s^2])"),))]


def _excitation_functions():
    return [FunctionSpec(
        "excitation", f"excitation_{pulse.name}",
        f"The {pulse.title}: ground acceleration over g and ground velocity over "
        f"g/p at tau = p t, zero outside the pulse.",
        (Arg("tau", (excitation.tau,), "tau = p t [-]"), Arg("params", pulse.params, pulse.params_doc)),
        (Arg("a", (pulse.acceleration,), "ug''/g [-]"), Arg("v", (pulse.velocity,), "ug' p/g [-]")))
        for pulse in excitation.pulses()]


@functools.lru_cache(maxsize=1)
def build():
    """Run every derivation (tens of seconds) and return the :class:`DerivedModel`."""
    dim = flexible.derive_dimensional()
    impacts = tuple(flexible.derive_impact_maps())
    dl = flexible.derive_dimensionless(dim, list(impacts))
    housner = {name: rigid.derive_housner(name) for name in rigid.INERTIA_OVER_R2}
    lo = rigid.derive_linear_oscillator()
    functions = tuple(_flexible_functions(dl) + _housner_functions(housner) + _linear_functions(lo)
                      + _excitation_functions())
    return DerivedModel(dim, impacts, dl, housner, lo, functions)

"""The model tables' types and the pieces every table writer shares (a bottom module of derive/).

A model table (:class:`ModelSpec`) is the data the compiled engine reads for one model; a
:class:`FunctionSpec` is one generated CasADi function. The role of every kernel and its
signature are listed in ``derive.model``'s docstring.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import sympy as sp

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
    """What the engine needs to know of one model, all of it data (derive.model's docstring lists
    the kernel roles and their signatures).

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
    #: the laws whose impact map takes the user's coefficient r (the `r` input): derived, as the
    #: laws whose post-impact state depends on r
    coefficient_laws: tuple = ()

    @property
    def n_coordinates(self) -> int:
        """The number of generalised coordinates (half the state) [-]."""
        return len(self.state) // 2

    def functions(self) -> tuple[str, ...]:
        """Every generated function the engine calls for this model."""
        return tuple(self.kernels.values()) + tuple(self.impact.values())


@dataclass(frozen=True)
class ExcitationSpec:
    """A pulse with a closed form: its kernel (a, v at tau), its support (start, end) and its
    normal form (derive.excitation.NormalForm as data: scale and rate as ((parameter, power),
    ...), shift a parameter or None, shape the parameters of its normalised form)."""

    name: str
    title: str
    params: tuple
    params_doc: str
    kernel: str
    support: str
    normal_form: dict
    #: the kernels of the pulse's angles (every argument of a sin or cos, linear in tau): their
    #: rates, their cosines and sines at tau, and the acceleration from those, so that the
    #: engine moves the angles through a step by angle addition instead of taking sin and cos
    #: at every stage; "" and 0 for a pulse without angles
    rates: str = ""
    trig: str = ""
    of_angles: str = ""
    n_angles: int = 0


# --- Inputs and docs shared by the generated functions ------------------------------
S_IN = Arg("s", (S.s,), "pivot sign: +1 rocking on the right corner, -1 on the left [-]")
SNEW_IN = Arg("s_new", (S.s,), "the new pivot sign [-]")
A_IN = Arg("a", (S.a,), "ground acceleration ug''/g [-]")
AV_IN = Arg("a_v", (S.a_v,), "vertical ground acceleration vg''/g, upwards: gravity acts as g (1 + a_v) [-]")
R_IN = Arg("r", (S.r,), "coefficient of restitution on the rotation rate, used by `restitution` only [-]")
LIM_IN = Arg(
    "limits",
    (S.theta_over, S.clearance_ratio),
    "(overturning angle [rad], least distance of the mass from the vertical through the pivot over B [-])",
)
THM_IN = Arg("theta_m", (S.theta,), "the largest |theta| so far, theta_m >= 0 [rad]")

POWER_DOC = "(ground, damping) [-]"
X_PLUS_DOC = (
    "the state after the impact, same order as x; theta is 0 and, after a full-contact law, so is the rotation rate"
)


def rocking_guards(
    x_in: Arg, theta: sp.Symbol, rate: sp.Symbol, extra: Sequence[tuple[Guard, sp.Expr]] = ()
) -> tuple[tuple[sp.Expr, ...], tuple[Guard, ...]]:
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


def return_estimate(energy: Sequence[sp.Expr]) -> sp.Expr:
    """theta_max/alpha that a rigid point mass leaving theta = 0 at rate th_d would reach.

    From its energy (kinetic, gravitational) over m g R: cos(alpha - theta_1) = E(theta = 0,
    th_d) at the peak theta_1 (1 where the rate suffices to reach the vertical through the pivot).
    """
    e0 = sp.expand(sp.Add(*energy).subs({S.theta: 0, S.s: 1}))
    theta_1 = S.alpha - sp.acos(e0)
    gravitational = energy[1].subs({S.s: 1, S.theta: theta_1})
    if sp.simplify(gravitational - e0) != 0:
        raise AssertionError("the reachable amplitude does not follow from the point-mass energy")
    return sp.Piecewise((1, e0 >= 1), (theta_1 / S.alpha, True))


def energy_change(
    energy: sp.Matrix, x_minus_subs: dict, x_plus_subs: dict, contact_energy: sp.Matrix | None = None
) -> sp.Expr:
    """E(after) - E(before) of an impact at theta = 0, reduced with s^2 = 1."""
    before = sp.Add(*energy).subs(S.theta, 0)
    after_energy = contact_energy if contact_energy is not None else energy.subs(S.s, -S.s)
    after = sp.Add(*after_energy).subs(S.theta, 0).subs(x_plus_subs, simultaneous=True)
    return tidy(reduce_pivot_sign(sp.expand(after - before.subs(x_minus_subs))))


SETTLE_POTENTIAL_DOC = (
    "(on the right corner at theta = theta_m, on the left at theta = -theta_m): the least "
    "potential energy over the flexible coordinates [-]"
)


def uplift_margin_function(
    module: str, prefix: str, x_in: Arg, p_in: Arg, margins: Sequence[sp.Expr], what: str
) -> FunctionSpec:
    """The kernel of the uplift margins (derive.settle.uplift_margins) of one model."""
    return FunctionSpec(
        module,
        f"{prefix}_uplift_margin",
        f"For each uplift guard of the {what} in full contact with the ground at rest, "
        "1 - sqrt(2 E_el G P^-1 G^T) / c0 (derive.settle): where > 0 that guard cannot "
        "reach 0 while the energy above rest does not grow.",
        (x_in, p_in),
        (Arg("margin", tuple(margins), "(one per uplift guard) [-]"),),
    )


def free_contact_functions(module: str, prefix: str, x_in: Arg, p_in: Arg, free: Any, what: str) -> list[FunctionSpec]:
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


def never_gains(d_e: sp.Expr, kinetic: sp.Expr, rates: Sequence[sp.Symbol]) -> bool:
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
    "rocking_rhs_vertical": "rhs_vertical",
    "contact_rhs_vertical": "contact_rhs_vertical",
    "contact_guards_vertical": "uplift_guards_vertical",
}


def suffixed_kernels(name: str) -> dict[str, str]:
    """The ``kernels`` of a ModelSpec whose functions are ``<name>_<suffix>`` (:data:`SUFFIX_OF_ROLE`)."""
    return {role: f"{name}_{suffix}" for role, suffix in SUFFIX_OF_ROLE.items()}

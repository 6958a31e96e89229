"""The shipped models as Lagrangian definitions, each with the form its table is written in.

Every shipped rocking model is a :class:`derive.user.RockingModel`, derived by derive.user and
written by derive.builder like any user model. A :class:`derive.builder.TableForm` adds what is
the model's own: its names, its dimensionless parameters (the substitution that writes the
definition's parameters in them) and the hand-chosen forms (the adjugate solve, the clearance
guard, closed forms of the energy changes), each checked by the builder against the derivation.
derive/flexible.py, derive/rigid.py and derive/multimass.py derive the same models
independently; the tests compare the tables with them ("derive twice").
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy as sp

from . import symbols as S
from .builder import TableForm, write
from .mechanics import tidy
from .tables import S_IN, Arg, FunctionSpec, Guard, ModelSpec
from .user import (
    GRAVITY,
    NEVER_GAINING_LAWS,
    PIVOT_SIDE,
    Body,
    Carry,
    Coordinate,
    Parameter,
    Part,
    RockingModel,
    derive,
)

_m = sp.Symbol("m", positive=True)  # the mass [kg]


@dataclass(frozen=True)
class Entry:
    """A shipped model: its definition and the form of its table."""

    definition: RockingModel
    form: TableForm

    def write(self) -> tuple[tuple[FunctionSpec, ...], ModelSpec]:
        """Derive the definition and write its table (derive.builder.write)."""
        return write(derive(self.definition, shipped=True), self.form)


# --- The flexible structure of the paper ------------------------------------------

FLEXIBLE_X_IN = Arg("x", S.STATE, "state (u/R0 [-], theta [rad], d(u/R0)/dtau [-], dtheta/dtau [-]), tau = p t")
FLEXIBLE_P_IN = Arg("params", S.PARAMS, "(alpha [rad], omega_n/p [-], zeta [-])")


def flexible_definition() -> RockingModel:
    """The paper's flexible structure (model.md section 1): a mass m at height H on a massless
    rigid base of half-width B, moving u relative to it against a spring of frequency omega_n
    and a dashpot of damping ratio zeta."""
    return RockingModel(
        "flexible",
        coordinates=(
            Coordinate(S.theta, "rocking", S.theta_d),
            Coordinate(S.u, "length", S.u_d, "elastic displacement"),
        ),
        bodies=(Body(_m, S.u, S.H, name="mass"),),
        half_width=S.B,
        parameters=(
            Parameter(S.H, "length"),
            Parameter(S.B, "length"),
            Parameter(_m, "mass"),
            Parameter(S.omega_n, "frequency"),
            Parameter(S.zeta, "dimensionless"),
        ),
        potential=_m * S.omega_n**2 * S.u**2 / 2,
        dissipation=_m * S.zeta * S.omega_n * S.u_d**2,
        title="the flexible rocking structure of the paper",
    )


def _flexible_energy_changes():
    """Energy change over g R0 of the laws whose sign is proved, in the form that shows it.

    With v- the pre-impact mass velocity and d the line from the new corner to the mass (over
    R0 p and R0): `rigid` removes the component of v- along d, -(v-.d)^2 / (2 d.d) <= 0;
    `sticking` destroys the vertical velocity, -(u/R0 - s sin alpha)^2 th_d^2 / 2 <= 0;
    `momentum` is -(positive factor) x (the indicator of :func:`_momentum_gain_indicator`).
    """
    sa, ca_ = sp.sin(S.alpha), sp.cos(S.alpha)
    v = sp.Matrix([S.uh_d + ca_ * S.th_d, -(S.uh - S.s * sa) * S.th_d])
    d = sp.Matrix([S.uh + S.s * sa, ca_])
    return {
        "rigid": -(v.dot(d) ** 2) / (2 * d.dot(d)),
        "sticking": -((S.uh - S.s * sa) ** 2) * S.th_d**2 / 2,
        "momentum": -2 * sa * ca_ / (ca_**2 + (S.uh + S.s * sa) ** 2) * _momentum_gain_indicator(),
    }


def _momentum_gain_indicator():
    """theta'- [u'- (B + s u) + B H theta'-] over (R0 p)^2: the `momentum` law adds energy exactly
    where it is < 0 (derive.flexible.momentum_energy_gain_indicator derives it on its own)."""
    sa, ca_ = sp.sin(S.alpha), sp.cos(S.alpha)
    return tidy(S.th_d * (S.uh_d * (sa + S.s * S.uh) + sa * ca_ * S.th_d))


def _flexible_extra(form, out, dm):
    return (
        FunctionSpec(
            form.module,
            "flexible_momentum_energy_gain",
            "theta'- [u'- (B + s u) + B H theta'-] over (R0 p)^2 at theta = 0: the "
            "`momentum` law adds energy exactly where this is < 0 (derived in "
            "derive.flexible.momentum_energy_gain_indicator).",
            (form.x_in, S_IN, form.p_in),
            (Arg("indicator", (_momentum_gain_indicator(),), "[-]"),),
            True,
        ),
    )


FLEXIBLE_DOCS = {
    "guards": "The guards of rocking on corner s: s theta (impact), overturning angle - s "
    "theta, s dtheta/dtau (peak) and the pivot clearance.",
    "mass_matrix": "Mass matrix M of M q'' = F while rocking on corner s, q = (u/R0, theta), "
    "row 1 over R0 p^2 and row 2 over R0^2 p^2.",
    "forcing": "Forcing F of M q'' = F while rocking on corner s.",
    "rhs": "d(x)/dtau while rocking on corner s (M q'' = F solved by its adjugate), and "
    "the power over g R0 p of the ground motion (-ug'' X_rel') and of the damping "
    "(2 zeta omega_n u'^2).",
    "contact_rhs": "d(x)/dtau in full contact: the linear oscillator u'' + 2 zeta omega_n u' + "
    "omega_n^2 u = -ug'' (theta stays 0), and the powers.",
    "uplift_guards": "Vertical reaction over g of the corner that lifts, in full contact: entry 0 "
    "for rocking on the right corner (the left corner lifts), entry 1 for rocking "
    "on the left. Uplift when an entry falls to 0 from above.",
    "angular_momentum": "Angular momentum of the mass about the right and the left corner over "
    "R0^2 p, while rocking on corner s, in the frame of the ground.",
}


def flexible() -> Entry:
    """The paper's flexible structure and its table ``flexible`` (lengths over R0, tau = p t
    with p^2 = g/R0, parameters (alpha, omega_n/p, zeta))."""
    sa, ca_ = sp.sin(S.alpha), sp.cos(S.alpha)
    form = TableForm(
        name="flexible",
        module="flexible",
        title="the flexible rocking structure of the paper",
        x_in=FLEXIBLE_X_IN,
        p_in=FLEXIBLE_P_IN,
        substitutions={
            S.H: ca_,
            S.B: sa,
            _m: 1,
            S.omega_n: S.Omega,
            GRAVITY: 1,
            S.u: S.uh,
            S.u_d: S.uh_d,
        },
        alpha=S.alpha,
        energy_unit="g R0",
        determinant=(sa - S.s * S.uh) ** 2,
        clearance=(
            Guard(
                "clearance",
                "distance of the mass from the vertical through the pivot, less "
                "clearance_ratio B (over R0); det M is the square of that distance",
            ),
            sa - S.s * S.uh - S.clearance_ratio * sa,
        ),
        energy_changes=_flexible_energy_changes(),
        proved=("rigid", "sticking"),
        docs=FLEXIBLE_DOCS,
        extra=_flexible_extra,
        must_settle=True,
    )
    return Entry(flexible_definition(), form)


# --- Housner's rigid models ---------------------------------------------------------

HOUSNER_X_IN = Arg("x", S.RIGID_STATE, "state (theta [rad], dtheta/dtau [-]), tau = p t with the model's own p")
HOUSNER_P_IN = Arg("params", (S.alpha,), "(alpha [rad],)")
#: The rotational inertia about the centre of mass over m R^2 of each of Housner's models [-].
HOUSNER_INERTIA_OVER_R2 = {"point_mass": sp.Integer(0), "rectangular_block": sp.Rational(1, 3)}


def housner_definition(name: str) -> RockingModel:
    """Housner's rigid model ``name`` (a key of :data:`HOUSNER_INERTIA_OVER_R2`): a body of mass m
    whose centre of mass is at height H over the middle of a base of half-width B, with the
    rotational inertia of that key times m (B^2 + H^2)."""
    inertia = HOUSNER_INERTIA_OVER_R2[name] * _m * (S.B**2 + S.H**2)
    return RockingModel(
        name,
        coordinates=(Coordinate(S.theta, "rocking", S.theta_d),),
        bodies=(Body(_m, 0, S.H, inertia=inertia, name=name),),
        half_width=S.B,
        parameters=(Parameter(S.H, "length"), Parameter(S.B, "length"), Parameter(_m, "mass")),
        title=f"Housner's {name.replace('_', ' ')}",
    )


def _housner_extra(form, out, dm):
    """Housner's coefficient of restitution: theta'+/theta'- of the `rigid` law (test-only)."""
    prefix = form.prefix or form.name
    rate_plus = out(dm.impact["rigid"][1])
    return (
        FunctionSpec(
            form.module,
            f"{prefix}_restitution",
            f"Housner's coefficient of restitution theta'+/theta'- of the {dm.model.name.replace('_', ' ')} "
            "(angular momentum about the new corner).",
            (form.p_in,),
            (Arg("r", (tidy(sp.cancel(rate_plus / S.th_d)),), "[-]"),),
            True,
        ),
    )


def housner(name: str) -> Entry:
    """Housner's rigid model ``name`` and its table (tau = p t with p^2 = g m R / I_O, energies
    over m g R, parameter alpha)."""
    ratio = HOUSNER_INERTIA_OVER_R2[name]
    gravity = 1 + ratio  # g / (R p^2) = I_O / (m R^2)
    sa, ca_ = sp.sin(S.alpha), sp.cos(S.alpha)
    form = TableForm(
        name=name,
        prefix=f"housner_{name}",
        module="housner",
        title=f"Housner's {name.replace('_', ' ')}",
        x_in=HOUSNER_X_IN,
        p_in=HOUSNER_P_IN,
        substitutions={S.H: ca_, S.B: sa, _m: 1, GRAVITY: gravity},
        alpha=S.alpha,
        energy_scale=gravity,
        energy_unit="m g R",
        extra=_housner_extra,
        must_settle=True,
    )
    return Entry(housner_definition(name), form)


# --- The n-mass towers (model.md section 10) ----------------------------------------

#: The numbers of masses of the towers written into generated/ (one mass is `flexible`); others
#: are written on demand (rocking.ondemand), by :func:`tower` too.
MULTI_MASS_COUNTS = (2, 3, 4)


def multi_mass_model_name(n: int) -> str:
    """The model table name of the n-mass tower.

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


def tower_gravity(sym: S.MultiMassSymbols) -> sp.Expr:
    """J = g/(R p^2) = I_O/(M R^2) = sum mu_i (eta_i^2 cos^2 alpha + sin^2 alpha) of the n-mass
    tower in its table's parameters [-] (p of the rigid body of the same masses)."""
    sa, ca_ = sp.sin(S.alpha), sp.cos(S.alpha)
    return sum(m * (e**2 * ca_**2 + sa**2) for m, e in zip(sym.mu, sym.eta))


def tower_definition(n: int) -> RockingModel:
    """The n-mass tower (model.md section 10) in the units of its table: the total mass M, the half
    diagonal R of the centroid and 1/p of the rigid body of the same masses. n point masses mu_i
    at (uh_i, eta_i cos alpha) in the base's frame (they translate by uh_i across the axially rigid
    strut), a base of half-width sin alpha, the storey springs uh^T K uh/2 of a shear building and
    the dissipation uh'^T C uh'/2 of the damping matrix C; g is J (:func:`tower_gravity`)."""
    sym = S.multi_mass_symbols(n)
    ca_ = sp.cos(S.alpha)
    K, C = sym.stiffness_matrix(), sym.damping_matrix()
    u, ud = sp.Matrix(sym.uh), sp.Matrix(sym.uh_d)
    return RockingModel(
        multi_mass_model_name(n),
        coordinates=(
            Coordinate(S.theta, "rocking", S.th_d),
            *(
                Coordinate(q, "length", rate, f"displacement of mass {i} over R")
                for i, (q, rate) in enumerate(zip(sym.uh, sym.uh_d), 1)
            ),
        ),
        bodies=tuple(
            Body(m, q, e * ca_, name=f"mass {i}") for i, (m, q, e) in enumerate(zip(sym.mu, sym.uh, sym.eta), 1)
        ),
        half_width=sp.sin(S.alpha),
        parameters=(
            Parameter(S.alpha, "angle"),
            *(Parameter(v, "dimensionless") for v in (*sym.mu, *sym.eta, *sym.kappa, *sym.c)),
        ),
        potential=(u.T * K * u)[0] / 2,
        dissipation=(ud.T * C * ud)[0] / 2,
        title=f"the {n}-mass flexible rocking structure",
    )


def tower(n: int) -> Entry:
    """The n-mass tower and its table ``multi_mass_<n>``: the polynomial normal form with gravity J
    one symbol until the end (the kernels stay short for any n), the arrow mass matrix solved by
    its Schur complement, the clearance of the masses, and the mass ratios' relation sum mu_i = 1
    (the total mass is the unit)."""
    sym = S.multi_mass_symbols(n)
    sa = sp.sin(S.alpha)
    schur = sum(m * (sa - S.s * q) ** 2 for m, q in zip(sym.mu, sym.uh))  # det M = prod(mu_i) schur
    form = TableForm(
        name=multi_mass_model_name(n),
        module="multimass",
        title=f"the {n}-mass flexible rocking structure",
        x_in=Arg(
            "x",
            sym.state,
            f"state (u_1/R .. u_{n}/R [-], theta [rad], their rates d/dtau [-]), "
            "tau = p t with p of the rigid body of the same masses, R its half diagonal",
        ),
        p_in=Arg(
            "params",
            sym.params,
            f"(alpha [rad], m_i/M (i = 1..{n}), h_i/h_c, k_i/(M p^2), the damping matrix C/(M p) "
            "row by row, upper triangle) [-]",
        ),
        substitutions={GRAVITY: tower_gravity(sym)},
        alpha=S.alpha,
        normal="polynomial",
        schur=schur,
        total_mass=1,
        clearance=(
            Guard(
                "clearance",
                "sum m_i/M (distance of mass i from the vertical through the pivot over R)^2 "
                "less (clearance_ratio B/R)^2; det M is prod(m_i/M) times the sum",
            ),
            schur - (S.clearance_ratio * sa) ** 2,
        ),
        proved=NEVER_GAINING_LAWS,  # derive.user's Carnot forms: the map to full contact among them
        docs={
            "rhs": f"d(x)/dtau of the {n}-mass structure rocking on corner s (the arrow mass matrix solved by "
            "its Schur complement), and the power over M R^2 p^3 of the ground motion and of the damping.",
            "contact_rhs": f"d(x)/dtau of the {n}-mass structure in full contact: the linear shear building "
            "M u'' + C u' + K u = -M 1 ug'' (theta stays 0), and the powers.",
        },
        must_settle=True,
    )
    return Entry(tower_definition(n), form)


# --- The rocking frame (Makris & Vassiliou 2013) -----------------------------------

_m_beam = sp.Symbol("m_b", positive=True)  # the cap beam's mass [kg]


def rocking_frame_name(n_columns: int) -> str:
    """The model name of the rocking frame of ``n_columns`` columns: ``rocking_frame_<n>``."""
    return f"rocking_frame_{n_columns}"


def rocking_frame_definition(n_columns: int) -> RockingModel:
    """The rocking frame of Makris & Vassiliou (2013) as a mechanism: ``n_columns`` identical
    uniform columns 2H x 2B [m] (mass m [kg], each a part that rocks on the corners of its own base)
    under a rigid cap beam of mass m_b [kg] that rests on their tops without sliding: rocking on side s, each
    column carries the beam at its top corner opposite its pivot, (-s B, 2H), so the beam
    translates (no theta but the columns'). The columns stand 4B apart centre to centre; the
    spacing and the beam's depth do not enter the motion."""
    if not (isinstance(n_columns, int) and not isinstance(n_columns, bool)) or n_columns < 2:
        raise ValueError(f"a rocking frame has n_columns >= 2 columns (an integer), got {n_columns!r}")
    columns = tuple(Part(f"column_{i}", S.B, 4 * S.B * (2 * i - n_columns - 1) / 2) for i in range(1, n_columns + 1))
    column_inertia = _m * (S.B**2 + S.H**2) / 3
    return RockingModel(
        rocking_frame_name(n_columns),
        coordinates=(Coordinate(S.theta, "rocking", S.theta_d),),
        bodies=(
            *(Body(_m, 0, S.H, inertia=column_inertia, name=c.name, part=c.name) for c in columns),
            Body(
                _m_beam,
                0,
                2 * S.H,
                name="cap beam",
                carried_by=tuple(Carry(c.name, -PIVOT_SIDE * S.B, 2 * S.H) for c in columns),
            ),
        ),
        half_width=None,
        parameters=(
            Parameter(S.H, "length", "half the height of a column"),
            Parameter(S.B, "length", "half the width of a column"),
            Parameter(_m, "mass", "the mass of one column"),
            Parameter(_m_beam, "mass", "the mass of the cap beam"),
        ),
        title=f"the rocking frame of {n_columns} columns under a cap beam (Makris & Vassiliou 2013)",
        parts=columns,
    )


def entries() -> tuple[Entry, ...]:
    """Every shipped model of the catalogue, in the engine's order."""
    return (flexible(), *(housner(name) for name in HOUSNER_INERTIA_OVER_R2), *(tower(n) for n in MULTI_MASS_COUNTS))


#: The table names of the catalogue's models, in the engine's order.
NAMES = ("flexible", *HOUSNER_INERTIA_OVER_R2, *(multi_mass_model_name(n) for n in MULTI_MASS_COUNTS))


@functools.cache
def written(name: str) -> tuple[tuple[FunctionSpec, ...], ModelSpec]:
    """The kernels and the table of the catalogue's model ``name`` (a key of :data:`NAMES`),
    derived and written once per process (a minute for the flexible structure)."""
    for entry in entries():
        if entry.form.name == name:
            return entry.write()
    raise KeyError(f"no catalogue model {name!r}; the catalogue has {NAMES}")

"""The one encoder: from structures, excitations, an impact law and integrator options to the
engine's arrays, with one validation for every path (``simulate()`` and every sweep).

The structure and excitation objects know nothing of the engine; this module maps them to
the model tables of ``rocking.generated.models`` (a model name and its dimensionless
parameters, a pulse name and its dimensionless parameters, or a record's samples) and lays
cases into the layouts of :mod:`rocking._engine.layout`, vectorised over any number of cases.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from ..generated import BUILDERS
from ..generated import models as tables
from ..impact import ImpactLaw
from ..options import IntegratorOptions
from . import layout as L
from .memo import per_frozen_object

#: Free motion after the excitation ends when no end time is given, times 1/p [-].
DEFAULT_FREE_TAU = 20.0
#: Impacts closer than this in tau end the rocking (the Zeno guard) [-].
ZENO_DTAU = 1e-9
#: The longest step [-] in tau = p t, whatever the excitation.
H_MAX_CAP = 0.25
#: Steps per period of a pulse while it acts (its kinks are stops of their own); after its end
#: the step is at most H_MAX_CAP [-].
STEPS_PER_PULSE_PERIOD = 40
#: The most simulated time in tau, against a run that would exhaust memory or time [-].
MAX_TAU_END = 1e7
#: The settled-demand certificate's margins (docs: *Phases and transitions*, "Settled demand"):
#: the energy must stay below the least potential at theta_max by this fraction of that potential
#: above rest, plus this many times the energy-balance residual so far; in contact every uplift
#: guard's margin must exceed the same fraction [-].
SETTLE_MARGIN = 1e-3
SETTLE_RESIDUAL = 10.0
#: A relative energy-balance residual above this is reported (docs: *Model and derivation*,
#: energy audit); at the default rtol = 1e-6 measured residuals stay below about 1e-4 [-].
ENERGY_RESIDUAL_WARNING = 1e-3


def _real(value):
    return (
        isinstance(value, (int, float, np.integer, np.floating))
        and not isinstance(value, bool)
        and math.isfinite(value)
    )


# --- Structures and excitations in the tables' terms --------------------------------


def _terms_of(structure):
    try:
        terms = structure.model_terms
    except AttributeError:
        raise ValueError(
            f"structure must be a FlexibleStructure, RigidBlock, LinearOscillator, MultiMassStructure or a "
            f"user-defined model's structure, got {type(structure).__name__}"
        ) from None
    return terms()


#: The :class:`ModelTerms` of a structure: its own ``model_terms()``, derived once per object for a
#: frozen structure (the built-in ones are frozen dataclasses) and on every call for others.
model_terms = per_frozen_object(_terms_of)


def excitation_terms(excitation, p, g):
    """The :class:`ExcitationTerms` of an excitation (its own ``engine_terms(p, g)``) for a
    structure of frequency p [rad/s] under gravity g [m/s^2]; None for free motion."""
    if excitation is None:
        return None
    try:
        terms = excitation.engine_terms
    except AttributeError:
        raise ValueError(f"excitation must be one of rocking.excitations, got {type(excitation).__name__}") from None
    return terms(p, g)


def starting_at_first_sample(terms):
    """The terms of a record that starts before t = 0 moved to start at tau = 0, and the shift:
    (terms, tau_origin), where tau_origin <= 0 is the record's first sample (0 otherwise). The
    engine integrates from tau = 0; times on the record's own axis are tau + tau_origin."""
    if terms is None or terms.kind != "table" or terms.table_tau0 >= 0:
        return terms, 0.0
    return dataclasses.replace(terms, table_tau0=0.0), terms.table_tau0


def vertical_on_the_run_axis(terms, tau_origin, p):
    """A vertical excitation's ExcitationTerms on the run's axis, which starts at the horizontal
    record's first sample (tau_origin <= 0); ValueError for a vertical record that starts before."""
    if terms.kind != "table":
        if tau_origin < 0:  # a pulse acts from t = 0, which the run's axis would move
            raise ValueError(
                f"a vertical pulse with a horizontal record that starts before t = 0 (at {tau_origin / p:.6g} s) "
                "is not supported: give the vertical component as a record on the same time axis"
            )
        return terms
    start = terms.table_tau0 - tau_origin
    if start < -1e-9 * max(1.0, abs(terms.table_tau0)):
        where = "the horizontal record's first sample" if tau_origin < 0 else "the start of every run"
        raise ValueError(
            f"the vertical record starts at t = {terms.table_tau0 / p:.6g} s, before the run "
            f"(t = {tau_origin / p:.6g} s, {where}); give both components on one time axis"
        )
    return dataclasses.replace(terms, table_tau0=max(start, 0.0))


_RESIDUAL_SCALE_FIELDS = ("ENERGY_MAX", "GROUND_WORK", "DAMPING_WORK", "IMPACT_LOSS")
_RESIDUAL_SCALE_INDEX = tuple(L.SUM[k] for k in _RESIDUAL_SCALE_FIELDS)
_RESIDUAL_MAX = L.SUM["RESIDUAL_MAX"]


def _lift_energy(alpha):
    # 1 - cos(alpha): the energy over g R0 that lifts a rigid point mass to the vertical
    return float(1.0 - np.cos(alpha))


# a Python float's (a structure's slenderness), kept: np.cos of a scalar costs a microsecond
_lift_energy_of_float = functools.lru_cache(maxsize=1024)(_lift_energy)


def energy_residual(summaries, alpha=None):
    """The energy-balance residual of each summary row, relative to the energy scale of the run:
    the largest of the peak energy above rest, the ground's work, the damping and impact losses
    and, for a rocking model of slenderness alpha [rad], the energy 1 - cos(alpha) that lifts a
    rigid point mass from rest to the vertical through its pivot (over g R0), so that a barely
    excited run does not divide by a vanishing energy [-]. ``alpha``: None for a model that does
    not rock, else a scalar or one value per row.
    """
    S = L.SUM
    if np.ndim(summaries) == 1 and np.ndim(alpha) == 0:
        one = run_energy_residual(np.asarray(summaries).tolist(), alpha)
        if one is not None:
            return np.array([one])
    s = np.atleast_2d(summaries)
    scale = np.max(np.abs(s[:, [S[k] for k in _RESIDUAL_SCALE_FIELDS]]), axis=1)
    if alpha is not None:
        scale = np.maximum(scale, 1.0 - np.cos(alpha))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(scale > 0, s[:, S["RESIDUAL_MAX"]] / scale, 0.0)


def run_energy_residual(summary, alpha=None):
    """:func:`energy_residual` of one run on plain floats (what ``simulate()`` needs, without
    array overhead): ``summary`` a sequence of the SUM.n floats, ``alpha`` [rad] a float or
    None; None when a scale is not finite (then :func:`energy_residual` decides) [-]."""
    values = [abs(summary[k]) for k in _RESIDUAL_SCALE_INDEX]
    if not math.isfinite(sum(values)):
        return None
    scale = max(values)
    if alpha is not None:
        scale = max(scale, _lift_energy_of_float(alpha) if type(alpha) is float else _lift_energy(alpha))
    return summary[_RESIDUAL_MAX] / scale if scale > 0 else 0.0


@functools.cache
def _support_function(kind):
    return BUILDERS[tables.EXCITATIONS[kind]["support"]]()


def pulse_support(kind, params):
    """(start, end) in tau of pulses of one kind, from the generated support function.

    ``params`` (n, k) holds one pulse a row; returns an (n, 2) array.
    """
    params = np.atleast_2d(np.asarray(params, dtype=float))
    if len(params) == 1:
        return np.array([_one_support(kind, tuple(params[0].tolist()))])
    return np.asarray(_support_function(kind).map(len(params))(params.T)).T


@functools.lru_cache(maxsize=4096)
def _one_support(kind, params):
    # a pure function of its arguments: a repeated excitation is not evaluated again
    return tuple(np.asarray(_support_function(kind)(params)).ravel().tolist())


def pulse_h_max(kind, params):
    """The longest step that resolves a pulse [-]: a fortieth of its period (of its duration
    for the rectangular pulse, whose value is constant: a twentieth, at least 1e-3)."""
    params = np.atleast_2d(params)
    if kind == "rectangular_pulse":
        return np.maximum(params[:, 1] / 20, 1e-3)
    return 2 * math.pi / params[:, 1] / STEPS_PER_PULSE_PERIOD


def excitation_extent(terms):
    """(end of the excitation in tau, longest step that resolves it) of ExcitationTerms."""
    if terms is None:
        return 0.0, math.inf
    if terms.kind == "table":
        return terms.table_tau0 + terms.table_dtau * (len(terms.table) - 1), math.inf
    support = pulse_support(terms.kind, [terms.params])
    return float(support[0, 1]), float(pulse_h_max(terms.kind, [terms.params])[0])


# --- Validation of the dimensionless parameters, by name ------------------------------

_PARAMETER_RULES = {
    "alpha": (lambda v: (v > 0) & (v < math.pi / 2), "the slenderness alpha must be in (0, pi/2) [rad]"),
    "Omega": (lambda v: (v > 0) & (v <= 1e6), "omega_n/p must be in (0, 1e6] [-]"),
    "zeta": (lambda v: (v >= 0) & (v < 1), "the damping ratio zeta must be in [0, 1) [-]"),
    # pulses
    "w": (lambda v: (v > 0) & (v <= 1e6), "omega/p must be in (0, 1e6] [-]"),
    "gamma": (lambda v: (v > 0) & (v <= 1e3), "gamma must be in (0, 1e3] [-]"),
    "duration": (lambda v: v > 0, "the pulse duration must be > 0"),
}


def _check_parameters(names, values, what):
    """ValueError unless every row of ``values`` (n, k), parameters ``names``, is finite and
    within the rules of its names."""
    if len(values) == 1:  # one case: plain floats are faster
        _check_row(tuple(names), tuple(values[0].tolist()), what)
        return
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{what}: every parameter must be a finite number")
    for j, name in enumerate(names):
        rule = _PARAMETER_RULES.get(name)
        if rule is None:
            continue
        ok = rule[0](values[:, j])
        if not np.all(ok):
            raise ValueError(f"{what}: {rule[1]}, got {float(values[~ok, j][0])!r}")


@functools.lru_cache(maxsize=4096)
def _check_row(names, row, what):
    # _check_parameters of one case, on plain floats; kept, as a pure function of its
    # arguments (a rule gives the same verdict for 0.0 and -0.0, the only equal floats that
    # differ; an error is not cached: it is raised again)
    if not all(map(math.isfinite, row)):
        raise ValueError(f"{what}: every parameter must be a finite number")
    for name, value in zip(names, row):
        rule = _PARAMETER_RULES.get(name)
        if rule is not None and not rule[0](value):
            raise ValueError(f"{what}: {rule[1]}, got {float(value)!r}")


def _pulse_extent(kind, params):
    """(end in tau, longest step [-], at most H_MAX_CAP) of n pulses of one kind, params (n, k)
    checked by _check_parameters; ValueError for a pulse that starts before t = 0."""
    support = pulse_support(kind, params)
    # a pulse the run would cut (round-off of a start at 0 aside) is refused, not cut
    if np.any(support[:, 0] < -1e-9 * np.maximum(1.0, np.abs(support[:, 1]))):
        raise ValueError(
            f"pulse {kind!r} starts before t = 0 (at tau = {support[:, 0].min():.6g}); start it at or after 0"
        )
    return support[:, 1], np.minimum(pulse_h_max(kind, params), H_MAX_CAP)


@functools.lru_cache(maxsize=4096)
def _one_pulse_extent(kind, params):
    # one pulse (a tuple of floats): a pure function of its arguments, so a repeated excitation
    # is not evaluated again (an error is not cached: it is raised again)
    end, h_max = _pulse_extent(kind, np.array([params]))
    return float(end[0]), float(h_max[0])


# --- The engine's arrays -------------------------------------------------------------


@dataclass
class Encoded:
    """The engine's arrays for n cases: cfg (n, CFG.n), icfg (n, ICFG.n), exc (n, k) and the
    record table shared by every case."""

    cfg: np.ndarray
    icfg: np.ndarray
    exc: np.ndarray
    table: np.ndarray
    excitation_end: np.ndarray  # where the ground comes to rest, in tau, per case
    # where the ground starts to fall faster than g (1 + a_v <= 0), in tau, per case (nan: never);
    # the run ends there (free flight is not modelled)
    free_flight: np.ndarray | None = None
    # the end each run was asked for, in tau (before the free-flight cut)
    planned_end: np.ndarray | None = None


#: The columns of cfg and icfg that every case of an encode() call shares, in the order encode()
#: writes them.
_SHARED_CFG = [
    L.CFG[name]
    for name in (
        "RESTITUTION",
        "OVERTURN_ANGLE",
        "RETURN_RATIO",
        "CLEARANCE_RATIO",
        "RTOL",
        "ATOL",
        "H_MAX_FREE",
        "TABLE_TAU0",
        "TABLE_DTAU",
        "TABLE_GAIN",
        "ZENO_DTAU",
        "SETTLE_MARGIN",
        "SETTLE_RESIDUAL",
    )
]
_SHARED_ICFG = [
    L.ICFG[name] for name in ("MODEL", "LAW", "EXCITATION", "PHASE0", "MAX_STEPS", "STOP_WHEN_SETTLED", "LANDING")
]
#: The columns encode() writes per case.
_CFG_H_MAX, _CFG_TAU_END, _CFG_PARAMS, _CFG_X0 = (L.CFG[name] for name in ("H_MAX", "TAU_END", "PARAMS", "X0"))


#: The record table of cases without a record (read-only: shared by every Encoded).
_NO_TABLE = np.zeros(0)
_NO_TABLE.flags.writeable = False


def _as_rows(values):
    """``values`` (k,) or (n, k) as a 2-D float array: np.atleast_2d(np.asarray(values, float))."""
    array = np.asarray(values, dtype=float)
    return array[None] if array.ndim == 1 else np.atleast_2d(array)


def _rows(array, n):
    """A 2-D array with n rows: itself if it has them, else broadcast (one row for every case)."""
    return array if array.shape[0] == n else np.broadcast_to(array, (n, array.shape[1]))


def encode(
    model,
    params,
    impact,
    excitation,
    exc_params,
    tau_end,
    options,
    *,
    x0=None,
    phase0=0,
    table=None,
    table_tau0=0.0,
    table_dtau=1.0,
    free_tau=None,
    model_table=None,
    vertical=None,
):
    """Lay n cases of one model under one kind of excitation into the engine's arrays.

    model : a model table name; params (n, k) or (k,): its dimensionless parameters;
    impact : ImpactLaw (or a law's name); excitation : "none", "table" or a pulse table name, with
    exc_params (n, m) or (m,); tau_end : the end of each run in tau (scalar or (n,)), or
    None for the end of the excitation plus ``free_tau`` (default DEFAULT_FREE_TAU);
    options : IntegratorOptions; x0 (n, nx) or (nx,) and phase0 (0, +1, -1): the initial
    state; table : a record's samples over g, from tau = table_tau0 every table_dtau;
    model_table : a user-defined model's own table (its library holds it as model 0), whose
    parameters its structure object checks (here only for being finite); vertical : the
    ExcitationTerms of a vertical ground motion (upwards, over g; None: none), shared by every
    case: gravity then acts as g (1 + a_v), and each run ends where 1 + a_v first reaches 0.
    """
    if model_table is None and model not in tables.MODELS:
        raise ValueError(f"unknown model {model!r}; the engine runs {sorted(tables.MODELS)}")
    spec = tables.MODELS[model] if model_table is None else model_table
    impact = ImpactLaw.of(impact)
    if spec["theta_index"] is not None and impact.name not in spec["impact"]:
        # the engine would call a NULL kernel: every law a model runs is one its table has
        raise ValueError(
            f"the model {spec.get('name', model)!r} has no impact map for the {impact.name!r} law; "
            f"it has {sorted(spec['impact'])}"
        )
    if impact.landing != "contact" and impact.name in spec.get("full_contact_laws", ()):
        raise ValueError(
            f"the {impact.name!r} law ends every impact in full contact with its own velocities: "
            f"landing={impact.landing!r} does not apply to it"
        )
    options = IntegratorOptions.of(options)
    params = _as_rows(params)
    if params.shape[1] != len(spec["params"]):
        raise ValueError(f"model {model!r} takes parameters {spec['params']}, got {params.shape[1]}")
    exc_params = _as_rows(exc_params if exc_params is not None and len(exc_params) else (0.0,))
    tau_end = None if tau_end is None else np.asarray(tau_end, dtype=float)
    n = max(len(params), len(exc_params), 1 if tau_end is None else tau_end.size)
    params = _rows(params, n)
    exc_params = _rows(exc_params, n)
    _check_parameters(spec["params"] if model_table is None else (), params, f"model {model!r}")

    if excitation in tables.EXCITATIONS:
        names = tables.EXCITATIONS[excitation]["params"]
        if exc_params.shape[1] != len(names):
            raise ValueError(f"pulse {excitation!r} takes parameters {names}, got {exc_params.shape[1]}")
        _check_parameters(names, exc_params, f"pulse {excitation!r}")
        if n == 1:
            excitation_end, h_max = _one_pulse_extent(excitation, tuple(exc_params[0].tolist()))
        else:
            excitation_end, h_max = _pulse_extent(excitation, exc_params)
    elif excitation == "table":
        _check_record(table, table_tau0, table_dtau, "a record")
        excitation_end, h_max = table_tau0 + table_dtau * (len(table) - 1), H_MAX_CAP
    elif excitation == "none":
        excitation_end, h_max = 0.0, H_MAX_CAP
    else:
        raise ValueError(f"unknown excitation {excitation!r}")
    if not isinstance(excitation_end, np.ndarray):  # one value for every case
        excitation_end = np.full(n, excitation_end, dtype=float)
    v_layout = None if vertical is None else _vertical_layout(vertical, spec, model, n)
    if v_layout is not None:
        excitation_end = np.maximum(excitation_end, v_layout.end)
        h_max = np.minimum(h_max, v_layout.h_max)
    if tau_end is None:
        tau_end = excitation_end + (DEFAULT_FREE_TAU if free_tau is None else free_tau)
    free_flight, planned_end = None, np.broadcast_to(tau_end, (n,)).copy()
    if v_layout is not None:
        free_flight = np.broadcast_to(np.asarray(v_layout.free_flight, dtype=float), (n,)).copy()
        if np.any(free_flight <= 0):
            raise ValueError(
                "the vertical ground acceleration is at or below -g at the start: the structure "
                "would leave the ground at once (free flight is not modelled)"
            )
        tau_end = np.minimum(np.broadcast_to(tau_end, (n,)), free_flight)
    ends = tau_end.ravel().tolist() if tau_end.size == 1 else None  # one case: plain floats
    if not (math.isfinite(ends[0]) and ends[0] > 0 if ends else np.all(np.isfinite(tau_end) & (tau_end > 0))):
        raise ValueError("the end time must be finite and > 0")
    if ends[0] > MAX_TAU_END if ends else np.any(tau_end > MAX_TAU_END):
        raise ValueError(
            f"the run is too long: p t_end = {np.max(tau_end):.3g} > {MAX_TAU_END:.0e}; shorten t_end (or the excitation)"
        )

    nx = len(spec["state"])
    if phase0 not in (0, 1, -1) or (phase0 and spec["theta_index"] is None):
        raise ValueError(f"model {model!r} cannot start in phase {phase0!r}")

    cfg = np.zeros((n, L.CFG.n))
    # what every case shares, in one assignment
    cfg[:, _SHARED_CFG] = (
        impact.coefficient,
        options.overturn_angle,
        options.return_ratio,
        options.clearance_ratio,
        options.rtol,
        options.atol,
        H_MAX_CAP,
        table_tau0,
        table_dtau,
        1.0,  # the record as given; rocking.assessment scales one table per case
        ZENO_DTAU,
        SETTLE_MARGIN,
        SETTLE_RESIDUAL,
    )
    cfg[:, _CFG_H_MAX] = h_max
    cfg[:, _CFG_TAU_END] = tau_end
    cfg[:, _CFG_PARAMS : _CFG_PARAMS + params.shape[1]] = params
    if x0 is not None:  # None: at rest (the zeros already there)
        cfg[:, _CFG_X0 : _CFG_X0 + nx] = _rows(_as_rows(x0), n)
    icfg = np.zeros((n, L.ICFG.n), dtype=np.int64)
    icfg[:, _SHARED_ICFG] = (
        L.MODELS[model] if model_table is None else 0,
        L.LAWS[impact.name],
        L.EXCITATIONS[excitation],
        phase0,
        options.max_steps,
        # the engine also requires no output grid, and a model and law that allow the certificate
        int(bool(options.stop_when_settled)),
        L.LANDINGS[impact.landing],
    )
    table = _NO_TABLE if table is None else np.asarray(table, dtype=float)
    if v_layout is not None:
        icfg[:, L.ICFG["VERTICAL"]] = L.EXCITATIONS[v_layout.kind]
        if v_layout.table is not None:  # after the horizontal record's samples, if any
            icfg[:, L.ICFG["V_TABLE_START"]] = len(table)
            table = np.concatenate([table, v_layout.table])
            cfg[:, L.CFG["V_TABLE_TAU0"]] = v_layout.table_tau0
            cfg[:, L.CFG["V_TABLE_DTAU"]] = v_layout.table_dtau
        else:
            v_exc = L.CFG["V_EXC"]
            cfg[:, v_exc : v_exc + v_layout.params.shape[1]] = v_layout.params
    return Encoded(cfg, icfg, np.ascontiguousarray(exc_params), table, excitation_end, free_flight, planned_end)


@dataclass(frozen=True)
class _VerticalLayout:
    """A vertical excitation in the engine's terms: its kind, a pulse's parameters (one row for
    every case, or one per case) or a record's samples (over g, from tau = table_tau0 every
    table_dtau), where it ends and the longest step that resolves it, and where 1 + a_v first
    reaches 0 (inf: never) [-]; end, h_max and free_flight are numbers or one per case."""

    kind: str
    params: np.ndarray | None
    table: np.ndarray | None
    table_tau0: float
    table_dtau: float
    end: float | np.ndarray
    h_max: float | np.ndarray
    free_flight: float | np.ndarray


def _vertical_layout(terms, spec, model, n):
    """The :class:`_VerticalLayout` of the ExcitationTerms of a vertical ground motion for n cases,
    checked; ValueError for a model that has no kernels of it or a bad excitation."""
    if not spec["kernels"].get("rocking_rhs_vertical"):
        raise ValueError(
            f"the model {spec.get('name', model)!r} has no equations under vertical ground motion"
            + (" (it does not rock: gravity does not act on it)" if spec["theta_index"] is None else "")
        )
    if terms.kind == "table":
        table = np.asarray(terms.table, dtype=float)
        _check_record(table, terms.table_tau0, terms.table_dtau, "a vertical record")
        end = terms.table_tau0 + terms.table_dtau * (len(table) - 1)
        flight = _table_free_flight(table, terms.table_tau0, terms.table_dtau)
        return _VerticalLayout(
            "table", None, table, float(terms.table_tau0), float(terms.table_dtau), end, H_MAX_CAP, flight
        )
    if terms.kind not in tables.EXCITATIONS:
        raise ValueError(f"unknown vertical excitation {terms.kind!r}")
    names = tables.EXCITATIONS[terms.kind]["params"]
    rows = _as_rows(terms.params)
    if rows.shape[1] != len(names) or rows.shape[1] > L.MAX_PULSE_PARAMS or len(rows) not in (1, n):
        raise ValueError(f"pulse {terms.kind!r} takes parameters {names} (one row, or one per case), got {rows.shape}")
    _check_parameters(names, rows, f"vertical pulse {terms.kind!r}")
    if len(rows) == 1:  # one pulse for every case: plain floats, cached
        params = tuple(rows[0].tolist())
        end, h_max = _one_pulse_extent(terms.kind, params)
        return _VerticalLayout(terms.kind, rows, None, 0.0, 1.0, end, h_max, _pulse_free_flight(terms.kind, params))
    end, h_max = _pulse_extent(terms.kind, rows)
    return _VerticalLayout(terms.kind, rows, None, 0.0, 1.0, end, h_max, pulse_free_flights(terms.kind, rows))


def _check_record(table, tau0, dtau, what):
    """ValueError unless a record's samples (over g) are at least two, finite, in one row, and its
    start tau0 and interval dtau [-] are finite with dtau > 0; ``what`` names it in the message."""
    if table is None or np.ndim(table) != 1 or len(table) < 2 or not np.all(np.isfinite(table)):
        raise ValueError(f"{what} needs at least two finite samples")
    if not (_real(tau0) and _real(dtau) and dtau > 0):
        raise ValueError(f"{what} needs a finite start and a sampling interval > 0")


def _table_free_flight(table, tau0, dtau):
    """The first tau where 1 + a_v of a record's samples (linearly interpolated) reaches 0 [-]."""
    below = np.flatnonzero(table <= -1.0)
    if not len(below):
        return math.inf
    k = int(below[0])
    if k == 0:
        return float(tau0)
    a0, a1 = float(table[k - 1]), float(table[k])
    return float(tau0 + dtau * (k - 1 + (-1.0 - a0) / (a1 - a0)))


#: Samples per period of a pulse's normal form (per radian over 2 pi of s = rate (tau - shift))
#: where its first crossing of a_v = -1 is looked for [-].
FREE_FLIGHT_SAMPLES_PER_PERIOD = 400
#: Iterations of the regula falsi that refines a crossing inside its sample interval (it ends at
#: rounding in far fewer) [-].
_FREE_FLIGHT_ITERATIONS = 100


def _monomial(terms, columns, rows):
    """The product of parameters ``terms`` ((name, power), ...) for each row of ``rows`` (n, k)."""
    value = np.ones(len(rows))
    for name, power in terms:
        value = value * rows[:, columns[name]] ** power
    return value


def pulse_free_flights(kind, rows):
    """For pulses of one kind, params ``rows`` (n, k): the first tau where 1 + a(tau) <= 0, each
    pulse read as a vertical ground acceleration over g (inf: never) [-].

    Every pulse of a shape is a scaled, shifted copy of one normalised pulse f (derive's normal
    form a = scale f(rate (tau - shift))): f is sampled once per shape, its running minimum gives
    every pulse's first sample below -1/|scale| at once, and a regula falsi on the pulse's own
    kernel refines each crossing inside its interval to rounding.
    """
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    spec = tables.EXCITATIONS[kind]
    form, columns = spec["normal_form"], {name: j for j, name in enumerate(spec["params"])}
    scale = _monomial(form["scale"], columns, rows)
    rate = _monomial(form["rate"], columns, rows)
    shift = rows[:, columns[form["shift"]]] if form["shift"] else np.zeros(len(rows))
    support = pulse_support(kind, rows)
    edges = rate[:, None] * (support - shift[:, None])  # the support in s, the same for a shape
    level = np.divide(-1.0, np.abs(scale), out=np.full(len(rows), -np.inf), where=scale != 0)
    flight = np.full(len(rows), np.inf)
    lo, hi = np.zeros(len(rows)), np.zeros(len(rows))
    kernel = BUILDERS[spec["kernel"]]()
    shapes = rows[:, [columns[name] for name in form["shape"]]]
    _, group = np.unique(shapes, axis=0, return_inverse=True)
    for g in range(int(group.max()) + 1 if len(rows) else 0):
        members = np.flatnonzero((group.ravel() == g) & (scale != 0))
        if not len(members):
            continue
        first = members[0]
        s0, s1 = edges[first]
        n = int(min(max(math.ceil((s1 - s0) / (2 * math.pi) * FREE_FLIGHT_SAMPLES_PER_PERIOD), 64), 10**6))
        s = np.linspace(s0, s1, n + 1)
        taus = shift[first] + s / rate[first]
        a = np.asarray(kernel.map(n + 1)(taus[None, :], np.tile(rows[first][:, None], n + 1))[0]).ravel()
        f = a / scale[first]
        # the least of sign(scale) f up to each sample, for either sign of the scale
        least = {1.0: np.minimum.accumulate(f), -1.0: np.minimum.accumulate(-f)}
        for sign, running in least.items():
            these = members[np.sign(scale[members]) == sign]
            j = np.searchsorted(-running, -level[these], side="left")  # first j with running[j] <= level
            crossing = j <= n
            at_start = crossing & (j == 0)
            flight[these[at_start]] = support[these[at_start], 0]
            inside = these[crossing & (j > 0)]
            jj = j[crossing & (j > 0)]
            lo[inside] = shift[inside] + s[jj - 1] / rate[inside]
            hi[inside] = shift[inside] + s[jj] / rate[inside]
            flight[inside] = np.nan  # to refine
    refine = np.flatnonzero(np.isnan(flight))
    if len(refine):
        flight[refine] = _first_root(kernel, rows[refine], lo[refine], hi[refine])
    return flight


def _first_root(kernel, rows, lo, hi):
    """Where 1 + a(tau) reaches 0 in [lo, hi], 1 + a > 0 at lo and <= 0 at hi, for each pulse
    (params ``rows``): Illinois regula falsi on its kernel, vectorised over the brackets still
    open; returns the end of each final bracket where 1 + a <= 0 [-]."""

    def height(taus, which):
        return 1.0 + np.asarray(kernel.map(len(which))(taus[None, :], rows[which].T)[0]).ravel()

    every = np.arange(len(rows))
    f_lo, f_hi = height(lo, every), height(hi, every)
    hi = np.where(f_lo <= 0, lo, hi)  # a crossing at lo, within rounding of the sampling
    side = np.zeros(len(rows))  # which end moved last (Illinois: halve the other end's height)
    for _ in range(_FREE_FLIGHT_ITERATIONS):
        which = np.flatnonzero((hi - lo > 4 * np.spacing(np.abs(hi))) & (f_hi < 0) & (f_lo > 0))
        if not len(which):
            break
        a, b, fa, fb = lo[which], hi[which], f_lo[which], f_hi[which]
        # at least a few ulps inside: a false position at the root's rounding would otherwise
        # shrink the bracket by ulps per step
        tol = 2 * np.spacing(np.abs(b))
        t = np.clip(b - fb * (b - a) / (fb - fa), a + tol, b - tol)
        ft = height(t, which)
        down = ft <= 0  # the crossing is at or before t
        last = side[which]
        f_lo[which] = np.where(down & (last == -1), 0.5 * fa, np.where(down, fa, ft))
        f_hi[which] = np.where(~down & (last == 1), 0.5 * fb, np.where(down, ft, fb))
        lo[which] = np.where(down, a, t)
        hi[which] = np.where(down, t, b)
        side[which] = np.where(down, -1.0, 1.0)
    return hi


@functools.lru_cache(maxsize=256)
def _pulse_free_flight(kind, params):
    """:func:`pulse_free_flights` of one pulse (a tuple of floats) [-]."""
    return float(pulse_free_flights(kind, np.array([params]))[0])


def tighter(cfg, factor=10.0):
    """The same cases with rtol and atol divided by ``factor`` (a retry after a failure)."""
    cfg = np.array(cfg, copy=True)
    cfg[..., L.CFG["RTOL"]] /= factor
    cfg[..., L.CFG["ATOL"]] /= factor
    return cfg

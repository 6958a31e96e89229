"""simulate(): one event-driven simulation in compiled code, returned as a Response.

Phases and transitions (docs: *Phases and transitions*): full contact (a linear
oscillator) until an uplift guard (a corner reaction) reaches zero; rocking on one
corner until theta returns to 0 (an impact, mapped by the chosen law) or passes
the overturning angle; back to full contact when an impact leaves too little
rocking to go on. Every threshold is dimensionless, so that similitude (Eq. 7)
holds exactly for the integrated equations.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np
from numpy.typing import ArrayLike

from ._caller import warn_the_caller
from ._engine import build as engine
from ._engine import layout as L
from ._engine.encoder import (
    ENERGY_RESIDUAL_WARNING,
    encode,
    energy_residual,
    excitation_terms,
    model_terms,
    run_energy_residual,
    starting_at_first_sample,
    tighter,
    vertical_on_the_run_axis,
)
from ._engine.memo import per_frozen_object
from .excitations import as_excitation
from .impact import ImpactLaw
from .options import IntegratorOptions
from .structures import FlexibleStructure, LinearOscillator, RigidBlock

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

    from .excitations import Excitation
    from .multimass import MultiMassStructure
    from .records import Record
    from .resultants import Resultants

#: What simulate() runs: any of the structures.
Structure = Union[FlexibleStructure, RigidBlock, LinearOscillator, "MultiMassStructure"]

__all__ = ["simulate", "Response", "Event", "SimulationError"]

#: The default output interval in tau = p t [-].
DEFAULT_OUTPUT_DTAU = 0.02
#: The most output points of one simulation (t_eval or the default grid) [-].
MAX_OUTPUT_POINTS = 20_000_000


class SimulationError(RuntimeError):
    """The integration failed; the message names the structure, the excitation and the time."""


@dataclass(frozen=True)
class Event:
    """One transition of a simulation (dimensional).

    kind : "uplift", "impact", "overturn" or "aborted_uplift" (rocking that never developed)
    t : time [s]
    phase_before, phase_after : 0 full contact, +1 rocking on the right corner, -1 on the left
    state_before, state_after : (u [m], theta [rad], u' [m/s], theta' [rad/s]); for a
        MultiMassStructure (u_1..u_n [m], theta [rad], u_1'..u_n' [m/s], theta' [rad/s]); for
        a user-defined model (rocking.usermodel) its coordinates beside theta [m or rad], theta,
        then their rates
    energy_before, energy_after : energy above rest per unit mass [J/kg]
    angular_momentum_before, angular_momentum_after : about the new pivot corner (a mechanism:
        about every part's new corner), per unit mass [m^2/s], for the models with a coordinate
        beside theta (the flexible, multi-mass and user models); 0 for the rigid ones
    inadmissible : the law's post-impact state would drive the lifted corner into the ground,
        so the structure went to full contact with the `sticking` velocities
    returned_to_contact : the rocking left by the impact was below the return threshold
    energy_gain : the impact added energy (possible under `momentum` and `restitution`)
    """

    kind: str
    t: float
    phase_before: int
    phase_after: int
    state_before: tuple
    state_after: tuple
    energy_before: float
    energy_after: float
    angular_momentum_before: float
    angular_momentum_after: float
    inadmissible: bool = False
    returned_to_contact: bool = False
    energy_gain: bool = False

    @property
    def energy_loss(self) -> float:
        """Energy lost at this event per unit mass [J/kg] (negative if gained)."""
        return self.energy_before - self.energy_after


class _Deferred:
    """A value computed on first access: ``build(*args)``, kept once built. Module level (not
    a closure) so that a Response that was never asked for its events still pickles."""

    __slots__ = ("args", "build")

    def __init__(self, build, *args):
        self.build, self.args = build, args


class _DeferredField:
    """A dataclass field whose value may be given as a :class:`_Deferred`: it is built when the
    attribute is first read, then stored (``simulate()`` defers to that moment what most callers
    never read: the Event objects, the rates and the phase, ground acceleration and energy
    columns, each the same array an eager build gives)."""

    def __set_name__(self, owner, name):
        self.slot = "_deferred_" + name

    def __get__(self, obj, objtype=None):
        if obj is None:
            raise AttributeError(self.slot)  # no class-level default: the field stays required
        value = obj.__dict__[self.slot]
        if isinstance(value, _Deferred):
            value = obj.__dict__[self.slot] = value.build(*value.args)
        return value

    def __set__(self, obj, value):
        obj.__dict__[self.slot] = value


@dataclass
class Response:
    """The result of :func:`simulate` (dimensional; the dimensionless forms are properties).

    t [s], u [m], theta [rad], u_dot [m/s], theta_dot [rad/s], phase (0, +1, -1),
    ground_acceleration [m/s^2] and vertical_ground_acceleration [m/s^2] (upwards; zeros without
    a vertical component) on the output grid; energy [J/kg] above rest, ground_work,
    damping_work and impact_loss [J/kg] accumulated from t = 0 (per unit of the total mass).
    The energy and the ground accelerations are computed by the engine's kernels when first read
    (all in one call), the Event objects when ``events`` is first read.
    For a MultiMassStructure u and u_dot hold one row per mass (shape (n, len(t))) and u_max
    one maximum of |u_i| per mass [m], located exactly by the engine. For a user-defined model
    (rocking.usermodel) u, u_dot and u_max hold one row (one maximum) per coordinate beside
    theta, in its own unit (m for a length, rad for an angle).
    ``stats``: the engine's accepted and rejected steps (n_steps, n_rejected_steps), and
    t_free_contact [s]: from when on the response is the closed-form free vibration in full
    contact (docs: *Phases and transitions*), or None.
    ``vertical``: the vertical excitation of the run (None: none); ``t_free_flight`` [s]: where
    the run ended because the ground started to fall faster than g (nan: it did not).
    """

    structure: Structure
    excitation: Excitation | Record | None
    impact_law: str
    t: np.ndarray
    u: np.ndarray
    theta: np.ndarray
    # the rarely read columns are built when first read (required fields: see events)
    u_dot: np.ndarray = _DeferredField()  # type: ignore[assignment]
    theta_dot: np.ndarray = _DeferredField()  # type: ignore[assignment]
    phase: np.ndarray = _DeferredField()  # type: ignore[assignment]
    ground_acceleration: np.ndarray = _DeferredField()  # type: ignore[assignment]
    vertical_ground_acceleration: np.ndarray = _DeferredField()  # type: ignore[assignment]
    energy: np.ndarray = _DeferredField()  # type: ignore[assignment]
    ground_work: np.ndarray = _DeferredField()  # type: ignore[assignment]
    damping_work: np.ndarray = _DeferredField()  # type: ignore[assignment]
    impact_loss: np.ndarray = _DeferredField()  # type: ignore[assignment]
    theta_max: float  # type: ignore[misc]
    t_theta_max: float  # type: ignore[misc]
    overturned: bool  # type: ignore[misc]
    t_overturn: float  # type: ignore[misc]
    # a required field (the descriptor gives no class default); mypy reads it as a default
    events: list[Event] = _DeferredField()  # type: ignore[assignment]
    energy_balance_residual: float  # type: ignore[misc]  # (see events)
    u_max: object = 0.0  # [m]: a float, or one per mass (an array) for a MultiMassStructure
    model: str = ""
    falling_at_end: bool = False
    vertical: Excitation | Record | None = None
    t_free_flight: float = math.nan  # [s]: where the run ended, the ground falling faster than g (nan: never)
    warnings: list = field(default_factory=list)
    stats: dict = field(default_factory=dict)
    #: the forward sensitivities of a run asked for them (simulate(sensitivities=...)), else None
    sensitivities: Any = None

    def _sensitivities(self, what="this run has no sensitivities"):
        if self.sensitivities is None:
            raise ValueError(f"{what}: simulate(..., sensitivities=[names])")
        return self.sensitivities

    def sensitivity(self, quantity: str, name: str) -> Any:
        """d(quantity)/d(name) [the quantity's unit over the parameter's]: ``quantity`` one of
        theta_max [rad], t_theta_max [s], u_max [m] (one per coordinate for a tower or a user
        model), t_overturn [s], peaks [rad] and peaks.t [s] (aligned with :attr:`peaks`),
        events.t [s] and events.state_after (aligned with :attr:`events`, in the units of
        Event.state_after); nan where it does not exist (a grazing event before it, an overturned
        run's theta_max, ...): :meth:`sensitivity_reason` says why."""
        return self._sensitivities().value(quantity, name)

    def sensitivity_reason(self, quantity: str, name: str) -> str | None:
        """Why d(quantity)/d(name) does not exist (a str), or None where it does."""
        sens = self._sensitivities()
        value = sens.value(quantity, name)
        if np.all(np.isfinite(value)):
            return None
        taus = {"theta_max": "TAU_THETA_MAX", "t_theta_max": "TAU_THETA_MAX", "t_overturn": "TAU_OVERTURN"}
        tau = float(sens.run_summary[L.SUM[taus[quantity]]]) if quantity in taus else math.inf
        return sens.reason(quantity, tau) or "a grazing or non-smooth event before it (see the events' sensitivities)"

    def sensitivity_history(self, name: str) -> dict:
        """d/d(name) of u [m], theta [rad], u_dot [m/s] and theta_dot [rad/s] on the output grid,
        at fixed t (over the parameter's unit; nan after an event with no derivative)."""
        return self._sensitivities().history(name)

    def sensitivity_growth(self, name: str) -> float:
        """The largest |d x / d z| of the dimensionless state over the run [-]: how much the
        sensitivity to ``name`` grew (long chaotic records make it grow)."""
        return self._sensitivities().growth(name)

    @property
    def peaks(self) -> tuple[np.ndarray, np.ndarray]:
        """The times [s] and values [rad] of theta's local extrema (a run with sensitivities)."""
        sens = self._sensitivities("Response.peaks are recorded by a run with sensitivities")
        taus = sens.peaks[:, L.PEAK["TAU"]]
        return taus / sens.p + sens.t_origin, sens.peaks[:, L.PEAK["THETA"]].copy()

    @property
    def alpha(self) -> float:
        """Slenderness of the structure [rad] (nan for the linear oscillator, which does not rock)."""
        return getattr(self.structure, "alpha", math.nan)

    @property
    def theta_max_over_alpha(self) -> float:
        """Maximum |theta| over alpha [-] (the paper's rocking demand)."""
        return self.theta_max / self.alpha if self.alpha else math.nan

    @property
    def tau(self) -> np.ndarray:
        """Dimensionless time p t [-]."""
        return self.t * self.structure.p

    @property
    def impacts(self) -> list[Event]:
        """The impact events, in time order."""
        return [e for e in self.events if e.kind == "impact"]

    @property
    def uplifts(self) -> list[Event]:
        """The uplift events, in time order."""
        return [e for e in self.events if e.kind == "uplift"]

    @property
    def n_impacts(self) -> int:
        """The number of impacts [-]."""
        return len(self.impacts)

    @property
    def n_uplifts(self) -> int:
        """The number of uplifts [-]."""
        return len(self.uplifts)

    @functools.cached_property
    def resultants(self) -> Resultants:
        """Base shear, overturning moment and absolute accelerations on the output grid, from the
        state history and the derived equations (:func:`rocking.resultants.response_resultants`);
        computed once, on first use."""
        from .resultants import response_resultants

        return response_resultants(self)

    @property
    def base_shear(self) -> np.ndarray:
        """Horizontal force of the structure on its foundation, -sum m_i X_i'' [N] (per unit mass
        [N/kg] for a FlexibleStructure or a point-mass RigidBlock, which carry no mass)."""
        return self.resultants.base_shear

    @property
    def overturning_moment(self) -> np.ndarray:
        """Moment of the structure on its foundation about the base centre, positive towards
        positive theta [N m] (per unit mass [N m/kg] for the single-mass models)."""
        if self.resultants.overturning_moment is None:
            raise ValueError("the linear oscillator has no geometry: it has no overturning moment")
        return self.resultants.overturning_moment

    @property
    def absolute_acceleration(self) -> np.ndarray:
        """Horizontal absolute acceleration of the mass [m/s^2]; one row per mass for a
        MultiMassStructure."""
        values = self.resultants.absolute_acceleration
        return values if np.ndim(self.u) == 2 else values[0]

    @property
    def top_acceleration(self) -> np.ndarray:
        """Horizontal absolute acceleration of the top mass [m/s^2]."""
        return self.resultants.top_acceleration

    def summary(self) -> dict[str, Any]:
        """The headline numbers as plain Python values (what ``rocking simulate --json`` prints)."""
        return {
            "model": self.model,
            "impact_law": self.impact_law,
            "theta_max": self.theta_max,
            # no ratio rather than a nan (the linear oscillator has no slenderness) or the
            # overturning angle over alpha (an overturned structure has no finite demand)
            "theta_max_over_alpha": (
                self.theta_max_over_alpha
                if self.structure.model_terms().alpha is not None and not self.overturned
                else None
            ),
            "t_theta_max": self.t_theta_max,
            "overturned": self.overturned,
            "falling_at_end": self.falling_at_end,
            "t_overturn": self.t_overturn if self.overturned else None,
            "n_impacts": self.n_impacts,
            "n_uplifts": self.n_uplifts,
            "n_energy_gaining_impacts": sum(e.energy_gain for e in self.impacts),
            "u_max": self.u_max.tolist() if isinstance(self.u_max, np.ndarray) else self.u_max,
            "energy_balance_residual": self.energy_balance_residual,
            "warnings": list(self.warnings),
            "t_end": float(self.t[-1]) if len(self.t) else 0.0,
            **(
                {"t_free_flight": None if math.isnan(self.t_free_flight) else self.t_free_flight}
                if self.vertical is not None
                else {}
            ),
            **dict(self.stats.items()),
        }

    def plot(self, path: str | Path | None = None, title: str | None = None) -> Figure:
        """Draw theta/alpha and u against t as in the paper's Fig. 2; save to ``path`` if given.

        Returns the matplotlib figure.
        """
        from .plots.response import plot_response

        return plot_response(self, path=path, title=title)

    def to_dataset(self, inputs: Mapping[str, Any] | None = None) -> xr.Dataset:
        """The history as an xarray Dataset: time t [s], theta [rad], u [m], rates, phase, ground
        acceleration [m/s^2] and energies [J/kg] with units, the inputs in attrs (see
        :func:`rocking.history.response_dataset`)."""
        from .history import response_dataset

        return response_dataset(self, inputs)


def _state_values(state_names, u, theta, u_dot, theta_dot, scale, p):
    """The dimensionless state of a model table, from (u [m], theta [rad], u' [m/s], theta' [rad/s])."""
    values = {"uh": u / scale, "theta": theta, "uh_d": u_dot / (scale * p), "th_d": theta_dot / p}
    return np.array([values[name] for name in state_names])


def _multi_mass_count(names):
    """The number of masses of a multi-mass model's state names (0 for every other model)."""
    return sum(1 for name in names if name.startswith("uh_") and not name.startswith("uh_d"))


def _initial_state(structure, initial, terms):
    """The model's dimensionless initial state and the starting phase."""
    if initial is None:
        return None, 0  # at rest (encode() writes zeros)
    names = terms.spec["state"]
    own_state = terms.coordinate_scales is not None  # a model that names its own state (a user model)
    n_masses = _multi_mass_count(names) or (len(names) // 2 - 1 if own_state else 0)
    if n_masses or own_state:  # own_state: a rigid user model's (theta, theta') too
        try:
            values = [float(v) for v in initial]
        except (TypeError, ValueError):
            values = None
        if values is None or len(values) != len(names):
            if own_state:
                raise ValueError(
                    f"initial must be the state {tuple(names)} of the model {terms.name!r} "
                    "(coordinates in m or rad, then theta [rad], then their rates [m/s or rad/s]): "
                    f"{len(names)} numbers"
                )
            raise ValueError(
                f"initial must be (u_1..u_{n_masses} [m], theta [rad], u_1'..u_{n_masses}' [m/s], "
                f"theta' [rad/s]): {len(names)} numbers"
            )
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"initial state must be finite, got {initial!r}")
        scale, p = terms.length_scale, terms.p
        scales = terms.coordinate_scales if terms.coordinate_scales is not None else (scale,) * n_masses
        factor = np.array([*scales, 1.0, *(c * p for c in scales), p])
        theta, theta_dot = values[n_masses], values[-1]
        phase = int(np.sign(theta)) if theta else int(np.sign(theta_dot))
        return np.array(values) / factor, phase
    try:
        u, theta, u_dot, theta_dot = (float(v) for v in initial)
    except (TypeError, ValueError):
        raise ValueError("initial must be (u [m], theta [rad], u' [m/s], theta' [rad/s])") from None
    if not all(math.isfinite(v) for v in (u, theta, u_dot, theta_dot)):
        raise ValueError(f"initial state must be finite, got {initial!r}")
    # what the model's state holds decides, not its class
    if (u or u_dot) and "uh" not in names:
        raise ValueError(f"the {terms.name} model has no elastic translation: initial u and u' must be 0")
    if (theta or theta_dot) and terms.spec["theta_index"] is None:
        raise ValueError(f"the {terms.name} model does not rock: initial theta and theta' must be 0")
    phase = int(np.sign(theta)) if theta else int(np.sign(theta_dot))
    return _state_values(names, u, theta, u_dot, theta_dot, terms.length_scale, terms.p), phase


_STEP_LIMITS = (L.STATUS_CODES["MAX_STEPS"], L.STATUS_CODES["STEP_UNDERFLOW"])
#: From this omega_n/p on, the rigid model is the flexible one to within (p/omega_n)^2 <= 1e-8 [-].
RIGID_LIMIT_OMEGA_N_OVER_P = 1e4


def _step_limit_advice(structure, t_end, options):
    """What made a valid run hit the step limit, and what to do: '; ' and a sentence, or ''.

    The scales that make a rocking run stiff or long are named from the structure's own
    dimensionless groups (omega_n/p, zeta, alpha) and the run's length [s]."""
    ratio = getattr(structure, "omega_n_over_p", None)
    zeta = getattr(structure, "zeta", None)
    alpha = getattr(structure, "alpha", None)
    p = getattr(structure, "p", None)
    hints = []
    if isinstance(ratio, float) and ratio >= RIGID_LIMIT_OMEGA_N_OVER_P:
        hints.append(
            f"the elastic mode is {ratio:.3g} times faster than rocking (omega_n/p): the rigid model "
            f"(RigidBlock, `--model rigid` with the same --p and --alpha) gives the same rocking to within "
            f"(p/omega_n)^2 = {ratio**-2:.1e}"
        )
    elif isinstance(ratio, float) and isinstance(p, float):
        periods = ratio * p * t_end / (2 * math.pi)
        damped = f", with zeta = {zeta:g}" if isinstance(zeta, float) else ""
        hints.append(f"the run spans {periods:.3g} periods of the elastic mode (omega_n/p = {ratio:.3g}{damped})")
    if isinstance(alpha, float) and alpha < 0.01:
        hints.append(f"alpha = {alpha:.3g} rad is so slender that impacts follow each other within tiny times")
    hints.append(
        f"a looser tolerance (rtol = {10 * options.rtol:g}), a shorter run than t_end = {t_end:.6g} s, or "
        f"more steps (IntegratorOptions(max_steps=...), now {options.max_steps})"
    )
    return "; " + "; ".join(hints)


def _describe(structure, excitation, law):
    return f"{structure!r} under {excitation!r} with the {str(law)!r} impact law"


@dataclass
class _Prepared:
    """What simulate() makes of its arguments before the engine runs: the structure's plan, the
    checked excitation, law and options, p [rad/s], g [m/s^2], the record's time origin [s] and
    the encoded run (rocking._engine.encoder.encode)."""

    plan: Any
    terms: Any
    excitation: Any
    law: ImpactLaw
    options: IntegratorOptions
    p: float
    g: float
    t_origin: float
    vertical: Any
    encoded: Any
    phase0: int

    @property
    def state_factors(self) -> np.ndarray:
        """The physical factor of each entry of the model's dimensionless state (m, 1, m/s,
        rad/s, ...: its Response unit over the engine's)."""
        nx = len(self.terms.spec["state"])
        rows = np.abs(np.array(_event_states(self.terms.model, np.eye(nx), self.terms), dtype=float))
        return rows.sum(axis=1)


def _prepare(structure, excitation, t_end, impact, options, initial, vertical):
    """simulate()'s arguments checked and encoded for the engine (:class:`_Prepared`); also what
    the sensitivities differentiate (rocking.sensitivity)."""
    plan = _plan(structure)
    terms = plan.terms
    if excitation is not None:
        excitation = as_excitation(excitation)
    law = ImpactLaw.of(impact)
    options = IntegratorOptions.of(options)
    if options.stop_when_settled:
        raise ValueError(
            "simulate() returns the whole time history, so it cannot stop when the demand is settled; "
            "stop_when_settled is for summary-only sweeps (rocking.sweep, demand maps, spectra): "
            "leave it None or False here"
        )
    if not options.overturn_angle <= plan.overturn_limit:
        raise ValueError(f"overturn_angle must be in (0, pi/2 + alpha] [rad], got {options.overturn_angle!r}")

    p, g = terms.p, structure.g
    exc = excitation_terms(excitation, p, g)
    # a record's time origin is its own: the run starts at its first sample if that is before
    # t = 0, and every time is reported on the record's axis
    exc, tau_origin = starting_at_first_sample(exc)
    t_origin = tau_origin / p
    vertical_terms = None
    if vertical is not None:
        vertical = as_excitation(vertical)
        vertical_terms = vertical_on_the_run_axis(excitation_terms(vertical, p, g), tau_origin, p)
    if t_end is not None and not (
        isinstance(t_end, (int, float, np.integer, np.floating))
        and not isinstance(t_end, bool)
        and math.isfinite(t_end)
        and t_end > t_origin
    ):
        raise ValueError(f"t_end must be a finite time after the start, {t_origin:g} s [s], got {t_end!r}")
    x0, phase0 = _initial_state(structure, initial, terms)
    kind = exc.kind if exc is not None else "none"
    encoded = encode(
        terms.model,
        terms.params,
        law,
        kind,
        exc.params if exc else (),
        None if t_end is None else p * (t_end - t_origin),
        options,
        x0=x0,
        phase0=phase0,
        table=exc.table if exc is not None else None,
        table_tau0=exc.table_tau0 if exc is not None else 0.0,
        table_dtau=exc.table_dtau if exc is not None else 1.0,
        model_table=terms.table,
        vertical=vertical_terms,
    )
    return _Prepared(plan, terms, excitation, law, options, p, g, t_origin, vertical, encoded, phase0)


def simulate(
    structure: Structure,
    excitation: Excitation | Record | None = None,
    *,
    t_end: float | None = None,
    impact: ImpactLaw | str = "rigid",
    options: IntegratorOptions | None = None,
    t_eval: ArrayLike | None = None,
    initial: Sequence[float] | None = None,
    vertical: Excitation | Record | None = None,
    sensitivities: Sequence[str] | str | None = None,
) -> Response:
    """Simulate ``structure`` under ``excitation`` with event handling in compiled code.

    Parameters
    ----------
    structure : FlexibleStructure, RigidBlock, LinearOscillator, MultiMassStructure or a user model's
        The structure; a user-defined model's structure comes from
        :meth:`rocking.usermodel.UserModel.structure`.
    excitation : Excitation or Record, optional
        An excitation from rocking.excitations (or anything with an ``as_ground_acceleration()``
        method, such as a Record); None for free motion.
    t_end : float, optional
        End time [s]; default: the end of the excitation plus 20/p (free motion after it).
    impact : ImpactLaw or str
        The impact law (docs: *Impact laws*), e.g. ``"rigid"`` or
        ``ImpactLaw("restitution", 0.8)``; for rigid blocks `rigid` and `momentum` use
        Housner's coefficient of the block.
    options : IntegratorOptions, optional
        Tolerances and thresholds of the integration (default ``IntegratorOptions()``).
    t_eval : array_like, optional
        Output times [s] (non-decreasing, within [0, t_end]); default every 0.02/p.
    initial : sequence of float, optional
        (u [m], theta [rad], u' [m/s], theta' [rad/s]) at t = 0; default rest (for a
        MultiMassStructure (u_1..u_n [m], theta [rad], u_1'..u_n' [m/s], theta' [rad/s]); for a
        user-defined model its state (coordinates beside theta, theta, then their rates)).
    vertical : Excitation or Record, optional
        The vertical ground acceleration, positive upwards (a record's UP channel, any pulse), on
        the time axis of ``excitation``: gravity then acts as g + a_v(t) in every phase, uplift,
        impact and overturning included. Where the ground falls faster than g (g + a_v < 0) the
        structure would leave the ground; free flight is not modelled, so the run ends there and
        says so (``Response.t_free_flight``, a warning). Not for the linear oscillator, on which
        gravity does not act.
    sensitivities : sequence of str or str, optional
        Parameters to differentiate every result by, through every impact (rocking.sensitivity:
        a structure parameter by its constructor name, ``restitution``, ``excitation.<field>``,
        ``excitation.scale``, ``initial.<entry>``; up to 16, or one comma-separated str). Read
        them with ``Response.sensitivity(quantity, name)`` and ``sensitivity_history(name)``.

    Returns
    -------
    Response

    Raises
    ------
    ValueError for bad input; SimulationError when the integration fails even after retrying
    with a tenfold tighter tolerance.
    """
    args = dict(
        structure=structure,
        excitation=excitation,
        t_end=t_end,
        impact=impact,
        options=options,
        initial=initial,
        vertical=vertical,
    )
    prepared = _prepare(**args)
    directions = None
    if sensitivities is not None:
        from .sensitivity import seeds_for

        names, directions = seeds_for(sensitivities, _prepare, args)
        seeds = np.array([d.seed for d in directions])
    plan, terms, excitation, law, options = (
        prepared.plan,
        prepared.terms,
        prepared.excitation,
        prepared.law,
        prepared.options,
    )
    p, g, t_origin, vertical, encoded = prepared.p, prepared.g, prepared.t_origin, prepared.vertical, prepared.encoded
    cfg, icfg = encoded.cfg[0], encoded.icfg[0]
    tau_end = float(cfg[_CFG_TAU_END])
    # output times are checked against the end asked for: a run that ends early at a free flight
    # fills its grid up to there, as one that overturns does
    tau_planned = float(encoded.planned_end[0]) if encoded.planned_end is not None else tau_end
    if t_eval is None:
        n = math.ceil(tau_end / DEFAULT_OUTPUT_DTAU)
        if n + 1 > MAX_OUTPUT_POINTS:
            raise ValueError(
                f"the default output grid would have {n + 1} points (> {MAX_OUTPUT_POINTS}); "
                "shorten t_end or pass t_eval"
            )
        tau_out = _uniform_grid(tau_end, n + 1)
    else:
        t_eval = np.asarray(t_eval, dtype=float)
        tau_out = p * (t_eval - t_origin)
        if (
            t_eval.ndim != 1
            or len(t_eval) == 0
            or len(t_eval) > MAX_OUTPUT_POINTS
            or not np.all(np.isfinite(t_eval))
            or np.any(np.diff(t_eval) < 0)
            or tau_out[0] < -1e-12 * tau_end
            or tau_out[-1] > tau_planned * (1 + 1e-12)
        ):
            raise ValueError(
                f"t_eval must be a non-empty, non-decreasing array of times in [{t_origin:g} s, t_end] [s]"
            )
        tau_out = np.clip(tau_out, 0.0, tau_planned)

    run_cfg = cfg
    for attempt in range(2):
        if attempt:
            run_cfg = tighter(cfg)
        if directions is None:
            raw = engine.run(run_cfg, icfg, encoded.exc[0], encoded.table, tau_out, library=terms.library)
        else:
            library = None if terms.source is None else terms.source.sensitivity_library
            sens = engine.run_sensitivities(
                run_cfg, icfg, encoded.exc[0], encoded.table, tau_out, seeds, library=library
            )
            raw = sens.run
        if raw.status == 0:
            break
        t_fail = raw.summary[L.SUM["TAU_FINAL"]] / p
        reason = L.STATUS.get(raw.status, f"status {raw.status}")
        if raw.status == L.STATUS_CODES["SINGULAR"]:
            raise SimulationError(
                f"{_describe(structure, excitation, law)}: {reason} at t = {t_fail:.6g} s; the model "
                f"does not apply beyond this point (the elastic translation reached the base width)"
            )
        if attempt == 1:
            advice = _step_limit_advice(structure, tau_end / p, options) if raw.status in _STEP_LIMITS else ""
            raise SimulationError(
                f"{_describe(structure, excitation, law)}: integration failed at t = {t_fail:.6g} s "
                f"({reason}) with rtol = {options.rtol:g} and, retried, rtol = {run_cfg[L.CFG['RTOL']]:g}{advice}"
            )
    run = (run_cfg, icfg, encoded.exc[0], encoded.table)
    free_flight = encoded.free_flight[0] if encoded.free_flight is not None else math.inf
    # reported only where the run reached it (not where it overturned or failed before)
    reached = raw.summary[L.SUM["TAU_FINAL"]] >= free_flight * (1 - 1e-12) and free_flight <= tau_end
    response = _response(
        structure,
        excitation,
        law.name,
        raw,
        plan,
        g,
        tau_out,
        t_origin,
        float(encoded.excitation_end[0]),
        run,
        vertical,
        free_flight / p + t_origin if reached else math.nan,
    )
    if directions is not None:
        response.sensitivities = _sensitivities(names, directions, sens, plan, prepared, tau_out)
    return response


def _sensitivities(names, directions, sens, plan, prepared, tau_out):
    """The Response's :class:`rocking.sensitivity.Sensitivities` of an engine run with them."""
    from .sensitivity import Sensitivities

    terms = plan.terms
    if terms.coordinate_scales is not None:
        slots = tuple(range(len(terms.coordinate_scales)))
    elif plan.n_masses:
        slots = tuple(range(plan.n_masses))
    else:
        slots = () if plan.columns.indices[0] is None else (plan.columns.indices[0],)
    columns = plan.columns
    return Sensitivities(
        names=names,
        directions=directions,
        summary=sens.summary,
        events=sens.events,
        outputs=sens.outputs,
        peaks=sens.peaks,
        run_summary=sens.run.summary,
        run_events=sens.run.events,
        outputs_x=sens.run.y,
        tau_out=np.asarray(tau_out),
        p=prepared.p,
        t_origin=prepared.t_origin,
        factors=prepared.state_factors,
        theta_index=plan.theta_index,
        coordinate_slots=slots,
        u_max_is_array=terms.coordinate_scales is not None or bool(plan.n_masses),
        event_states=functools.partial(_event_states, terms.model, terms=terms),
        history_columns=lambda values: dict(zip(("u", "theta", "u_dot", "theta_dot"), columns.all(values))),
    )


def _uniform_grid(end, num):
    """``np.linspace(0.0, end, num)`` (the same floats: its arithmetic for a start at 0 and
    num >= 2), without its generic overhead [same unit as ``end``]."""
    grid = np.arange(num, dtype=float)
    grid *= end / (num - 1)
    grid[-1] = end
    return grid


_CFG_TAU_END = L.CFG["TAU_END"]


@dataclass(frozen=True)
class _Plan:
    """What simulate() derives from a structure alone: its model terms and where its outputs
    are in the engine's arrays (derived once per built-in structure object, see :func:`_plan`)."""

    terms: Any
    names: tuple  # the model's state names
    n_masses: int  # masses of a multi-mass model (0 for every other)
    alpha: float | None  # slenderness of a rocking model [rad]
    overturn_limit: float  # the largest overturn_angle, pi/2 + alpha [rad]
    theta_index: int | None  # theta and its rate in the state (None: the model does not rock)
    rate_index: int | None
    columns: _StateColumns  # the state's columns in the Response's units
    name: str  # the model's name (Response.model)

    @classmethod
    def of(cls, structure):
        terms = model_terms(structure)
        names = tuple(terms.spec["state"])
        rocks = "theta" in names and "th_d" in names
        return cls(
            terms=terms,
            names=names,
            n_masses=_multi_mass_count(names),
            alpha=terms.alpha,
            overturn_limit=math.pi / 2 + getattr(structure, "alpha", 0.0),
            theta_index=names.index("theta") if rocks else None,
            rate_index=names.index("th_d") if rocks else None,
            columns=_StateColumns.of(terms, names),
            name=terms.name,
        )


#: The :class:`_Plan` of a structure, kept while the structure lives when it is frozen (the
#: built-in ones); a user-defined model's is derived on every call.
_plan = per_frozen_object(_Plan.of)


def _falling_at_end(summary, plan, ground_end):
    """Whether the run ended (at t_end) rocking past the vertical through the pivot with the
    ground at rest and without the energy to come back: the structure is falling.

    The test is the rigid point mass's (exact for Housner's models; for the flexible structure
    it neglects u): s theta > alpha, and either moving away from the vertical (s theta' >= 0)
    or, moving back, with too little energy to climb over it: th_d^2/2 + cos(s theta - alpha) < 1.
    """
    phase = int(summary[_S_PHASE_FINAL])
    alpha = plan.alpha
    if phase == 0 or alpha is None:
        return False
    if summary[_S_TAU_FINAL] < ground_end:
        return False  # the ground still moves
    s_theta = phase * summary[_S_X_FINAL + plan.theta_index]
    s_rate = phase * summary[_S_X_FINAL + plan.rate_index]
    return bool(s_theta > alpha and (s_rate >= 0 or s_rate**2 / 2 + math.cos(s_theta - alpha) < 1))


def _columns(model, values, terms):
    """(u [m], theta [rad], u' [m/s], theta' [rad/s]) from rows of a model's dimensionless
    state; entries the model does not have are 0. For a multi-mass model u and u' hold one
    row per mass."""
    return _StateColumns.of(terms).all(values)


@dataclass(frozen=True)
class _StateColumns:
    """How (u, theta, u', theta') come from rows of a model's dimensionless state (plain values,
    so that a deferred column of a Response pickles)."""

    width: int  # the state's size
    n_masses: int  # masses of a multi-mass model (0 for every other)
    coordinate_scales: tuple | None  # a user model's scale of each coordinate [m or 1]
    indices: tuple  # where (uh, theta, uh_d, th_d) are in a single-mass model's state (None: not there)
    scale: float  # the length scale [m]
    p: float  # the frequency parameter [rad/s]

    @classmethod
    def of(cls, terms, names=None):
        names = terms.spec["state"] if names is None else names
        return cls(
            width=len(names),
            n_masses=_multi_mass_count(names),
            coordinate_scales=None if terms.coordinate_scales is None else tuple(terms.coordinate_scales),
            indices=tuple(names.index(name) if name in names else None for name in ("uh", "theta", "uh_d", "th_d")),
            scale=terms.length_scale,
            p=terms.p,
        )

    def all(self, values):
        """The four columns (u, theta, u', theta')."""
        return [self.column(values, k) for k in range(4)]

    def column(self, values, k):
        """Column k of (u [m], theta [rad], u' [m/s], theta' [rad/s]); u and u' one row per
        mass (per coordinate) for a multi-mass (a user) model."""
        values = (values if values.ndim == 2 else np.atleast_2d(values))[:, : self.width]
        scale, p = self.scale, self.p
        if self.coordinate_scales is not None:  # a user model: (q, theta, q', theta'), q one row each
            c = np.array(self.coordinate_scales)[:, None]
            n = len(c)
            if k == 0:
                return values[:, :n].T * c
            if k == 1:
                return values[:, n]
            if k == 2:
                return values[:, n + 1 : -1].T * c * p
            return values[:, -1] * p
        n_masses = self.n_masses
        if n_masses:
            if k == 0:
                return values[:, :n_masses].T * scale
            if k == 1:
                return values[:, n_masses]
            if k == 2:
                return values[:, n_masses + 1 : -1].T * scale * p
            return values[:, -1] * p
        index = self.indices[k]
        if index is None:
            return np.zeros(len(values))
        return values[:, index] * (scale, 1.0, scale * p, p)[k]


def _event_states(model, values, terms):
    """The dimensional state of each event row, as tuples in the order of Event.state_before."""
    u, theta, u_dot, theta_dot = _columns(model, values, terms)
    if u.ndim == 2:
        return np.column_stack([u.T, theta, u_dot.T, theta_dot]).tolist()
    return np.column_stack([u, theta, u_dot, theta_dot]).tolist()


def _events(raw_events, terms, energy_rest, energy_scale, t_origin):
    """The Event objects of the engine's event rows (dimensional), in time order."""
    E = L.EV
    p, scale = terms.p, terms.length_scale
    kinds = {v: k for k, v in L.EVENT_KINDS.items()}
    # the states of every event at once, as (u, theta, u', theta') rows
    states_before = _event_states(terms.model, raw_events[:, E.slice("X_BEFORE")], terms)
    states_after = _event_states(terms.model, raw_events[:, E.slice("X_AFTER")], terms)
    columns = (
        "KIND",
        "TAU",
        "PHASE_BEFORE",
        "PHASE_AFTER",
        "ENERGY_BEFORE",
        "ENERGY_AFTER",
        "ANG_MOM_BEFORE",
        "ANG_MOM_AFTER",
        "FLAGS",
    )
    rest, momentum_scale = energy_rest, scale**2 * p
    inadmissible, returned = L.FLAGS["INADMISSIBLE"], L.FLAGS["RETURN"] | L.FLAGS["ZENO"]
    gain = L.FLAGS["ENERGY_GAIN"]
    rows = raw_events[:, [E[c] for c in columns]].tolist()  # plain floats: one conversion for all
    events = []
    for (kind, tau, pb, pa, eb, ea, lb, la, flags), before, after in zip(rows, states_before, states_after):
        flags = int(flags)
        events.append(
            Event(
                kind=kinds[int(kind)],
                t=tau / p + t_origin,
                phase_before=int(pb),
                phase_after=int(pa),
                state_before=tuple(before),
                state_after=tuple(after),
                energy_before=(eb - rest) * energy_scale,
                energy_after=(ea - rest) * energy_scale,
                angular_momentum_before=lb * momentum_scale,
                angular_momentum_after=la * momentum_scale,
                inadmissible=bool(flags & inadmissible),
                returned_to_contact=bool(flags & returned),
                energy_gain=bool(flags & gain),
            )
        )
    return events


# the summary's and aux rows' fields read per run, looked up once (hot: every simulate() call)
_S_PHASE_FINAL, _S_TAU_FINAL, _S_X_FINAL = L.SUM["PHASE_FINAL"], L.SUM["TAU_FINAL"], L.SUM["X_FINAL"]
_S_ENERGY_REST, _S_OVERTURNED, _S_COORD_ABS_MAX = L.SUM["ENERGY_REST"], L.SUM["OVERTURNED"], L.SUM["COORD_ABS_MAX"]
_S_THETA_MAX, _S_TAU_THETA_MAX, _S_TAU_OVERTURN = L.SUM["THETA_MAX"], L.SUM["TAU_THETA_MAX"], L.SUM["TAU_OVERTURN"]
_S_TAU_FREE_CONTACT = L.SUM["TAU_FREE_CONTACT"]
_S_N_STEPS, _S_N_REJECTED = L.SUM["N_STEPS"], L.SUM["N_REJECTED"]
_A_PHASE = L.AUX["PHASE"]
_A_GROUND_WORK, _A_DAMPING_WORK, _A_IMPACT_LOSS = L.AUX["GROUND_WORK"], L.AUX["DAMPING_WORK"], L.AUX["IMPACT_LOSS"]


class _OutputValues:
    """The energy [J/kg] and the horizontal and vertical ground accelerations [m/s^2] on a run's
    output grid, computed together by the engine (rocking._engine.build.output_values) when one of
    them is first read."""

    __slots__ = ("args", "values")

    def __init__(self, run, tau, phase, x, terms, energy_scale, g):
        self.args, self.values = (run, tau, phase, x, terms, energy_scale, g), None

    def get(self, which):
        if self.values is None:
            run, tau, phase, x, terms, energy_scale, g = self.args
            energy, ground, vertical = engine.output_values(*run, tau, phase, x, library=terms.library)
            self.values = {
                "energy": energy * energy_scale,
                "ground_acceleration": ground * g,
                "vertical_ground_acceleration": vertical * g,
            }
        return self.values[which]


def _aux_column(aux, index, factor):
    """One column of the engine's aux rows, scaled (a deferred Response column)."""
    return aux[:, index] * factor


def _phase_column(aux, index):
    """The phase column of the engine's aux rows, as integers (a deferred Response column)."""
    return aux[:, index].astype(int)


def _response(structure, excitation, law, raw, plan, g, tau_out, t_origin, ground_end, run, vertical, t_free_flight):
    terms = plan.terms
    s = raw.summary.tolist()  # plain floats: cheaper to read one by one than the array
    p, scale = terms.p, terms.length_scale
    energy_scale = g * scale if terms.energy_scale is None else terms.energy_scale
    # tau stays for the energy and the ground acceleration (computed when first read)
    tau = tau_out[: len(raw.y)]
    outputs = _OutputValues(run, tau, raw.aux[:, _A_PHASE], raw.y, terms, energy_scale, g)
    t = tau / p
    t += t_origin
    # the Event objects are built when Response.events is first read
    events = _Deferred(_events, raw.events, terms, raw.summary[_S_ENERGY_REST], energy_scale, t_origin)
    alpha = plan.alpha
    residual = run_energy_residual(s, alpha)
    if residual is None:  # a scale that is not finite: the array form decides
        residual = float(energy_residual(raw.summary, alpha)[0])
    overturned = bool(s[_S_OVERTURNED])
    falling = not overturned and _falling_at_end(s, plan, ground_end)
    messages = []
    if residual > ENERGY_RESIDUAL_WARNING:
        messages.append(
            f"the energy balance does not close: relative residual {residual:.2g} > "
            f"{ENERGY_RESIDUAL_WARNING:g}; tighten rtol (docs: energy audit)"
        )
    if math.isfinite(t_free_flight):
        messages.append(
            f"the run ends at t = {t_free_flight:.6g} s, where the ground starts to fall faster than g "
            f"(the vertical acceleration reaches -{g:g} m/s^2): the structure would leave the ground, and "
            "free flight is not modelled; the history and its peaks are those up to then"
        )
    if falling:
        messages.append(
            f"at t_end = {s[_S_TAU_FINAL] / p + t_origin:.6g} s the structure is past the "
            "vertical through its pivot with the ground at rest: it is falling (it would "
            "overturn); extend t_end to see it"
        )
    for message in messages:
        warn_the_caller(f"{_describe(structure, excitation, law)}: {message}")
    columns, y = plan.columns, raw.y
    n_masses = plan.n_masses
    if terms.coordinate_scales is not None:  # one maximum of |q_i| per coordinate [m or rad]
        u_max = raw.summary[_S_COORD_ABS_MAX : _S_COORD_ABS_MAX + len(terms.coordinate_scales)] * np.array(
            terms.coordinate_scales
        )
    elif n_masses:  # one maximum of |u_i| per mass, located exactly by the engine
        u_max = raw.summary[_S_COORD_ABS_MAX : _S_COORD_ABS_MAX + n_masses] * scale
    else:
        uh_index = columns.indices[0]  # the elastic translation's place in the state
        u_max = s[_S_COORD_ABS_MAX + uh_index] * scale if uh_index is not None else 0.0
    aux = raw.aux
    return Response(
        structure=structure,
        excitation=excitation,
        impact_law=law,
        t=t,
        u=columns.column(y, 0),
        theta=columns.column(y, 1),
        u_dot=_Deferred(columns.column, y, 2),
        theta_dot=_Deferred(columns.column, y, 3),
        phase=_Deferred(_phase_column, aux, _A_PHASE),
        ground_acceleration=_Deferred(outputs.get, "ground_acceleration"),
        vertical_ground_acceleration=_Deferred(outputs.get, "vertical_ground_acceleration"),
        energy=_Deferred(outputs.get, "energy"),
        ground_work=_Deferred(_aux_column, aux, _A_GROUND_WORK, energy_scale),
        damping_work=_Deferred(_aux_column, aux, _A_DAMPING_WORK, energy_scale),
        impact_loss=_Deferred(_aux_column, aux, _A_IMPACT_LOSS, energy_scale),
        theta_max=s[_S_THETA_MAX],
        t_theta_max=float(s[_S_TAU_THETA_MAX] / p + t_origin),
        overturned=overturned,
        t_overturn=float(s[_S_TAU_OVERTURN] / p + t_origin) if overturned else math.nan,
        events=events,
        energy_balance_residual=residual,
        u_max=u_max,
        model=plan.name,
        falling_at_end=falling,
        vertical=vertical,
        t_free_flight=t_free_flight,
        warnings=messages,
        stats={
            "n_steps": int(s[_S_N_STEPS]),
            "n_rejected_steps": int(s[_S_N_REJECTED]),
            # from when on the run was the closed-form free vibration in full contact, or None
            "t_free_contact": float(s[_S_TAU_FREE_CONTACT] / p + t_origin) if s[_S_TAU_FREE_CONTACT] >= 0 else None,
        },
    )

"""An independent, slow reference simulator (SciPy ``solve_ivp``) to cross-check :func:`rocking.simulate`.

Nothing here comes from derive/, generated/ or the compiled engine: the equations are
typed in from their published or specified form, in dimensional units, so that an error
in the derivation, the code generation or the engine's event logic shows up as a
disagreement between the two simulators.

- Rocking of the flexible structure: the paper's Eq. 1a/1b as printed (upper sign s = +1,
  rocking on the right corner), with the 2x2 mass matrix solved numerically.
- Full contact: the linear SDOF u'' + 2 zeta omega_n u' + omega_n^2 u = -ug''.
- Uplift: the closed-form corner reactions of model.md section 2.
- Impacts: the table of model.md section 3 (rigid, momentum, sticking, restitution), with
  the admissibility fallback to full contact with the sticking velocities (or at rest, for
  landing "rest").
- Housner's point mass and rectangular block (model.md section 4) and the linear oscillator.
- Multi-mass structures (model.md section 10): Eq. 1a for each mass and the sum of Eq. 1b over
  the masses, the corner reactions from moments about a corner, the impact laws from the
  angular momentum of the masses about the new corner.
- Return to full contact after an impact when the rigid point-mass amplitude estimate
  alpha - acos(cos(alpha) + (theta'/p)^2 / 2) is below return_ratio * alpha, and a Zeno guard
  (two impacts closer than 1e-9 / p), as :func:`rocking.simulate` documents.

Integration is DOP853 with terminal events (SciPy locates roots on the dense output with
Brent's method); it restarts at every transition and at every kink or jump of the
excitation (pulse ends, record samples), so that the high-order method never steps across
a discontinuity of the right-hand side. Use it in tests and benchmarks only: it is of order
100-1000 times slower than the engine.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ..excitations import CosinePulse, Excitation, GroundAcceleration, MPWavelet, RectangularPulse, SinePulse
from ..multimass import MultiMassStructure
from ..structures import FlexibleStructure, LinearOscillator, RigidBlock

__all__ = ["reference_simulate", "ReferenceResult", "ReferenceSimulationError"]

IMPACT_LAWS = ("rigid", "momentum", "sticking", "restitution")

#: Dimensionless defaults, the same values that simulate() documents.
DEFAULT_FREE_TAU = 20.0  # free motion after the excitation ends [-] (times 1/p)
DEFAULT_OUTPUT_DTAU = 0.02  # default output spacing [-] (times 1/p)
ZENO_DTAU = 1e-9  # two impacts closer than this (times 1/p) end the rocking [-]
MAX_STEP_TAU = 0.25  # largest step [-] (times 1/p): events cannot hide inside a step
MAX_INSTANT_TRANSITIONS = 8  # transitions at one instant before giving up (a chattering guard)


class ReferenceSimulationError(RuntimeError):
    """The reference integration failed or left the model (mass over the pivot)."""


@dataclass
class ReferenceResult:
    """What :func:`reference_simulate` returns (dimensional).

    t [s], u [m], theta [rad], u_dot [m/s], theta_dot [rad/s] and phase (0 full contact,
    +1 rocking on the right corner, -1 on the left) on the output grid, truncated at the
    overturning time as simulate() does; theta_max [rad] is the largest |theta| at any
    step, peak (theta' = 0) or transition; events is a list of dicts (kind, t, phase_before,
    phase_after, state_before, state_after, and for impacts inadmissible and returned).
    """

    structure: object
    t: np.ndarray
    u: np.ndarray
    theta: np.ndarray
    u_dot: np.ndarray
    theta_dot: np.ndarray
    phase: np.ndarray
    theta_max: float
    t_theta_max: float
    overturned: bool
    t_overturn: float
    events: list = field(default_factory=list)
    n_rhs_calls: int = 0

    @property
    def alpha(self) -> float:
        return getattr(self.structure, "alpha", math.nan)

    @property
    def theta_max_over_alpha(self) -> float:
        return self.theta_max / self.alpha

    @property
    def impact_times(self) -> np.ndarray:
        """Times of the impacts [s]."""
        return np.array([e["t"] for e in self.events if e["kind"] == "impact"])

    @property
    def uplift_times(self) -> np.ndarray:
        """Times of the uplifts [s] (rocking that never developed counts as an uplift too)."""
        return np.array([e["t"] for e in self.events if e["kind"] == "uplift"])

    @property
    def n_impacts(self) -> int:
        return len(self.impact_times)

    @property
    def n_uplifts(self) -> int:
        return len(self.uplift_times)


# --- the models, dimensional ---------------------------------------------------------------


class _Model:
    """Right-hand sides, guards and impact maps of one structure. State y = (u, theta, u', theta')."""

    def __init__(self, structure, excitation, law, restitution):
        self.structure = structure
        self.law, self.r = law, restitution
        self.g = structure.g
        self.p = structure.p
        self.alpha = getattr(structure, "alpha", None)  # the linear oscillator does not rock
        self.ground = (lambda t: 0.0) if excitation is None else (lambda t: float(excitation.acceleration(t)))
        self.n_rhs = 0

    def rhs(self, phase):
        raise NotImplementedError

    def uplift_guards(self):
        """Event functions (t, y) -> corner reaction, falling through 0 at uplift on the right, left."""
        raise NotImplementedError

    landing_kind = "contact"

    def landing(self, y):
        """The state after an impact that lands in full contact: the sticking velocities, or for
        landing "rest" at rest relative to the ground (every rate 0, the positions kept)."""
        if self.landing_kind == "rest":
            rest = np.array(y, dtype=float)
            rest[len(rest) // 2 :] = 0.0
            return rest
        return self.sticking(y)


class _Flexible(_Model):
    def __init__(self, structure, excitation, law, restitution):
        super().__init__(structure, excitation, law, restitution)
        s = structure
        self.H, self.B, self.wn, self.zeta, self.R0 = s.H, s.B, s.omega_n, s.zeta, s.R0

    def contact_rhs(self, t, y):
        self.n_rhs += 1
        u, _, ud, _ = y
        udd = -self.ground(t) - 2 * self.zeta * self.wn * ud - self.wn**2 * u
        return np.array([ud, 0.0, udd, 0.0])

    def rocking_rhs(self, s):
        H, B, R0, g, wn, zeta, alpha = self.H, self.B, self.R0, self.g, self.wn, self.zeta, self.alpha

        def f(t, y):
            self.n_rhs += 1
            u, th, ud, thd = y
            ag = self.ground(t)
            # Eq. 1a:  u'' + H th'' + (sB - u) th'^2 + 2 zeta wn u' + wn^2 u = -ag cos th + g sin th
            f1 = -ag * math.cos(th) + g * math.sin(th) - (s * B - u) * thd**2 - 2 * zeta * wn * ud - wn**2 * u
            # Eq. 1b:  (R0^2 + u^2 - 2 s B u) th'' + H u'' - s 2 th' u' (B - s u)
            #          = ag (-R0 cos(alpha - s th) + u sin th) + g (-s R0 sin(alpha - s th) + u cos th)
            f2 = (
                s * 2 * thd * ud * (B - s * u)
                + ag * (-R0 * math.cos(alpha - s * th) + u * math.sin(th))
                + g * (-s * R0 * math.sin(alpha - s * th) + u * math.cos(th))
            )
            mass = np.array([[1.0, H], [H, R0**2 + u**2 - 2 * s * B * u]])
            udd, thdd = np.linalg.solve(mass, np.array([f1, f2]))
            return np.array([ud, thd, udd, thdd])

        return f

    def rhs(self, phase):
        return self.contact_rhs if phase == 0 else self.rocking_rhs(phase)

    def uplift_guards(self):
        H, B, g, wn, zeta = self.H, self.B, self.g, self.wn, self.zeta

        # model.md section 2: rocking starts on the right when H (wn^2 u + 2 zeta wn u') >= g (B - u),
        # on the left when it is <= -g (B + u). Divided by g B so the values are O(1).
        def right(t, y):
            return (g * (B - y[0]) - H * (wn**2 * y[0] + 2 * zeta * wn * y[2])) / (g * B)

        def left(t, y):
            return (g * (B + y[0]) + H * (wn**2 * y[0] + 2 * zeta * wn * y[2])) / (g * B)

        return right, left

    def guard_rate(self):
        """d/dt of the right guard (the left one's is its negative): 0 at the guards' extrema."""
        H, B, g, wn, zeta = self.H, self.B, self.g, self.wn, self.zeta

        def rate(t, y):
            udd = -self.ground(t) - 2 * zeta * wn * y[2] - wn**2 * y[0]
            return (-g * y[2] - H * (wn**2 * y[2] + 2 * zeta * wn * udd)) / (g * B)

        return rate

    def pivot_clearance(self, s, clearance_ratio):
        # det M = (B - s u)^2: the model ends where the mass is over the pivot (u -> s B)
        return lambda t, y: (self.B - s * y[0]) / self.B - clearance_ratio

    def sticking(self, y):
        """Both corners land; the mass keeps its horizontal velocity u' + H theta' (model.md section 3)."""
        return np.array([y[0], 0.0, y[2] + self.H * y[3], 0.0])

    def impact(self, s, y):
        """Post-impact state of the law for an impact ending rocking on corner s; None for full contact."""
        H, B = self.H, self.B
        u, _, ud, thd = y
        if self.law == "sticking":
            return None
        if self.law == "rigid":
            ud_plus = 0.0
            thd_plus = (H * ud + (H**2 + u**2 - B**2) * thd) / (H**2 + (u + s * B) ** 2)
        elif self.law == "momentum":
            ud_plus = ud
            thd_plus = (H**2 + u**2 - B**2) / (H**2 + (u + s * B) ** 2) * thd
        else:  # restitution
            ud_plus, thd_plus = ud, self.r * thd
        return np.array([u, 0.0, ud_plus, thd_plus])


class _Housner(_Model):
    def __init__(self, structure, excitation, law, restitution):
        super().__init__(structure, excitation, law, restitution)
        a = self.alpha
        # Housner's coefficients (model.md section 4)
        self.housner_r = math.cos(2 * a) if structure.kind == "point-mass" else 1 - 1.5 * math.sin(a) ** 2

    def rhs(self, phase):
        if phase == 0:

            def rest(t, y):
                self.n_rhs += 1
                return np.zeros(4)

            return rest
        s, p2, g, alpha = phase, self.p**2, self.g, self.alpha

        def f(t, y):
            self.n_rhs += 1
            th = y[1]
            # theta'' = -p^2 [sin(s alpha - theta) + (ug''/g) cos(s alpha - theta)]
            thdd = -p2 * (math.sin(s * alpha - th) + self.ground(t) / g * math.cos(s * alpha - th))
            return np.array([0.0, y[3], 0.0, thdd])

        return f

    def uplift_guards(self):
        tan_a, g = math.tan(self.alpha), self.g
        # uplift from rest when |ug''| > g tan(alpha); ug'' > 0 starts rocking on the left corner
        return (lambda t, y: 1.0 + self.ground(t) / (g * tan_a), lambda t, y: 1.0 - self.ground(t) / (g * tan_a))

    def sticking(self, y):
        return np.zeros(4)

    def impact(self, s, y):
        if self.law == "sticking":
            return None
        ratio = self.r if self.law == "restitution" else self.housner_r
        return np.array([0.0, 0.0, 0.0, ratio * y[3]])


class _Linear(_Flexible):
    def __init__(self, structure, excitation, law, restitution):
        _Model.__init__(self, structure, excitation, law, restitution)
        self.wn, self.zeta = structure.omega_n, structure.zeta

    def rhs(self, phase):
        return self.contact_rhs

    def uplift_guards(self):
        return ()


class _MultiMass(_Flexible):
    """n point masses on a shear-type strut (model.md section 10), typed in from the paper's
    equations applied to each mass: Eq. 1a for every u_i (with the strut's stiffness and
    damping forces f = K u + C u' in place of m omega_n^2 u + 2 zeta omega_n m u'), and the sum
    over the masses of Eq. 1b (with H -> h_i) for theta. State (u_1..u_n, theta, rates)."""

    def __init__(self, structure, excitation, law, restitution):
        _Model.__init__(self, structure, excitation, law, restitution)
        s = structure
        self.n_masses = s.n_masses
        self.B = s.B
        self.m, self.h = np.array(s.masses), np.array(s.heights)
        self.K, self.C = s.stiffness_matrix, s.damping_matrix

    def _split(self, y):
        n = self.n_masses
        return y[:n], y[n], y[n + 1 : 2 * n + 1], y[2 * n + 1]

    def contact_rhs(self, t, y):
        self.n_rhs += 1
        u, _, ud, _ = self._split(y)
        udd = -self.ground(t) - (self.K @ u + self.C @ ud) / self.m
        return np.concatenate([ud, [0.0], udd, [0.0]])

    def rocking_rhs(self, s):
        m, h, B, g, n = self.m, self.h, self.B, self.g, self.n_masses

        def f(t, y):
            self.n_rhs += 1
            u, th, ud, thd = self._split(y)
            ag = self.ground(t)
            d = u - s * B  # abscissa of each mass from the pivot, at theta = 0
            c, sn = math.cos(th), math.sin(th)
            # Eq. 1a per mass: m (u'' + h th'' - d th'^2) + f = m (-ag cos th + g sin th)
            f1 = m * (-ag * c + g * sn + d * thd**2) - self.K @ u - self.C @ ud
            # Eq. 1b per mass, summed: m [(h^2 + d^2) th'' + h u'' + 2 th' u' d]
            #                          = m [ag (-h cos th + d sin th) + g (h sn + d cos th)]
            f2 = np.sum(m * (ag * (-h * c + d * sn) + g * (h * sn + d * c) - 2 * thd * ud * d))
            mass = np.zeros((n + 1, n + 1))
            mass[:n, :n] = np.diag(m)
            mass[:n, n] = mass[n, :n] = m * h
            mass[n, n] = np.sum(m * (h**2 + d**2))
            acc = np.linalg.solve(mass, np.concatenate([f1, [f2]]))
            return np.concatenate([ud, [thd], acc[:n], [acc[n]]])

        return f

    def uplift_guards(self):
        m, h, B, g = self.m, self.h, self.B, self.g
        scale = g * B * np.sum(m)

        # moments about the corner that stays down (d'Alembert, massless base): the other
        # corner's reaction is [sum m g (B -+ u) -+ sum h (K u + C u')] / (2B)
        def right(t, y):
            u, _, ud, _ = self._split(y)
            return (g * np.sum(m * (B - u)) - h @ (self.K @ u + self.C @ ud)) / scale

        def left(t, y):
            u, _, ud, _ = self._split(y)
            return (g * np.sum(m * (B + u)) + h @ (self.K @ u + self.C @ ud)) / scale

        return right, left

    def guard_rate(self):
        m, h, B, g = self.m, self.h, self.B, self.g
        scale = g * B * np.sum(m)

        def rate(t, y):
            u, _, ud, _ = self._split(y)
            udd = -self.ground(t) - (self.K @ u + self.C @ ud) / m
            return (-g * np.sum(m * ud) - h @ (self.K @ ud + self.C @ udd)) / scale

        return rate

    def pivot_clearance(self, s, clearance_ratio):
        # the rocking mass matrix is singular only when every mass is over the pivot
        m, B = self.m, self.B
        return lambda t, y: np.sum(m * (y[: self.n_masses] - s * B) ** 2) / np.sum(m) / B**2 - clearance_ratio**2

    def sticking(self, y):
        u, _, ud, thd = self._split(y)
        return np.concatenate([u, [0.0], ud + self.h * thd, [0.0]])

    def impact(self, s, y):
        m, h, B = self.m, self.h, self.B
        u, _, ud, thd = self._split(y)
        if self.law == "sticking":
            return None
        arm = u + s * B  # abscissa of each mass from the new corner (-s B)
        inertia = np.sum(m * (arm**2 + h**2))
        # angular momentum about the new corner before: velocities (u' + h th', -(u - s B) th')
        before = np.sum(m * (arm * (-(u - s * B) * thd) - h * (ud + h * thd)))
        if self.law == "rigid":  # rotation about the new corner: v = (h th+, -arm th+)
            ud_plus, thd_plus = np.zeros_like(ud), -before / inertia
        elif self.law == "momentum":  # u' kept: L+ = -inertia th+ - sum m h u'
            ud_plus, thd_plus = ud, -(before + np.sum(m * h * ud)) / inertia
        else:
            ud_plus, thd_plus = ud, self.r * thd
        return np.concatenate([u, [0.0], ud_plus, [thd_plus]])


def _breakpoints(excitation):
    """Times [s] where the excitation has a kink or a jump: integration restarts there."""
    if excitation is None:
        return np.zeros(0)
    if isinstance(excitation, GroundAcceleration):
        return np.asarray(excitation.t, dtype=float)
    if isinstance(excitation, MPWavelet):
        return np.array(excitation.support, dtype=float)
    if isinstance(excitation, RectangularPulse):
        return np.array([0.0, excitation.duration])
    if isinstance(excitation, (SinePulse, CosinePulse)):
        return np.array([0.0, excitation.end])
    return np.array([0.0, excitation.end])


def _resolving_step(excitation):
    """Largest step [s] that resolves the excitation's shape (a fortieth of a pulse period)."""
    if isinstance(excitation, MPWavelet):
        return 2 * math.pi / excitation.omega / 40
    if isinstance(excitation, (SinePulse, CosinePulse)):
        return excitation.end / 40
    if isinstance(excitation, RectangularPulse):
        return excitation.duration / 20
    if isinstance(excitation, GroundAcceleration):
        return excitation.dt
    return math.inf


def _event(fun, direction, terminal):
    fun.direction, fun.terminal = direction, terminal
    return fun


def _amplitude_ratio(alpha, theta_dot_over_p):
    """Rigid point-mass amplitude over alpha reached from theta = 0 at rate theta' (energy)."""
    arg = math.cos(alpha) + 0.5 * theta_dot_over_p**2
    return 1.0 if arg >= 1.0 else (alpha - math.acos(arg)) / alpha


def reference_simulate(
    structure: Any,
    excitation: Excitation | None = None,
    t_end: float | None = None,
    impact: str = "rigid",
    restitution: float | None = None,
    t_eval: ArrayLike | None = None,
    rtol: float = 1e-9,
    atol: float | None = None,
    overturn_angle: float = math.pi / 2,
    return_ratio: float = 1e-4,
    initial: Sequence[float] | None = None,
    clearance_ratio: float = 1e-3,
    landing: str = "contact",
) -> ReferenceResult:
    """Simulate like :func:`rocking.simulate`, slowly and independently (SciPy DOP853).

    Parameters
    ----------
    structure : FlexibleStructure, RigidBlock, LinearOscillator or MultiMassStructure
        The structure.
    excitation : Excitation, optional
        The ground acceleration [m/s^2] from ``.acceleration(t)``; None for free motion.
    t_end : float, optional
        End time [s]; default the end of the excitation plus 20/p.
    impact : str
        "rigid", "momentum", "sticking" or "restitution" (model.md section 3).
    restitution : float, optional
        r, the ratio of rotation rates, for the `restitution` law [-].
    t_eval : array_like, optional
        Output times [s]; default every 0.02/p from 0 to t_end.
    rtol : float
        Relative tolerance of DOP853 [-].
    atol : float, optional
        Absolute tolerance on the dimensionless state (u/L, theta, u'/(L p), theta'/p) [-], L the
        structure's length scale; default rtol / 1000 (as simulate()).
    overturn_angle : float
        |theta| at which the run ends, flagged overturned [rad].
    return_ratio : float
        Return to full contact after an impact whose rigid point-mass amplitude estimate is below
        return_ratio * alpha [-].
    initial : sequence of float, optional
        (u [m], theta [rad], u' [m/s], theta' [rad/s]) at t = 0; default rest.
    clearance_ratio : float
        Stop with an error when |B - s u| < clearance_ratio * B [-].
    landing : str
        How an impact that ends in full contact lands: "contact" (the sticking velocities) or
        "rest" (at rest relative to the ground), as rocking.ImpactLaw's ``landing``.

    Returns
    -------
    ReferenceResult
    """
    if impact not in IMPACT_LAWS:
        raise ValueError(f"impact law must be one of {IMPACT_LAWS}, got {impact!r}")
    if (impact == "restitution") != (restitution is not None):
        raise ValueError("restitution=r is required by, and only by, the `restitution` law")
    if excitation is not None and not isinstance(excitation, Excitation):
        raise ValueError(f"excitation must be an Excitation, got {type(excitation).__name__}")
    if isinstance(structure, FlexibleStructure):
        model = _Flexible(structure, excitation, impact, restitution)
        length = structure.R0
    elif isinstance(structure, RigidBlock):
        model = _Housner(structure, excitation, impact, restitution)
        length = structure.R
    elif isinstance(structure, MultiMassStructure):
        model = _MultiMass(structure, excitation, impact, restitution)
        length = structure.R
    elif isinstance(structure, LinearOscillator):
        model = _Linear(structure, excitation, impact, restitution)
        length = structure.g / structure.p**2
    else:
        raise ValueError(f"unsupported structure {type(structure).__name__}")
    if landing not in ("contact", "rest"):
        raise ValueError(f"landing must be 'contact' or 'rest', got {landing!r}")
    model.landing_kind = landing

    p, alpha = structure.p, getattr(structure, "alpha", None)
    if t_end is None:
        t_end = (excitation.end if excitation is not None else 0.0) + DEFAULT_FREE_TAU / p
    if t_eval is None:
        n = math.ceil(p * t_end / DEFAULT_OUTPUT_DTAU)
        t_eval = np.linspace(0.0, p * t_end, n + 1) / p
    t_eval = np.asarray(t_eval, dtype=float)
    nq = getattr(model, "n_masses", 1)  # the state is (u_1..u_nq, theta, their rates)
    it, ir = nq, 2 * nq + 1  # where theta and theta' are
    atol_scaled = (rtol * 1e-3 if atol is None else atol) * np.array([length] * nq + [1.0] + [length * p] * nq + [p])
    max_step = min(MAX_STEP_TAU / p, _resolving_step(excitation))
    breaks = _breakpoints(excitation)
    breaks = breaks[(breaks > 0) & (breaks < t_end)]

    # initial state and phase (as simulate(): the sign of theta, else of theta')
    y = np.zeros(2 * nq + 2) if initial is None else np.array([float(v) for v in initial])
    if len(y) != 2 * nq + 2:
        raise ValueError(f"initial must hold {2 * nq + 2} numbers (u, theta, their rates)")
    phase = int(np.sign(y[it])) if y[it] else int(np.sign(y[ir]))

    out = np.full((len(t_eval), 2 * nq + 2), np.nan)
    out_phase = np.zeros(len(t_eval), dtype=int)
    n_filled = 0
    events = []
    theta_max, t_theta_max = abs(y[it]), 0.0
    overturned, t_overturn = False, math.nan
    t, t_last_impact = 0.0, -math.inf
    started_by_uplift = False
    instant_count, t_instant = 0, math.nan

    def record_peak(tt, th):
        nonlocal theta_max, t_theta_max
        if abs(th) > theta_max:
            theta_max, t_theta_max = abs(th), tt

    def log(kind, tt, before_phase, after_phase, yb, ya, **extra):
        events.append(
            dict(
                kind=kind,
                t=tt,
                phase_before=before_phase,
                phase_after=after_phase,
                state_before=tuple(float(v) for v in yb),
                state_after=tuple(float(v) for v in ya),
                **extra,
            )
        )

    def immediate_uplift(tt, yy):
        guards = model.uplift_guards()
        if not guards:
            return 0
        right, left = guards[0](tt, yy), guards[1](tt, yy)
        if right < 0 and right <= left:
            return 1
        if left < 0:
            return -1
        return 0

    def to_contact_and_maybe_uplift(tt, yy):
        """Full contact at tt; uplift at once if a corner reaction is already negative."""
        up = immediate_uplift(tt, yy)
        if up:
            log("uplift", tt, 0, up, yy, yy)
        return up

    if phase == 0:
        phase = to_contact_and_maybe_uplift(0.0, y)
        started_by_uplift = phase != 0
    if len(t_eval) and t_eval[0] <= 0.0:
        while n_filled < len(t_eval) and t_eval[n_filled] <= 0.0:
            out[n_filled], out_phase[n_filled] = y, phase
            n_filled += 1

    while t < t_end * (1 - 1e-15):
        nxt = breaks[breaks > t * (1 + 1e-15) + 1e-300]
        t_stop = min(t_end, nxt[0]) if len(nxt) else t_end
        if phase == 0:
            up = to_contact_and_maybe_uplift(t, y)  # a guard can jump below 0 at a break
            if up:
                phase, started_by_uplift = up, True
                continue
            guards = model.uplift_guards()
            evs = [_event(guards[0], -1, True), _event(guards[1], -1, True)] if guards else []
            names = ["uplift_right", "uplift_left"][: len(evs)]
            if isinstance(model, _Flexible) and guards:
                evs.append(_event(model.guard_rate(), 0, False))
                names.append("guard_extremum")
        else:
            s = phase
            evs = [
                _event(lambda tt, yy, s=s: s * yy[it], -1, True),
                _event(lambda tt, yy, s=s: overturn_angle - s * yy[it], -1, True),
                _event(lambda tt, yy: yy[ir], 0, False),
            ]
            names = ["impact", "overturn", "peak"]
            if isinstance(model, _Flexible):
                evs.append(_event(model.pivot_clearance(s, clearance_ratio), -1, True))
                names.append("clearance")
        first_step = None
        if phase != 0 and y[it] == 0.0:
            # Rocking from theta = 0 (after an uplift or an impact): the first step must not jump
            # over a whole short excursion, or the event search sees theta already back below 0
            # and finds the root at the segment's start. A rigid point mass leaving theta = 0 at
            # rate w lands after about 2 w / (p^2 sin alpha); start at 1/20 of that.
            excursion = 2 * abs(y[ir]) / (p**2 * math.sin(alpha))
            first_step = min(1e-3 / p, max(excursion / 20, 1e-9 / p), t_stop - t)
        for _retry in range(6):
            sol = solve_ivp(
                model.rhs(phase),
                (t, t_stop),
                y,
                method="DOP853",
                rtol=rtol,
                atol=atol_scaled,
                events=evs,
                dense_output=True,
                max_step=max_step,
                first_step=first_step,
            )
            spurious = (
                phase != 0
                and not started_by_uplift
                and sol.status == 1
                and len(sol.t_events[0])
                and sol.t_events[0][-1] == t
            )
            if not spurious:
                break
            first_step = (first_step or 1e-3 / p) / 100  # the root at t was the excursion's start
        else:
            raise ReferenceSimulationError(f"cannot resolve the rocking excursion after t = {t:.9g} s")
        if sol.status < 0:
            raise ReferenceSimulationError(f"solve_ivp failed at t = {sol.t[-1]:.6g} s: {sol.message}")
        t_new, y_new = float(sol.t[-1]), sol.y[:, -1].copy()
        which = None
        if sol.status == 1:
            for i, name in enumerate(names):
                if evs[i].terminal and len(sol.t_events[i]) and sol.t_events[i][-1] == t_new:
                    which = name
                    break
        # A terminal indicator that dips below 0 and recovers inside one step is invisible to the
        # sign test on the step's ends; its extremum (a non-terminal event) is not. The missed
        # transition is then the root between the last step point and that extremum.
        if phase != 0:
            s = phase
            checks = [
                ("impact", lambda tt, yy, s=s: s * yy[it], 2),
                ("overturn", lambda tt, yy, s=s: overturn_angle - s * yy[it], 2),
            ]
        elif "guard_extremum" in names:
            checks = [("uplift_right", evs[0], 2), ("uplift_left", evs[1], 2)]
        else:
            checks = []
        for name, indicator, k in checks:
            dips = [tt for tt, yy in zip(sol.t_events[k], sol.y_events[k]) if indicator(tt, yy) < 0 and t < tt < t_new]
            if not dips:
                continue
            t_b = dips[0]
            t_a = max(tt for tt in sol.t if tt < t_b)
            t_root = brentq(
                lambda tt, indicator=indicator, sol=sol: indicator(tt, sol.sol(tt)),
                t_a,
                t_b,
                xtol=1e-15 * max(1.0, t_b),
                rtol=1e-15,
            )
            if t_root < t_new:
                t_new, y_new, which = float(t_root), sol.sol(t_root), name
        # outputs in (t, t_new] come from this phase's dense output (as the engine: pre-event state)
        k0 = n_filled
        while n_filled < len(t_eval) and t_eval[n_filled] <= t_new:
            n_filled += 1
        if n_filled > k0:
            out[k0:n_filled] = sol.sol(t_eval[k0:n_filled]).T
            out_phase[k0:n_filled] = phase
        for th_step, tt in zip(sol.y[it], sol.t):
            if tt <= t_new:
                record_peak(tt, th_step)
        if phase != 0:
            for tt, yy in zip(sol.t_events[2], sol.y_events[2]):
                if tt <= t_new:
                    record_peak(tt, yy[it])
        # a transition at (nearly) the same instant as the last one: guard against chattering
        if which is not None:
            if t_new - t_instant <= ZENO_DTAU / p:
                instant_count += 1
                if instant_count > MAX_INSTANT_TRANSITIONS:
                    raise ReferenceSimulationError(f"transitions do not settle at t = {t_new:.9g} s")
            else:
                instant_count, t_instant = 0, t_new
        t, y = t_new, y_new
        if which is None:
            continue
        if which in ("uplift_right", "uplift_left"):
            phase = 1 if which == "uplift_right" else -1
            log("uplift", t, 0, phase, y, y)
            started_by_uplift = True
            continue
        if which == "overturn":
            overturned, t_overturn = True, t
            record_peak(t, y[it])
            log("overturn", t, phase, phase, y, y)
            break
        if which == "clearance":
            raise ReferenceSimulationError(f"the mass reached the vertical through the pivot at t = {t:.6g} s")
        # impact: theta is 0 up to the root tolerance; set it exactly
        s = phase
        y_before = y.copy()
        y_before[it] = 0.0
        theta_went_up = np.any(s * sol.y[it] > 0) or np.any(s * sol.sol(np.linspace(sol.t[0], t, 9))[it] > 0)
        if started_by_uplift and not theta_went_up:
            # rocking that never developed: both corners back on the ground (sticking velocities)
            y = model.sticking(y_before)
            log("aborted_uplift", t, s, 0, y_before, y)
            phase = to_contact_and_maybe_uplift(t, y)
            started_by_uplift = phase != 0
            continue
        y_after = model.impact(s, y_before)
        inadmissible = returned = False
        if y_after is not None:
            if -s * y_after[ir] <= 0.0:
                inadmissible = True  # would drive the lifted corner into the ground
            elif _amplitude_ratio(alpha, y_after[ir] / p) < return_ratio:
                returned = True  # the Zeno tail: too little rocking to go on
            elif t - t_last_impact < ZENO_DTAU / p:
                returned = True
        full_contact = y_after is None or inadmissible or returned
        y = model.landing(y_before) if full_contact else y_after
        new_phase = 0 if full_contact else -s
        log("impact", t, s, new_phase, y_before, y, inadmissible=inadmissible, returned=returned)
        t_last_impact = t
        started_by_uplift = False
        phase = to_contact_and_maybe_uplift(t, y) if full_contact else new_phase
        started_by_uplift = full_contact and phase != 0

    n_out = n_filled if overturned else len(t_eval)
    if not overturned and n_filled < len(t_eval):  # points at exactly t_end
        out[n_filled:], out_phase[n_filled:] = y, phase
    out, out_phase = out[:n_out], out_phase[:n_out]
    return ReferenceResult(
        structure=structure,
        t=t_eval[:n_out].copy(),
        u=out[:, 0] if nq == 1 else out[:, :nq].T,
        theta=out[:, it],
        u_dot=out[:, it + 1] if nq == 1 else out[:, it + 1 : ir].T,
        theta_dot=out[:, ir],
        phase=out_phase,
        theta_max=float(theta_max),
        t_theta_max=float(t_theta_max),
        overturned=overturned,
        t_overturn=t_overturn,
        events=events,
        n_rhs_calls=model.n_rhs,
    )

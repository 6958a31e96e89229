"""Would an exponential integrator lengthen the rocking step of a stiff structure? (issue 29, measured)

While a stiff structure (omega_n/p = 24) rocks, the engine's DOP853 stays at h ~ 0.014-0.02
(tau = p t): the flexible mode (eigenvalue about -54 +- 151i) is re-excited at each impact and
limits the step (benchmarks/stiff_mode.py). This script integrates the same rocking segments
with DOP853 and with exponential integrators that take the linear part exactly, the linear
operator being the Jacobian of the rocking right-hand side at each step's start, and compares
their steps, evaluations and error against a tight reference.

Case: bench_simulate.py's worst one (alpha = 0.15 rad, zeta = 0.05, M&P wavelet gamma = 1,
phi = 0, omega/p = 4, A p/(g tan alpha) = 0.9), for omega_n/p in {24, 10, 4}. Segments start
from the engine's own states (rocking.simulate(), rtol = 1e-6; its Event list): just after the
uplift into the longest rocking under the pulse, and at the start of the 1st, 5th, 10th, 15th
and 20th rocking half-cycle after the pulse -- just after an impact onto the other corner
(omega_n/p = 24), or just after the uplift that follows an impact, its short bounce and a spell
of full contact (10 and 4; the bounces, under 0.1 tau, are left out); each runs to the engine's
next event (the next impact: theta crossing 0), 1.0 tau or the pulse's end, whichever is first.

Methods (all in this file, on one adaptive driver with the engine's controller: its error norm,
safety 0.9, step factor in [0.2, 5], its step caps, a tenth of the pulse period over four
while the pulse acts and 0.25 after it):
  DOP853           Dormand-Prince 8(5,3), the engine's scheme and error estimate (tableau
                   from scipy.integrate._ivp.dop853_coefficients); cross-checked against
                   solve_ivp(method="DOP853")'s evaluation count.
  Lawson-DOP853    Lawson (integrating-factor) DOP853 with L = df/dx at the step's start:
                   the tableau applied to v = exp(-s L) x (order 8, the same 5/3 estimates).
  Lawson-DOP853/shift
                   the same about the linearisation's own solution q0 + q1 s (z = x - q0 - q1 s,
                   so that z' - L z is the nonlinear remainder alone: plain Lawson turns the
                   constant part f(x_n) - L x_n into an oscillation at Im(lambda_f)).
  Lawson-DP5(4)/shift
                   the shifted Lawson scheme on Dormand-Prince 5(4) (order 5, embedded 4).
  exprb43          Hochbruck-Ostermann exponential Rosenbrock of order 4 (embedded 3), on the
                   time-augmented autonomous system (x, tau), J = its full 5 x 5 Jacobian.
The exponentials and phi functions are applied through an eigendecomposition of the (small,
here well-conditioned) Jacobian, which is exact to rounding; the cost model counts them both
ways (below).

Reported per segment and method: accepted and rejected steps, right-hand-side (f) and Jacobian
evaluations, matrix exponentials per step (a Pade expm per distinct argument c h L; phi
functions as expms of the augmented matrices of Al-Mohy & Higham), the error against the
reference (solve_ivp DOP853, rtol 1e-12, atol 1e-14, dense output) at the segment's end and the
largest over the accepted step ends -- both max_i |x_i - x_ref,i| / max_segment |x_ref,i|, i.e.
relative to each component's range -- and an estimated cost in C [us]:
  f call 100 ns (the engine's kernel); Jacobian 4 f calls (forward mode, one direction per state);
  "f+J":  these evaluations alone (the floor, were the matrix functions free);
  "Pade": each expm of an n x n matrix at Higham's (2005) scaling-and-squaring Pade flop count,
          (2 pi_m + 8/3 + 2 s) n^3 for degree m with pi_m products and s squarings chosen from
          its 1-norm, at 1 flop/ns;
  "eig":  instead one eigendecomposition per step start (25 n^3 flops, Golub & Van Loan's
          figure for the real QR algorithm with eigenvectors, plus 4 (8/3) n^3 to invert the
          complex eigenvector matrix), 8 n^2 flops per complex matrix-vector product and 40 per
          complex exponential, at 1 flop/ns.
"Equal accuracy": every method also runs over a ladder of rtol (atol = rtol / 1000, as the
engine); the exponential methods' costs are interpolated (log-log) at the largest error that
DOP853 reaches at rtol 1e-6, and "x cheaper" is DOP853's cost over that.

Diagnostics (rtol 1e-6, over all segments of an omega_n/p): each method's mean step; its median
step over the segments' second halves, where an impact's transient (decaying like exp(-54 tau)
at omega_n/p = 24) has died out, and that step times |lambda_f|; the share of its steps whose
largest scaled error is in u/R0 or its rate; the nonlinear remainder
r = f(x) - f(x_n) - J_n (x - x_n) (J_n the time-augmented Jacobian at the step start) over each
Lawson-DOP853/shift step, sampled on the reference, relative to f (scaled per component), and
the share of r along J_n's flexible (complex) eigenvectors, |fast|/|slow|; and the same share of
each exponential method's local error estimate. A constant-step order check on one segment per
omega_n/p verifies the implementations.

Run: python benchmarks/stiff_exponential.py [--quick]
     (--quick: omega_n/p = 24 only and a shorter rtol ladder; the full run takes under a minute)
"""

import argparse
import itertools
import math
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.integrate import RK45, solve_ivp

# DOP853's tableau with its two error estimators: the private module is the one SciPy's own
# DOP853 uses (stable since SciPy 1.4); copying its 16 x 16 table here would add nothing.
from scipy.integrate._ivp import dop853_coefficients as dop853

import rocking
from rocking import IntegratorOptions
from rocking.generated import BUILDERS

ALPHA = 0.15  # slenderness [rad]
ZETA = 0.05  # damping ratio [-]
P = 1.0  # frequency parameter [rad/s]: tau = t
OMEGA_OVER_P = 4.0  # the wavelet's frequency [-]
STRENGTH = 0.9  # A p / (g tan alpha) [-]
TAU_END = 40.0  # the engine's run [-]
RTOL = 1e-6  # the benchmarks' tolerance [-]
ATOL_OVER_RTOL = 1e-3  # the engine's default atol = rtol / 1000 [-]
HALF_CYCLES = (1, 5, 10, 15, 20)  # which rocking half-cycles after the pulse start a segment (1-based)
SEGMENT_SPAN = 1.0  # the longest segment [tau]
MIN_HALF_CYCLE = 0.1  # shorter rocking after an impact is a bounce, not a half-cycle [tau]
H_MAX_FREE = 0.25  # the engine's step cap once the pulse has ended [tau]
STEPS_PER_PULSE_PERIOD = 40  # the engine's cap while the pulse acts: period / 40
RHS_NS = 100.0  # one right-hand side call in C [ns]
JACOBIAN_IN_RHS = 4.0  # one Jacobian in right-hand side calls (a forward direction per state)
REFERENCE_TOLERANCES = {"rtol": 1e-12, "atol": 1e-14}


# -- the model ---------------------------------------------------------------------------------


@dataclass
class Model:
    """The rocking right-hand side of one structure under the wavelet, as CasADi functions of
    (tau [-], x = (u/R0, theta [rad], d(u/R0)/dtau, dtheta/dtau) [-], s = pivot sign [-])."""

    f: ca.Function  # xdot [-]
    jac: ca.Function  # (df/dx [1/tau], df/dtau [1/tau])
    pulse_end: float  # where the wavelet stops [tau]
    h_max_pulse: float  # the engine's step cap while it acts [tau]

    def rhs(self, tau, x, s):
        return np.asarray(self.f(tau, x, s)).ravel()

    def jacobians(self, tau, x, s):
        jx, jt = self.jac(tau, x, s)
        return np.asarray(jx), np.asarray(jt).ravel()


def build_model(omega_n_over_p):
    """The generated kernels flexible_rhs and excitation_mp_wavelet, wired as the engine does."""
    rhs = BUILDERS["flexible_rhs"]()
    wavelet = BUILDERS["excitation_mp_wavelet"]()
    # the kernel's amplitude is A p/g = (A p/(g tan alpha)) tan(alpha); the pulse starts at 0
    gamma, phi = 1.0, 0.0
    tau0 = math.pi * gamma / OMEGA_OVER_P
    wavelet_params = ca.DM([STRENGTH * math.tan(ALPHA), OMEGA_OVER_P, gamma, phi, tau0])
    tau, s = ca.SX.sym("tau"), ca.SX.sym("s")
    x = ca.SX.sym("x", 4)
    a_g = wavelet(tau, wavelet_params)[0]
    xdot = rhs(x, s, ca.DM([ALPHA, omega_n_over_p, ZETA]), a_g)[0]
    return Model(
        f=ca.Function("rocking_rhs", [tau, x, s], [xdot]),
        jac=ca.Function("rocking_jacobian", [tau, x, s], [ca.jacobian(xdot, x), ca.jacobian(xdot, tau)]),
        pulse_end=2 * tau0,
        h_max_pulse=2 * math.pi / OMEGA_OVER_P / STEPS_PER_PULSE_PERIOD,
    )


@dataclass
class Segment:
    label: str
    tau_start: float  # [tau]
    tau_end: float  # [tau]
    x0: np.ndarray  # dimensionless state just after the event [-]
    sign: float  # pivot sign while rocking [-]
    engine_t: np.ndarray  # the engine's output times inside the segment [tau]
    engine_theta: np.ndarray  # and its theta there [rad]


def engine_segments(omega_n_over_p, pulse_end):
    """The segments' starts from the engine's own run, and its theta history over each."""
    structure = rocking.FlexibleStructure.from_dimensionless(P, ALPHA, omega_n_over_p, ZETA)
    wavelet = rocking.MPWavelet.from_groups(structure, OMEGA_OVER_P, STRENGTH)
    response = rocking.simulate(structure, wavelet, t_end=TAU_END / P, options=IntegratorOptions(rtol=RTOL))
    R0, p = structure.g / structure.p**2, structure.p
    to_dimensionless = np.array([1 / R0, 1.0, 1 / (R0 * p), 1 / p])
    events = response.events
    times = np.array([e.t * p for e in events] + [TAU_END])

    def end_of(k):  # the next event, SEGMENT_SPAN, or the pulse's end (a kink, as the engine stops)
        start = times[k]
        return min(times[k + 1], start + SEGMENT_SPAN, pulse_end if start < pulse_end else math.inf)

    def segment(label, k):
        event, start, end = events[k], times[k], end_of(k)
        inside = (response.t * p > start) & (response.t * p < end)
        return Segment(
            label,
            start,
            end,
            np.asarray(event.state_after) * to_dimensionless,
            float(event.phase_after),
            response.t[inside] * p,
            response.theta[inside],
        )

    segments = []
    uplifts = [k for k, e in enumerate(events) if e.kind == "uplift" and times[k] < pulse_end]
    if uplifts:  # the uplift into the longest rocking under the pulse
        segments.append(segment("uplift", max(uplifts, key=lambda k: end_of(k) - times[k])))
    # after the pulse: the n-th start of a rocking half-cycle -- an impact onto the other corner
    # (omega_n/p = 24), or an uplift from the full contact that follows an impact and its short
    # bounce (10, 4) -- leaving out the bounces themselves
    starts = [k for k, e in enumerate(events) if e.phase_after != 0 and times[k] >= pulse_end]
    half_cycles = [k for k in starts if times[k + 1] - times[k] >= MIN_HALF_CYCLE]
    for n in HALF_CYCLES:
        if n <= len(half_cycles):
            k = half_cycles[n - 1]
            segments.append(segment(f"{events[k].kind} {n}", k))
    bounces = len(starts) - len(half_cycles)
    return segments, response.stats, bounces


# -- cost model --------------------------------------------------------------------------------

# Higham (2005): the largest 1-norm for Pade degree m without scaling, and its matrix products
PADE_THETA = {3: 1.495585217958292e-2, 5: 2.539398330063230e-1, 7: 9.504178996162932e-1, 9: 2.097847961257068}
PADE_THETA_13 = 5.371920351148152
PADE_PRODUCTS = {3: 2, 5: 3, 7: 4, 9: 5, 13: 6}


def pade_expm_flops(norm_1, n):
    """Flops of expm of an n x n matrix of 1-norm norm_1 by scaling and squaring [flop]."""
    solve = 8.0 / 3.0  # LU (2/3 n^3) and n right-hand sides (2 n^3)
    for m, theta in PADE_THETA.items():
        if norm_1 <= theta:
            return (2 * PADE_PRODUCTS[m] + solve) * n**3
    squarings = max(0, math.ceil(math.log2(norm_1 / PADE_THETA_13)))
    return (2 * PADE_PRODUCTS[13] + solve + 2 * squarings) * n**3


@dataclass
class Cost:
    """Operation counts of one integration, and their cost in C [ns] under the two models."""

    rhs: int = 0
    jacobians: int = 0
    expms: int = 0  # Pade expms (augmented ones for phi functions)
    expm_flops: float = 0.0
    eigs: int = 0
    eig_flops: float = 0.0
    complex_matvec_flops: float = 0.0
    complex_exps: int = 0
    other_flops: float = 0.0

    def add_expm(self, norm_1, n):
        self.expms += 1
        self.expm_flops += pade_expm_flops(norm_1, n)

    def add_eig(self, n):
        self.eigs += 1
        self.eig_flops += 25 * n**3 + 4 * (8 / 3) * n**3

    def add_complex_matvecs(self, count, n):
        self.complex_matvec_flops += count * 8 * n**2

    def evaluations_ns(self):
        return RHS_NS * (self.rhs + JACOBIAN_IN_RHS * self.jacobians)

    def pade_ns(self):
        return self.evaluations_ns() + self.expm_flops + self.other_flops

    def eig_ns(self):
        return (
            self.evaluations_ns()
            + self.eig_flops
            + self.complex_matvec_flops
            + 40 * self.complex_exps
            + self.other_flops
        )


# -- the integrators ---------------------------------------------------------------------------


@dataclass
class Run:
    """One adaptive integration of a segment."""

    tau: list  # accepted step ends [tau]
    x: list  # the states there [-]
    accepted: int = 0
    rejected: int = 0
    cost: Cost = field(default_factory=Cost)
    fast_error_share: list = field(default_factory=list)  # per accepted step [-]
    limiting: list = field(default_factory=list)  # per accepted step: the state entry of the largest scaled error


def error_scale(x_old, x_new, rtol, atol):
    return atol + rtol * np.maximum(np.abs(x_old), np.abs(x_new))


def dop853_norm(h, err5, err3, scale):
    """The engine's (Hairer's) DOP853 error norm from the order-5 and order-3 estimates [-]."""
    e5, e3 = np.sum((err5 / scale) ** 2), np.sum((err3 / scale) ** 2)
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * len(scale))


def rms_norm(err, scale):
    return float(np.sqrt(np.mean((err / scale) ** 2)))


class Eigen:
    """J = V diag(d) V^-1, for applying exp(c h J) and phi_k(c h J) to vectors."""

    def __init__(self, jacobian):
        self.matrix = jacobian
        self.d, self.V = np.linalg.eig(jacobian)
        self.V_inv = np.linalg.inv(self.V)
        self.n = len(self.d)
        self.fast = np.abs(self.d.imag) > 1e-9  # the flexible pair (the rocking modes are real)

    def to_modes(self, x):
        return self.V_inv @ x

    def from_modes(self, y):
        return (self.V @ y).real

    def fast_share(self, vector, scale):
        """|fast part| / |slow part| of a vector split along the eigenvectors (scaled RMS) [-]."""
        padded = np.zeros(self.n)
        padded[: len(vector)] = vector  # a state vector against the time-augmented Jacobian
        y = self.to_modes(padded)
        fast = (self.V[:, self.fast] @ y[self.fast]).real
        slow = (self.V[:, ~self.fast] @ y[~self.fast]).real
        return rms_norm(fast[: len(scale)], scale) / max(rms_norm(slow[: len(scale)], scale), 1e-300)


def phi_functions(z, k_max):
    """phi_0..phi_kmax of the complex array z (phi_0 = exp): Taylor below |z| = 1, where the
    recurrence phi_k = (phi_{k-1} - 1/(k-1)!) / z loses digits, the recurrence above."""
    z = np.asarray(z, dtype=complex)
    out = np.empty((k_max + 1, *z.shape), dtype=complex)
    small = np.abs(z) < 1.0
    out[0] = np.exp(z)
    for k in range(1, k_max + 1):
        out[k] = np.where(small, 0, (out[k - 1] - 1 / math.factorial(k - 1)) / np.where(small, 1, z))
        terms = [z**m / math.factorial(m + k) for m in range(25)]
        out[k] = np.where(small, np.sum(terms, axis=0), out[k])
    return out


@dataclass(frozen=True)
class Tableau:
    name: str
    A: np.ndarray
    b: np.ndarray
    c: np.ndarray
    error_order: int  # the local error estimate is O(h^(error_order + 1))
    dop853_estimates: tuple | None = None  # (E5, E3) with the f(x_new) entry last
    embedded: np.ndarray | None = None  # b - b_hat with the f(x_new) entry last


DOP853 = Tableau(
    "DOP853",
    dop853.A[: dop853.N_STAGES, : dop853.N_STAGES],
    dop853.B,
    dop853.C[: dop853.N_STAGES],
    7,
    dop853_estimates=(dop853.E5, dop853.E3),
)
DP54 = Tableau("DP5(4)", RK45.A, RK45.B, RK45.C, 4, embedded=RK45.E)


def step_cap(model, tau):
    return model.h_max_pulse if tau < model.pulse_end else H_MAX_FREE


def rk_step(model, tableau, tau, x, f0, h, s, eigen, cost, drift=None):
    """One step of the tableau, plain (eigen None) or Lawson with L = eigen's Jacobian.

    Lawson integrates v = exp(-s L) z with the tableau, z = x about an origin: 0 (plain), or
    (drift = (q0, q1)) the linearisation's own solution q0 + q1 (tau - tau_n), so that what is
    left, z' - L z, is the nonlinear remainder only (a constant or ramp left in it would be
    turned into a fast oscillation by exp(-s L)). Returns x_new, f(x_new), and the error
    vector(s) in x: (err5, err3) for DOP853, else (err,). The stages live in L's
    eigen-coordinates, where exp(+-c h L) is diagonal."""
    stages = len(tableau.b)
    if eigen is None:
        K = np.empty((stages + 1, 4))
        K[0] = f0
        for i in range(1, stages):
            K[i] = model.rhs(tau + tableau.c[i] * h, x + h * (tableau.A[i, :i] @ K[:i]), s)
        x_new = x + h * (tableau.b @ K[:stages])
        K[stages] = f_new = model.rhs(tau + h, x_new, s)
        cost.rhs += stages
    else:
        q0, q1 = drift if drift is not None else (np.zeros(4), np.zeros(4))
        d = eigen.d
        v0 = eigen.to_modes(x - q0)
        K = np.empty((stages + 1, 4), dtype=complex)
        K[0] = eigen.to_modes(f0 - q1) - d * v0  # c_1 = 0: the integrating factor is 1
        for i in range(1, stages):
            V = v0 + h * (tableau.A[i, :i] @ K[:i])
            growth = np.exp(tableau.c[i] * h * d)
            ds = tableau.c[i] * h
            X = eigen.from_modes(growth * V) + q0 + q1 * ds
            K[i] = eigen.to_modes(model.rhs(tau + ds, X, s) - q1) / growth - d * V
        V_new = v0 + h * (tableau.b @ K[:stages])
        growth = np.exp(h * d)
        x_new = eigen.from_modes(growth * V_new) + q0 + q1 * h
        f_new = model.rhs(tau + h, x_new, s)
        K[stages] = eigen.to_modes(f_new - q1) / growth - d * V_new
        cost.rhs += stages
        cost.complex_exps += stages * eigen.n  # exp(c_i h d) for every stage with c_i > 0
        cost.add_complex_matvecs(2 * stages + 1, eigen.n)
        # the Pade route: exp(+c h L) and exp(-c h L) for every distinct c > 0
        norm = np.abs(eigen.matrix).sum(axis=0).max()
        for c in np.unique(np.round(tableau.c[1:], 12)):
            cost.add_expm(c * h * norm, eigen.n)
            cost.add_expm(c * h * norm, eigen.n)
    if tableau.dop853_estimates is not None:
        errors = tuple(h * (E @ K) for E in tableau.dop853_estimates)
    else:
        errors = (h * (tableau.embedded @ K),)
    if eigen is not None:  # from v back to z (= x less the origin) at the step's end
        errors = tuple(eigen.from_modes(growth * e) for e in errors)
    return x_new, f_new, errors


def linearisation_drift(jx, jt, f0, x, cost):
    """(q0, q1): q0 + q1 s solves z' = f0 + jx (z - x) + jt s exactly [-, 1/tau]."""
    q1 = -np.linalg.solve(jx, jt)
    q0 = x + np.linalg.solve(jx, q1 - f0)
    cost.other_flops += (2 / 3 + 2 * 2 / 4) * 4**3  # one LU, two solves
    return q0, q1


def exprb43_step(model, tau, x, f0, h, s, eigen, jacobian, cost):
    """One exprb43 step (Hochbruck & Ostermann, Acta Numerica 2010) on y = (x, tau), y' = F(y) =
    (f(tau, x), 1), J = F'(y_n):
        U2 = y + h/2 phi1(h/2 J) F,  U3 = y + h phi1(h J) (F + D2),
        y_new = y + h phi1 F + h phi3 (16 D2 - 2 D3) + h phi4 (-48 D2 + 12 D3),
        error = h phi4 (-48 D2 + 12 D3)  (against the order-3 solution),
    with D_i = F(U_i) - F - J (U_i - y)."""
    d = eigen.d
    y = np.append(x, tau)
    F = np.append(f0, 1.0)

    def remainder(U):
        FU = np.append(model.rhs(U[4], U[:4], s), 1.0)
        return FU - F - jacobian @ (U - y)

    phi_half = phi_functions(0.5 * h * d, 1)
    phi_full = phi_functions(h * d, 4)
    F_modes = eigen.to_modes(F)
    U2 = y + 0.5 * h * eigen.from_modes(phi_half[1] * F_modes)
    D2 = remainder(U2)
    D2_modes = eigen.to_modes(D2)
    U3 = y + h * eigen.from_modes(phi_full[1] * (F_modes + D2_modes))
    D3_modes = eigen.to_modes(remainder(U3))
    error_modes = h * phi_full[4] * (-48 * D2_modes + 12 * D3_modes)
    y_new = y + eigen.from_modes(h * phi_full[1] * F_modes + h * phi_full[3] * (16 * D2_modes - 2 * D3_modes))
    y_new += eigen.from_modes(error_modes)
    x_new = y_new[:4]
    f_new = model.rhs(y_new[4], x_new, s)
    cost.rhs += 3  # F(U2), F(U3), F(y_new) (the next step's F(y_n))
    cost.complex_exps += 2 * eigen.n
    cost.add_complex_matvecs(8, eigen.n)
    # the Pade route: phi1(h/2 J) and phi1(h J) by (n+1) augmented expms, the phi3/phi4
    # combinations of the solution and of the error by two (n+4) ones (Al-Mohy & Higham 2011)
    norm = np.abs(jacobian).sum(axis=0).max()
    cost.add_expm(0.5 * h * norm, eigen.n + 1)
    cost.add_expm(h * norm, eigen.n + 1)
    cost.add_expm(h * norm, eigen.n + 4)
    cost.add_expm(h * norm, eigen.n + 4)
    return x_new, f_new, (eigen.from_modes(error_modes)[:4],)


def integrate(model, segment, method, rtol, h0=None, fixed_step=None):
    """Adaptive integration of the segment with the engine's controller [Run]; with fixed_step
    [tau], constant steps instead, every one accepted (for the order check)."""
    atol = rtol * ATOL_OVER_RTOL
    tau, x, s = segment.tau_start, segment.x0.copy(), segment.sign
    f0 = model.rhs(tau, x, s)
    run = Run([tau], [x.copy()])
    cost = run.cost
    cost.rhs += 1
    tableau = TABLEAUS.get(method)
    shifted = method.endswith("/shift")
    error_order = tableau.error_order if tableau is not None else 3
    h = fixed_step or h0 or 1e-3
    err_last, h_last = 1.0, h
    eigen = jacobian = drift = None
    while tau < segment.tau_end * (1 - 1e-14):
        if method != "DOP853" and eigen is None:  # a new step start: its Jacobian
            jx, jt = model.jacobians(tau, x, s)
            cost.jacobians += 1
            if method == "exprb43":
                jacobian = np.zeros((5, 5))
                jacobian[:4, :4], jacobian[:4, 4] = jx, jt
            else:
                jacobian = jx
                drift = linearisation_drift(jx, jt, f0, x, cost) if shifted else None
            eigen = Eigen(jacobian)
            cost.add_eig(eigen.n)
        h = min(h, step_cap(model, tau))
        h_wanted, to_end = h, tau + h >= segment.tau_end
        if to_end:
            h = segment.tau_end - tau
        if method == "exprb43":
            x_new, f_new, errors = exprb43_step(model, tau, x, f0, h, s, eigen, jacobian, cost)
        else:
            lawson = None if method == "DOP853" else eigen
            x_new, f_new, errors = rk_step(model, tableau, tau, x, f0, h, s, lawson, cost, drift)
        scale = error_scale(x, x_new, rtol, atol)
        if tableau is not None and tableau.dop853_estimates is not None:
            err = dop853_norm(1.0, errors[0], errors[1], scale)  # h is inside the estimates
        else:
            err = rms_norm(errors[0], scale)
        if not np.isfinite(err):
            err = 1e10
        if fixed_step is not None:
            err = 0.0
        exponent = -1.0 / (error_order + 1)
        if err > 1.0:
            run.rejected += 1
            h *= max(0.2, 0.9 * err**exponent)
            continue
        run.accepted += 1
        run.limiting.append(int(np.argmax(np.abs(errors[0]) / scale)))
        if eigen is not None:
            run.fast_error_share.append(eigen.fast_share(errors[0], scale))
        # the engine's floor: the error the last step predicts for this size (an oscillating
        # estimate passes near 0 now and then, and a step grown on it fails)
        err_floor = 0.5 * err_last * (h / h_last) ** (error_order + 1)
        err_last, h_last = err, h
        h_next = h * min(5.0, max(0.2, 0.9 * max(err, err_floor, 1e-10) ** exponent))
        tau, x, f0 = tau + h, x_new, f_new
        run.tau.append(tau)
        run.x.append(x.copy())
        eigen = None
        h = max(h_next, h_wanted) if to_end else h_next
        if fixed_step is not None:
            h = fixed_step
    return run


# -- the reference and the comparison --------------------------------------------------------


def reference(model, segment):
    solution = solve_ivp(
        lambda tau, x: model.rhs(tau, x, segment.sign),
        (segment.tau_start, segment.tau_end),
        segment.x0,
        method="DOP853",
        dense_output=True,
        **REFERENCE_TOLERANCES,
    )
    if not solution.success:
        raise RuntimeError(f"reference failed on {segment.label}: {solution.message}")
    grid = np.linspace(segment.tau_start, segment.tau_end, 401)
    component_range = np.abs(solution.sol(grid)).max(axis=1)
    return solution.sol, component_range


def run_errors(run, ref_sol, component_range):
    """(error at the end, largest error over the accepted step ends), relative to range [-]."""
    taus, xs = np.array(run.tau), np.array(run.x)
    errors = np.abs(xs - ref_sol(taus).T) / component_range
    per_step = errors.max(axis=1)
    return per_step[-1], per_step.max()


def remainder_diagnostics(model, segment, run, ref_sol, samples=8):
    """Over each accepted step [tau_n, tau_n+1] of `run`, sampled on the reference: the largest
    |r| / |f| with r = f(x) - f(x_n) - J_n (x - x_n) - f_tau (tau - tau_n), and the share of r
    along J_n's flexible eigenvectors (|fast| / |slow|), both scaled per component [-]."""
    taus = np.array(run.tau)
    grid = np.linspace(segment.tau_start, segment.tau_end, 401)
    f_range = np.abs(np.array([model.rhs(t, ref_sol(t), segment.sign) for t in grid])).max(axis=0)
    ratios, shares = [], []
    for tau_n, tau_next in itertools.pairwise(taus):
        x_n = ref_sol(tau_n)
        f_n = model.rhs(tau_n, x_n, segment.sign)
        jx, jt = model.jacobians(tau_n, x_n, segment.sign)
        augmented = np.zeros((5, 5))
        augmented[:4, :4], augmented[:4, 4] = jx, jt
        eigen = Eigen(augmented)
        worst_ratio, worst_share = 0.0, 0.0
        for tau in np.linspace(tau_n, tau_next, samples + 1)[1:]:
            x = ref_sol(tau)
            f = model.rhs(tau, x, segment.sign)
            r = f - f_n - jx @ (x - x_n) - jt * (tau - tau_n)
            ratio = np.max(np.abs(r) / f_range) / np.max(np.abs(f) / f_range)
            if ratio > worst_ratio:
                worst_ratio = ratio
                worst_share = eigen.fast_share(r, f_range)
        ratios.append(worst_ratio)
        shares.append(worst_share)
    return np.array(ratios), np.array(shares)


def observed_orders(model, segment, ref_sol, span=0.08, steps=(4, 8, 16)):
    """Each method's error at tau_start + span with constant steps span/N, and the order it shows
    from the last two halvings (log2 of the error ratio), against the reference [-]."""
    short = Segment(segment.label, segment.tau_start, segment.tau_start + span, segment.x0, segment.sign, [], [])
    exact = ref_sol(short.tau_end)
    component_range = np.abs(ref_sol(np.linspace(short.tau_start, short.tau_end, 9))).max(axis=1)
    rows = []
    for method in METHODS:
        errors = []
        for n in steps:
            run = integrate(model, short, method, RTOL, fixed_step=span / n)
            errors.append(np.max(np.abs(run.x[-1] - exact) / component_range))
        rows.append((method, errors, math.log2(errors[-2] / errors[-1])))
    return rows


def equal_accuracy_cost(ladder, target_error):
    """A method's cost interpolated (log-log) at target_error over its rtol ladder; None when
    the ladder does not bracket it."""
    errors = np.array([e for e, _ in ladder])
    costs = np.array([c for _, c in ladder])
    order = np.argsort(errors)
    log_e, log_c = np.log(errors[order]), np.log(costs[order])
    if not (log_e[0] <= math.log(target_error) <= log_e[-1]):
        return None
    return float(np.exp(np.interp(math.log(target_error), log_e, log_c)))


METHODS = ("DOP853", "Lawson-DOP853", "Lawson-DOP853/shift", "Lawson-DP5(4)/shift", "exprb43")
TABLEAUS = {"DOP853": DOP853, "Lawson-DOP853": DOP853, "Lawson-DOP853/shift": DOP853, "Lawson-DP5(4)/shift": DP54}


def compare(omega_n_over_p, rtol_ladder):
    model = build_model(omega_n_over_p)
    segments, stats, bounces = engine_segments(omega_n_over_p, model.pulse_end)
    print(
        f"\n=== omega_n/p = {omega_n_over_p:g}: the engine's run has {stats['n_steps']} steps "
        f"({stats['n_rejected_steps']} rejected) to tau = {stats.get('t_free_contact') or TAU_END:.2f}; "
        f"{bounces} rocking phases after the pulse are bounces shorter than {MIN_HALF_CYCLE:g} tau (not used)"
    )
    # the mean steps and the diagnostics over all segments at rtol 1e-6
    steps = {m: [0, 0.0] for m in METHODS}
    late_steps = {m: [] for m in METHODS}  # the steps over each segment's second half [tau]
    flexible_limited = {m: [] for m in METHODS}  # 1: u/R0 or its rate had the largest scaled error
    costs = {m: [0, 0.0, 0.0] for m in METHODS}  # steps tried, Pade ns, eig ns
    eigenvalues = np.linalg.eigvals(model.jacobians(0.0, np.zeros(4), 1.0)[0])
    flexible_rate = np.max(np.abs(eigenvalues))  # |lambda_f| at rest [1/tau]
    fast_error = {m: [] for m in METHODS[1:]}
    remainder_ratios, remainder_shares = [], []
    order_checked = False
    for segment in segments:
        ref_sol, component_range = reference(model, segment)
        if len(segment.engine_t):
            agreement = np.max(np.abs(ref_sol(segment.engine_t)[1] - segment.engine_theta))
        else:  # a segment shorter than the engine's output spacing
            agreement = math.nan
        check = solve_ivp(
            lambda tau, x, seg=segment: model.rhs(tau, x, seg.sign),
            (segment.tau_start, segment.tau_end),
            segment.x0,
            method="DOP853",
            rtol=RTOL,
            atol=RTOL * ATOL_OVER_RTOL,
        )
        print(
            f"\n{segment.label}: tau {segment.tau_start:.4f} -> {segment.tau_end:.4f} (span "
            f"{segment.tau_end - segment.tau_start:.4f}), pivot {segment.sign:+.0f}; reference vs engine "
            f"max|d theta| = {agreement:.1e} rad at {len(segment.engine_t)} outputs, "
            f"theta_ref(end) = {ref_sol(segment.tau_end)[1]:+.1e}; solve_ivp DOP853 at rtol {RTOL:g}: "
            f"{check.nfev} f evaluations"
        )
        header = (
            f"  {'method':20s} {'acc':>5s} {'rej':>4s} {'f evals':>8s} {'jac':>5s} {'expm/step':>9s} "
            f"{'err end':>8s} {'err max':>8s} {'f+J us':>7s} {'Pade us':>8s} {'eig us':>8s} {'x cheaper Pade/eig':>19s} "
            f"{'equal-acc. x cheaper Pade/eig':>30s}"
        )
        print(header)
        print("  " + "-" * (len(header) - 2))
        results = {}
        for method in METHODS:
            ladder = []
            for rtol in rtol_ladder:
                run = integrate(model, segment, method, rtol)
                end_error, max_error = run_errors(run, ref_sol, component_range)
                ladder.append((max_error, run.cost.pade_ns(), run.cost.eig_ns()))
                if rtol == RTOL:
                    results[method] = (run, end_error, max_error)
            results[method] += (ladder,)
        dop_run, _, dop_max_error, _ = results["DOP853"]
        dop_ns = dop_run.cost.pade_ns()
        for method in METHODS:
            run, end_error, max_error, ladder = results[method]
            c = run.cost
            pade_ns, eig_ns = c.pade_ns(), c.eig_ns()
            equal = []
            for column in (1, 2):  # the Pade and the eig cost models
                cost = equal_accuracy_cost([(row[0], row[column]) for row in ladder], dop_max_error)
                equal.append(f"{dop_ns / cost:6.2f}" if cost else "   n/a")
            print(
                f"  {method:20s} {run.accepted:5d} {run.rejected:4d} {c.rhs:8d} {c.jacobians:5d} "
                f"{c.expms / max(run.accepted + run.rejected, 1):9.1f} {end_error:8.1e} {max_error:8.1e} "
                f"{c.evaluations_ns() / 1e3:7.2f} "
                f"{pade_ns / 1e3:8.2f} {eig_ns / 1e3:8.2f} {dop_ns / pade_ns:9.2f} / {dop_ns / eig_ns:6.2f} "
                f"{equal[0]:>20s} / {equal[1]}"
            )
            steps[method][0] += run.accepted
            taus = np.array(run.tau)
            middle = 0.5 * (segment.tau_start + segment.tau_end)
            late_steps[method].extend(np.diff(taus)[taus[:-1] >= middle])
            flexible_limited[method].extend(np.isin(run.limiting, (0, 2)))
            costs[method][0] += run.accepted + run.rejected
            costs[method][1] += pade_ns
            costs[method][2] += eig_ns
            steps[method][1] += segment.tau_end - segment.tau_start
            if method != "DOP853":
                fast_error[method].extend(run.fast_error_share)
        span = segment.tau_end - segment.tau_start
        if not order_checked and segment.tau_start >= model.pulse_end and span >= 0.08:
            order_checked = True  # once, on a smooth stretch (after the pulse's kink)
            print(
                f"  order check from this segment's start, {0.08:g} tau in 4, 8, 16 constant steps: the error "
                "there (the order it shows; the reference is good to about 1e-13)"
            )
            for method, errors, order in observed_orders(model, segment, ref_sol):
                print(f"    {method:20s} " + " ".join(f"{e:8.1e}" for e in errors) + f"  ({order:.1f})")
        ratios, shares = remainder_diagnostics(model, segment, results["Lawson-DOP853/shift"][0], ref_sol)
        remainder_ratios.extend(ratios)
        remainder_shares.extend(shares)
    print(f"\n  omega_n/p = {omega_n_over_p:g}, all segments, rtol {RTOL:g}:")
    print(
        f"  {'method':20s} {'mean h':>8s} {'median h, 2nd halves':>21s} {'|lambda_f| h there':>19s} "
        f"{'steps limited by u, du':>23s} {'us/step Pade':>13s} {'us/step eig':>12s}"
    )
    for method, (n, span) in steps.items():
        late = np.median(late_steps[method])
        tried, pade_total, eig_total = costs[method]
        print(
            f"  {method:20s} {span / max(n, 1):8.4f} {late:21.4f} {flexible_rate * late:19.2f} "
            f"{np.mean(flexible_limited[method]) * 100:22.0f}% {pade_total / tried / 1e3:13.2f} "
            f"{eig_total / tried / 1e3:12.2f}"
        )
    print(f"  (|lambda_f| = {flexible_rate:.1f} /tau: the flexible mode while rocking at rest)")
    print(
        "  remainder over the Lawson-DOP853/shift steps, max_step |r|/|f|: median "
        f"{np.median(remainder_ratios):.1e}, max {np.max(remainder_ratios):.1e}; its flexible-mode share "
        f"|fast|/|slow|: median {np.median(remainder_shares):.1e}"
    )
    for method, shares in fast_error.items():
        shares = np.array(shares)
        print(
            f"  {method:20s} local error estimate's |fast|/|slow|: median {np.median(shares):.1e}, "
            f"fast part dominant on {np.mean(shares > 1) * 100:.0f}% of the steps"
        )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="omega_n/p = 24 only, a shorter rtol ladder")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    ladder = (1e-5, 1e-6, 1e-7, 1e-8) if args.quick else (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9)
    print(__doc__.splitlines()[0])
    print(
        f"alpha = {ALPHA}, zeta = {ZETA}, M&P wavelet gamma = 1, phi = 0, omega/p = {OMEGA_OVER_P:g}, "
        f"A p/(g tan alpha) = {STRENGTH}; rtol = {RTOL:g}, atol = rtol/1000; rtol ladder {ladder}"
    )
    print(
        "cost in C: f call 100 ns, Jacobian = 4 f calls; Pade: expm flops at 1 flop/ns; eig: one "
        "eigendecomposition per step start; 'x cheaper' = DOP853's cost / the method's (at rtol 1e-6; "
        "equal-acc.: interpolated at DOP853's err max)"
    )
    for omega_n_over_p in (24.0,) if args.quick else (24.0, 10.0, 4.0):
        compare(omega_n_over_p, ladder)
    print(f"\n({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()

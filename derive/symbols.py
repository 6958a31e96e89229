"""The symbols of the model, in the fixed order every derived function uses.

Never rely on ``expr.free_symbols`` for an order: it changes with the hash seed.
Every tuple below is the order of an input vector of a generated function.
"""

from dataclasses import dataclass

import sympy as sp

# --- Dimensional symbols [SI units] -----------------------------------------
t = sp.Symbol("t", real=True)  # time [s]
H = sp.Symbol("H", positive=True)  # height of the mass over the base [m]
B = sp.Symbol("B", positive=True)  # half width of the base [m]
g = sp.Symbol("g", positive=True)  # gravitational acceleration [m/s^2]
omega_n = sp.Symbol("omega_n", positive=True)  # natural frequency in full contact [rad/s]
zeta = sp.Symbol("zeta", nonnegative=True)  # damping ratio [-]
s = sp.Symbol("s", real=True)  # pivot: +1 right corner, -1 left corner [-]
ug_dd = sp.Symbol("ug_dd", real=True)  # ground acceleration [m/s^2]

# Generalised coordinates and their rates (plain symbols, not functions of t)
u, theta = sp.symbols("u theta", real=True)  # [m], [rad]
u_d, theta_d = sp.symbols("u_d theta_d", real=True)  # [m/s], [rad/s]
u_dd, theta_dd = sp.symbols("u_dd theta_dd", real=True)  # [m/s^2], [rad/s^2]

# Rigid blocks
R = sp.Symbol("R", positive=True)  # half diagonal of a rectangular block [m]
alpha = sp.Symbol("alpha", positive=True)  # slenderness atan(B/H) [rad]
I_c = sp.Symbol("I_c", nonnegative=True)  # moment of inertia about the centre of mass, per unit mass [m^2]

# --- Dimensionless symbols (tau = p t, lengths over R0, accelerations over g) ---
Omega = sp.Symbol("Omega", positive=True)  # omega_n / p [-]
a = sp.Symbol("a", real=True)  # ground acceleration ug_dd / g [-]
a_v = sp.Symbol("a_v", real=True)  # vertical ground acceleration vg_dd / g, upwards [-]
r = sp.Symbol("r", real=True)  # coefficient of restitution on the rotation rate [-]
uh, uh_d = sp.symbols("uh uh_d", real=True)  # u / R0, d(u/R0)/dtau [-]
th_d = sp.Symbol("th_d", real=True)  # dtheta/dtau [-]
uh_dd, th_dd = sp.symbols("uh_dd th_dd", real=True)

#: Dimensional parameters, in order.
DIM_PARAMS = (H, B, g, omega_n, zeta)
#: Dimensional state while rocking (u, theta, u', theta').
DIM_STATE = (u, theta, u_d, theta_d)

#: Dimensionless parameters of the flexible structure, in order.
PARAMS = (alpha, Omega, zeta)
#: Dimensionless state (u/R0, theta, d(u/R0)/dtau, dtheta/dtau), in order.
STATE = (uh, theta, uh_d, th_d)
#: Dimensionless state of the rigid models (theta, dtheta/dtau).
RIGID_STATE = (theta, th_d)

# --- Engine limits passed to the guards (dimensionless) ------------------------
theta_over = sp.Symbol("theta_over", positive=True)  # overturning angle [rad]
clearance_ratio = sp.Symbol(
    "clearance_ratio", nonnegative=True
)  # closest approach of the mass to the vertical through the pivot, over B [-]
#: Dimensionless state of the linear oscillator (u p^2/g, du/dtau p^2/g) with tau = p t.
LINEAR_STATE = (uh, uh_d)
#: Dimensionless parameters of the linear oscillator (omega_n/p, zeta).
LINEAR_PARAMS = (Omega, zeta)


# --- The n-mass towers (derive/multimass.py, derive.catalogue) -------------------


@dataclass(frozen=True)
class MultiMassSymbols:
    """The symbols of the n-mass model, in the orders of the generated functions' inputs."""

    n: int
    mu: tuple  # mass ratios m_i / M [-]
    eta: tuple  # height ratios h_i / h_c [-]
    kappa: tuple  # stiffness ratios k_i / (M p^2) [-]
    c: tuple  # damping matrix entries C_ij / (M p), i <= j, row by row [-]
    uh: tuple  # u_i / R [-]
    uh_d: tuple  # d(u_i / R)/dtau [-]
    uh_dd: tuple

    @property
    def params(self) -> tuple[sp.Symbol, ...]:
        """The parameter inputs, in order: alpha, mu, eta, kappa, c."""
        return (alpha, *self.mu, *self.eta, *self.kappa, *self.c)

    @property
    def state(self) -> tuple[sp.Symbol, ...]:
        """The state, in order: u_i/R, theta, their tau-rates."""
        return (*self.uh, theta, *self.uh_d, th_d)

    def damping_matrix(self) -> sp.Matrix:
        """The symmetric damping matrix C / (M p) [-] from its upper-triangle entries ``c``."""
        n, it = self.n, iter(self.c)
        C = sp.zeros(n, n)
        for i in range(n):
            for j in range(i, n):
                C[i, j] = C[j, i] = next(it)
        return C

    def stiffness_matrix(self) -> sp.Matrix:
        """The storey stiffness matrix K / (M p^2) [-] of a shear building from ``kappa``."""
        n, K = self.n, sp.zeros(self.n, self.n)
        for i in range(n):
            K[i, i] += self.kappa[i]
            if i + 1 < n:
                K[i, i] += self.kappa[i + 1]
                K[i, i + 1] = K[i + 1, i] = -self.kappa[i + 1]
        return K


def multi_mass_symbols(n: int) -> MultiMassSymbols:
    """The symbols of the n-mass model.

    Parameters
    ----------
    n : int
        The number of masses, >= 1.

    Returns
    -------
    MultiMassSymbols
        1-based names: mu_1, uh_1, c_1_2, ...
    """
    if not (isinstance(n, int) and n >= 1):
        raise ValueError(f"the number of masses must be an integer >= 1, got {n!r}")
    idx = range(1, n + 1)
    return MultiMassSymbols(
        n,
        mu=tuple(sp.Symbol(f"mu_{i}", positive=True) for i in idx),
        eta=tuple(sp.Symbol(f"eta_{i}", positive=True) for i in idx),
        kappa=tuple(sp.Symbol(f"kappa_{i}", positive=True) for i in idx),
        c=tuple(sp.Symbol(f"c_{i}_{j}", real=True) for i in idx for j in idx if j >= i),
        uh=tuple(sp.Symbol(f"uh_{i}", real=True) for i in idx),
        uh_d=tuple(sp.Symbol(f"uh_d_{i}", real=True) for i in idx),
        uh_dd=tuple(sp.Symbol(f"uh_dd_{i}", real=True) for i in idx),
    )

"""The symbols of the model, in the fixed order every derived function uses.

Never rely on ``expr.free_symbols`` for an order: it changes with the hash seed.
Every tuple below is the order of an input vector of a generated function.
"""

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

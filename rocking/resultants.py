"""Base shear, overturning moment and absolute accelerations of a simulated response.

Computed after the run from the state history and the derived equations, not by finite
differences: at every output point the accelerations (u_i'', theta'') are the generated
right-hand side of the point's phase (the model's ``rocking_rhs`` or ``contact_rhs`` kernel,
evaluated for all points at once), and the absolute accelerations of the masses follow from
their exact kinematics (docs: *Model and derivation*): while rocking on corner s,

    X_i = x_g + s B + (u_i - s B) cos(theta) + h_i sin(theta),
    Y_i = -(u_i - s B) sin(theta) + h_i cos(theta),

differentiated twice (in full contact theta = 0 and X_i = x_g + u_i, Y_i = h_i), the heights
over the ground, which moves by y_g (zero without vertical ground motion; under it the
kernels are those of gravity g + y_g''). With the masses m_i and the massless base, Newton's
law for the masses gives the forces that the structure exerts on its foundation:

* base shear V = -sum m_i X_i''  [N], positive when it pushes the foundation towards +x
  (in full contact the shear of the first storey, k_1 u_1 + sum_j (C u')_j);
* overturning moment about the base centre (the point of the foundation midway between the
  two corners' seats, on the ground line)
  M = sum m_i [(X_i - x_g)(g + y_g'' + Y_i'') - Y_i X_i'']  [N m], positive in the sense of
  positive theta (tipping towards +x); it includes the weight's moment of the displaced masses. While
  rocking on corner s all the reaction acts at that corner, so M = s B N with N the vertical
  reaction; about the pivot the moment is zero, which is why the base centre is the reference.

The FlexibleStructure and the point-mass RigidBlock carry no mass: their base shear and
moment are per unit mass [N/kg], [N m/kg]. The LinearOscillator has no geometry: it has a
base shear and an absolute acceleration but no overturning moment. The rectangular rigid
block is a distributed mass, which these point-mass sums do not describe.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ._engine.encoder import model_terms
from .generated import BUILDERS

if TYPE_CHECKING:
    from ._types import ResponseLike

__all__ = ["Resultants", "response_resultants", "mass_accelerations"]


@dataclass(frozen=True)
class Resultants:
    """The force resultants and absolute accelerations of a response, on its output grid.

    absolute_acceleration : horizontal absolute acceleration X_i'' of each mass [m/s^2], shape
        (n_masses, len(t)) (the ground's acceleration included)
    vertical_acceleration : vertical absolute acceleration y_g'' + Y_i'' of each mass [m/s^2],
        same shape (the vertical ground acceleration y_g'' included, zero without one)
    base_shear : horizontal force of the structure on its foundation [N] (per unit mass
        [N/kg] for the single-mass models)
    overturning_moment : moment of the structure on its foundation about the base centre
        [N m] (per unit mass [N m/kg] for the single-mass models); None for the linear
        oscillator
    per_unit_mass : whether base_shear and overturning_moment are per unit mass
    u_ddot : the elastic accelerations u_i'' in the base's frame [m/s^2], one row per mass
        (zeros for the rigid block)
    theta_ddot : the rotational acceleration theta'' [rad/s^2]
    """

    absolute_acceleration: np.ndarray
    vertical_acceleration: np.ndarray
    base_shear: np.ndarray
    overturning_moment: np.ndarray | None
    per_unit_mass: bool
    u_ddot: np.ndarray
    theta_ddot: np.ndarray

    @property
    def top_acceleration(self) -> np.ndarray:
        """Horizontal absolute acceleration of the top (last) mass [m/s^2]."""
        return self.absolute_acceleration[-1]


def _point_masses(structure):
    """The structure's PointMasses; a ValueError that says which structures have them."""
    point_masses = getattr(structure, "point_masses", None)
    if point_masses is None:
        raise ValueError(
            "base shear, overturning moment and absolute accelerations are defined for point-mass "
            "models (MultiMassStructure, FlexibleStructure, a point-mass RigidBlock, LinearOscillator), "
            f"not for a {type(structure).__name__}"
        )
    return point_masses()


def _accelerations(spec, builders, x, phase, params, a, a_v=None):
    """d(x)/dtau of the dimensionless states ``x`` (one column per point) from the generated
    kernels (``builders``: name -> casadi.Function maker) of each point's phase named by the model
    table ``spec``, all points of a phase in one mapped call; ``a`` and ``a_v`` [-]: the
    horizontal and the vertical ground acceleration over g at each point (a_v None: no vertical
    ground motion, the kernels without it)."""
    xdot = np.zeros_like(x)
    suffix = "" if a_v is None else "_vertical"
    for rocking in (False, True):
        where = np.flatnonzero(phase != 0) if rocking else np.flatnonzero(phase == 0)
        if not len(where):
            continue
        name = spec["kernels"][("rocking_rhs" if rocking else "contact_rhs") + suffix]
        kernel = builders[name]().map(len(where))
        params_column = np.asarray(params, dtype=float)[:, None]
        ground = (a[where][None, :],) if a_v is None else (a[where][None, :], a_v[where][None, :])
        args = (
            (x[:, where], phase[where][None, :].astype(float), params_column, *ground)
            if rocking
            else (x[:, where], params_column, *ground)
        )
        xdot[:, where] = np.asarray(kernel(*args)[0])
    return xdot


def mass_accelerations(
    u: Any, u_dot: Any, u_dd: Any, theta: Any, theta_dot: Any, theta_dd: Any, s: Any, B: Any, h: Any, ground: Any
) -> tuple[np.ndarray, np.ndarray]:
    """(X'', Y''): the absolute horizontal and the vertical acceleration [m/s^2] of point masses
    at heights ``h`` [m] translating by u [m] (u' [m/s], u'' [m/s^2]) in the frame of a base of
    half-width B [m] rocking on corner s (0 in full contact) by theta [rad] (theta' [rad/s],
    theta'' [rad/s^2]), the ground accelerating by ``ground`` [m/s^2]: the kinematics
    X = x_g + s B + (u - s B) cos(theta) + h sin(theta), Y = -(u - s B) sin(theta) + h cos(theta)
    differentiated twice. Arrays broadcast (masses along the first axis, time along the last)."""
    c, sn = np.cos(theta), np.sin(theta)
    d = u - s * B  # distance of each mass from the vertical through the pivot, across the strut
    x_dd = (
        u_dd * c
        - 2 * u_dot * sn * theta_dot
        - d * (c * theta_dot**2 + sn * theta_dd)
        + h * (-sn * theta_dot**2 + c * theta_dd)
    ) + ground
    y_dd = (
        -u_dd * sn
        - 2 * u_dot * c * theta_dot
        + d * (sn * theta_dot**2 - c * theta_dd)
        - h * (c * theta_dot**2 + sn * theta_dd)
    )
    return x_dd, y_dd


def response_resultants(response: ResponseLike) -> Resultants:
    """The :class:`Resultants` of a :class:`rocking.simulate.Response` (see the module docstring).

    Raises
    ------
    ValueError for the rectangular rigid block (a distributed mass).
    """
    structure = response.structure
    terms = model_terms(structure)
    masses, heights, B, per_unit_mass = _point_masses(structure)
    spec = terms.spec  # a multi-mass model generated on demand has its own table and kernels
    builders = BUILDERS if terms.source is None else terms.source.model().builders
    names = spec["state"]
    n_t = len(response.t)
    p, scale, g = terms.p, terms.length_scale, structure.g
    elastic = "uh" in names or "uh_1" in names  # the rigid block has no u: one mass at u = 0
    u = np.atleast_2d(response.u) if elastic else np.zeros((1, n_t))
    u_dot = np.atleast_2d(response.u_dot) if elastic else np.zeros((1, n_t))
    theta, theta_dot = np.asarray(response.theta), np.asarray(response.theta_dot)
    # the dimensionless state, in the table's order, and its rate from the kernels
    values = {"theta": theta, "th_d": theta_dot / p}
    for i in range(len(u) if elastic else 0):
        values["uh" if "uh" in names else f"uh_{i + 1}"] = u[i] / scale
        values["uh_d" if "uh_d" in names else f"uh_d_{i + 1}"] = u_dot[i] / (scale * p)
    x = np.array([values[name] for name in names], dtype=float).reshape(len(names), n_t)
    phase = np.asarray(response.phase, dtype=int)
    ground = np.asarray(response.ground_acceleration, dtype=float)
    vertical = None if response.vertical is None else np.asarray(response.vertical_ground_acceleration, dtype=float)
    xdot = _accelerations(
        spec, builders, x, phase, terms.params, ground / g, None if vertical is None else vertical / g
    )
    rates = dict(zip(names, xdot * p * p))  # d2/dt2 of each coordinate, dimensionless over tau^2
    u_dd = np.array(
        [rates.get("uh_d" if "uh_d" in names else f"uh_d_{i + 1}", np.zeros(n_t)) * scale for i in range(len(u))]
    )
    theta_dd = rates.get("th_d", np.zeros(n_t))

    s = phase.astype(float)  # 0 in full contact, where theta = 0 and the terms in s vanish
    h = np.zeros(len(u)) if heights is None else heights
    h_ = h[:, None]
    x_dd, y_dd = mass_accelerations(u, u_dot, u_dd, theta, theta_dot, theta_dd, s, B, h_, ground)
    if vertical is not None:  # absolute: the ground's vertical acceleration too
        y_dd = y_dd + vertical
    c, sn = np.cos(theta), np.sin(theta)
    d = u - s * B
    m = masses[:, None]
    base_shear = -(m * x_dd).sum(axis=0)
    moment = None
    if heights is not None:
        x_rel = s * B + d * c + h_ * sn  # X_i - x_g
        y = -d * sn + h_ * c
        moment = (m * (x_rel * (g + y_dd) - y * x_dd)).sum(axis=0)
    return Resultants(x_dd, y_dd, base_shear, moment, per_unit_mass, u_dd, theta_dd)

"""Domain strategies for hypothesis: physical ranges with simple values in the mix.

The ranges follow the paper's structures (slender, alpha 0.05-0.4 rad; large,
p 0.3-5 rad/s) so that shrinking ends on obvious examples.
"""

import math

from hypothesis import strategies as st


def _with_simple(lo, hi, simple):
    return st.one_of(st.sampled_from(simple), st.floats(lo, hi, allow_nan=False, allow_infinity=False))


alpha = _with_simple(0.05, 0.4, [0.1, 0.15, 0.2, 0.3])  # slenderness [rad]
p = _with_simple(0.3, 5.0, [0.5, 1.0, 2.0])  # frequency parameter [rad/s]
omega_n_over_p = _with_simple(2.0, 50.0, [4.0, 10.0, 24.0])  # [-]
zeta = _with_simple(0.0, 0.2, [0.0, 0.02, 0.05])  # damping ratio [-]
pivot = st.sampled_from([1.0, -1.0])  # s [-]
rate = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False)  # dimensionless rate [-]


@st.composite
def pre_impact_state(draw):
    """(alpha, s, x) at theta = 0 just before an impact: rotating back towards theta = 0.

    u/R0 stays inside the model (|u| < B, i.e. |u/R0| < sin(alpha)), with a margin.
    """
    a = draw(alpha)
    s = draw(pivot)
    uh = draw(st.floats(-0.95, 0.95)) * math.sin(a)
    uh_d = draw(rate)
    th_d = -s * draw(st.floats(1e-3, 3.0))  # s*theta decreasing through 0
    return a, s, (uh, 0.0, uh_d, th_d)


def scaled(base):
    """``base`` examples under the default profiles (40 examples), proportionally more under
    `thorough` (HYPOTHESIS_PROFILE=thorough): for property tests whose examples are whole simulations."""
    from hypothesis import settings

    return max(1, round(base * settings.default.max_examples / 40))


@st.composite
def multi_mass_groups(draw, max_masses=4):
    """The dimensionless groups of a drawn multi-mass structure of 2..max_masses masses:
    (alpha [rad], m_i/M, h_i/h_c, k_i/(M p^2), zeta_j) for MultiMassStructure.from_dimensionless,
    with the first mode's omega_1/p in the paper's range."""
    import numpy as np

    n = draw(st.integers(2, max_masses))
    a = draw(alpha)
    masses = np.array(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    heights = np.cumsum(draw(st.lists(st.floats(0.3, 1.0), min_size=n, max_size=n)))
    mu = masses / masses.sum()
    eta = heights / (mu @ heights)
    shape = np.array(draw(st.lists(st.floats(0.5, 2.0), min_size=n, max_size=n)))
    # scale the stiffnesses so that omega_1/p is drawn directly
    K = np.diag(shape + np.append(shape[1:], 0.0)) - np.diag(shape[1:], 1) - np.diag(shape[1:], -1)
    w1 = math.sqrt(min(np.linalg.eigvals(K / mu[:, None]).real))
    kappa = shape * (draw(omega_n_over_p) / w1) ** 2
    zetas = draw(st.lists(zeta, min_size=n, max_size=n))
    return a, tuple(mu.tolist()), tuple(eta.tolist()), tuple(kappa.tolist()), tuple(zetas)

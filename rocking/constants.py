"""Constants the modules share: gravity, the paper's case, and the default thresholds.

Each is defined here once; the modules import it rather than retype it.
"""

from __future__ import annotations

__all__ = [
    "G",
    "PAPER_P",
    "PAPER_ALPHA",
    "PAPER_OMEGA_N",
    "PAPER_OMEGA_N_OVER_P",
    "PAPER_ZETA",
    "DEFAULT_ZETA",
    "PAPER_PULSE",
    "A_MAX",
    "SDM_OMEGA_N0",
    "SDM_OMEGA_NF",
]

#: Standard gravitational acceleration [m/s^2].
G = 9.81

# The paper's structure (Sect. 3.1.1): p = 1 rad/s, alpha = 0.15 rad, omega_n = 10 rad/s, zeta = 0.05.
#: Frequency parameter of the paper's structure [rad/s]; also the largest p of its "large
#: structures where p <= 1 and alpha >= 0.15" (Sect. 4.1.1), for which the amplitude axis is bounded.
PAPER_P = 1.0
#: Slenderness of the paper's structure [rad].
PAPER_ALPHA = 0.15
#: Natural frequency of the paper's structure in full contact [rad/s].
PAPER_OMEGA_N = 10.0
#: Relative stiffness of the paper's structure, omega_n / p [-].
PAPER_OMEGA_N_OVER_P = PAPER_OMEGA_N / PAPER_P
#: Damping ratio of the paper's structure [-].
PAPER_ZETA = 0.05
#: The damping ratio a flexible structure gets when none is given [-] (the paper's).
DEFAULT_ZETA = PAPER_ZETA
#: The paper's pulse (Sect. 3.1.1, Fig. 2's stand-in): an M&P wavelet with omega/p = 4,
#: A p/(g tan alpha) = 0.9, gamma = 1 and phi = 0 (groups [-], phi [rad]), the arguments of
#: ``MPWavelet.from_groups``.
PAPER_PULSE = {"omega_over_p": 4.0, "strength": 0.9, "gamma": 1.0, "phi": 0.0}

#: The paper's upper bound of the pulse amplitude A [m/s] (Sect. 4.1.1: "a conservative
#: theoretical upper bound of 1.5 m/s was defined for A", after Mavroeidis & Papageorgiou 2003).
A_MAX = 1.5

#: The bounds of the spectral demand measure's integral, Eq. 2 [rad/s] (at p = 1 rad/s).
SDM_OMEGA_N0 = 2.0
SDM_OMEGA_NF = 50.0

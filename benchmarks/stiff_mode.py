"""What limits the step while a stiff structure rocks (issue 29's first lever, profiled).

For the paper's structure (alpha = 0.15 rad, zeta = 0.05) at omega_n/p in {4, 10, 24}, under
bench_simulate.py's wavelets (gamma = 1, phi = 0, omega/p in {2, 4, 6}, A p/(g tan alpha) = 0.9,
tau_end = 40, rtol = 1e-6): the eigenvalues of the rocking phase's Jacobian at rest (the
flexible mode lambda_f and the rocking pair), the engine's mean step while the run is not
settled (to overturning or to the closed-form finish), and, at that step, DOP853's amplification |R(lambda_f h)| (below 1: stable) and its
local error on the flexible mode |R(lambda_f h) - exp(lambda_f h)|, relative to the mode's
amplitude. A step limited by stability has |R| near 1; one limited by accuracy on a mode that
keeps being excited has a small |R| and an error near rtol over the mode's amplitude share.

Run: python benchmarks/stiff_mode.py
"""

import re
from pathlib import Path

import casadi as ca
import numpy as np

import rocking
from rocking import IntegratorOptions
from rocking.generated import BUILDERS

ENGINE_C = Path(rocking.__file__).parent / "_engine" / "engine.c"
ALPHA, ZETA, RTOL, TAU_END = 0.15, 0.05, 1e-6, 40.0


def dop853_stability():
    """R(z) = 1 + z b^T (I - z A)^-1 1 of the engine's DOP853 tableau (read from engine.c)."""
    code = ENGINE_C.read_text()

    def array(name):
        body = re.search(rf"static const double {name}\[[^=]*= \{{(.*?)\}};", code, flags=re.S).group(1)
        return np.array([float(v) for v in re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", body)])

    b = array("RK8_B")
    A = array("RK8_A").reshape(16, 16)[: len(b), : len(b)]
    ones = np.ones(len(b))
    return lambda z: 1 + z * b @ np.linalg.solve(np.eye(len(b)) - z * A, ones)


def rocking_eigenvalues(omega_n_over_p):
    """Eigenvalues of d(x')/dx while rocking on the right corner at rest, no ground motion [1/tau]."""
    rhs = BUILDERS["flexible_rhs"]()
    x = ca.SX.sym("x", 4)
    xdot = rhs(x, 1.0, ca.DM([ALPHA, omega_n_over_p, ZETA]), 0.0)[0]
    jacobian = ca.Function("J", [x], [ca.jacobian(xdot, x)])
    return np.linalg.eigvals(np.array(jacobian([0, 0, 0, 0])))


def main():
    R = dop853_stability()
    print(f"alpha = {ALPHA}, zeta = {ZETA}, rtol = {RTOL:g}, wavelets gamma = 1, phi = 0, A p/(g tan alpha) = 0.9")
    header = (
        f"{'wn/p':>5s} {'w/p':>4s} {'flexible mode lambda_f':>24s} {'rocking':>8s} {'steps':>6s} "
        f"{'mean h':>8s} {'|R(lambda_f h)|':>16s} {'local error':>12s}"
    )
    print(header)
    print("-" * len(header))
    for wn in (4.0, 10.0, 24.0):
        eig = rocking_eigenvalues(wn)
        fast = eig[np.argmax(np.abs(eig.imag))]
        slow = float(np.max(eig.real[np.abs(eig.imag) < 1e-9]))
        structure = rocking.FlexibleStructure.from_dimensionless(1.0, ALPHA, wn, ZETA)
        for w in (2.0, 4.0, 6.0):
            wavelet = rocking.MPWavelet.from_groups(structure, w, 0.9)
            response = rocking.simulate(structure, wavelet, t_end=TAU_END, options=IntegratorOptions(rtol=RTOL))
            steps = response.stats["n_steps"]
            # the integrated span: to overturning, or to the closed-form finish in full contact
            span = response.t_overturn if response.overturned else (response.stats.get("t_free_contact") or TAU_END)
            h = span / steps
            z = fast * h
            print(
                f"{wn:5g} {w:4g} {fast.real:11.2f} {fast.imag:+10.2f}i {slow:8.3f} {steps:6d} {h:8.4f} "
                f"{abs(R(z)):16.3f} {abs(R(z) - np.exp(z)):12.1e}"
            )


if __name__ == "__main__":
    main()

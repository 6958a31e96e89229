"""Wall time of the three-mass tower against the single-mass structure under the same cases.

The cases are bench_simulate.py's 18 (an M&P wavelet, gamma = 1, phi = 0, omega/p in
{2, 4, 6}, A p / (g tan alpha) in {0.3, 0.9}, until tau = 40, rtol = 1e-6), for the paper's
structure (alpha = 0.15 rad, zeta = 0.05, omega_n/p in {4, 10, 24}) and for a three-mass
tower of the same alpha and p (equal masses at h_c/2, h_c, 3h_c/2, equal storey stiffnesses
scaled so that its first mode has omega_1/p = omega_n/p, zeta = 0.05 in every mode).

Run: python benchmarks/bench_multimass.py [--repeats N] [--all-cores]

Goal (issue 13): the three-mass median at most 3 times the single-mass median.
"""

import argparse
import os
import statistics
import sys

from bench_simulate import ALPHA, RTOL, TAU_END, ZETA, P, cases, cpu_model, median_time

import rocking

GOAL_RATIO = 3.0
MASS_RATIOS = (1 / 3, 1 / 3, 1 / 3)
HEIGHT_RATIOS = (0.5, 1.0, 1.5)


def tower(omega_1_over_p):
    """The three-mass tower of alpha = ALPHA, p = P with omega_1/p as given."""
    unit = rocking.MultiMassStructure.from_dimensionless(P, ALPHA, MASS_RATIOS, HEIGHT_RATIOS, (1, 1, 1), ZETA)
    scale = (omega_1_over_p / unit.modal_frequencies_over_p[0]) ** 2
    return rocking.MultiMassStructure.from_dimensionless(P, ALPHA, MASS_RATIOS, HEIGHT_RATIOS,
                                                         (scale,) * 3, ZETA)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21, help="repeats per case (median)")
    parser.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    args = parser.parse_args(argv)
    if not args.all_cores and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    single, multi = [], []
    for label, structure, wavelet in cases():
        three = tower(structure.omega_n_over_p)
        t1, r1 = median_time(lambda structure=structure, wavelet=wavelet: rocking.simulate(structure, wavelet, t_end=TAU_END / P, rtol=RTOL),
                             args.repeats)
        t3, r3 = median_time(lambda three=three, wavelet=wavelet: rocking.simulate(three, wavelet, t_end=TAU_END / P, rtol=RTOL),
                             args.repeats)
        single.append(t1)
        multi.append(t3)
        print(f"{label}: single {t1 * 1e3:7.3f} ms ({r1.n_impacts} impacts), three masses "
              f"{t3 * 1e3:7.3f} ms ({r3.n_impacts} impacts)")
    m1, m3 = statistics.median(single), statistics.median(multi)
    ratio = m3 / m1
    print(f"machine: {cpu_model()}; median single {m1 * 1e3:.3f} ms, three masses {m3 * 1e3:.3f} ms, "
          f"ratio {ratio:.2f} (goal <= {GOAL_RATIO:g})")
    return 0 if ratio <= GOAL_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())

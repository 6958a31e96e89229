"""Wall time of the three-mass tower against the single-mass structure under the same cases.

The cases are bench_simulate.py's 18 (an M&P wavelet, gamma = 1, phi = 0, omega/p in
{2, 4, 6}, A p / (g tan alpha) in {0.3, 0.9}, until tau = 40, rtol = 1e-6), for the paper's
structure (alpha = 0.15 rad, zeta = 0.05, omega_n/p in {4, 10, 24}) and for a three-mass
tower of the same alpha and p (equal masses at h_c/2, h_c, 3h_c/2, equal storey stiffnesses
scaled so that its first mode has omega_1/p = omega_n/p, zeta = 0.05 in every mode).

Run: python benchmarks/bench_multimass.py [--repeats N] [--all-cores] [--cpu-time]

--cpu-time measures the process's CPU time instead of the wall time: on a machine shared with
other work the wall time of a few milliseconds is mostly the scheduler's (medians varied by 3x
between runs at a load of 5 on 2 cores), the CPU time much less so.

Goals: the three-mass median at most 3 times the single-mass median (issue 13; the exit status
says whether it holds), and at most 1.5 times (issue 29).
"""

import argparse
import os
import statistics
import sys
import time

from bench_simulate import ALPHA, RTOL, TAU_END, ZETA, P, cases, cpu_model, median_time

import rocking
from rocking import IntegratorOptions

GOAL_RATIO = 3.0
GOAL_RATIO_ISSUE_29 = 1.5
MASS_RATIOS = (1 / 3, 1 / 3, 1 / 3)
HEIGHT_RATIOS = (0.5, 1.0, 1.5)


def tower(omega_1_over_p):
    """The three-mass tower of alpha = ALPHA, p = P with omega_1/p as given."""
    unit = rocking.MultiMassStructure.from_dimensionless(P, ALPHA, MASS_RATIOS, HEIGHT_RATIOS, (1, 1, 1), ZETA)
    scale = (omega_1_over_p / unit.modal_frequencies_over_p[0]) ** 2
    return rocking.MultiMassStructure.from_dimensionless(P, ALPHA, MASS_RATIOS, HEIGHT_RATIOS, (scale,) * 3, ZETA)


def cpu_median_time(fn, repeats):
    """Median CPU time of fn() over `repeats` calls [s], and the last result."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        result = fn()
        times.append(time.process_time() - start)
    return statistics.median(times), result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21, help="repeats per case (median)")
    parser.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    parser.add_argument("--cpu-time", action="store_true", help="measure CPU time, not wall time")
    args = parser.parse_args(argv)
    timer = cpu_median_time if args.cpu_time else median_time
    if not args.all_cores and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    single, multi, steps = [], [], []
    for label, structure, wavelet in cases():
        three = tower(structure.omega_n_over_p)
        t1, r1 = timer(
            lambda structure=structure, wavelet=wavelet: rocking.simulate(
                structure, wavelet, t_end=TAU_END / P, options=IntegratorOptions(rtol=RTOL)
            ),
            args.repeats,
        )
        t3, r3 = timer(
            lambda three=three, wavelet=wavelet: rocking.simulate(
                three, wavelet, t_end=TAU_END / P, options=IntegratorOptions(rtol=RTOL)
            ),
            args.repeats,
        )
        single.append(t1)
        multi.append(t3)
        n1, n3 = r1.stats["n_steps"], r3.stats["n_steps"]
        steps.append((n1, n3))
        print(
            f"{label}: single {t1 * 1e3:7.3f} ms ({r1.n_impacts} impacts, {n1} steps), three masses "
            f"{t3 * 1e3:7.3f} ms ({r3.n_impacts} impacts, {n3} steps)"
        )
    m1, m3 = statistics.median(single), statistics.median(multi)
    ratio = m3 / m1
    step_ratios = [n3 / n1 for n1, n3 in steps]
    per_step_ratios = [(t3 / n3) / (t1 / n1) for (n1, n3), t1, t3 in zip(steps, single, multi, strict=True)]
    print(
        f"three masses / single: steps median {statistics.median(step_ratios):.2f} "
        f"(from {min(step_ratios):.2f} to {max(step_ratios):.2f}: what the higher modes add), "
        f"time per step median {statistics.median(per_step_ratios):.2f} (the kernels and the larger state)"
    )
    print(
        f"machine: {cpu_model()}; {'CPU' if args.cpu_time else 'wall'} time: median single {m1 * 1e3:.3f} ms, three masses {m3 * 1e3:.3f} ms, "
        f"ratio {ratio:.2f} (goal <= {GOAL_RATIO:g}; issue 29's <= {GOAL_RATIO_ISSUE_29:g}: "
        f"{'met' if ratio <= GOAL_RATIO_ISSUE_29 else 'NOT met'})"
    )
    return 0 if ratio <= GOAL_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())

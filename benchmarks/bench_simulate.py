"""Wall time of one flexible rocking simulation: the compiled engine against the SciPy reference.

The cases are the paper's structure (alpha = 0.15 rad, zeta = 0.05) under a single M&P
wavelet (gamma = 1, phi = 0) for omega_n/p in {4, 10, 24}, omega/p in {2, 4, 6} and
A p / (g tan alpha) in {0.3, 0.9}: 18 simulations, each until tau = p t = 40, both
simulators at rtol = 1e-6. p = 1 rad/s (similitude, Eq. 7, makes the choice immaterial).

Run: python benchmarks/bench_simulate.py [--repeats N] [--all-cores]

The engine's calls are timed in N rounds, each of which runs every case once, so that a burst of
other work on a shared machine slows all cases alike instead of a few. A case's time is the
median of its N calls (the goal's figure); the median over the cases of each case's least time
is printed too, as the figure least disturbed by other work.

Goals: a median of at most 0.4 ms per ``simulate()`` call on one core (issue 15; the earlier
goal was 2 ms), at least 30 times faster than the reference, and theta_max/alpha within 1e-5
(relative) of the reference. Each case also reports the engine's steps (accepted/rejected)
and the time per accepted step. The process is pinned to one core unless --all-cores.
"""

import argparse
import itertools
import os
import platform
import statistics
import sys
import time

import numpy as np

import rocking
from rocking import IntegratorOptions
from rocking.testing.reference import reference_simulate

ALPHA = 0.15  # slenderness [rad]
ZETA = 0.05  # damping ratio [-]
P = 1.0  # frequency parameter [rad/s]
TAU_END = 40.0  # dimensionless duration p t [-]
RTOL = 1e-6  # both simulators [-]
OMEGA_N_OVER_P = (4.0, 10.0, 24.0)
OMEGA_OVER_P = (2.0, 4.0, 6.0)
STRENGTH = (0.3, 0.9)  # A p / (g tan alpha) [-]
GOAL_ENGINE_MS = 0.4
GOAL_AGREEMENT = 1e-5
GOAL_SPEEDUP = 30.0


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def cases():
    """(label, structure, wavelet) for the 18 cases."""
    for wn_p, w_p, strength in itertools.product(OMEGA_N_OVER_P, OMEGA_OVER_P, STRENGTH):
        structure = rocking.FlexibleStructure.from_dimensionless(P, ALPHA, wn_p, ZETA)
        wavelet = rocking.MPWavelet.from_groups(structure, w_p, strength)
        yield f"wn/p={wn_p:>4g} w/p={w_p:g} Ap/gtan={strength:g}", structure, wavelet


def median_time(fn, repeats):
    """Median wall time of fn() over `repeats` calls [s], and the last result."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--repeats", type=int, default=21, help="engine calls per case, in rounds over all cases (median)"
    )
    parser.add_argument("--reference-repeats", type=int, default=3, help="reference repeats per case")
    parser.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    args = parser.parse_args(argv)

    if not args.all_cores and hasattr(os, "sched_setaffinity"):
        core = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {core})
        where = f"pinned to core {core}"
    else:
        where = f"{os.cpu_count()} cores available, not pinned"
    import casadi
    import scipy

    print(f"CPU      : {cpu_model()} ({where})")
    print(
        f"Python   : {sys.version.split()[0]}  numpy {np.__version__}  scipy {scipy.__version__}  "
        f"casadi {casadi.__version__}"
    )
    print(
        f"Cases    : alpha = {ALPHA}, zeta = {ZETA}, M&P gamma = 1, phi = 0, tau_end = {TAU_END:g}, "
        f"rtol = {RTOL:g} (both)"
    )

    t_end = TAU_END / P
    all_cases = list(cases())
    # warm-up: compiles (first run) or loads the engine library, outside the timing
    start = time.perf_counter()
    rocking.simulate(all_cases[0][1], all_cases[0][2], t_end=t_end, options=IntegratorOptions(rtol=RTOL))
    print(f"Warm-up  : {1e3 * (time.perf_counter() - start):.0f} ms (engine build or load)\n")

    header = (
        f"{'case':32s} {'engine [ms]':>11s} {'reference [ms]':>14s} {'ratio':>7s} "
        f"{'theta/alpha eng':>15s} {'ref':>10s} {'rel.diff':>9s} {'impacts':>9s} {'steps':>10s} {'us/step':>8s}"
    )
    print(header)
    print("-" * len(header))
    calls = [
        lambda structure=structure, wavelet=wavelet: rocking.simulate(
            structure, wavelet, t_end=t_end, options=IntegratorOptions(rtol=RTOL)
        )
        for _label, structure, wavelet in all_cases
    ]
    times = [[] for _ in all_cases]
    responses = [call() for call in calls]
    for _ in range(args.repeats):  # rounds over all cases
        for call, case_times in zip(calls, times):
            start = time.perf_counter()
            call()
            case_times.append(time.perf_counter() - start)
    engine_times = [statistics.median(case_times) for case_times in times]
    least_times = [min(case_times) for case_times in times]
    reference_times, rel_diffs, steps, residuals = [], [], [], []
    for (label, structure, wavelet), t_eng, eng in zip(all_cases, engine_times, responses):
        t_ref, ref = median_time(
            lambda structure=structure, wavelet=wavelet: reference_simulate(structure, wavelet, t_end=t_end, rtol=RTOL),
            args.reference_repeats,
        )
        a, b = eng.theta_max_over_alpha, ref.theta_max_over_alpha
        rel = abs(a - b) / max(abs(b), 1e-300) if (a or b) else 0.0
        reference_times.append(t_ref)
        rel_diffs.append(rel)
        n_steps, n_rejected = eng.stats["n_steps"], eng.stats["n_rejected_steps"]
        steps.append(n_steps)
        residuals.append(eng.energy_balance_residual)
        print(
            f"{label:32s} {1e3 * t_eng:11.3f} {1e3 * t_ref:14.1f} {t_ref / t_eng:7.0f} "
            f"{a:15.8f} {b:10.6f} {rel:9.1e} {eng.n_impacts:>4d}/{ref.n_impacts:<4d} "
            f"{n_steps:>5d}/{n_rejected:<4d} {1e6 * t_eng / max(n_steps, 1):8.2f}"
        )

    med_eng = statistics.median(engine_times)
    med_ref = statistics.median(reference_times)
    ratios = [r / e for r, e in zip(reference_times, engine_times)]
    print("-" * len(header))
    print(
        f"median engine time per simulation : {1e3 * med_eng:.3f} ms   (max {1e3 * max(engine_times):.3f} ms; "
        f"goal <= {GOAL_ENGINE_MS:g} ms: {'met' if 1e3 * med_eng <= GOAL_ENGINE_MS else 'NOT met'})"
    )
    print(
        f"median of the least times         : {1e3 * statistics.median(least_times):.3f} ms   "
        f"(each case's fastest of its {args.repeats} calls)"
    )
    print(f"median reference time             : {1e3 * med_ref:.1f} ms")
    print(
        f"speed-up, ratio of medians        : {med_ref / med_eng:.0f}x   (per-case min {min(ratios):.0f}x, "
        f"median {statistics.median(ratios):.0f}x; goal >= {GOAL_SPEEDUP:g}x: "
        f"{'met' if min(ratios) >= GOAL_SPEEDUP else 'NOT met'})"
    )
    print(
        f"theta_max/alpha agreement         : max relative difference {max(rel_diffs):.1e}, "
        f"median {statistics.median(rel_diffs):.1e} (both at rtol {RTOL:g}; goal <= {GOAL_AGREEMENT:g}: "
        f"{'met' if max(rel_diffs) <= GOAL_AGREEMENT else 'NOT met'})"
    )
    per_step = [t / max(n, 1) for t, n in zip(engine_times, steps)]
    print(
        f"steps per simulation (accepted)   : median {statistics.median(steps):.0f}, mean "
        f"{statistics.mean(steps):.0f}, total {sum(steps)}; time per step (whole call) median "
        f"{1e6 * statistics.median(per_step):.2f} us"
    )
    print(
        f"steps attempted (accepted + rejected): total {sum(steps) + sum(r.stats['n_rejected_steps'] for r in responses)}"
    )
    print(f"energy audit                      : max residual {max(residuals):.1e}")


if __name__ == "__main__":
    main()

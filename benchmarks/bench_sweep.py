"""Benchmark of the sweep engine on the Fig. 15 workload.

Full run: the 20 bins x 30 omega/p in [1, 8] x 30 A p/(g tan alpha) in [0.1, 1.5] for
omega_n/p in {4, 10, 24} and the rigid block (Housner's point mass) = 72,000 simulations,
from a cold cache (a temporary directory), with 2 threads. Then the parallel speed-up on one
structure (omega_n/p = 4, 18,000 simulations): 1 worker, 2 threads, 2 processes, each
computing everything (no cache). ``--quick`` shrinks the grid to 6 x 6 for CI.

The maps stop each run once its demand is settled (IntegratorOptions.stop_when_settled, on by
default in maps; ``--full-runs`` turns it off); the script prints how many runs settled, and
``--steps N`` adds, per structure, the integration steps of N random cases of the workload with
and without the early stop, and checks that their theta_max, its time and overturning agree.

    python benchmarks/bench_sweep.py [--quick] [--full-runs] [--steps N] [--no-speedup]
"""

import argparse
import concurrent.futures as cf
import os
import platform
import tempfile
import time

import numpy as np

import rocking
from rocking import bins, maps, sweep
from rocking._engine import build as engine
from rocking._engine import layout as L

STRUCTURES = (4.0, 10.0, 24.0, "rigid")


def machine():
    model = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{model}, {os.cpu_count()} logical cores, Python {platform.python_version()}"


def timed(structure, grid, settle=True, **execution):
    start = time.perf_counter()
    options = rocking.IntegratorOptions(stop_when_settled=settle)
    ds = maps.bin_maps(structure, *grid, options=options, execution=rocking.Execution(**execution))
    return time.perf_counter() - start, ds


def steps_saved(structure, n, seed=0):
    """Steps of n random cases of the workload (a random bin's wavelet, omega/p in [1, 8],
    A p/(g tan alpha) in [0.1, 1.5], alpha = 0.15 rad, zeta = 0.05) without and with the early
    stop: (steps of the full runs, steps with the early stop, the share that settled, whether
    theta_max, its time and overturning agree to 1e-12 relative)."""
    rng = np.random.default_rng(seed)
    picks = [(bins.BINS[rng.integers(len(bins.BINS))], rng.uniform(1, 8), rng.uniform(0.1, 1.5)) for _ in range(n)]
    sums = {}
    for settle in (False, True):
        options = rocking.IntegratorOptions(stop_when_settled=settle)
        cases = [
            sweep.wavelet_cases(
                dict(omega_n_over_p=structure, omega_over_p=w, amplitude=a, gamma=b.gamma, phi=b.phi),
                alpha=0.15,
                zeta=0.05,
                options=options,
            )
            for b, w, a in picks
        ]
        stacked = [np.vstack([getattr(c, name) for c in cases]) for name in ("cfg", "icfg", "exc")]
        sums[settle] = engine.run_batch(*stacked)
    S = L.SUM
    full, early = sums[False], sums[True]
    agree = all(
        np.allclose(early[:, S[k]], full[:, S[k]], rtol=1e-12, atol=0)
        for k in ("THETA_MAX", "TAU_THETA_MAX", "OVERTURNED")
    )
    return full[:, S["N_STEPS"]].sum(), early[:, S["N_STEPS"]].sum(), early[:, S["SETTLED"]].mean(), agree


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 6 x 6 intensity grid (CI-sized)")
    parser.add_argument("--full-runs", action="store_true", help="no early stop when the demand is settled")
    parser.add_argument("--steps", type=int, default=0, metavar="N", help="steps saved on N random cases per structure")
    parser.add_argument("--no-speedup", action="store_true", help="skip the parallel speed-up part")
    args = parser.parse_args(argv)
    settle = not args.full_runs
    n = 6 if args.quick else 30
    grid = (np.linspace(1, 8, n), np.linspace(0.1, 1.5, n))
    per_structure = len(bins.BINS) * n * n
    print(f"machine: {machine()}")
    print(f"load average before: {os.getloadavg()[0]:.2f} (other work on the machine slows these figures)")

    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as cache:
        total, n_failed, n_settled = 0.0, 0, 0
        for s in STRUCTURES:
            seconds, ds = timed(s, grid, settle, workers=2, cache_dir=cache)
            total += seconds
            n_failed += int(ds.attrs["n_failed"])
            n_settled += int(ds.attrs["n_settled"])
            print(
                f"  omega_n/p = {s!s:>5}: {per_structure} simulations in {seconds:6.1f} s "
                f"({per_structure / seconds:7.0f} /s), {int(ds.attrs['n_settled'])} settled early"
            )
        n_total = per_structure * len(STRUCTURES)
        print(
            f"Fig. 15 workload, cold cache, 2 threads, early stop {'on' if settle else 'off'}: {n_total} "
            f"simulations in {total:.1f} s = {n_total / total:.0f} simulations/s ({n_failed} failed, "
            f"{n_settled} = {100 * n_settled / n_total:.0f} % settled early)"
        )
        warm, _ = timed(STRUCTURES[0], grid, settle, workers=2, cache_dir=cache)
        print(f"  warm cache (omega_n/p = 4 again): {warm:.2f} s")
    if args.steps:
        print(f"steps of {args.steps} random cases per structure, full runs -> early stop:")
        for s in STRUCTURES:
            full, early, share, agree = steps_saved(s, args.steps)
            print(
                f"  omega_n/p = {s!s:>5}: {full / args.steps:7.0f} -> {early / args.steps:7.0f} steps per simulation "
                f"({100 * (1 - early / full):4.1f} % saved), {100 * share:.0f} % settled, "
                f"theta_max/t/overturned {'identical' if agree else 'DIFFER'}"
            )
    if args.no_speedup:
        print(f"load average after: {os.getloadavg()[0]:.2f}")
        return

    print(f"speed-up on omega_n/p = 4 ({per_structure} simulations, no cache):")
    serial, _ = timed(4.0, grid, settle, workers=1, use_cache=False)
    threads, _ = timed(4.0, grid, settle, workers=2, use_cache=False)
    with cf.ProcessPoolExecutor(2) as pool:
        pool.submit(int).result()  # start the workers outside the timing
        processes, _ = timed(4.0, grid, settle, workers=pool, use_cache=False)
    for label, seconds in (("1 worker", serial), ("2 threads", threads), ("2 processes", processes)):
        print(f"  {label:12s} {seconds:6.1f} s  {per_structure / seconds:7.0f} /s  speed-up {serial / seconds:4.2f}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()

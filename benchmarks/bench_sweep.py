"""Benchmark of the sweep engine on the Fig. 15 workload.

Full run: the 20 bins x 30 omega/p in [1, 8] x 30 A p/(g tan alpha) in [0.1, 1.5] for
omega_n/p in {4, 10, 24} and the rigid block (Housner's point mass) = 72,000 simulations,
from a cold cache (a temporary directory), with 2 threads. Then the parallel speed-up on one
structure (omega_n/p = 4, 18,000 simulations): 1 worker, 2 threads, 2 processes, each
computing everything (no cache). ``--quick`` shrinks the grid to 6 x 6 for CI.

    python benchmarks/bench_sweep.py [--quick]
"""

import argparse
import concurrent.futures as cf
import os
import platform
import tempfile
import time

import numpy as np

import rocking
from rocking import bins, maps

STRUCTURES = (4.0, 10.0, 24.0, "rigid")


def machine():
    model = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{model}, {os.cpu_count()} logical cores, Python {platform.python_version()}"


def timed(structure, grid, **execution):
    start = time.perf_counter()
    ds = maps.bin_maps(structure, *grid, execution=rocking.Execution(**execution))
    return time.perf_counter() - start, ds


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 6 x 6 intensity grid (CI-sized)")
    args = parser.parse_args(argv)
    n = 6 if args.quick else 30
    grid = (np.linspace(1, 8, n), np.linspace(0.1, 1.5, n))
    per_structure = len(bins.BINS) * n * n
    print(f"machine: {machine()}")
    print(f"load average before: {os.getloadavg()[0]:.2f} (other work on the machine slows these figures)")

    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as cache:
        total, n_failed = 0.0, 0
        for s in STRUCTURES:
            seconds, ds = timed(s, grid, workers=2, cache_dir=cache)
            total += seconds
            n_failed += int(ds.attrs["n_failed"])
            print(
                f"  omega_n/p = {s!s:>5}: {per_structure} simulations in {seconds:6.1f} s "
                f"({per_structure / seconds:7.0f} /s)"
            )
        n_total = per_structure * len(STRUCTURES)
        print(
            f"Fig. 15 workload, cold cache, 2 threads: {n_total} simulations in {total:.1f} s "
            f"= {n_total / total:.0f} simulations/s ({n_failed} failed)"
        )
        warm, _ = timed(STRUCTURES[0], grid, workers=2, cache_dir=cache)
        print(f"  warm cache (omega_n/p = 4 again): {warm:.2f} s")

    print(f"speed-up on omega_n/p = 4 ({per_structure} simulations, no cache):")
    serial, _ = timed(4.0, grid, workers=1, use_cache=False)
    threads, _ = timed(4.0, grid, workers=2, use_cache=False)
    with cf.ProcessPoolExecutor(2) as pool:
        pool.submit(int).result()  # start the workers outside the timing
        processes, _ = timed(4.0, grid, workers=pool, use_cache=False)
    for label, seconds in (("1 worker", serial), ("2 threads", threads), ("2 processes", processes)):
        print(f"  {label:12s} {seconds:6.1f} s  {per_structure / seconds:7.0f} /s  speed-up {serial / seconds:4.2f}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()

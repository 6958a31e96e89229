"""The Fig. 15 workload on threads, a process pool and a dask LocalCluster, for the shipped models
and a user model (issue 29's "scale beyond one machine").

The grid is bench_sweep.py's: 20 bins x 30 omega/p x 30 A p/(g tan alpha), per structure. The
shipped models are Fig. 15's four (omega_n/p in {4, 10, 24} and the rigid block); the user model
is the tutorial's block with a tuned mass damper (bench_ida.py's ``tmd_block``), whose cases
carry its generated source to every worker. ``--quick`` shrinks the grid to 6 x 6. Each run starts
from a cold cache (its own temporary directory); a pool's or a cluster's start-up and each
worker's first load of the engine (a map of one intensity per structure) are left out of the
timings: they are paid once per study, not per map. The overhead is what an executor costs over
threads on the same cores (task submission, pickling the chunks' cases, results back). Every
executor must give the threads' maps bit for bit.

    python benchmarks/bench_dask.py [--quick] [--workers 2] [--executor threads,processes,dask]
                                    [--subjects shipped,user]

Needs the `dask` extra for ``dask`` (pip install 'rocking[dask]').
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np
from bench_ida import EXECUTORS, started_executors, tmd_block
from bench_sweep import STRUCTURES, machine

import rocking as R
from rocking import Execution, bins, maps

SUBJECTS = ("shipped", "user")


def workload(structures, grid, workers):
    """(wall time [s], every structure's theta_max/alpha map) of the bin maps from a cold cache."""
    with tempfile.TemporaryDirectory(prefix="bench-dask-") as cache:
        demands = []
        start = time.perf_counter()
        for structure in structures:
            execution = Execution(workers=workers, cache_dir=cache)
            if structure in STRUCTURES:  # omega_n/p or "rigid"
                ds = maps.bin_maps(structure, *grid, execution=execution)
            else:
                ds = maps.bin_maps(structure=structure, omega_over_p=grid[0], amplitude=grid[1], execution=execution)
            if int(ds.attrs["n_failed"]):
                raise SystemExit(f"bench_dask: {ds.attrs['n_failed']} cases failed for {structure!r}")
            demands.append(np.asarray(ds["theta_max_over_alpha"]))
        return time.perf_counter() - start, demands


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 6 x 6 intensity grid (CI-sized)")
    parser.add_argument("--workers", type=int, default=2, help="threads, processes or Dask workers [-]")
    parser.add_argument(
        "--executor",
        default=",".join(EXECUTORS),
        help=f"comma-separated, of {', '.join(EXECUTORS)}; the first is the reference (default all)",
    )
    parser.add_argument(
        "--subjects",
        default=",".join(SUBJECTS),
        help="comma-separated: shipped (Fig. 15's four structures), user (the tuned-mass-damper block)",
    )
    args = parser.parse_args(argv)
    kinds = [k.strip() for k in args.executor.split(",") if k.strip()]
    chosen = [s.strip() for s in args.subjects.split(",") if s.strip()]
    if not kinds or any(k not in EXECUTORS for k in kinds):
        parser.error(f"--executor takes {', '.join(EXECUTORS)} (comma-separated), got {args.executor!r}")
    if not chosen or any(s not in SUBJECTS for s in chosen):
        parser.error(f"--subjects takes {', '.join(SUBJECTS)} (comma-separated), got {args.subjects!r}")
    if args.workers < 1:
        parser.error("--workers must be >= 1")
    if "dask" in kinds:
        try:
            import distributed  # noqa: F401
        except ImportError:
            parser.error("--executor dask needs dask.distributed (pip install 'rocking[dask]')")
    n = 6 if args.quick else 30
    grid = (np.linspace(1, 8, n), np.linspace(0.1, 1.5, n))
    print(f"machine: {machine()}; {time.strftime('%Y-%m-%d %H:%M %Z')}")
    print(f"load average before: {os.getloadavg()[0]:.2f} (other work on the machine slows these figures)")
    with tempfile.TemporaryDirectory(prefix="bench-dask-model-") as folder:
        subjects = {}
        if "shipped" in chosen:
            subjects["Fig. 15's four structures (omega_n/p = 4, 10, 24, rigid)"] = list(STRUCTURES)
        if "user" in chosen:
            subjects["user model: the block with a tuned mass damper"] = [tmd_block(Path(folder))]
        R.simulate(R.RigidBlock.from_dimensionless(2.0, 0.2), R.MPWavelet(0.1, 3.0, 2.0, 0.0))  # compile
        seen = {}
        for kind, workers in started_executors(kinds, args.workers):
            for label, structures in subjects.items():
                # each worker loads the engine (a user model's its own) outside the timing
                workload(structures, (grid[0][:1], grid[1][:1]), workers)
                wall, demands = workload(structures, grid, workers)
                n_total = len(bins.BINS) * n * n * len(structures)
                print(
                    f"{label} on {args.workers} {kind}: {n_total} simulations in {wall:6.1f} s "
                    f"({n_total / wall:6.0f} sims/s)"
                )
                seen.setdefault(label, []).append((kind, wall, demands))
        for label, runs in seen.items():
            (first_kind, first_wall, first), *others = runs
            for kind, wall, demands in others:
                same = all(np.array_equal(a, b, equal_nan=True) for a, b in zip(demands, first, strict=True))
                print(
                    f"{label}: {kind} {100 * (wall / first_wall - 1):+.0f} % against {first_kind}; "
                    f"the same maps bit for bit: {same}"
                )
                if not same:
                    return 1
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

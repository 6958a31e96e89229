"""The Fig. 15 workload on a dask LocalCluster of 2 worker processes, against 2 threads.

The grid is bench_sweep.py's (20 bins x 30 omega/p x 30 A p/(g tan alpha) for omega_n/p in
{4, 10, 24} and the rigid block; ``--quick`` shrinks it to 6 x 6). Each run starts from a cold
cache (its own temporary directory). The cluster's start-up is timed apart: a multi-node
cluster is started once per study, not per map. The overhead is what the cluster costs over
threads on the same cores (task submission, pickling the chunks' cases, results back).

    python benchmarks/bench_dask.py [--quick]

Needs the `dask` extra (pip install 'rocking[dask]').
"""

import argparse
import os
import tempfile
import time

import numpy as np
from bench_sweep import STRUCTURES, machine

from rocking import Execution, bins, maps


def _load_engine():
    """Load (or build) the compiled engine in a worker, outside the timing."""
    from rocking._engine import build as engine

    engine.load()


def workload(grid, workers):
    """Wall time [s] of every structure's bin maps from a cold cache."""
    with tempfile.TemporaryDirectory(prefix="bench-dask-") as cache:
        start = time.perf_counter()
        for structure in STRUCTURES:
            ds = maps.bin_maps(structure, *grid, execution=Execution(workers=workers, cache_dir=cache))
            if int(ds.attrs["n_failed"]):
                raise SystemExit(f"bench_dask: {ds.attrs['n_failed']} cases failed for omega_n/p = {structure}")
        return time.perf_counter() - start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 6 x 6 intensity grid (CI-sized)")
    args = parser.parse_args(argv)
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("bench_dask: needs dask.distributed (pip install 'rocking[dask]')")
        return 2
    n = 6 if args.quick else 30
    grid = (np.linspace(1, 8, n), np.linspace(0.1, 1.5, n))
    n_total = len(bins.BINS) * n * n * len(STRUCTURES)
    print(f"machine: {machine()}")
    print(f"load average before: {os.getloadavg()[0]:.2f} (other work on the machine slows these figures)")
    threads = workload(grid, 2)
    print(f"2 threads                 : {n_total} simulations in {threads:6.1f} s ({n_total / threads:6.0f} /s)")
    start = time.perf_counter()
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        client.run(_load_engine)
        startup = time.perf_counter() - start
        cluster_time = workload(grid, client)
    print(
        f"LocalCluster, 2 processes : {n_total} simulations in {cluster_time:6.1f} s "
        f"({n_total / cluster_time:6.0f} /s); cluster start-up {startup:.1f} s, apart"
    )
    print(f"overhead against threads  : {100 * (cluster_time / threads - 1):+.0f} %")
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

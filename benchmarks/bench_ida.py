"""IDA wall time (issue 28) on threads, processes and a Dask cluster: the FEMA P695 far-field
set (44 components) on a rigid block, on the paper's flexible structure and on a user model (the
tutorial's block with a tuned mass damper), traced by hunt and fill, cold cache; prints runs,
wall time, simulations per second, the records that resurrect and the collapse medians, and
checks that every executor gives the same IDA (the same runs, bit for bit).

    python benchmarks/bench_ida.py [--executor threads,processes,dask] [--workers 2]
                                   [--records N] [--structures rigid,flexible,user]

processes: a ``ProcessPoolExecutor`` of --workers spawned processes; dask: a
``distributed.LocalCluster`` of --workers processes of one thread each, passed as
``Execution(workers=client)``. Their start-up (and each worker's first load of the engine) is
timed apart: a pool or a cluster is started once per study, not per IDA.
"""

import argparse
import concurrent.futures as cf
import math
import multiprocessing
import os
import tempfile
import time
from contextlib import ExitStack
from pathlib import Path

import numpy as np
from bench_sweep import machine

import rocking as R
from rocking.assessment import OVERTURNING, ida

EXECUTORS = ("threads", "processes", "dask")
STRUCTURES = ("rigid", "flexible", "user")


def _load_engine() -> None:
    """Load (or build) the shipped engine in a worker, outside the timing."""
    from rocking._engine import build

    build.load()


def tmd_block(folder: Path):
    """The user-model tutorial's block carrying a tuned mass damper (docs/tutorials/user-model.md):
    B = 1 m, h = 4 m, m_b = 20 t, a 1 t damper at 7 m tuned to 3p with 20 % damping."""
    import sympy as sp

    from rocking import usermodel as um

    theta, theta_d, v, v_d = sp.symbols("theta theta_d v v_d", real=True)
    B, h, m_b, m_d, h_d, k_d, c_d = sp.symbols("B h m_b m_d h_d k_d c_d", positive=True)
    model = um.RockingModel(
        "tmd_block",
        coordinates=(um.Coordinate(theta, "rocking", theta_d), um.Coordinate(v, "length", v_d, "travel of the damper")),
        bodies=(um.Body(m_b, 0, h, inertia=m_b * (B**2 + h**2) / 3, name="block"), um.Body(m_d, v, h_d, name="damper")),
        half_width=B,
        parameters=(
            um.Parameter(B, "length", "half width"),
            um.Parameter(h, "length", "half height"),
            um.Parameter(m_b, "mass"),
            um.Parameter(m_d, "mass"),
            um.Parameter(h_d, "length", "height of the damper"),
            um.Parameter(k_d, "stiffness"),
            um.Parameter(c_d, "damping"),
        ),
        potential=k_d * v**2 / 2,
        dissipation=c_d * v_d**2 / 2,
        title="a rocking block carrying a tuned mass damper",
    )
    tmd = um.load(um.generate(model, folder / "tmd_block"))
    tmd.compile()  # the engine build, cached: each worker loads it from the cache
    geometry = dict(B=1.0, h=4.0, m_b=20e3, h_d=7.0)
    p = tmd.structure(**geometry, m_d=1e3, k_d=1.0, c_d=1.0).p  # p does not depend on the spring
    return tmd.structure(**geometry, m_d=1e3, k_d=1e3 * (3 * p) ** 2, c_d=2 * 0.2 * 1e3 * (3 * p))


def structures(chosen, folder):
    """The structures benchmarked, by label."""
    made = {
        "rigid": ("rigid block (p = 2 rad/s, alpha = 0.2)", lambda: R.RigidBlock.from_dimensionless(2.0, 0.2)),
        "flexible": (
            "paper's flexible structure (p = 1 rad/s, alpha = 0.15, omega_n/p = 10)",
            lambda: R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05),
        ),
        "user": ("user model: the tutorial's block with a tuned mass damper", lambda: tmd_block(folder)),
    }
    return {made[name][0]: made[name][1]() for name in chosen}


def executor(kind, workers, stack):
    """What ``Execution(workers=...)`` gets for ``kind``, started (its start-up excluded from the
    timings: each worker has loaded the engine), and the start-up time [s]."""
    started = time.perf_counter()
    if kind == "threads":
        return workers, 0.0
    if kind == "processes":
        pool = stack.enter_context(cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")))
        for future in [pool.submit(_load_engine) for _ in range(workers)]:
            future.result()
        return pool, time.perf_counter() - started
    from distributed import Client, LocalCluster

    cluster = stack.enter_context(
        LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    )
    client = stack.enter_context(Client(cluster))
    client.run(_load_engine)
    return client, time.perf_counter() - started


def started_executors(kinds, workers):
    """(kind, what ``Execution(workers=...)`` gets) for each of ``kinds`` in turn, each started
    before it is yielded (its start-up printed, apart from the timings) and shut down after."""
    for kind in kinds:
        with ExitStack() as stack:
            started, startup = executor(kind, workers, stack)
            if kind != "threads":
                print(f"{kind}: {workers} workers started in {startup:.1f} s (apart from the timings)")
            yield kind, started


def fingerprint(result):
    """Every run of an IDA, to compare executors: (record, scale, theta_max/alpha, overturned)."""
    return [
        (
            c.record,
            c.trace.scale.tobytes(),
            np.nan_to_num(c.trace.demand, nan=-1.0).tobytes(),
            c.trace.overturned.tobytes(),
        )
        for c in result.curves
    ]


def report(label, kind, result, wall, n_records):
    windows = result.collapse_windows()
    print(
        f"{label} on {kind}: {n_records} records, {result.n_runs} runs in {wall:.2f} s "
        f"({result.n_runs / wall:.0f} sims/s)"
    )
    print(
        f"  runs per record {result.n_runs / n_records:.0f}; complete {all(c.trace.complete for c in result.curves)}; "
        f"resurrections (more than one window of overturning) in {sum(len(w) > 1 for w in windows)} records"
    )
    first = result.first_exceedance(OVERTURNING)
    print(
        f"  PGA/(g tan alpha) at first overturning: median {result.median(OVERTURNING):.4g}, "
        f"dispersion {result.dispersion(OVERTURNING):.4g}, {int(np.isnan(first).sum())} records never within range; "
        f"theta_max/alpha >= 0.5: median {result.median(0.5):.4g}"
    )
    try:
        fragility = result.fragility(OVERTURNING)
    except ValueError as error:  # too few records overturn to fit one (a short --records)
        print(f"  lognormal fragility of overturning: none ({error})")
    else:
        print(f"  lognormal fragility of overturning: median {fragility.median:.4g}, beta {fragility.beta:.4g}")
    assert all(math.isfinite(c.im_at_scale_1) for c in result.curves)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2, help="threads, processes or Dask workers [-]")
    parser.add_argument("--records", type=int, default=44, help="the first N far-field components [-]")
    parser.add_argument(
        "--executor", default="threads", help=f"comma-separated, of {', '.join(EXECUTORS)} (default threads)"
    )
    parser.add_argument(
        "--structures",
        default="rigid,flexible",
        help=f"comma-separated, of {', '.join(STRUCTURES)} (default rigid,flexible)",
    )
    args = parser.parse_args(argv)
    kinds = [k.strip() for k in args.executor.split(",") if k.strip()]
    chosen = [s.strip() for s in args.structures.split(",") if s.strip()]
    if not kinds or any(k not in EXECUTORS for k in kinds):
        parser.error(f"--executor takes {', '.join(EXECUTORS)} (comma-separated), got {args.executor!r}")
    if not chosen or any(s not in STRUCTURES for s in chosen):
        parser.error(f"--structures takes {', '.join(STRUCTURES)} (comma-separated), got {args.structures!r}")
    if args.workers < 1 or not 1 <= args.records <= 44:
        parser.error("--workers must be >= 1 and --records from 1 to 44")
    if "dask" in kinds:
        try:
            import distributed  # noqa: F401
        except ImportError:
            parser.error("--executor dask needs dask.distributed (pip install 'rocking[dask]')")
    suite = [row["address"] for row in R.records.list_records("farfield")[: args.records]]
    print(f"machine: {machine()}; {time.strftime('%Y-%m-%d %H:%M %Z')}")
    print(f"load average before: {os.getloadavg()[0]:.2f} (other work on the machine slows these figures)")
    with tempfile.TemporaryDirectory(prefix="bench-ida-") as folder:
        subjects = structures(chosen, Path(folder))
        R.simulate(R.RigidBlock.from_dimensionless(2.0, 0.2), R.MPWavelet(0.1, 3.0, 2.0, 0.0))  # compile
        seen = {}
        for kind, workers in started_executors(kinds, args.workers):
            for label, structure in subjects.items():
                started = time.perf_counter()
                result = ida(
                    structure,
                    suite,
                    im="pga/(g tan alpha)",
                    im_range=(0.3, 8.0),
                    execution=R.Execution(workers=workers, use_cache=False),
                )
                wall = time.perf_counter() - started
                report(label, kind, result, wall, len(suite))
                seen.setdefault(label, []).append((kind, result))
        for label, runs in seen.items():
            (first_kind, first), *others = runs
            for kind, other in others:
                same = (
                    other.n_runs == first.n_runs
                    and fingerprint(other) == fingerprint(first)
                    and all(
                        np.array_equal(other.first_exceedance(s), first.first_exceedance(s), equal_nan=True)
                        for s in first.states
                    )
                )
                print(f"{label}: {kind} gives the IDA of {first_kind} run for run: {same}")
                if not same:
                    return 1
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The cost of forward sensitivities: a run with k of them against the plain run.

The cases are bench_simulate.py's 18 (the paper's structure under one M&P wavelet, omega_n/p in
{4, 10, 24}), with k = 1, 2, 4 and 8 sensitivities (B, zeta, omega_n, H, then the wavelet's A,
omega, gamma, phi). For each k it prints, as the median over the cases of each case's median
time: the whole simulate() call, and the engine's call alone (rocking._engine.build.run against
run_sensitivities with the same arrays), each over the plain run's; and the accepted and rejected
steps (the run with sensitivities controls the error of S too). The goal (issue 23): at most
1 + k times a plain run, and the plain run no slower than before (bench_simulate.py).

Run: python benchmarks/bench_sensitivity.py [--repeats N]
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np
from bench_simulate import TAU_END, cases, cpu_model

from rocking import simulate
from rocking._engine import build
from rocking._engine import layout as L
from rocking.sensitivity import seeds_for
from rocking.simulate import _prepare

NAMES = ("B", "zeta", "omega_n", "H", "excitation.A", "excitation.omega", "excitation.gamma", "excitation.phi")
KS = (1, 2, 4, 8)


def timed(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def measure(structure, wavelet, rows, repeats):
    """One case: the plain run and the runs with k sensitivities, timed into ``rows``."""
    t_end = TAU_END / structure.p
    call = dict(
        structure=structure, excitation=wavelet, t_end=t_end, impact="rigid", options=None, initial=None, vertical=None
    )
    prepared = _prepare(**call)
    cfg, icfg = prepared.encoded.cfg[0], prepared.encoded.icfg[0]
    exc, table = prepared.encoded.exc[0], prepared.encoded.table
    out = np.linspace(0.0, TAU_END, 2001)
    plain_call = timed(lambda: simulate(structure, wavelet, t_end=t_end), repeats)
    plain_engine = timed(lambda: build.run(cfg, icfg, exc, table, out), repeats)
    raw = build.run(cfg, icfg, exc, table, out)
    rows[0]["call"].append(1.0)
    rows[0]["engine"].append(plain_engine * 1e3)
    rows[0]["steps"].append((raw.summary[L.SUM["N_STEPS"]], raw.summary[L.SUM["N_REJECTED"]]))
    for k in KS:
        names = list(NAMES[:k])
        _, directions = seeds_for(names, _prepare, call)
        seeds = np.array([d.seed for d in directions])
        t_call = timed(lambda names=names: simulate(structure, wavelet, t_end=t_end, sensitivities=names), repeats)
        t_engine = timed(lambda seeds=seeds: build.run_sensitivities(cfg, icfg, exc, table, out, seeds), repeats)
        sens = build.run_sensitivities(cfg, icfg, exc, table, out, seeds)
        rows[k]["call"].append(t_call / plain_call)
        rows[k]["engine"].append(t_engine / plain_engine)
        rows[k]["steps"].append((sens.run.summary[L.SUM["N_STEPS"]], sens.run.summary[L.SUM["N_REJECTED"]]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=11, help="calls per case and k (median)")
    args = parser.parse_args(argv)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    print(f"machine: {cpu_model()}, Python {sys.version.split()[0]}, one core")
    build.load(), build.load(sensitivities=True)
    rows = {k: {"call": [], "engine": [], "steps": []} for k in (0, *KS)}
    for _, structure, wavelet in cases():
        measure(structure, wavelet, rows, args.repeats)
    print(f"plain run: engine median {statistics.median(rows[0]['engine']):.3f} ms per simulation")
    print(
        " k | engine / plain (median, worst) | simulate() / plain (median) | goal 1 + k | steps (accepted, rejected), median"
    )
    for k in KS:
        engine, whole = rows[k]["engine"], rows[k]["call"]
        steps = np.median(np.array(rows[k]["steps"]), axis=0)
        print(
            f"{k:2d} | {statistics.median(engine):6.2f} {max(engine):6.2f}"
            f"              | {statistics.median(whole):6.2f}"
            f"                      | {1 + k:4d}     | {steps[0]:.0f}, {steps[1]:.0f}"
        )
    base = np.median(np.array(rows[0]["steps"]), axis=0)
    print(f" 0 | plain steps (accepted, rejected), median: {base[0]:.0f}, {base[1]:.0f}")


if __name__ == "__main__":
    main()

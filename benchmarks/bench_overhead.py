"""The Python work of one ``simulate()`` call, apart from the compiled engine's (issue 15, W1).

For each of bench_simulate.py's 18 cases (the default output grid, rtol = 1e-6, tau_end = 40):

- simulate: the median wall time of ``rocking.simulate(...)``;
- engine.run: the median of the engine call alone, ``rocking._engine.build.run`` with the
  inputs simulate() gives it (encoded once, outside the loop);
- share: simulate minus engine.run (the Python around the engine, measured with the engine);
- stubbed: simulate() with ``build.run`` replaced by a function that returns the run's recorded
  result, so the figure is the Python alone, without the engine's noise.

Run: python benchmarks/bench_overhead.py [--repeats N] [--all-cores]

The process is pinned to one core unless --all-cores. The script uses only the encoder's and
the engine's entry points, so it runs on both sides of a change to the Python around them.
"""

import argparse
import math
import os
import platform
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_simulate

import rocking
from rocking import ImpactLaw, IntegratorOptions
from rocking._engine import build as engine
from rocking._engine import layout as L
from rocking._engine.encoder import encode, excitation_terms, model_terms

T_END = 40.0  # [s], with p = 1 rad/s: tau_end = 40 as in bench_simulate.py
DTAU = 0.02  # the default output interval in tau [-]


def times_us(fn, repeats):
    """(median, least) wall time of fn() over ``repeats`` calls, after one warm-up call [us]; the
    least is the figure least disturbed by other work on a shared machine."""
    fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e6, min(times) * 1e6


def engine_inputs(structure, wavelet, options):
    """The engine's arguments for one case, as simulate() lays them out (at rest, from t = 0)."""
    terms = model_terms(structure)
    exc = excitation_terms(wavelet, terms.p, structure.g)
    encoded = encode(
        terms.model,
        terms.params,
        ImpactLaw.of("rigid"),
        exc.kind,
        exc.params,
        T_END * terms.p,
        options,
        x0=np.zeros(len(terms.spec["state"])),
        phase0=0,
    )
    tau_end = float(encoded.cfg[0][L.CFG["TAU_END"]])
    tau_out = np.linspace(0.0, tau_end, math.ceil(tau_end / DTAU) + 1)
    return encoded.cfg[0], encoded.icfg[0], encoded.exc[0], encoded.table, tau_out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=201, help="calls per case and figure (median)")
    parser.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    args = parser.parse_args(argv)
    if not args.all_cores and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

    options = IntegratorOptions(rtol=bench_simulate.RTOL)
    real_run = engine.run
    rows = []
    for label, structure, wavelet in bench_simulate.cases():
        inputs = engine_inputs(structure, wavelet, options)

        def call(structure=structure, wavelet=wavelet):
            return rocking.simulate(structure, wavelet, t_end=T_END, options=options)

        t_sim = times_us(call, args.repeats)
        t_eng = times_us(lambda inputs=inputs: real_run(*inputs), args.repeats)
        recorded = real_run(*inputs)
        engine.run = lambda *a, recorded=recorded, **k: recorded
        try:
            t_stub = times_us(call, args.repeats)
        finally:
            engine.run = real_run
        # (median, least) of each, then the share from either
        rows.append([*t_sim, *t_eng, t_sim[0] - t_eng[0], t_sim[1] - t_eng[1], *t_stub])
        print(
            f"{label}: simulate {t_sim[0]:7.1f} us, engine.run {t_eng[0]:7.1f} us, "
            f"share {t_sim[0] - t_eng[0]:6.1f} us, stubbed {t_stub[0]:6.1f} us (medians)"
        )
    columns = np.array(rows)
    print(f"machine: {bench_simulate.cpu_model()}, Python {platform.python_version()}, numpy {np.__version__}")
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    for statistic, take in (("medians", 0), ("least times", 1)):
        sim, eng, share, stub = (np.median(columns[:, 2 * k + take]) for k in range(4))
        print(
            f"median over the {len(rows)} cases of the {statistic}: simulate {sim:.1f} us | engine.run {eng:.1f} us"
            f" | Python share (simulate - engine.run) {share:.1f} us | Python alone (engine stubbed) {stub:.1f} us"
        )


if __name__ == "__main__":
    main()

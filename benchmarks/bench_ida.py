"""IDA wall time (issue 28): the FEMA P695 far-field set (44 components) on a rigid block and on
the paper's flexible structure, traced by hunt and fill, cold cache; prints runs, wall time,
simulations per second, the records that resurrect and the collapse medians.

    python benchmarks/bench_ida.py [--workers 2] [--records N]
"""

import argparse
import math
import time

import numpy as np

import rocking as R
from rocking.assessment import OVERTURNING, ida


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2, help="threads [-]")
    parser.add_argument("--records", type=int, default=44, help="the first N far-field components [-]")
    args = parser.parse_args()
    suite = [row["address"] for row in R.records.list_records("farfield")[: args.records]]
    structures = {
        "rigid block (p = 2 rad/s, alpha = 0.2)": R.RigidBlock.from_dimensionless(2.0, 0.2),
        "paper's flexible structure (p = 1 rad/s, alpha = 0.15, omega_n/p = 10)": R.FlexibleStructure.from_dimensionless(
            1.0, 0.15, 10.0, 0.05
        ),
    }
    R.simulate(structures["rigid block (p = 2 rad/s, alpha = 0.2)"], R.MPWavelet(0.1, 3.0, 2.0, 0.0))  # compile
    for label, structure in structures.items():
        started = time.perf_counter()
        result = ida(
            structure,
            suite,
            im="pga/(g tan alpha)",
            im_range=(0.3, 8.0),
            execution=R.Execution(workers=args.workers, use_cache=False),
        )
        wall = time.perf_counter() - started
        windows = result.collapse_windows()
        print(
            f"{label}: {len(suite)} records, {result.n_runs} runs in {wall:.2f} s ({result.n_runs / wall:.0f} sims/s)"
        )
        print(
            f"  runs per record {result.n_runs / len(suite):.0f}; complete {all(c.trace.complete for c in result.curves)}; "
            f"resurrections (more than one window of overturning) in {sum(len(w) > 1 for w in windows)} records"
        )
        first = result.first_exceedance(OVERTURNING)
        print(
            f"  PGA/(g tan alpha) at first overturning: median {result.median(OVERTURNING):.3g}, "
            f"dispersion {result.dispersion(OVERTURNING):.3g}, {int(np.isnan(first).sum())} records never within range"
        )
        fragility = result.fragility(OVERTURNING)
        print(f"  lognormal fragility of overturning: median {fragility.median:.3g}, beta {fragility.beta:.3g}")
        assert all(math.isfinite(c.im_at_scale_1) for c in result.curves)


if __name__ == "__main__":
    main()

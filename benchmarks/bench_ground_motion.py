"""Benchmark: M&P fit of one record (median over the P695 pulse records) and all intensity measures
for the 100 FEMA P695 components. The issue's targets: <= 2 s a fit, <= 30 s for the 100 IM sets.

Run: python benchmarks/bench_ground_motion.py
"""

import os
import platform
import statistics
import time

from rocking.fitting import fit_wavelet
from rocking.intensity import intensity_measures
from rocking.records import list_records, load


def main():
    addresses = [row["address"] for row in list_records()]
    records = {a: load(a) for a in addresses}  # loading is not what is measured

    fit_times = []
    for a in (a for a in addresses if ":nearfield_pulse:" in a):
        start = time.perf_counter()
        fit_wavelet(records[a])
        fit_times.append(time.perf_counter() - start)

    start = time.perf_counter()
    for a in addresses:
        intensity_measures(records[a])
    ims_total = time.perf_counter() - start

    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, {platform.system()} {platform.release()}"
    )
    print(
        f"fit one record: median {statistics.median(fit_times):.3f} s, max {max(fit_times):.3f} s "
        f"over {len(fit_times)} nearfield_pulse components (target <= 2 s)"
    )
    print(f"intensity measures, all {len(addresses)} components: {ims_total:.2f} s (target <= 30 s)")


if __name__ == "__main__":
    main()

"""Time to derive and write a tower that generated/ does not hold (rocking.ondemand.render).

Each number of masses is rendered in a fresh Python process, as the first use of such a tower
would be: the derivation from its Lagrangian and the writing of its kernels and table, without
the compilation of its engine (which bench_multimass.py and the engine cache cover).

Run: python benchmarks/bench_ondemand.py [--masses 5 6 7] [--repeats N]

Prints, per number of masses, the median and the least wall time [s] and the size of the
rendered kernels [characters].
"""

import argparse
import statistics
import subprocess
import sys

from bench_simulate import cpu_model

_CHILD = """
import sys, time
from rocking import ondemand
start = time.perf_counter()
files = ondemand.render(int(sys.argv[1]))
print(time.perf_counter() - start, sum(len(text) for text in files.values()))
"""


def render_time(n: int) -> tuple[float, int]:
    """(wall time [s], characters written) of rendering the n-mass tower in a fresh process."""
    proc = subprocess.run([sys.executable, "-c", _CHILD, str(n)], capture_output=True, text=True, check=True)
    seconds, size = proc.stdout.split()
    return float(seconds), int(size)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--masses", type=int, nargs="+", default=[5, 6, 7], help="numbers of masses [-]")
    parser.add_argument("--repeats", type=int, default=2, help="fresh processes per number of masses")
    args = parser.parse_args(argv)
    if args.repeats < 1 or any(n < 2 for n in args.masses):
        parser.error("--repeats must be >= 1 and every number of masses >= 2")
    print(f"machine: {cpu_model()}, Python {sys.version.split()[0]}")
    for n in args.masses:
        runs = [render_time(n) for _ in range(args.repeats)]
        times = [t for t, _ in runs]
        print(
            f"{n} masses: median {statistics.median(times):.1f} s, least {min(times):.1f} s "
            f"({args.repeats} processes), kernels and table {runs[0][1]} characters"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())

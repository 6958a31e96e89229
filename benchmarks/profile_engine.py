"""Instruction counts of the engine (valgrind's callgrind): a repeatable measure where wall time is noisy.

Three workloads: ``simulate`` (the 18 cases of bench_simulate.py through rocking.simulate(),
Python included), ``tower`` (the same 18 on bench_multimass.py's three-mass tower) and ``sweep``
(432 wavelet cases: omega_n/p in {4, 24} and the rigid point mass, 6 omega/p x 6
A p/(g tan alpha), gamma in {1, 2}, phi in {0, pi/2}, through the sweeps' batch entry point). Each runs under callgrind with 1 and with 4 passes; the difference over 3
is the cost of one pass without the interpreter's start-up. The engine's own functions (self
cost, per pass) follow.

    python benchmarks/profile_engine.py [simulate|tower|sweep] [--top N] [--settle]

Needs valgrind (callgrind_annotate) on the PATH; a sweep pass takes about a minute under it.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: bench_simulate.py's 18 calls of rocking.simulate(), on the structures that ``{structures}``
#: makes of each case's (bench_multimass.tower for the three-mass tower)
_SIMULATE_CALLS = """
import sys
sys.path.insert(0, {{here!r}})
import rocking
from bench_simulate import cases, TAU_END, P, RTOL
from bench_multimass import tower
all_cases = [(label, {structures}, wavelet) for label, structure, wavelet in cases()]
rocking.simulate(all_cases[0][1], all_cases[0][2], t_end=TAU_END / P, options=rocking.IntegratorOptions(rtol=RTOL))
for _ in range({{passes}}):
    for label, structure, wavelet in all_cases:
        rocking.simulate(structure, wavelet, t_end=TAU_END / P, options=rocking.IntegratorOptions(rtol=RTOL))
"""

WORKLOADS = {
    "simulate": _SIMULATE_CALLS.format(structures="structure"),
    "tower": _SIMULATE_CALLS.format(structures="tower(structure.omega_n_over_p)"),
    "sweep": """
import numpy as np
from rocking import IntegratorOptions, sweep
from rocking._engine import build as engine
grid = dict(omega_over_p=np.linspace(1, 8, 6), amplitude=np.linspace(0.1, 1.5, 6), gamma=np.array([1.0, 2.0]),
            phi=np.array([0.0, np.pi / 2]))
options = IntegratorOptions(stop_when_settled={settle})
cases = [sweep.wavelet_cases(dict(omega_n_over_p=s, **grid), alpha=0.15, options=options) for s in (4.0, 24.0, "rigid")]
engine.load()
for _ in range({passes}):
    for c in cases:
        engine.run_batch(c.cfg, c.icfg, c.exc)
""",
}


def warm_up(workload, directory, settle=False):
    """One pass of the workload without valgrind, so that both measured runs find the same
    compiled .pyc files (a first run in a fresh tree writes them between the 1- and the 4-pass
    run, which skewed the per-pass figure by 10-20 M instructions)."""
    script = directory / f"{workload}_warm.py"
    script.write_text(WORKLOADS[workload].format(here=str(HERE), passes=1, settle=settle))
    subprocess.run([sys.executable, str(script)], capture_output=True, text=True, check=True)


def run(workload, passes, directory, settle=False):
    """(total instructions, {engine function: self instructions}) of one callgrind run."""
    script = directory / f"{workload}_{passes}.py"
    script.write_text(WORKLOADS[workload].format(here=str(HERE), passes=passes, settle=settle))
    out = directory / f"callgrind_{workload}_{passes}.out"
    proc = subprocess.run(
        ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable, str(script)],
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise SystemExit(f"the {workload} workload failed under valgrind:\n{proc.stderr[-2000:]}")
    total = int(re.search(r"Collected : (\d+)", proc.stderr).group(1))
    text = subprocess.run(["callgrind_annotate", "--threshold=100", str(out)], capture_output=True, text=True).stdout
    functions = {}
    for line in text.splitlines():
        match = re.match(r"\s*([\d,]+) .*?:(\S+) \[(.*)\]", line)
        if match and ("engine.so" in match.group(3) or "libm.so" in match.group(3)):
            name = match.group(2) + (" (libm)" if "libm.so" in match.group(3) else "")
            functions[name] = functions.get(name, 0) + int(match.group(1).replace(",", ""))
    # everything the compiled calls cost, inclusive: callgrind does not name the entry points'
    # own code (it books it to an unnamed libffi address), so the list above misses it
    inclusive = subprocess.run(
        ["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(out)], capture_output=True, text=True
    ).stdout
    calls = re.search(r"^\s*([\d,]+) .*?:ffi_call \[", inclusive, flags=re.M)
    functions[COMPILED] = int(calls.group(1).replace(",", "")) if calls else 0
    return total, functions


#: the key of the compiled calls' inclusive cost in run()'s functions
COMPILED = "(all compiled calls, inclusive)"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("workload", nargs="?", default="simulate", choices=sorted(WORKLOADS))
    parser.add_argument("--top", type=int, default=20, help="engine functions to list")
    parser.add_argument(
        "--settle", action="store_true", help="sweep: stop each run once its demand is settled (stop_when_settled)"
    )
    args = parser.parse_args(argv)
    if shutil.which("valgrind") is None or shutil.which("callgrind_annotate") is None:
        print("profile_engine: needs valgrind and callgrind_annotate on the PATH", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="profile-engine-") as tmp:
        warm_up(args.workload, Path(tmp), args.settle)
        one, f_one = run(args.workload, 1, Path(tmp), args.settle)
        four, f_four = run(args.workload, 4, Path(tmp), args.settle)
    per_pass = (four - one) / 3
    print(
        f"{args.workload}: {per_pass / 1e6:.1f} M instructions per pass (python {sys.version.split()[0]}, "
        f"cache {os.environ.get('ROCKING_CACHE', 'default')})"
    )
    compiled = (f_four.pop(COMPILED) - f_one.pop(COMPILED)) / 3
    print(f"  of which the compiled calls (inclusive): {compiled / 1e6:.1f} M ({100 * compiled / per_pass:.0f} %)")
    engine_total = 0.0
    rows = []
    for name in f_four:
        cost = (f_four[name] - f_one.get(name, 0)) / 3
        engine_total += cost
        rows.append((cost, name))
    print(
        f"  the named functions of the engine library and libm (self): {engine_total / 1e6:.1f} M; "
        "the entry points' own code is the rest"
    )
    for cost, name in sorted(rows, reverse=True)[: args.top]:
        print(f"  {cost / 1e6:9.2f} M  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

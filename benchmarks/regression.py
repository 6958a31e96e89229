"""The engine's regression set: record results before an engine change, compare after.

Every model x every impact law x wavelet, pulse, record and free-motion excitations, the
flexible model at several omega_n/p, through ``simulate()``, and a small sweep through
``run_sweep`` (the batch path). Only the public API is used, so the same script runs on
both sides of a refactor.

    python benchmarks/regression.py --record before.json
    python benchmarks/regression.py --compare before.json [--rtol 1e-10]

The comparison prints, for each quantity, the largest relative difference and the cases
whose event counts differ; it exits 1 if theta_max or a time differs by more than --rtol.
"""

import argparse
import json
import math
import sys

import numpy as np

import rocking
from rocking import Execution, ImpactLaw, sweep

ALPHA = 0.15  # slenderness [rad]
P = 1.5  # frequency parameter [rad/s]
ZETA = 0.05  # damping ratio [-]
LAWS = ("rigid", "momentum", "sticking", "restitution")


def structures():
    """(label, structure) for every model."""
    for ratio in (2.0, 4.0, 10.0, 24.0, 40.0):
        yield f"flexible wn/p={ratio:g}", rocking.FlexibleStructure.from_dimensionless(P, ALPHA, ratio, ZETA)
    for kind in ("point-mass", "rectangular"):
        yield f"rigid {kind}", rocking.RigidBlock.from_dimensionless(P, ALPHA, kind)


def excitations(g=9.81):
    """(label, excitation, initial state or None)."""
    tan = math.tan(ALPHA)
    yield "mp g1 phi0", rocking.MPWavelet(0.9 * g * tan / P, 4.0 * P, 1.0, 0.0), None
    yield "mp g2.5 phi1.2", rocking.MPWavelet(1.3 * g * tan / P, 2.5 * P, 2.5, 1.2), None
    yield "mp strong", rocking.MPWavelet(1.6 * g * tan / P, 1.5 * P, 1.5, 0.4), None
    yield "sine", rocking.SinePulse(1.5 * g * tan, 3.0 * P), None
    yield "cosine", rocking.CosinePulse(1.3 * g * tan, 2.0 * P), None
    yield "rect", rocking.RectangularPulse(1.15 * g * tan, 1.2 / P), None
    yield "record nf", rocking.records.load("p695:nearfield_pulse:1:a"), None
    yield "record ff", rocking.records.load("p695:farfield:3:b"), None
    yield "free", None, (0.0, 0.5 * ALPHA, 0.0, 0.0)


def _case(structure, law):
    return dict(impact=ImpactLaw(law, 0.9 if law == "restitution" else None))


def run_simulations():
    out = {}
    for s_label, structure in structures():
        for e_label, excitation, initial in excitations():
            for law in LAWS:
                key = f"{s_label} | {e_label} | {law}"
                kwargs = _case(structure, law)
                t_end = 30.0 / P if excitation is None else None
                try:
                    r = rocking.simulate(structure, excitation, t_end=t_end, initial=initial, **kwargs)
                except rocking.SimulationError as exc:
                    out[key] = {"error": str(exc).split(":")[-1].strip()}
                    continue
                kinds = {}
                for e in r.events:
                    kinds[e.kind] = kinds.get(e.kind, 0) + 1
                impacts = [e.t for e in r.impacts]
                out[key] = {
                    "theta_max": r.theta_max,
                    "t_theta_max": r.t_theta_max,
                    "overturned": r.overturned,
                    "t_overturn": r.t_overturn if r.overturned else None,
                    "n_impacts": r.n_impacts,
                    "n_uplifts": r.n_uplifts,
                    "events": kinds,
                    "n_energy_gain": sum(e.energy_gain for e in r.impacts),
                    "first_impact_times": impacts[:5],
                    "energy_residual": r.energy_balance_residual,
                    "n_steps": r.stats.get("n_steps"),
                }
    # the linear oscillator under every excitation (no law applies)
    for e_label, excitation, _initial in excitations():
        if excitation is None:
            continue
        r = rocking.simulate(rocking.LinearOscillator(omega_n=6.0, zeta=ZETA), excitation)
        out[f"linear | {e_label}"] = {
            "u_max": float(np.max(np.abs(r.u))),
            "energy_residual": r.energy_balance_residual,
            "n_steps": r.stats.get("n_steps"),
        }
    return out


def run_sweeps():
    out = {}
    coords = dict(
        omega_n_over_p=np.array([4.0, 24.0]),
        omega_over_p=np.array([1.5, 4.0]),
        amplitude=np.array([0.4, 1.2]),
        gamma=np.array([1.0, 2.5]),
        phi=np.array([0.0, 1.5]),
    )
    for law in LAWS:
        cases = sweep.wavelet_cases(
            coords, alpha=ALPHA, zeta=ZETA, impact=ImpactLaw(law, 0.9 if law == "restitution" else None)
        )
        ds = sweep.run_sweep(cases, execution=Execution(use_cache=False)).to_dataset()
        out[f"sweep flexible | {law}"] = {
            k: np.asarray(ds[k]).ravel().tolist() for k in ("theta_max_over_alpha", "n_impacts", "n_uplifts")
        }
        rigid = dict(coords, omega_n_over_p="rigid")
        cases = sweep.wavelet_cases(rigid, alpha=ALPHA, impact=ImpactLaw(law, 0.9 if law == "restitution" else None))
        ds = sweep.run_sweep(cases, execution=Execution(use_cache=False)).to_dataset()
        out[f"sweep rigid | {law}"] = {
            k: np.asarray(ds[k]).ravel().tolist() for k in ("theta_max_over_alpha", "n_impacts", "n_uplifts")
        }
    return out


def _rel(a, b):
    if a is None or b is None:
        return 0.0 if a == b else math.inf
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return math.inf
    both_nan = np.isnan(a) & np.isnan(b)
    d = np.abs(a - b) / np.maximum(np.maximum(np.abs(a), np.abs(b)), 1e-300)
    d = np.where(both_nan | (a == b), 0.0, d)
    return float(np.max(d)) if d.size else 0.0


def compare(before, after, rtol):
    worst, count_diffs, failed = {}, [], False
    for key in sorted(set(before) | set(after)):
        b, a = before.get(key), after.get(key)
        if b is None or a is None:
            print(f"missing on one side: {key}")
            failed = True
            continue
        if "error" in b or "error" in a:
            if b.get("error") != a.get("error"):
                print(f"{key}: before {b.get('error', 'ok')!r}, after {a.get('error', 'ok')!r}")
                failed = True
            continue
        for q in sorted(set(b) | set(a)):
            if q in ("events", "n_impacts", "n_uplifts", "n_energy_gain", "overturned"):
                if b.get(q) != a.get(q):
                    count_diffs.append(f"{key}: {q} {b.get(q)} -> {a.get(q)}")
                continue
            if q == "first_impact_times" and len(b.get(q) or []) != len(a.get(q) or []):
                continue  # reported through the counts
            d = _rel(b.get(q), a.get(q))
            if d > worst.get(q, (0.0, ""))[0]:
                worst[q] = (d, key)
            if (
                q in ("theta_max", "t_theta_max", "t_overturn", "first_impact_times", "theta_max_over_alpha", "u_max")
                and d > rtol
            ):
                failed = True
    print(f"{len(before)} cases compared; largest relative differences:")
    for q, (d, key) in sorted(worst.items()):
        print(f"  {q:22s} {d:.3g}   ({key})")
    print(f"{len(count_diffs)} count differences" + (":" if count_diffs else ""))
    for line in count_diffs:
        print("  " + line)
    return failed


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--record", metavar="FILE")
    group.add_argument("--compare", metavar="FILE")
    parser.add_argument("--rtol", type=float, default=1e-10)
    args = parser.parse_args(argv)
    results = {**run_simulations(), **run_sweeps()}
    if args.record:
        with open(args.record, "w") as f:
            json.dump(results, f, indent=1, sort_keys=True)
        print(f"recorded {len(results)} cases in {args.record}")
        return 0
    with open(args.compare) as f:
        before = json.load(f)
    return 1 if compare(before, results, args.rtol) else 0


if __name__ == "__main__":
    sys.exit(main())

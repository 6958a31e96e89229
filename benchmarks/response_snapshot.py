"""Every public output of simulate(), bit for bit: record a snapshot before a change, compare after.

benchmarks/regression.py compares summaries (theta_max, times, counts) within a tolerance; this
script compares whole Responses exactly: every array field (dtype, shape and bytes), every
scalar (type and repr), the Event objects and summary(), over regression.py's cases (every model
and law under wavelets, pulses, a record and free motion), bench_simulate.py's 18 cases (default
grid, a t_eval with repeated times, an initial state), the linear oscillator, a two-mass tower
and a record that starts before t = 0. A snapshot holds one SHA-256 digest per field.

    python benchmarks/response_snapshot.py --record before.json
    python benchmarks/response_snapshot.py --compare before.json

The comparison prints each case and field that differs and exits 1 if any does.
"""

import argparse
import hashlib
import json
import os
import sys
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_simulate
import regression

import rocking
from rocking import ImpactLaw, IntegratorOptions

FIELDS = (
    "t",
    "u",
    "theta",
    "u_dot",
    "theta_dot",
    "phase",
    "ground_acceleration",
    "energy",
    "ground_work",
    "damping_work",
    "impact_loss",
    "theta_max",
    "t_theta_max",
    "overturned",
    "t_overturn",
    "energy_balance_residual",
    "u_max",
    "model",
    "impact_law",
    "falling_at_end",
    "warnings",
    "stats",
)


def _digest(value):
    """A digest of one value: an array by dtype, shape and bytes, anything else by type and repr."""
    if isinstance(value, np.ndarray):
        text = f"ndarray {value.dtype.str} {value.shape} ".encode() + np.ascontiguousarray(value).tobytes()
    else:
        text = f"{type(value).__name__} {value!r}".encode()
    return hashlib.sha256(text).hexdigest()


def cases():
    """(label, structure, excitation, keyword arguments of simulate())."""
    for s_label, structure in regression.structures():
        for e_label, excitation, initial in regression.excitations():
            for law in regression.LAWS:
                kwargs = dict(
                    initial=initial,
                    t_end=30.0 / regression.P if excitation is None else None,
                    impact=ImpactLaw(law, 0.9 if law == "restitution" else None),
                )
                yield f"{s_label} | {e_label} | {law}", structure, excitation, kwargs
    for e_label, excitation, _initial in regression.excitations():
        yield f"linear | {e_label}", rocking.LinearOscillator(omega_n=6.0, zeta=0.05), excitation, {}
        grid = dict(t_end=12.0, t_eval=np.linspace(0.0, 12.0, 777))
        yield f"linear, t_eval | {e_label}", rocking.LinearOscillator(omega_n=6.0, zeta=0.0), excitation, grid
    options = IntegratorOptions(rtol=bench_simulate.RTOL)
    for label, structure, wavelet in bench_simulate.cases():
        yield f"bench | {label}", structure, wavelet, dict(t_end=40.0, options=options)
        yield f"bench, t_eval | {label}", structure, wavelet, dict(t_end=40.0, t_eval=[0.0, 3.3, 3.3, 40.0])
        yield f"bench, initial | {label}", structure, None, dict(t_end=10.0, initial=(0.001, 0.02, 0.0, -0.01))
    tower = rocking.MultiMassStructure(B=2.0, heights=(5.0, 10.0), masses=(1.0, 2.0), stiffnesses=(4e3, 3e3), zeta=0.05)
    yield "two masses", tower, rocking.MPWavelet(0.8, 3.0, 1.0, 0.0), dict(t_end=15.0)
    yield "two masses, initial", tower, None, dict(t_end=5.0, initial=(0.0, 0.0, 0.03, 0.0, 0.0, 0.0))
    t = np.arange(-1.0, 8.0, 0.01)
    record = rocking.GroundAcceleration(t, 3.0 * np.sin(4 * t) * (t > -0.5))
    flexible = rocking.FlexibleStructure.from_dimensionless(1.5, 0.15, 10.0, 0.05)
    yield "record from t = -1 s", flexible, record, {}
    block = rocking.RigidBlock.from_dimensionless(1.5, 0.15)
    yield "record from t = -1 s, t_eval", block, record, dict(t_eval=np.linspace(-1.0, 20.0, 333))


def snapshot():
    """{case: {field: digest}} (or {"error": message} for a case that raises)."""
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for label, structure, excitation, kwargs in cases():
            try:
                r = rocking.simulate(structure, excitation, **kwargs)
            except Exception as exc:  # a refused or failed case is part of the behaviour
                out[label] = {"error": f"{type(exc).__name__}: {exc}"}
                continue
            digests = {name: _digest(getattr(r, name)) for name in FIELDS}
            digests["events"] = _digest([repr(e) for e in r.events])
            digests["summary"] = _digest(repr(r.summary()))
            out[label] = digests
    return out


def compare(before, after):
    """The (case, field) pairs that differ, printed; True if any does."""
    differ = False
    for label in sorted(set(before) | set(after)):
        b, a = before.get(label), after.get(label)
        if b is None or a is None:
            print(f"{label}: only {'after' if b is None else 'before'}")
            differ = True
            continue
        fields = sorted(name for name in set(b) | set(a) if b.get(name) != a.get(name))
        if fields:
            print(f"{label}: {', '.join(fields)}")
            differ = True
    print(f"{len(before)} cases compared: " + ("some differ" if differ else "every field identical, bit for bit"))
    return differ


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--record", metavar="FILE", help="write the snapshot to FILE (JSON)")
    group.add_argument("--compare", metavar="FILE", help="compare with the snapshot in FILE")
    args = parser.parse_args(argv)
    current = snapshot()
    if args.record:
        with open(args.record, "w") as f:
            json.dump(current, f, indent=0, sort_keys=True)
        print(f"{len(current)} cases recorded in {args.record}")
        return 0
    with open(args.compare) as f:
        before = json.load(f)
    return 1 if compare(before, current) else 0


if __name__ == "__main__":
    sys.exit(main())

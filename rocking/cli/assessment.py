"""The `rocking ida` subcommand: an incremental dynamic analysis of a structure over a record
suite, its collapse intensities, medians, dispersions and fragility curves (issue 28).

:func:`add_commands` adds it to the main parser's subparsers; bad input raises ValueError or
UsageError, which the main CLI reports in one line with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from .options import (
    UsageError,
    add_execution_options,
    add_figure_options,
    add_impact_options,
    check_output_file,
    check_plot_file,
    execution_from_args,
    figure_dpi,
    impact_from_args,
    parse_floats,
)
from .output import envelope
from .simulate import add_structure_options, structure_from_args

__all__ = ["add_commands"]


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `ida` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    p = subparsers.add_parser(
        "ida",
        help="incremental dynamic analysis over a record suite: every overturning boundary, medians, fragility curves",
    )
    add_structure_options(p)
    p.add_argument(
        "--records",
        default="farfield",
        metavar="SUITE",
        help="a FEMA P695 set (farfield, nearfield_pulse, nearfield_no_pulse: every component; default "
        "farfield), a folder of record files, or records separated by commas (p695 addresses or files)",
    )
    p.add_argument(
        "--im",
        default="pga",
        help="intensity measure: pga [g], pgv [m/s], sa(T) at the period T [s] [g], 'pga/(g tan alpha)' [-] "
        "or 'pgv p/(g tan alpha)' [-] (default pga)",
    )
    p.add_argument(
        "--im-range",
        metavar="LOW:HIGH",
        help="the intensities traced, in the IM's unit (default 0.05:3, or 0.2:10 for the dimensionless ones)",
    )
    p.add_argument(
        "--damage-states",
        default="0.5,1",
        metavar="X1,X2,...",
        help="thresholds of theta_max/alpha [-] (default 0.5,1); overturning is always one",
    )
    p.add_argument(
        "--compare-ims",
        metavar="IM1,IM2,...",
        help="also compare these intensity measures for overturning: efficiency (the dispersion of each at "
        "first overturning) and sufficiency (its regression on the records' magnitude and distance)",
    )
    add_impact_options(p)
    p.add_argument("--resolution", type=float, default=0.05, help="the fill's largest relative step [-] (default 0.05)")
    p.add_argument(
        "--tolerance", type=float, default=0.005, help="the brackets' relative width at a boundary [-] (default 0.005)"
    )
    p.add_argument("--max-runs", type=int, default=1000, help="the most runs per record [-] (default 1000)")
    p.add_argument("--t-end", type=float, help="end of each run [s] (default: end of the record + 20/p)")
    p.add_argument(
        "--out", metavar="FILE.nc", help="every run (record, intensity, scale, theta_max/alpha, overturned) as NetCDF"
    )
    p.add_argument("--plot", metavar="FILE", help="draw the IDA curves and fragility curves to FILE")
    add_figure_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object (with version, inputs and units)")
    add_execution_options(p, workers=None)
    p.set_defaults(func=cmd_ida)


def _state_name(state: Any) -> str:
    return state if isinstance(state, str) else f"theta_max/alpha >= {state:g}"


def _number(value: float) -> float | None:
    """A number for JSON: None for NaN and infinity (never in range, still overturning)."""
    return float(value) if math.isfinite(value) else None


def _range(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    parts = text.split(":")
    try:
        low, high = (float(v) for v in parts)
    except ValueError:
        raise UsageError(f"--im-range reads LOW:HIGH (two numbers, e.g. 0.05:3), got {text!r}") from None
    return low, high


def _suite(text: str) -> str | list[str]:
    """--records: a set's name or a folder as it is, else the records separated by commas."""
    from pathlib import Path

    from ..records import P695_SETS

    if text in P695_SETS or Path(text).is_dir():
        return text
    return [part.strip() for part in text.split(",") if part.strip()]


def cmd_ida(args: argparse.Namespace) -> int:
    """Run `rocking ida`.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        The exit status: 0.
    """
    from ..ida import ida

    check_output_file(args.out, "--out", suffixes=[".nc"], example="ida.nc")
    check_plot_file(args.plot)
    structure = structure_from_args(args)
    states = parse_floats(args.damage_states, 0, 16, "--damage-states")
    result = ida(
        structure,
        _suite(args.records),
        im=args.im,
        im_range=_range(args.im_range),
        damage_states=states,
        impact=impact_from_args(args),
        resolution=args.resolution,
        tolerance=args.tolerance,
        max_runs=args.max_runs,
        t_end=args.t_end,
        execution=execution_from_args(args, progress=sys.stderr.isatty()),
    )
    if args.out:
        from ..history import write_netcdf

        write_netcdf(result.to_dataset(), args.out)
    if args.plot:
        from ..plots.assessment import plot_ida

        with figure_dpi(args):
            plot_ida(result, args.plot)
    unit = result.measure.unit
    fragilities: dict[str, dict[str, Any]] = {}
    for state in result.states:
        try:
            fit = result.fragility(state)
            fragilities[_state_name(state)] = {"median": fit.median, "beta": fit.beta}
        except ValueError as exc:  # no exceedance within the range, or every run exceeds
            fragilities[_state_name(state)] = {"median": None, "beta": None, "why not": " ".join(str(exc).split())}
    windows = result.collapse_windows()
    rows: list[dict[str, Any]] = [
        {
            "record": c.record,
            "im_at_scale_1": c.im_at_scale_1,
            "runs": len(c.trace.scale),
            "complete": c.trace.complete,
            "first_exceedance": {_state_name(s): _number(c.first_exceedance(s)) for s in result.states},
            "overturning_windows": [{"start": _number(a), "end": _number(b)} for a, b in w],
        }
        for c, w in zip(result.curves, windows)
    ]
    summary: dict[str, Any] = {
        "im": result.measure.name,
        "im_unit": unit,
        "im_range": list(result.im_range),
        "damage_states": list(result.thresholds),
        "records": rows,
        "median": {_state_name(s): _number(result.median(s)) for s in result.states},
        "dispersion": {_state_name(s): _number(result.dispersion(s)) for s in result.states},
        "fragility": fragilities,
        "n_runs": result.n_runs,
        "wall_time": result.wall_time,
        "simulations_per_second": result.n_runs / result.wall_time if result.wall_time > 0 else None,
    }
    if args.compare_ims:
        compared = result.compare_measures([m.strip() for m in args.compare_ims.split(",") if m.strip()])
        summary["measures"] = {
            str(name): {
                "unit": str(compared["units"].values[k]),
                **{v: float(compared[v].values[k]) for v in compared.data_vars},
            }
            for k, name in enumerate(compared["im"].values)
        }
    if args.json:
        names = [_state_name(s) for s in result.states]
        units = {
            "records.im_at_scale_1": unit,
            "records.runs": "1",
            "im_range": unit,
            "damage_states": "1",
            "n_runs": "1",
            "wall_time": "s",
            "simulations_per_second": "1/s",
        }
        for name in names:
            units |= {
                f"records.first_exceedance.{name}": unit,
                f"median.{name}": unit,
                f"dispersion.{name}": "1",
                f"fragility.{name}.median": unit,
                f"fragility.{name}.beta": "1",
            }
        units |= {"records.overturning_windows.start": unit, "records.overturning_windows.end": unit}
        for name, row in summary.get("measures", {}).items():
            units |= {f"measures.{name}.{key}": "1" for key in row if key not in ("unit", "median")}
            units[f"measures.{name}.median"] = row["unit"]
        inputs = {
            "structure": repr(structure),
            "records": args.records,
            "im": args.im,
            "impact": result.impact,
            "resolution": args.resolution,
            "tolerance": args.tolerance,
            "max_runs": args.max_runs,
        }
        print(json.dumps(envelope(summary, inputs, units=units)))
        return 0
    print(f"{structure!r}, {result.impact} impact law")
    print(
        f"  {len(rows)} records, {result.measure.name} from {result.im_range[0]:g} to {result.im_range[1]:g} [{unit}]; "
        f"{result.n_runs} runs in {result.wall_time:.1f} s ({summary['simulations_per_second'] or 0:.0f} simulations/s)"
    )
    header = "".join(f"{name:>26s}" for name in fragilities)
    print(f"  {'record':44s}{header}  windows of overturning")
    for row in rows:
        cells = "".join(f"{v:26.3g}" if v is not None else f"{'never':>26s}" for v in row["first_exceedance"].values())
        incomplete = "" if row["complete"] else "  (max-runs reached)"
        print(f"  {row['record'][:44]:44s}{cells}  {len(row['overturning_windows'])}{incomplete}")
    for label, values in (("median", summary["median"]), ("dispersion [-]", summary["dispersion"])):
        cells = "".join(f"{v:26.3g}" if v is not None else f"{'-':>26s}" for v in values.values())
        print(f"  {label:44s}{cells}")
    for name, entry in fragilities.items():
        if entry["median"] is None:
            print(f"  fragility of {name}: none ({entry['why not']})")
        else:
            print(f"  fragility of {name}: lognormal, median {entry['median']:.3g} [{unit}], beta {entry['beta']:.3g}")
    if args.compare_ims:
        print(f"  intensity measures at first overturning ({compared.attrs['n_records']} records that overturn):")
        print(f"  {'measure':24s} {'median':>12s} {'beta [-]':>9s} {'p (magnitude)':>14s} {'p (distance)':>13s}")
        for name, row in summary["measures"].items():
            print(
                f"  {name:24s} {row['median']:8.3g} [{row['unit']}]".ljust(41)
                + f" {row['beta']:9.3f} {row['magnitude_p_value']:14.3f} {row['distance_p_value']:13.3f}"
            )
    if args.out:
        print(f"wrote {args.out}")
    if args.plot:
        print(f"wrote {args.plot}")
    return 0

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
        help="intensity measure: pga [g], pgv [m/s], sa(T), in g, at the period T [s], 'pga/(g tan alpha)' [-] "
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

    f = subparsers.add_parser(
        "fragility", help="fit a fragility curve to an IDA (rocking ida --out) or to stripes in a CSV"
    )
    f.add_argument(
        "data",
        metavar="DATA",
        help="an IDA's runs (.nc from rocking ida --out), or a CSV of stripes with the header im,exceeded[,trials] "
        "(exceeded 0/1 per analysis, or counts of trials; a unit may follow im in brackets: im [g])",
    )
    f.add_argument(
        "--state",
        default="overturning",
        help="the damage state of an IDA: overturning (default) or a theta_max/alpha threshold it traced",
    )
    f.add_argument("--kind", choices=["lognormal", "shifted"], default="lognormal", help="the form (default lognormal)")
    f.add_argument("--level", type=float, default=0.95, help="confidence level of the intervals [-] (default 0.95)")
    f.add_argument("--plot", metavar="FILE", help="draw the data, the fit and the median's interval to FILE")
    add_figure_options(f)
    f.add_argument("--json", action="store_true", help="print one JSON object (with version, inputs and units)")
    f.set_defaults(func=cmd_fragility)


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
    """--records: records separated by commas as a list; a set's name, a folder or one record as
    it is (rocking.ida tells them apart)."""
    return [part.strip() for part in text.split(",") if part.strip()] if "," in text else text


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
    compared_ims = [m.strip() for m in (args.compare_ims or "").split(",") if m.strip()]
    from ..ida import intensity_measure

    for name in compared_ims:  # before the work, not after it
        intensity_measure(name)
    if args.compare_ims is not None and not compared_ims:
        raise UsageError("--compare-ims lists intensity measures separated by commas, e.g. pga,pgv,sa(1.0)")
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
            "name": c.name,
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
        compared = result.compare_measures(compared_ims)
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


def _stripes_from_csv(path: str) -> tuple[Any, Any, Any, str]:
    """(intensities, exceeded, trials or None, unit) of a CSV of stripes."""
    import re
    from pathlib import Path

    import numpy as np

    try:
        lines = [line.strip() for line in Path(path).read_text(encoding="utf-8").splitlines()]
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"cannot read {path}: {getattr(exc, 'strerror', None) or exc}") from None
    lines = [line for line in lines if line and not line.startswith("#")]
    if not lines:
        raise ValueError(f"{path}: no header im,exceeded[,trials] and no rows")
    header = [h.strip() for h in lines[0].split(",")]
    names = [re.sub(r"\s*\[.*\]$", "", h) for h in header]
    if names[:2] != ["im", "exceeded"] or len(names) > 3 or (len(names) == 3 and names[2] != "trials"):
        raise ValueError(f"{path}: the header must be im,exceeded or im,exceeded,trials (got {lines[0]!r})")
    unit_match = re.search(r"\[(.*)\]$", header[0])
    try:
        rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    except ValueError:
        raise ValueError(f"{path}: every row must be {len(names)} numbers separated by commas") from None
    if rows.ndim != 2 or rows.shape[1] != len(names) or not len(rows):
        raise ValueError(f"{path}: every row must be {len(names)} numbers separated by commas")
    trials = rows[:, 2] if len(names) == 3 else None
    exceeded = (
        rows[:, 1]
        if trials is not None
        else rows[:, 1].astype(bool)
        if np.isin(rows[:, 1], (0, 1)).all()
        else rows[:, 1]
    )
    return rows[:, 0], exceeded, trials, unit_match.group(1) if unit_match else "1"


def cmd_fragility(args: argparse.Namespace) -> int:
    """Run `rocking fragility`.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        The exit status: 0.
    """
    from pathlib import Path

    import numpy as np

    from ..fragility import fit_fragility

    check_plot_file(args.plot)
    if not (0 < args.level < 1):
        raise UsageError(f"--level is a confidence level in (0, 1), got {args.level:g}")
    if Path(args.data).suffix.lower() == ".nc":
        import xarray as xr

        from ..ida import OVERTURNING, IDAResult

        try:
            ds = xr.load_dataset(args.data, engine="scipy")
        except (OSError, ValueError, TypeError) as exc:
            raise ValueError(f"cannot read {args.data} as NetCDF: {' '.join(str(exc).split())}") from None
        result = IDAResult.from_dataset(ds)
        state: float | str = OVERTURNING if args.state == OVERTURNING else _threshold(args.state)
        fit = result.fragility(state, kind=args.kind)
        unit, label, what = result.measure.unit, result.measure.label, f"{_state_name(state)} ({result.measure.name})"
        # the stripes read from one IDA share its records: they are not independent analyses
        stripes_of_records = len(result.curves)
    else:
        if args.state != "overturning":
            raise UsageError("--state chooses a damage state of an IDA (.nc); a CSV of stripes is one state already")
        im, exceeded, trials, unit = _stripes_from_csv(args.data)
        fit = fit_fragility(im, exceeded, kind=args.kind, trials=trials)
        label, what = f"intensity [{unit}]", "the stripes' outcomes"
        stripes_of_records = 0
    intervals = fit.interval(args.level) if fit.kind == "lognormal" and not stripes_of_records else None
    if args.plot:
        from ..plots.assessment import plot_fragility

        with figure_dpi(args):
            plot_fragility(fit, args.plot, im_label=label, level=args.level if intervals else None)
    summary: dict[str, Any] = {
        "kind": fit.kind,
        "median": fit.median,
        "beta": fit.beta,
        "shift": fit.shift,
        "median_interval": list(intervals[0]) if intervals else None,
        "beta_interval": list(intervals[1]) if intervals else None,
        "level": args.level,
        "log_likelihood": fit.log_likelihood,
        "n_intensities": len(np.unique(fit.intensities)),
        "n_analyses": int(fit.trials.sum()),
    }
    if args.json:
        units = {"median": unit, "shift": unit, "median_interval": unit, "beta": "1", "beta_interval": "1"}
        units |= {"level": "1", "log_likelihood": "1", "n_intensities": "1", "n_analyses": "1"}
        print(json.dumps(envelope(summary, {"data": args.data, "state": args.state, "kind": args.kind}, units=units)))
        return 0
    print(
        f"fragility of {what}: {fit.kind}, from {summary['n_analyses']} outcomes at {summary['n_intensities']} intensities"
        + (f" (the stripes of {stripes_of_records} records' IDA curves)" if stripes_of_records else "")
    )
    print(
        f"  median {fit.median:.4g} [{unit}], beta {fit.beta:.4g} [-]"
        + (f", shift {fit.shift:.4g} [{unit}]" if fit.kind == "shifted" else "")
    )
    if intervals:
        (m_low, m_high), (b_low, b_high) = intervals
        print(
            f"  {100 * args.level:g} % intervals: median [{m_low:.4g}, {m_high:.4g}], beta [{b_low:.4g}, {b_high:.4g}]"
        )
    elif stripes_of_records:
        print(
            f"  no intervals: the stripes of one IDA share its {stripes_of_records} records, so they are not "
            "independent analyses (fit stripes of independent analyses from a CSV for intervals)"
        )
    else:
        print("  no intervals for the shifted lognormal (with its shift held they do not cover the truth)")
    if args.plot:
        print(f"wrote {args.plot}")
    return 0


def _threshold(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--state is overturning or a theta_max/alpha threshold (a number), got {text!r}") from None
    return value

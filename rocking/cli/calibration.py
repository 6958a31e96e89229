"""The `rocking calibrate` subcommand: fit a structure's parameters to a measured rocking test on
the exact sensitivities (issue 23; rocking.calibration).

:func:`add_commands` adds it to the main parser's subparsers; bad input raises ValueError or
UsageError, which the main CLI reports in one line with exit status 2.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from .options import (
    UsageError,
    add_figure_options,
    add_impact_options,
    add_record_options,
    check_plot_file,
    figure_dpi,
    impact_from_args,
    parse_floats,
    record_from_args,
    record_inputs,
)
from .output import envelope
from .simulate import add_structure_options, structure_from_args

__all__ = ["add_commands"]

_RECORD_ONLY = (
    ("--units", "units"),
    ("--channel", "channel"),
    ("--scale", "scale"),
    ("--scale-to-pga", "scale_to_pga"),
    ("--scale-to-pgv", "scale_to_pgv"),
)


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `calibrate` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    p = subparsers.add_parser(
        "calibrate",
        help="fit a structure's parameters to a measured rocking test (theta(t) or a decay's peaks), with intervals",
    )
    p.add_argument(
        "data",
        metavar="DATA.csv",
        help="the measurement: two columns, t [s] and theta [rad], with a header row (--kind peaks: the time and "
        "|theta| of each peak after the release)",
    )
    add_structure_options(p)
    p.add_argument(
        "--fit",
        required=True,
        metavar="NAME1,NAME2,...",
        help="the parameters to fit, from the starting values the structure and the law give (e.g. restitution,B; "
        "any name of rocking.sensitivity)",
    )
    p.add_argument("--kind", choices=["history", "peaks"], default="history", help="what DATA holds (default history)")
    p.add_argument(
        "--initial",
        metavar="u,theta,u',theta'",
        help="the initial state [m, rad, m/s, rad/s] (a free-rocking test's release; for a tower or a user model "
        "its whole state, as simulate's initial)",
    )
    add_impact_options(p)
    p.add_argument(
        "--record",
        metavar="RECORD",
        help="the table's acceleration of a shake-table test (a file or an address, as simulate's --record); "
        "without it, free rocking",
    )
    p.add_argument("--t-end", type=float, help="end of each run [s] (default: from the data)")
    p.add_argument("--rtol", type=float, default=1e-10, help="relative tolerance of each run [-] (default 1e-10)")
    p.add_argument("--plot", metavar="FILE", help="draw the measured and fitted response and the residuals to FILE")
    add_figure_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object (with rocking_version, inputs and units)")
    add_record_options(p)
    p.set_defaults(func=cmd_calibrate)


def cmd_calibrate(args: argparse.Namespace) -> int:
    """Run `rocking calibrate`.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        The exit status: 0.
    """
    from ..calibration import Measurement, calibrate
    from ..options import IntegratorOptions
    from ..sensitivity import parameter_unit

    given = [option for option, key in _RECORD_ONLY if getattr(args, key) is not None]
    if given and args.record is None:
        raise UsageError(f"{', '.join(given)}: options that go with --record (the table's acceleration) only")
    check_plot_file(args.plot)
    structure = structure_from_args(args)
    impact = impact_from_args(args)
    initial = parse_floats(args.initial, 2, 64, "--initial u,theta,u',theta'") if args.initial is not None else None
    measured = Measurement.from_csv(args.data, kind=args.kind)
    excitation = record_from_args(args.record, args).as_ground_acceleration() if args.record is not None else None
    fit = calibrate(
        structure,
        measured,
        args.fit,
        excitation=excitation,
        impact=impact,
        initial=initial,
        t_end=args.t_end,
        options=IntegratorOptions(rtol=args.rtol),
    )
    if args.plot:
        from ..plots.response import plot_calibration

        with figure_dpi(args):
            plot_calibration(fit, args.plot)
    inputs: dict[str, Any] = {
        "data": args.data,
        "kind": args.kind,
        "structure": repr(structure),
        "fit": args.fit,
        "initial": initial,
        "impact_law": impact.name,
        "restitution_start": impact.restitution,
        "rtol": args.rtol,
        "t_end": args.t_end,
        "g": structure.g,
    }
    if args.record is not None:
        inputs.update(record_inputs(args.record, args))
    inputs = {k: v for k, v in inputs.items() if v is not None}
    intervals = fit.interval(0.95)
    units = {
        "n_runs": "1",
        "degrees_of_freedom": "1",
        "inputs.restitution_start": "1",
        "inputs.initial": "the state's units (m or rad, then m/s or rad/s)",
    }
    payload: dict[str, Any] = {"fitted": {}, "n_runs": fit.n_runs, "degrees_of_freedom": fit.dof}
    for name, value, se, (low, high) in zip(fit.names, fit.values, fit.standard_errors, intervals):
        unit = parameter_unit(name, structure)
        payload["fitted"][name] = {"value": value, "standard_error": se, "interval_95": [low, high]}
        for key in ("value", "standard_error", "interval_95"):
            units[f"fitted.{name}.{key}"] = unit
    for group, scatter in fit.residual_scale.items():
        label, unit = group.split(" [")
        payload[f"residual_scatter_{label}"] = scatter
        units[f"residual_scatter_{label}"] = unit.rstrip("]")
    if args.json:
        print(json.dumps(envelope(payload, inputs, units=units)))
    else:
        print(f"{structure!r}, {impact.name} law")
        print(f"data: {args.data} ({len(measured.t)} {'peaks' if args.kind == 'peaks' else 'samples'})")
        print(fit.summary())
        if args.plot:
            print(f"figure: {args.plot}")
    return 0

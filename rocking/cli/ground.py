"""The ground-motion subcommands: `rocking records list`, `rocking ims RECORD`, `rocking fit RECORD`.

:func:`add_commands` adds them to the main parser's subparsers; each sets
``func(args) -> exit code``. Bad input raises ValueError, which the main CLI
reports as ``rocking <cmd>: error: <message>`` with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math

from .options import (
    RECORD_HELP,
    add_figure_options,
    add_record_options,
    check_plot_file,
    figure_dpi,
    record_from_args,
    record_inputs,
)
from .output import envelope

__all__ = ["add_commands"]


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `records`, `ims` and `fit` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    records = subparsers.add_parser("records", help="the FEMA P695 ground-motion records available")
    records_sub = records.add_subparsers(dest="records_command", metavar="{list}", required=True)
    listing = records_sub.add_parser("list", help="list the records: address, event, station, component, PGA, PGV")
    listing.add_argument(
        "--set", choices=("farfield", "nearfield_pulse", "nearfield_no_pulse"), help="only this record set"
    )
    listing.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object: the rows under 'records', with version, inputs and units",
    )
    listing.set_defaults(func=_records_list)

    ims = subparsers.add_parser("ims", help="intensity measures of a record (the paper's Table 2)")
    ims.add_argument("record", metavar="RECORD", help=RECORD_HELP)
    ims.add_argument("--json", action="store_true", help="print one JSON object (with version, inputs and units)")
    add_record_options(ims)
    ims.add_argument(
        "--tp-method",
        choices=("robust", "half-cycle"),
        default="robust",
        help="T_p's rule: robust (default; the half cycle ends where the pulse does) or "
        "half-cycle (zero crossing to zero crossing); see docs/intensity-measures.md",
    )
    ims.set_defaults(func=_ims)

    fit = subparsers.add_parser("fit", help="fit the M&P wavelet to a record's velocity pulse (Sect. 3.2.2)")
    fit.add_argument("record", metavar="RECORD", help=RECORD_HELP)
    fit.add_argument("--json", action="store_true", help="print one JSON object")
    fit.add_argument("--plot", metavar="FILE", help="draw the paper's Fig. 4 panel to FILE (e.g. fit.png)")
    fit.add_argument(
        "--pulses", type=int, choices=(1, 2), default=1, help="also fit a second pulse to the residual (2)"
    )
    add_figure_options(fit)
    add_record_options(fit)
    fit.set_defaults(func=_fit)


def _records_list(args):
    from ..records import list_records

    rows = list_records(args.set)
    if args.json:
        print(json.dumps(envelope({"records": list(rows)}, {"set": args.set or "all"}), indent=1))
        return 0
    print(
        f"{'address':28s} {'event':24s} {'year':>4s} {'station':26s} {'component':17s} "
        f"{'PGA [g]':>7s} {'PGV [m/s]':>9s}"
    )
    for r in rows:
        print(
            f"{r['address']:28s} {r['event'][:24]:24s} {r['year']:4d} {r['station'][:26]:26s} "
            f"{r['component'] + ' ' + r['orientation']:17s} {r['pga_g']:7.3f} {r['pgv']:9.3f}"
        )
    return 0


def _ims(args):
    from ..intensity import intensity_measures

    record = record_from_args(args.record, args)
    values = intensity_measures(record, tp_method=args.tp_method)
    if args.json:
        print(
            json.dumps(
                envelope(
                    {"record": args.record, "name": record.name, **values.as_dict()},
                    record_inputs(args.record, args, record),
                )
            )
        )
        return 0
    print(record.name)
    for key, value in values.items():
        print(f"  {values.label(key):34s} {value:10.4f} {values.unit(key)}")
    return 0


def _fit(args):
    from ..fitting import fit_wavelet

    check_plot_file(args.plot)
    record = record_from_args(args.record, args)
    fit = fit_wavelet(record, n_pulses=args.pulses)
    if args.plot:
        from ..plots.ground import plot_wavelet_fit

        with figure_dpi(args):
            plot_wavelet_fit(record, fit, args.plot)
    if args.json:
        inputs = {**record_inputs(args.record, args, record), "pulses": args.pulses}
        print(json.dumps(envelope({"record": args.record, "name": record.name, **fit.as_dict()}, inputs)))
        return 0
    print(record.name)
    for label, f in (("pulse", fit), ("second pulse", fit.second)):
        if f is None:
            continue
        print(
            f"  {label}: A = {f.A:.4f} m/s, omega = {f.omega:.4f} rad/s (T = {f.period:.3f} s), "
            f"gamma = {f.gamma:.3f}, phi = {f.phi:.4f} rad ({f.phi / math.pi:.3f} pi), t0 = {f.t0:.3f} s"
        )
        print(
            f"    window [{f.window[0]:.3f}, {f.window[1]:.3f}] s, Ep = {f.Ep:.3f}, Eth = {f.Eth:.3f}, "
            f"bin {f.bin or 'outside'}, good fit (Ep < 0.15 and Eth > 0.6): {'yes' if f.good_fit else 'no'}"
        )
        if f.outside_record:
            print(f"    not a pulse of this record: {f.outside_record}")
    if args.plot:
        print(f"  figure: {args.plot}")
    return 0

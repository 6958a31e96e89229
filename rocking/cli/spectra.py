"""The `rocking spectrum RECORD` subcommand: a rocking spectrum (Fig. 3) and its SDM (Eq. 2).

:func:`add_commands` adds it to the main parser's subparsers; it sets
``func(args) -> exit code``. Bad input raises ValueError, which the main CLI reports
as ``rocking spectrum: error: <message>`` with exit status 2.
"""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING

from ..constants import DEFAULT_ZETA, PAPER_ALPHA, PAPER_P, G
from .options import (
    RECORD_OR_WAVELET_HELP,
    add_execution_options,
    add_figure_options,
    add_full_runs_option,
    add_impact_options,
    add_record_options,
    add_vertical_option,
    check_finite,
    check_plot_file,
    execution_from_args,
    figure_dpi,
    impact_from_args,
    parse_range,
    record_from_args,
    record_inputs,
    summary_options_from_args,
    vertical_from_args,
)
from .output import envelope

if TYPE_CHECKING:
    from ..excitations import MPWavelet
    from ..records import Record

__all__ = ["add_commands", "parse_excitation"]


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `spectrum` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    p = subparsers.add_parser(
        "spectrum", help="rocking spectrum theta_max/alpha over omega_n and its SDM (Fig. 3, Eq. 2)"
    )
    p.add_argument("record", metavar="RECORD", help=RECORD_OR_WAVELET_HELP)
    p.add_argument(
        "--structure",
        metavar="FILE.toml",
        help="the spectrum of this structure's family (a tower, a user model, ... in a TOML file; see "
        "rocking.structure_files): its first frequency in full contact set to each --omega-n, "
        "instead of --p/--alpha/--zeta/--g",
    )
    p.add_argument("--p", type=float, help="frequency parameter sqrt(g/R0) [rad/s] (default 1, Sect. 3.1.1)")
    p.add_argument("--alpha", type=float, help=f"slenderness [rad] (default {PAPER_ALPHA:g})")
    p.add_argument("--zeta", type=float, help=f"damping ratio [-] (default {DEFAULT_ZETA:g})")
    p.add_argument(
        "--omega-n",
        default="2:50:49",
        metavar="START:STOP:N",
        help="N natural frequencies from START to STOP [rad/s], evenly spaced (default 2:50:49); "
        "the SDM integrates over [START, STOP]",
    )
    add_impact_options(p)
    p.add_argument("--g", type=float, help=f"gravitational acceleration [m/s^2] (default {G:g})")
    p.add_argument(
        "--linear", action="store_true", help="also report the linear elastic oscillator's peak |u| [m] per omega_n"
    )
    p.add_argument("--plot", metavar="FILE", help="draw the Fig. 3 style spectrum (and the linear one) to FILE")
    add_figure_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object (with version, inputs and units)")
    add_execution_options(p, workers=None)
    add_full_runs_option(p)
    add_record_options(p)
    add_vertical_option(p, "RECORD")
    p.set_defaults(func=_spectrum)


def parse_excitation(spec: str, args: argparse.Namespace | None = None) -> Record | MPWavelet:
    """A Record from a p695 address or a file (read and scaled as the record options of ``args``
    say), or an MPWavelet from ``wavelet:A,omega,gamma,phi``.

    Parameters
    ----------
    spec : str
        A record (see :data:`rocking.cli.options.RECORD_HELP`) or ``wavelet:A,omega,gamma,phi``
        (A [m/s], omega [rad/s], gamma [-], phi [rad]).
    args : argparse.Namespace, optional
        The parsed command line whose record options (``--units``, ``--scale``, ...) apply to a
        record; None reads the record as it is.

    Returns
    -------
    rocking.records.Record or rocking.excitations.MPWavelet

    Raises
    ------
    ValueError
        If the wavelet is malformed, or record options are given with a wavelet.
    """
    if spec.lower().startswith("wavelet:"):
        from ..excitations import MPWavelet

        body = spec.split(":", 1)[1]
        try:
            values = [float(v) for v in body.split(",")]
        except ValueError:
            values = []
        if len(values) != 4:
            raise ValueError(
                f"{spec!r}: an M&P wavelet reads wavelet:A,omega,gamma,phi (A [m/s], omega [rad/s], "
                "gamma [-], phi [rad]), e.g. wavelet:0.5,4,1,0"
            )
        if args is not None and any(
            getattr(args, k) is not None for k in ("units", "channel", "scale", "scale_to_pga", "scale_to_pgv")
        ):
            raise ValueError("--units, --channel and the --scale options are for records; scale a wavelet with its A")
        return MPWavelet(*values)
    if args is not None:
        return record_from_args(spec, args)
    from ..records import load

    return load(spec)


#: The options that describe the paper's structure, which a --structure file replaces, and their defaults.
_PAPER_STRUCTURE = {"p": PAPER_P, "alpha": PAPER_ALPHA, "zeta": DEFAULT_ZETA, "g": G}


def _spectrum(args):
    from ..spectra import rocking_spectrum, structure_spectrum

    check_plot_file(args.plot)
    structure = None
    if args.structure is not None:
        given = [f"--{name}" for name in _PAPER_STRUCTURE if getattr(args, name) is not None]
        if given:
            raise ValueError(
                f"--structure FILE describes the whole structure: {', '.join(given)} does not go with it "
                "(put it in the file)"
            )
        from ..structure_files import load_structure

        structure = load_structure(args.structure)
    for name, default in _PAPER_STRUCTURE.items():
        if getattr(args, name) is None:
            setattr(args, name, default if structure is None else getattr(structure, name, None))
    if structure is None:
        check_finite(args.g, "--g [m/s^2]", positive=True)
    excitation = parse_excitation(args.record, args)
    omega_n = parse_range(args.omega_n)
    impact = impact_from_args(args)
    run_options = dict(
        impact=impact,
        options=summary_options_from_args(args),
        execution=execution_from_args(args),
        vertical=vertical_from_args(args, excitation),
    )
    if structure is None:
        spectrum = rocking_spectrum(
            excitation, p=args.p, alpha=args.alpha, zeta=args.zeta, omega_n=omega_n, g=args.g, **run_options
        )
    else:
        spectrum = structure_spectrum(excitation, structure, omega_n=omega_n, **run_options)
        args.zeta = spectrum.zeta  # the first mode's, as the family keeps it
    summary = {"record": args.record, **spectrum.as_dict()}
    if args.linear:
        summary["u_max_linear"] = [float(u) for u in spectrum.linear()]
    if args.plot:
        with figure_dpi(args):
            spectrum.plot(args.plot)
    if args.json:
        excitation_inputs = (
            {"excitation": args.record}
            if args.record.lower().startswith("wavelet:")
            else record_inputs(args.record, args)
        )
        inputs = {
            **excitation_inputs,
            "structure_file": args.structure,
            "p": args.p,
            "alpha": args.alpha,
            "zeta": args.zeta,
            "omega_n": args.omega_n,
            "impact_law": args.impact or "rigid",
            "restitution": args.restitution,
            "g": args.g,
            "vertical": args.vertical,
        }
        print(json.dumps(envelope(summary, {k: v for k, v in inputs.items() if v is not None})))
        return 0
    print(spectrum.label)
    if structure is not None:
        print(f"  structure: {structure!r} ({args.structure}), its first frequency set to each omega_n")
    print(f"  p = {args.p:g} rad/s, alpha = {args.alpha:g} rad, zeta = {args.zeta:g}, {impact} impact law")
    if spectrum.vertical is not None:
        ended = int(spectrum.free_flight.sum())
        print(
            f"  vertical: {spectrum.vertical.name}"
            + (
                f"; {ended} runs end at its free flight, t = {spectrum.t_free_flight:.6g} s (lower bounds)"
                if ended
                else ""
            )
        )
    sdm = summary["sdm"]
    print(
        f"  SDM (Eq. 2, omega_n {spectrum.sdm_bounds[0]:g}-{spectrum.sdm_bounds[1]:g} rad/s) = "
        + (f"{sdm:.4f}" if sdm is not None else "undefined (failed cases)")
        + (" at least (a lower bound: runs it integrates end at free flight)" if spectrum.sdm_is_lower_bound else "")
    )
    print(
        f"  {'omega_n [rad/s]':>16s} {'theta_max/alpha':>16s} {'Eq. 2 ordinate':>15s}  {'note':12s}"
        + (" max|u| linear [m]" if args.linear else "").rstrip()
    )
    capped = spectrum.capped
    for k, w in enumerate(spectrum.omega_n):
        ratio = spectrum.theta_max_over_alpha[k]
        notes = [
            "failed" if spectrum.failed[k] else "",
            "beyond alpha" if not spectrum.failed[k] and ratio >= 1 and not spectrum.overturned[k] else "",
            "free flight" if spectrum.free_flight[k] else "",
        ]
        note = ", ".join(n for n in notes if n)
        # an overturned structure has no rocking amplitude: say so instead of printing the overturning angle
        shown = f"{'overturned':>16s}" if spectrum.overturned[k] else f"{ratio:16.4f}"
        line = f"  {w:16.4g} {shown} {capped[k]:15.4f}  {note:12s}"
        if args.linear:
            line += f" {summary['u_max_linear'][k]:.4g}"
        print(line.rstrip())
    if args.plot:
        print(f"  figure: {args.plot}")
    return 0

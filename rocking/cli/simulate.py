"""`rocking simulate`: one structure under one excitation."""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

from ..constants import DEFAULT_ZETA, PAPER_ALPHA, PAPER_OMEGA_N_OVER_P, PAPER_P, PAPER_PULSE, PAPER_ZETA, G
from ..options import IntegratorOptions
from .options import (
    MAX_OUTPUT_POINTS,
    UsageError,
    add_figure_options,
    add_impact_options,
    add_record_options,
    add_vertical_option,
    check_count,
    check_finite,
    check_output_file,
    check_plot_file,
    figure_dpi,
    impact_from_args,
    parse_floats,
    record_from_args,
    record_inputs,
    vertical_from_args,
)
from .output import UNITS, envelope

__all__ = ["add_commands", "add_structure_options", "structure_from_args"]


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `simulate` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    p = subparsers.add_parser("simulate", help="simulate one structure under one excitation")
    add_structure_options(p)
    p.add_argument(
        "--wavelet",
        metavar="A,omega,gamma,phi[,t0]",
        help="M&P wavelet: A [m/s], omega [rad/s], gamma [-], phi [rad], t0 [s]",
    )
    p.add_argument("--pulse", choices=["sine", "cosine", "rect"], help="one acceleration pulse")
    p.add_argument("--amplitude", type=float, help="pulse amplitude [m/s^2]")
    p.add_argument("--omega", type=float, help="pulse frequency [rad/s] (sine, cosine)")
    p.add_argument("--duration", type=float, help="pulse duration [s] (rect)")
    p.add_argument(
        "--record",
        metavar="RECORD",
        help="a ground-motion record: a file (two columns: time [s], acceleration [g, or --units]; "
        "PEER .AT2; CSMIP .V2; K-NET/KiK-net ASCII) or a p695:<set>:<id>:<component> address",
    )
    add_vertical_option(p, "--record")
    add_impact_options(p)
    p.add_argument("--t-end", type=float, help="end time [s] (default: end of excitation + 20/p)")
    p.add_argument("--rtol", type=float, default=IntegratorOptions().rtol, help="relative tolerance [-]")
    p.add_argument("--plot", metavar="FILE", help="draw the Fig. 2 style history to FILE (.png, .pdf, .svg)")
    add_figure_options(p)
    p.add_argument(
        "--out",
        metavar="FILE",
        help="write the history (t, theta, u, rates, phase, ground acceleration, energies) "
        "to FILE: .nc (NetCDF) or .csv",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object (with rocking_version, inputs and units)")
    p.add_argument(
        "--sensitivities",
        metavar="NAME1,NAME2,...",
        help="also print the derivatives of theta_max, t_theta_max, u_max and t_overturn with respect to these "
        "parameters, through every impact (e.g. B,zeta,restitution,excitation.A; see rocking.sensitivity)",
    )
    add_record_options(p)
    p.set_defaults(func=cmd_simulate)


def add_structure_options(p: argparse.ArgumentParser) -> None:
    """The options that describe one structure (``--structure FILE.toml``, or the model and its
    parameters), shared by the commands that run one (simulate, ida).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    p.add_argument(
        "--structure",
        metavar="FILE.toml",
        help="the structure from a TOML file (model and parameters; see rocking.structure_files) "
        "instead of the options below",
    )
    p.add_argument(
        "--model",
        choices=["flexible", "rigid", "rigid-block", "linear", "multi-mass"],
        help="flexible structure (the default), Housner point mass (rigid), rectangular block, linear "
        "oscillator, or n masses on a flexible shear-type strut (multi-mass)",
    )
    p.add_argument("--heights", metavar="h1,h2,...", help="multi-mass: heights of the masses, increasing [m]")
    p.add_argument("--masses", metavar="m1,m2,...", help="multi-mass: the masses, from the base up [kg]")
    p.add_argument(
        "--stiffnesses", metavar="k1,k2,...", help="multi-mass: storey stiffnesses, k1 from the base to mass 1 [N/m]"
    )
    p.add_argument(
        "--H",
        type=float,
        help="height of the mass above the base [m] (flexible, rigid); half the height of the block (rigid-block)",
    )
    p.add_argument("--B", type=float, help="half width of the base [m] (of the block, rigid-block)")
    p.add_argument("--omega-n", type=float, help="natural frequency in full contact [rad/s]")
    p.add_argument(
        "--zeta",
        type=float,
        help=f"damping ratio [-] of the flexible structure or the linear oscillator (default {DEFAULT_ZETA:g})",
    )
    p.add_argument("--g", type=float, help=f"gravitational acceleration [m/s^2] (default {G:g})")
    p.add_argument("--p", type=float, help="frequency parameter sqrt(g/R0) [rad/s]")
    p.add_argument("--alpha", type=float, help="slenderness [rad]")
    p.add_argument("--omega-n-over-p", type=float, help="omega_n / p [-]")


def _multi_mass_from_args(args):
    """The MultiMassStructure of --B, --heights, --masses, --stiffnesses and --zeta."""
    from .. import MultiMassStructure

    extra = [
        o
        for o, v in (
            ("--H", args.H),
            ("--omega-n", args.omega_n),
            ("--p", args.p),
            ("--alpha", args.alpha),
            ("--omega-n-over-p", args.omega_n_over_p),
        )
        if v is not None
    ]
    if extra:
        raise UsageError(
            f"--model multi-mass takes --B, --heights, --masses and --stiffnesses: {', '.join(extra)} does not apply"
        )
    missing = [
        o
        for o, v in (
            ("--B", args.B),
            ("--heights", args.heights),
            ("--masses", args.masses),
            ("--stiffnesses", args.stiffnesses),
        )
        if v is None
    ]
    if missing:
        raise UsageError(f"--model multi-mass needs {', '.join(missing)}")
    check_finite(args.g, "--g [m/s^2]", positive=True)
    heights = parse_floats(args.heights, 1, 16, "--heights [m]")
    masses = parse_floats(args.masses, 1, 16, "--masses [kg]")
    stiffnesses = parse_floats(args.stiffnesses, 1, 16, "--stiffnesses [N/m]")
    zeta = DEFAULT_ZETA if args.zeta is None else args.zeta
    try:
        return MultiMassStructure(args.B, heights, masses, stiffnesses, zeta, args.g)
    except ValueError as error:
        raise UsageError(str(error)) from None


# the options that describe a structure on the command line, which a --structure file replaces
_STRUCTURE_OPTIONS = (
    ("--model", "model"),
    ("--H", "H"),
    ("--B", "B"),
    ("--omega-n", "omega_n"),
    ("--p", "p"),
    ("--alpha", "alpha"),
    ("--omega-n-over-p", "omega_n_over_p"),
    ("--heights", "heights"),
    ("--masses", "masses"),
    ("--stiffnesses", "stiffnesses"),
    ("--zeta", "zeta"),
    ("--g", "g"),
)


def structure_from_args(args: argparse.Namespace) -> Any:
    """The structure the options of :func:`add_structure_options` describe (a --structure file,
    or the model and its parameters; by default the paper's flexible structure).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    structure

    Raises
    ------
    UsageError
        For options that do not go together or are missing.
    """
    if args.structure is not None:
        given = [option for option, key in _STRUCTURE_OPTIONS if getattr(args, key) is not None]
        if given:
            raise UsageError(
                f"--structure FILE describes the whole structure: {', '.join(given)} does not go with "
                "it (put it in the file)"
            )
        from ..structure_files import load_structure

        return load_structure(args.structure)
    args.model = args.model or "flexible"
    args.g = G if args.g is None else args.g
    return _structure_from_options(args)


def _structure_from_options(args):
    from .. import FlexibleStructure, LinearOscillator, RigidBlock

    if args.model == "multi-mass":
        return _multi_mass_from_args(args)
    if any(v is not None for v in (args.heights, args.masses, args.stiffnesses)):
        raise UsageError("--heights, --masses and --stiffnesses go with --model multi-mass")

    dimensional = [args.H, args.B, args.omega_n]
    dimensionless = [args.p, args.alpha, args.omega_n_over_p]
    if any(v is not None for v in dimensional) and any(v is not None for v in dimensionless):
        raise UsageError(
            "give the structure either dimensionally (--H --B --omega-n) or "
            "dimensionlessly (--p --alpha --omega-n-over-p), not both"
        )
    g = args.g
    check_finite(g, "--g [m/s^2]", positive=True)
    if args.model == "linear":
        if args.omega_n is None:
            raise UsageError("--model linear needs --omega-n [rad/s] (and --zeta)")
        extra = [o for o, v in (("--H", args.H), ("--B", args.B)) if v is not None]
        if extra:
            raise UsageError(f"--model linear has no geometry: {', '.join(extra)} does not apply")
        return LinearOscillator(args.omega_n, DEFAULT_ZETA if args.zeta is None else args.zeta, g)
    if args.model in ("rigid", "rigid-block"):
        extra = [
            o
            for o, v in (("--omega-n", args.omega_n), ("--omega-n-over-p", args.omega_n_over_p), ("--zeta", args.zeta))
            if v is not None
        ]
        if extra:
            raise UsageError(
                f"--model {args.model} has no elastic part: {', '.join(extra)} does not apply "
                "(it belongs to the flexible structure)"
            )
        kind = "point-mass" if args.model == "rigid" else "rectangular"
        if args.p is not None or args.alpha is not None:
            if args.p is None or args.alpha is None:
                raise UsageError(f"--model {args.model} needs both --p and --alpha")
            return RigidBlock.from_dimensionless(args.p, args.alpha, kind, g)
        if args.H is None or args.B is None:
            raise UsageError(f"--model {args.model} needs --H and --B [m], or --p and --alpha")
        return RigidBlock(args.H, args.B, kind, g)
    zeta = DEFAULT_ZETA if args.zeta is None else args.zeta
    if all(v is None for v in dimensional + dimensionless):
        # the paper's structure (Sect. 3.1.1)
        return FlexibleStructure.from_dimensionless(PAPER_P, PAPER_ALPHA, PAPER_OMEGA_N_OVER_P, zeta, g)
    if any(v is not None for v in dimensionless):
        if None in dimensionless:
            raise UsageError("the dimensionless flexible structure needs --p, --alpha and --omega-n-over-p")
        return FlexibleStructure.from_dimensionless(args.p, args.alpha, args.omega_n_over_p, zeta, g)
    if None in dimensional:
        raise UsageError("the flexible structure needs --H, --B and --omega-n (or --p, --alpha, --omega-n-over-p)")
    return FlexibleStructure(args.H, args.B, args.omega_n, zeta, g)


def _excitation_from_args(args):
    from .. import CosinePulse, MPWavelet, RectangularPulse, SinePulse

    given = [x for x in (args.wavelet, args.pulse, args.record) if x is not None]
    if len(given) > 1:
        raise UsageError("give one excitation: --wavelet, --pulse or --record")
    if args.pulse is None:
        extra = [
            o
            for o, v in (("--amplitude", args.amplitude), ("--omega", args.omega), ("--duration", args.duration))
            if v is not None
        ]
        if extra:
            raise UsageError(
                f"{', '.join(extra)} describe(s) a --pulse; give --pulse sine|cosine|rect or leave them out"
            )
    record_only = [
        option
        for option, key in (
            ("--units", "units"),
            ("--channel", "channel"),
            ("--scale", "scale"),
            ("--scale-to-pga", "scale_to_pga"),
            ("--scale-to-pgv", "scale_to_pgv"),
        )
        if getattr(args, key) is not None
    ]
    if record_only and args.record is None and args.vertical is not None:
        raise UsageError(
            f"{', '.join(record_only)}: the unit and scaling of --record, which --vertical follows; give --record, "
            "or --vertical-units UNIT for the vertical record's unit and scale its file itself"
        )
    if record_only and args.record is None:
        raise UsageError(
            f"{', '.join(record_only)}: options that go with --record only; a --wavelet or --pulse has its own amplitude"
        )
    if args.wavelet is not None:
        A, omega, gamma, phi, *t0 = parse_floats(args.wavelet, 4, 5, "--wavelet A,omega,gamma,phi[,t0]")
        return MPWavelet(A, omega, gamma, phi, t0[0] if t0 else None)
    if args.pulse is not None:
        if args.amplitude is None:
            raise UsageError("--pulse needs --amplitude [m/s^2]")
        if args.pulse == "rect":
            if args.duration is None or args.omega is not None:
                raise UsageError("--pulse rect needs --duration T [s] (not --omega)")
            return RectangularPulse(args.amplitude, args.duration)
        if args.omega is None or args.duration is not None:
            raise UsageError(f"--pulse {args.pulse} needs --omega W [rad/s] (not --duration)")
        return (SinePulse if args.pulse == "sine" else CosinePulse)(args.amplitude, args.omega)
    if args.record is not None:
        return record_from_args(args.record, args).as_ground_acceleration()
    return None


def _simulate_inputs(args, structure, excitation):
    """The ``inputs`` of simulate's JSON and history: what produced the result."""
    from .._engine.encoder import model_terms

    inputs = {
        "structure": repr(structure),
        "model": model_terms(structure).name,
        "structure_file": args.structure,
        "excitation": repr(excitation),
        "impact_law": args.impact or "rigid",
        "restitution": args.restitution,
        "rtol": args.rtol,
        "t_end": args.t_end,
        "g": structure.g,
    }
    if args.record is not None:
        inputs.update(record_inputs(args.record, args))
    if args.vertical is not None:
        inputs["vertical"] = args.vertical
    return {k: v for k, v in inputs.items() if v is not None}


def _sensitivity_summary(response: Any) -> tuple[dict[str, Any], dict[str, str]]:
    """``d(quantity)/d(name)`` of a run with sensitivities, and their units: None where one does
    not exist (JSON has no nan), with the reason under ``sensitivity_reasons``; empty without
    sensitivities."""
    sens = response.sensitivities
    if sens is None:
        return {}, {}
    from ..sensitivity import SENSITIVITY_QUANTITIES, parameter_unit, per_unit

    values: dict[str, Any] = {}
    units: dict[str, str] = {}
    reasons: dict[str, str] = {}
    for name in sens.names:
        over = parameter_unit(name, response.structure)
        for quantity in ("theta_max", "t_theta_max", "u_max", "t_overturn"):
            unit = SENSITIVITY_QUANTITIES[quantity]
            found = np.atleast_1d(np.asarray(response.sensitivity(quantity, name), dtype=float))
            # one u_max per mass (a tower) or coordinate (a user model): u_max_1, u_max_2, ...
            keys = [quantity] if found.size == 1 else [f"{quantity}_{i + 1}" for i in range(found.size)]
            for key, value in zip(keys, found):
                values[f"d_{key}_d_{name}"] = float(value) if np.isfinite(value) else None
                units[f"d_{key}_d_{name}"] = per_unit(unit, over)
                if not np.isfinite(value):
                    reasons[f"d_{key}_d_{name}"] = response.sensitivity_reason(quantity, name) or "no derivative"
    if reasons:
        values["sensitivity_reasons"] = reasons
    return values, units


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run `rocking simulate`: one structure under one excitation, summarised, drawn and written.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        The exit status: 0.
    """
    from .. import FlexibleStructure, MPWavelet, simulate
    from .._engine.encoder import model_terms

    check_plot_file(args.plot)
    check_output_file(args.out, "--out", (".nc", ".csv"), example="history.nc")
    check_finite(args.t_end, "--t-end [s]", positive=True)
    structure = structure_from_args(args)
    excitation = _excitation_from_args(args)
    if excitation is None:
        # the paper's pulse; the linear oscillator has no alpha: that of the paper's structure
        groups_of = (
            structure
            if hasattr(structure, "alpha")
            else FlexibleStructure.from_dimensionless(
                structure.p, PAPER_ALPHA, PAPER_OMEGA_N_OVER_P, PAPER_ZETA, structure.g
            )
        )
        excitation = MPWavelet.from_groups(groups_of, **PAPER_PULSE)
    impact = impact_from_args(args)
    if args.impact is not None and model_terms(structure).spec["theta_index"] is None:
        raise UsageError(
            f"{model_terms(structure).name!r} does not rock, so it has no impacts: --impact does not apply"
        )
    if args.vertical is not None and model_terms(structure).spec["theta_index"] is None:
        raise UsageError(
            f"{model_terms(structure).name!r} does not rock, so gravity does not act on it: --vertical does not apply"
        )
    vertical = vertical_from_args(args, excitation)  # only a --record carries a scale
    _check_run_length(structure, excitation, args.t_end, vertical)
    response = simulate(
        structure,
        excitation,
        t_end=args.t_end,
        impact=impact,
        options=IntegratorOptions(rtol=args.rtol),
        vertical=vertical,
        sensitivities=args.sensitivities,
    )
    inputs = _simulate_inputs(args, structure, excitation)
    if args.plot:
        with figure_dpi(args):
            response.plot(args.plot)
    if args.out:
        from ..history import write_history

        write_history(response.to_dataset(inputs), args.out)
    summary = response.summary()
    derivatives, derivative_units = _sensitivity_summary(response)
    if args.json:
        print(json.dumps(envelope({**summary, **derivatives}, inputs, units=derivative_units)))
    else:
        print(f"{structure!r}")
        print(f"excitation: {excitation!r}")
        if vertical is not None:
            print(f"vertical: {vertical!r}")
        for key, value in summary.items():
            if key == "theta_max_over_alpha" and summary["overturned"]:
                value = "overturned"
            unit = UNITS.get(key, "1")
            shown = f"{value:.6g}" if isinstance(value, float) else f"{value}"
            # a unit after every number that has one, as the JSON's units table gives it
            if isinstance(value, (int, float)) and not isinstance(value, bool) and unit != "1":
                shown += f" [{unit}]"
            print(f"  {key}: {shown}")
        reasons = derivatives.get("sensitivity_reasons", {})
        for key, value in derivatives.items():
            if key != "sensitivity_reasons":
                print(
                    f"  {key}: "
                    + (f"none: {reasons[key]}" if value is None else f"{value:.6g} [{derivative_units[key]}]")
                )
        if args.plot:
            print(f"figure: {args.plot}")
        if args.out:
            print(f"history: {args.out}")
    return 0


def _check_run_length(structure, excitation, t_end, vertical=None):
    """Refuse a run whose output grid (every 0.02/p, as simulate's default) would not fit (the
    default end is that of the later of the two components)."""
    from .._engine.encoder import DEFAULT_FREE_TAU, excitation_extent, excitation_terms, model_terms
    from ..simulate import DEFAULT_OUTPUT_DTAU

    p = model_terms(structure).p
    excitation_end = excitation_extent(excitation_terms(excitation, p, structure.g))[0]
    if vertical is not None:
        excitation_end = max(excitation_end, excitation_extent(excitation_terms(vertical, p, structure.g))[0])
    tau_end = p * t_end if t_end is not None else excitation_end + DEFAULT_FREE_TAU
    check_count(
        tau_end / DEFAULT_OUTPUT_DTAU,
        MAX_OUTPUT_POINTS,
        f"the output grid of this run (p t_end / {DEFAULT_OUTPUT_DTAU:g}, t_end = {tau_end / p:.6g} s)",
        "shorten --t-end, or the excitation (its end sets the default t_end)",
    )

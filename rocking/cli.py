"""The ``rocking`` command line.

Every sub-command reports bad input as one line on stderr and exits with status 2; what can
be checked (sizes, output paths, options that do not apply) is checked before any work. A
numerical failure that the toolkit reports (an integration that does not finish, an engine
that cannot be built) is one line on stderr and exit status 1; ``rocking derive --check``
exits 1 when generated/ is stale.
"""

import argparse
import math
import re
import sys
import warnings
from pathlib import Path


class UsageError(Exception):
    """Bad command-line input: printed as one line, exit status 2."""


#: The most output samples of one `rocking simulate` (each ~80 bytes) [-].
MAX_OUTPUT_POINTS = 2_000_000
#: The most cases of one sweep on the command line (each ~0.5 kB while it runs) [-].
MAX_SWEEP_CASES = 1_000_000
#: The most threads of --workers [-].
MAX_WORKERS = 1024


def check_count(n, limit, what, advice):
    """UsageError unless the count n [-] is at most ``limit``, naming both and what to do."""
    if not n <= limit:
        raise UsageError(f"{what} would be {n:.3g}, more than the limit of {limit:.3g}; {advice}")


def check_workers(workers):
    """UsageError unless --workers is None or a count of threads in [1, MAX_WORKERS]."""
    if workers is not None and not 1 <= workers <= MAX_WORKERS:
        raise UsageError(f"--workers must be from 1 to {MAX_WORKERS} threads, got {workers}")


def check_output_file(path, option, suffixes=None, example="result.nc"):
    """UsageError unless ``path`` can be written as a file: not a folder, in a folder that exists,
    and (if ``suffixes`` is given) with one of those extensions. Checked before any work."""
    if path is None:
        return
    target = Path(path)
    if not str(path).strip():
        raise UsageError(f"{option} needs a file name (e.g. {option} {example})")
    if target.is_dir() or str(path).endswith(("/", "\\")):
        raise UsageError(f"{option} {path!r} is a folder; give a file name (e.g. {option} {example})")
    parent = target.parent
    if not parent.is_dir():
        raise UsageError(f"{option} {path!r}: the folder {str(parent)!r} does not exist; create it first")
    if suffixes is not None and target.suffix.lower() not in suffixes:
        raise UsageError(f"{option} {path!r} needs one of the extensions {', '.join(suffixes)}")


def figure_suffixes():
    """The extensions matplotlib can write [str], e.g. '.png', '.pdf', '.svg'."""
    from matplotlib.backend_bases import FigureCanvasBase

    return sorted("." + s for s in FigureCanvasBase.get_supported_filetypes())


def check_plot_file(path, option="--plot"):
    """check_output_file for a figure (an extension matplotlib knows, so that the file it
    writes is the one named)."""
    if path is not None:
        check_output_file(path, option, figure_suffixes(), example="figure.png")


def check_output_dir(path, option):
    """UsageError if ``path`` exists and is not a folder (a folder is created when missing)."""
    if path is not None and Path(path).exists() and not Path(path).is_dir():
        raise UsageError(f"{option} {path!r} is a file; give a folder")


def check_cache_options(args):
    """--cache DIR and --no-cache exclude each other; DIR must be a folder if it exists."""
    if getattr(args, "cache", None) is not None:
        if getattr(args, "no_cache", False):
            raise UsageError("--cache DIR and --no-cache exclude each other")
        check_output_dir(args.cache, "--cache")


def check_finite(value, option, positive=False):
    """UsageError unless the number of ``option`` is finite (and > 0 if ``positive``)."""
    if value is not None and not (math.isfinite(value) and (value > 0 or not positive)):
        raise UsageError(f"{option} must be a finite number{' > 0' if positive else ''}, got {value!r}")


def _generated_dir():
    import rocking.generated

    return Path(rocking.generated.__file__).parent


def cmd_derive(args):
    from rocking.derive import codegen, latex

    check_output_dir(args.out, "--out")
    check_output_dir(args.latex, "--latex")
    target = Path(args.out) if args.out else _generated_dir()
    if args.check:
        stale = codegen.stale_files(target)
        for name in stale:
            print(f"stale: {target / name}")
        if stale:
            print(f"{len(stale)} generated file(s) differ from derive/; run `rocking derive`.")
            return 1
        print(f"generated/ is up to date ({target}).")
    else:
        for path in codegen.write(target):
            print(f"wrote {path}")
    if args.latex:
        for path in latex.write(args.latex):
            print(f"wrote {path}")
    return 0


def _floats(text, n_min, n_max, what):
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise UsageError(f"{what} takes comma-separated numbers, got {text!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise UsageError(f"{what} takes finite numbers, got {text!r}")
    if not (n_min <= len(values) <= n_max):
        raise UsageError(f"{what} takes {n_min} to {n_max} comma-separated numbers, got {len(values)}")
    return values


def _multi_mass_from_args(args):
    """The MultiMassStructure of --B, --heights, --masses, --stiffnesses and --zeta."""
    from rocking import MultiMassStructure

    extra = [o for o, v in (("--H", args.H), ("--omega-n", args.omega_n), ("--p", args.p),
                            ("--alpha", args.alpha), ("--omega-n-over-p", args.omega_n_over_p)) if v is not None]
    if extra:
        raise UsageError(f"--model multi-mass takes --B, --heights, --masses and --stiffnesses: "
                         f"{', '.join(extra)} does not apply")
    missing = [o for o, v in (("--B", args.B), ("--heights", args.heights), ("--masses", args.masses),
                              ("--stiffnesses", args.stiffnesses)) if v is None]
    if missing:
        raise UsageError(f"--model multi-mass needs {', '.join(missing)}")
    check_finite(args.g, "--g [m/s^2]", positive=True)
    heights = _floats(args.heights, 1, 16, "--heights [m]")
    masses = _floats(args.masses, 1, 16, "--masses [kg]")
    stiffnesses = _floats(args.stiffnesses, 1, 16, "--stiffnesses [N/m]")
    zeta = 0.05 if args.zeta is None else args.zeta
    try:
        return MultiMassStructure(args.B, heights, masses, stiffnesses, zeta, args.g)
    except ValueError as error:
        raise UsageError(str(error)) from None


def _structure_from_args(args):
    from rocking import FlexibleStructure, LinearOscillator, RigidBlock

    if args.model == "multi-mass":
        return _multi_mass_from_args(args)
    if any(v is not None for v in (args.heights, args.masses, args.stiffnesses)):
        raise UsageError("--heights, --masses and --stiffnesses go with --model multi-mass")

    dimensional = [args.H, args.B, args.omega_n]
    dimensionless = [args.p, args.alpha, args.omega_n_over_p]
    if any(v is not None for v in dimensional) and any(v is not None for v in dimensionless):
        raise UsageError("give the structure either dimensionally (--H --B --omega-n) or "
                         "dimensionlessly (--p --alpha --omega-n-over-p), not both")
    g = args.g
    check_finite(g, "--g [m/s^2]", positive=True)
    if args.model == "linear":
        if args.omega_n is None:
            raise UsageError("--model linear needs --omega-n [rad/s] (and --zeta)")
        extra = [o for o, v in (("--H", args.H), ("--B", args.B)) if v is not None]
        if extra:
            raise UsageError(f"--model linear has no geometry: {', '.join(extra)} does not apply")
        return LinearOscillator(args.omega_n, 0.05 if args.zeta is None else args.zeta, g)
    if args.model in ("rigid", "rigid-block"):
        extra = [o for o, v in (("--omega-n", args.omega_n), ("--omega-n-over-p", args.omega_n_over_p),
                                ("--zeta", args.zeta)) if v is not None]
        if extra:
            raise UsageError(f"--model {args.model} has no elastic part: {', '.join(extra)} does not apply "
                             "(it belongs to the flexible structure)")
        kind = "point-mass" if args.model == "rigid" else "rectangular"
        if args.p is not None or args.alpha is not None:
            if args.p is None or args.alpha is None:
                raise UsageError(f"--model {args.model} needs both --p and --alpha")
            return RigidBlock.from_dimensionless(args.p, args.alpha, kind, g)
        if args.H is None or args.B is None:
            raise UsageError(f"--model {args.model} needs --H and --B [m], or --p and --alpha")
        return RigidBlock(args.H, args.B, kind, g)
    zeta = 0.05 if args.zeta is None else args.zeta
    if all(v is None for v in dimensional + dimensionless):
        # the paper's structure (Sect. 3.1.1)
        return FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, zeta, g)
    if any(v is not None for v in dimensionless):
        if None in dimensionless:
            raise UsageError("the dimensionless flexible structure needs --p, --alpha and --omega-n-over-p")
        return FlexibleStructure.from_dimensionless(args.p, args.alpha, args.omega_n_over_p, zeta, g)
    if None in dimensional:
        raise UsageError("the flexible structure needs --H, --B and --omega-n (or --p, --alpha, "
                         "--omega-n-over-p)")
    return FlexibleStructure(args.H, args.B, args.omega_n, zeta, g)


def _excitation_from_args(args):
    from rocking import CosinePulse, MPWavelet, RectangularPulse, SinePulse

    given = [x for x in (args.wavelet, args.pulse, args.record) if x is not None]
    if len(given) > 1:
        raise UsageError("give one excitation: --wavelet, --pulse or --record")
    if args.pulse is None:
        extra = [o for o, v in (("--amplitude", args.amplitude), ("--omega", args.omega),
                                ("--duration", args.duration)) if v is not None]
        if extra:
            raise UsageError(f"{', '.join(extra)} describe(s) a --pulse; give --pulse sine|cosine|rect or "
                             "leave them out")
    if args.wavelet is not None:
        A, omega, gamma, phi, *t0 = _floats(args.wavelet, 4, 5, "--wavelet A,omega,gamma,phi[,t0]")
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
        from rocking.cli_output import record_from_args

        return record_from_args(args.record, args).as_ground_acceleration()
    if any(getattr(args, k) is not None for k in ("units", "scale", "scale_to_pga", "scale_to_pgv")):
        raise UsageError("--units, --scale, --scale-to-pga and --scale-to-pgv go with --record")
    return None


def _simulate_inputs(args, structure, excitation):
    """The ``inputs`` of simulate's JSON and history: what produced the result."""
    from rocking.cli_output import record_inputs

    inputs = {"structure": repr(structure), "model": args.model, "excitation": repr(excitation),
              "impact_law": args.impact, "restitution": args.restitution, "rtol": args.rtol,
              "t_end": args.t_end, "g": args.g}
    if args.record is not None:
        inputs.update(record_inputs(args.record, args))
    return {k: v for k, v in inputs.items() if v is not None}


def cmd_simulate(args):
    import json
    import math

    from rocking import MPWavelet, simulate
    from rocking.cli_output import envelope, figure_dpi

    check_plot_file(args.plot)
    check_finite(args.t_end, "--t-end [s]", positive=True)
    structure = _structure_from_args(args)
    excitation = _excitation_from_args(args)
    if excitation is None:
        # the paper's pulse: omega/p = 4, A p/(g tan alpha) = 0.9, gamma = 1, phi = 0
        p, alpha = structure.p, getattr(structure, "alpha", 0.15)
        excitation = MPWavelet(0.9 * structure.g * math.tan(alpha) / p, 4 * p, 1.0, 0.0)
    if args.restitution is not None and args.impact != "restitution":
        raise UsageError("--restitution goes with --impact restitution")
    if args.out is not None and Path(args.out).suffix.lower() not in (".nc", ".csv"):
        raise UsageError(f"--out {args.out}: the history is written as .nc (NetCDF) or .csv")
    _check_run_length(structure, excitation, args.t_end)
    response = simulate(structure, excitation, t_end=args.t_end, impact=args.impact,
                        restitution=args.restitution, rtol=args.rtol)
    inputs = _simulate_inputs(args, structure, excitation)
    if args.plot:
        with figure_dpi(args):
            response.plot(args.plot)
    if args.out:
        from rocking.history import write_history

        write_history(response.to_dataset(inputs), args.out)
    summary = response.summary()
    if args.json:
        print(json.dumps(envelope(summary, inputs)))
    else:
        print(f"{structure!r}")
        print(f"excitation: {excitation!r}")
        for key, value in summary.items():
            if key == "theta_max_over_alpha" and summary["overturned"]:
                value = "overturned"
            print(f"  {key}: {value:.6g}" if isinstance(value, float) else f"  {key}: {value}")
        if args.plot:
            print(f"figure: {args.plot}")
        if args.out:
            print(f"history: {args.out}")
    return 0


def _check_run_length(structure, excitation, t_end):
    """Refuse a run whose output grid (every 0.02/p, as simulate's default) would not fit."""
    from rocking._engine.encoder import DEFAULT_FREE_TAU, excitation_extent, excitation_terms, model_terms
    from rocking.simulate import DEFAULT_OUTPUT_DTAU

    p = model_terms(structure).p
    excitation_end = excitation_extent(excitation_terms(excitation, p, structure.g))[0]
    tau_end = p * t_end if t_end is not None else excitation_end + DEFAULT_FREE_TAU
    check_count(tau_end / DEFAULT_OUTPUT_DTAU, MAX_OUTPUT_POINTS, "the output grid of this run (p t_end / "
                f"{DEFAULT_OUTPUT_DTAU:g}, t_end = {tau_end / p:.6g} s)",
                "shorten --t-end, or the excitation (its end sets the default t_end)")


def cmd_paper(args):
    import json
    import sys

    from rocking import paper

    if args.workers < 1:
        raise UsageError(f"--workers must be >= 1, got {args.workers}")
    check_output_dir(args.out, "--out")
    from rocking.cli_output import envelope, figure_dpi

    with figure_dpi(args):
        results = paper.run(args.figure, out=args.out, quick=args.quick,
                            beyond_permissible=args.beyond_permissible, workers=args.workers,
                            cache_dir=args.cache, use_cache=not args.no_cache, progress=sys.stderr.isatty())
    if args.json:
        inputs = {"figure": args.figure, "quick": args.quick, "beyond_permissible": args.beyond_permissible}
        payload = json.loads(json.dumps({"figures": paper.as_json(results)}, default=paper._plain))
        print(json.dumps(envelope(payload, inputs, described={
            "figures.": "each figure's checks name their quantities: theta/alpha, SDM, ratios and "
                        "fractions are dimensionless [-], omega/p [-], periods [s], PGV [m/s]"})))
        return 0
    print(paper.format_table(results))
    print()
    for name, result in results.items():
        print(f"figure {name}: " + ", ".join(str(Path(args.out) / f) for f in result["files"]))
    print(f"findings (all numbers): {Path(args.out) / 'findings.json'}")
    return 0


def cmd_demo(args):
    """The main job on built-in defaults."""
    from rocking import demo

    check_output_dir(args.out, "--out")
    from rocking.cli_output import figure_dpi

    with figure_dpi(args):
        return demo.run(out_dir=Path(args.out))


def build_parser():
    from rocking import __version__
    from rocking.cli_output import add_figure_options, add_record_options

    parser = _Parser(
        prog="rocking",
        description="Rocking response of large flexible structures (Acikgoz & DeJong 2014).")
    parser.add_argument("--version", action="version", version=f"rocking {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("derive", help="regenerate generated/ from the symbolic derivation")
    p.add_argument("--check", action="store_true",
                   help="regenerate into a temporary place and exit 1 naming each stale file")
    p.add_argument("--latex", metavar="DIR", help="also write the equations as LaTeX into DIR")
    p.add_argument("--out", metavar="DIR",
                   help="directory of the generated package (default: the installed rocking.generated)")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("simulate", help="simulate one structure under one excitation")
    p.add_argument("--model", choices=["flexible", "rigid", "rigid-block", "linear", "multi-mass"],
                   default="flexible",
                   help="flexible structure, Housner point mass (rigid), rectangular block, linear oscillator, "
                        "or n masses on a flexible shear-type strut (multi-mass)")
    p.add_argument("--heights", metavar="h1,h2,...", help="multi-mass: heights of the masses, increasing [m]")
    p.add_argument("--masses", metavar="m1,m2,...", help="multi-mass: the masses, from the base up [kg]")
    p.add_argument("--stiffnesses", metavar="k1,k2,...",
                   help="multi-mass: storey stiffnesses, k1 from the base to mass 1 [N/m]")
    p.add_argument("--H", type=float, help="height of the mass [m]")
    p.add_argument("--B", type=float, help="half width of the base [m]")
    p.add_argument("--omega-n", type=float, help="natural frequency in full contact [rad/s]")
    p.add_argument("--zeta", type=float, help="damping ratio [-] of the flexible structure or the linear "
                   "oscillator (default 0.05)")
    p.add_argument("--g", type=float, default=9.81, help="gravitational acceleration [m/s^2]")
    p.add_argument("--p", type=float, help="frequency parameter sqrt(g/R0) [rad/s]")
    p.add_argument("--alpha", type=float, help="slenderness [rad]")
    p.add_argument("--omega-n-over-p", type=float, help="omega_n / p [-]")
    p.add_argument("--wavelet", metavar="A,omega,gamma,phi[,t0]",
                   help="M&P wavelet: A [m/s], omega [rad/s], gamma [-], phi [rad], t0 [s]")
    p.add_argument("--pulse", choices=["sine", "cosine", "rect"], help="one acceleration pulse")
    p.add_argument("--amplitude", type=float, help="pulse amplitude [m/s^2]")
    p.add_argument("--omega", type=float, help="pulse frequency [rad/s] (sine, cosine)")
    p.add_argument("--duration", type=float, help="pulse duration [s] (rect)")
    p.add_argument("--record", metavar="RECORD",
                   help="a ground-motion record: a file (two columns: time [s], acceleration [g, or --units]; "
                        "PEER .AT2; CSMIP .V2) or a p695:<set>:<id>:<component> address")
    p.add_argument("--impact", choices=["rigid", "momentum", "sticking", "restitution"], default="rigid",
                   help="impact law (default rigid)")
    p.add_argument("--restitution", type=float, help="coefficient r for --impact restitution [-]")
    p.add_argument("--t-end", type=float, help="end time [s] (default: end of excitation + 20/p)")
    p.add_argument("--rtol", type=float, default=1e-6, help="relative tolerance [-]")
    p.add_argument("--plot", metavar="FILE", help="draw the Fig. 2 style history to FILE (.png, .pdf, .svg)")
    add_figure_options(p)
    p.add_argument("--out", metavar="FILE",
                   help="write the history (t, theta, u, rates, phase, ground acceleration, energies) "
                        "to FILE: .nc (NetCDF) or .csv")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object (with rocking_version, inputs and units)")
    add_record_options(p)
    p.set_defaults(func=cmd_simulate)

    from rocking import cli_cache, cli_ground, cli_maps, cli_spectra

    cli_ground.add_commands(sub)
    cli_spectra.add_commands(sub)
    cli_maps.add_commands(sub)
    cli_cache.add_commands(sub)

    p = sub.add_parser("paper", help="regenerate one of the paper's figures (or all, or table2)")
    p.add_argument("figure", help="2-18, table2, all (the figures and Table 2) or impact-laws "
                                  "(Table 2's SDMs under each impact law)")
    p.add_argument("--quick", action="store_true", help="coarse grids that run in minutes")
    p.add_argument("--beyond-permissible", action="store_true",
                   help="extend the amplitude axes past the paper's permissible range "
                        "A p/(g tan alpha) <= 1.5 m/s p/(g tan alpha) (1.01) to 1.5")
    p.add_argument("--json", action="store_true",
                   help="print one JSON list: per figure its figure, paper, found and verdict")
    p.add_argument("--out", default="paper", metavar="DIR", help="output folder (default ./paper)")
    p.add_argument("--workers", type=int, default=1, help="threads for the sweeps (default 1)")
    p.add_argument("--cache", metavar="DIR", help="sweep cache directory (default: the user cache)")
    p.add_argument("--no-cache", action="store_true", help="neither read nor write the sweep cache")
    add_figure_options(p)
    p.set_defaults(func=cmd_paper)

    p = sub.add_parser("demo", help="the main job on built-in defaults: check, then demonstrate")
    p.add_argument("--out", metavar="DIR", default="rocking-demo",
                   help="directory for the demo's outputs (default: ./rocking-demo)")
    add_figure_options(p)
    p.set_defaults(func=cmd_demo)
    return parser


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line and exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


# an option's value that starts with a minus: a number, a grid (-5:50:10), a list (-1,2), -inf
_NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d|inf|nan)", re.IGNORECASE)


def _join_negative_values(argv):
    """``--opt -5:50:10`` -> ``--opt=-5:50:10``: argparse reads a value that starts with a minus
    as an option unless it is a plain number, which a grid or a list is not."""
    out = []
    for k, arg in enumerate(argv):
        if arg == "--":
            return out + argv[k:]
        if out and out[-1].startswith("--") and "=" not in out[-1] and _NEGATIVE_VALUE.match(arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


def _one_line(exc):
    """The exception's message on one line."""
    return " ".join(str(exc).split()) or type(exc).__name__


def main(argv=None):
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(_join_negative_values([str(a) for a in argv]))
    with warnings.catch_warnings():
        # a warning (e.g. failed cases of a sweep) is one line too, without the source line
        warnings.showwarning = lambda message, *rest, **kw: print(
            f"rocking {args.command}: warning: {_one_line(message)}", file=sys.stderr)
        return _run(args)


def _run(args):
    from rocking._engine.build import EngineError
    from rocking.simulate import SimulationError

    try:
        check_workers(getattr(args, "workers", None))
        check_cache_options(args)
        return args.func(args) or 0
    except (UsageError, ValueError) as exc:
        print(f"rocking {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except (SimulationError, EngineError) as exc:
        print(f"rocking {args.command}: failed: {_one_line(exc)}", file=sys.stderr)
        return 1
    except MemoryError:
        print(f"rocking {args.command}: failed: out of memory; use smaller grids or a shorter run",
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"rocking {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader of our output went away (e.g. `rocking records list | head`)
        sys.stderr.close()
        return 0
    except OSError as exc:  # an output that cannot be written (permissions, a full disk, ...)
        print(f"rocking {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

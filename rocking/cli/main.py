"""The main command: the parser of every sub-command, and how their failures are reported.

Every sub-command reports bad input as one line on stderr and exits with status 2; what can
be checked (sizes, output paths, options that do not apply) is checked before any work. A
numerical failure that the toolkit reports (an integration that does not finish, an engine
that cannot be built) is one line on stderr and exit status 1; ``rocking derive --check``
exits 1 when generated/ is stale.
"""

from __future__ import annotations

import argparse
import re
import sys
import warnings

from ..outputs import MACHINE_ERRNOS, replacing_allowed
from . import assessment, cache, calibration, derive, ground, maps, paper, simulate, spectra
from .options import UsageError, check_cache_options, check_output_options, check_workers, figure_dpi

__all__ = ["build_parser", "main"]

#: The command families, in the order of `rocking --help`.
COMMAND_FAMILIES = (derive, simulate, ground, spectra, maps, assessment, calibration, cache, paper)


def build_parser() -> argparse.ArgumentParser:
    """The parser of `rocking` and all its sub-commands.

    Returns
    -------
    argparse.ArgumentParser
        Its usage errors are one line on stderr and exit status 2.
    """
    from .._version import __version__

    parser = _Parser(
        prog="rocking", description="Rocking response of large flexible structures (Acikgoz & DeJong 2014)."
    )
    parser.add_argument("--version", action="version", version=f"rocking {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for family in COMMAND_FAMILIES:
        family.add_commands(sub)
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


def main(argv: list[str] | None = None) -> int:
    """Run `rocking` with ``argv``.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``rocking``; default the command line (``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 on success, 2 for bad input, 1 for a numerical failure (or a stale
        generated/ under ``rocking derive --check``), 130 when interrupted.
    """
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(_join_negative_values([str(a) for a in argv]))
    with warnings.catch_warnings():
        # a warning (e.g. failed cases of a sweep) is one line too, without the source line
        warnings.showwarning = lambda message, *rest, **kw: print(
            f"rocking {args.command}: warning: {_one_line(message)}", file=sys.stderr
        )
        return _run(args)


def _run(args):
    from .._engine.build import EngineError
    from ..simulate import SimulationError
    from ..sweep import SweepFailed

    try:
        check_workers(getattr(args, "workers", None))
        check_cache_options(args)
        with figure_dpi(args):  # --dpi's value is checked before any work
            pass
        check_output_options(args)
        with replacing_allowed(getattr(args, "force", False)):
            return args.func(args) or 0
    except (UsageError, ValueError) as exc:
        print(f"rocking {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except OverflowError as exc:  # an input number no float holds, wherever it was first used
        print(f"rocking {args.command}: error: a number is out of the floating-point range ({exc})", file=sys.stderr)
        return 2
    except (SimulationError, EngineError, SweepFailed) as exc:
        print(f"rocking {args.command}: failed: {_one_line(exc)}", file=sys.stderr)
        return 1
    except MemoryError:
        print(f"rocking {args.command}: failed: out of memory; use smaller grids or a shorter run", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"rocking {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader of our output went away (e.g. `rocking records list | head`)
        sys.stderr.close()
        return 0
    except OSError as exc:
        if exc.errno in MACHINE_ERRNOS:  # a full disk, a failing device: the run failed, not the input
            print(f"rocking {args.command}: failed: {_one_line(exc)}", file=sys.stderr)
            return 1
        print(f"rocking {args.command}: error: {_one_line(exc)}", file=sys.stderr)  # e.g. no permission
        return 2

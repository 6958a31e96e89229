"""`rocking derive`: regenerate generated/ from the symbolic derivation, or check it."""

from __future__ import annotations

import argparse
from pathlib import Path

from .options import add_force_option, check_output_dir, check_output_file

__all__ = ["add_commands"]


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `derive` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    p = subparsers.add_parser("derive", help="regenerate generated/ from the symbolic derivation")
    p.add_argument(
        "--check", action="store_true", help="regenerate into a temporary place and exit 1 naming each stale file"
    )
    p.add_argument("--latex", metavar="DIR", help="also write the equations as LaTeX into DIR")
    p.add_argument(
        "--out", metavar="DIR", help="directory of the generated package (default: the installed rocking.generated)"
    )
    add_force_option(p)
    p.set_defaults(func=cmd_derive)


def _generated_dir():
    from .. import generated

    return Path(generated.__file__).parent


def cmd_derive(args: argparse.Namespace) -> int:
    """Run `rocking derive`: write generated/ (and LaTeX), or with ``--check`` report stale files.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        The exit status: 0, or 1 when ``--check`` finds stale files.
    """
    from ..derive import codegen, latex

    check_output_dir(args.out, "--out")
    check_output_dir(args.latex, "--latex")
    target = Path(args.out) if args.out is not None else _generated_dir()
    # the files a run writes, checked before the minutes of the derivation (rocking.outputs)
    if not args.check:
        for name in codegen.FILE_NAMES:
            check_output_file(str(target / name), "--out")
    if args.latex:
        for entry in sorted(Path(args.latex).iterdir()):
            if latex.OUTPUT_NAME.match(entry.name):
                check_output_file(str(entry), "--latex")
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

"""The ``rocking`` command line.

Every sub-command reports bad input as one line on stderr and exits with status 2;
``rocking derive --check`` exits 1 when generated/ is stale.
"""

import argparse
import sys
from pathlib import Path


class UsageError(Exception):
    """Bad command-line input: printed as one line, exit status 2."""


def _generated_dir():
    import rocking.generated

    return Path(rocking.generated.__file__).parent


def cmd_derive(args):
    from rocking.derive import codegen, latex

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


def cmd_demo(args):
    """The main job on built-in defaults."""
    from rocking import demo

    return demo.run(out_dir=Path(args.out))


def build_parser():
    parser = _Parser(
        prog="rocking",
        description="Rocking response of large flexible structures (Acikgoz & DeJong 2014).")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("derive", help="regenerate generated/ from the symbolic derivation")
    p.add_argument("--check", action="store_true",
                   help="regenerate into a temporary place and exit 1 naming each stale file")
    p.add_argument("--latex", metavar="DIR", help="also write the equations as LaTeX into DIR")
    p.add_argument("--out", metavar="DIR",
                   help="directory of the generated package (default: the installed rocking.generated)")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("demo", help="the main job on built-in defaults: check, then demonstrate")
    p.add_argument("--out", metavar="DIR", default="rocking-demo",
                   help="directory for the demo's outputs (default: ./rocking-demo)")
    p.set_defaults(func=cmd_demo)
    return parser


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line and exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args) or 0
    except (UsageError, ValueError) as exc:
        print(f"rocking {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"rocking {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())

"""`rocking paper` (the paper's figures and tables, with verdicts) and `rocking demo` (the main job)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .options import (
    add_execution_options,
    add_figure_options,
    add_impact_options,
    check_output_dir,
    execution_from_args,
    figure_dpi,
    impact_from_args,
)
from .output import envelope

__all__ = ["add_commands"]


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `paper` and `demo` to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    p = subparsers.add_parser("paper", help="regenerate one of the paper's figures (or all, or table2)")
    p.add_argument(
        "figure",
        help="2-18, table2, all (the figures and Table 2; with --workers N >= 2 drawn on up to N processes "
        "at once) or impact-laws (Table 2's SDMs under each impact law)",
    )
    p.add_argument("--quick", action="store_true", help="coarse grids that run in minutes")
    p.add_argument(
        "--beyond-permissible",
        action="store_true",
        help="extend the amplitude axes past the paper's permissible range "
        "A p/(g tan alpha) <= 1.5 m/s p/(g tan alpha) (1.01) to 1.5",
    )
    p.add_argument(
        "--json", action="store_true", help="print one JSON list: per figure its figure, paper, found and verdict"
    )
    p.add_argument("--out", default="paper", metavar="DIR", help="output folder (default ./paper)")
    add_impact_options(p)
    p.add_argument(
        "--zeta",
        type=float,
        default=None,
        help="damping ratio of the flexible structure [-] (default the paper's 0.05); with --impact, runs "
        "the figures and their checks under another model than the paper's",
    )
    add_execution_options(p, workers=1)
    add_figure_options(p)
    p.set_defaults(func=cmd_paper)

    p = subparsers.add_parser("demo", help="the main job on built-in defaults: check, then demonstrate")
    p.add_argument(
        "--out",
        metavar="DIR",
        default="rocking-demo",
        help="directory for the demo's outputs (default: ./rocking-demo)",
    )
    add_figure_options(p)
    p.set_defaults(func=cmd_demo)


def cmd_paper(args: argparse.Namespace) -> int:
    """Run `rocking paper`: the figures and tables asked for, with their verdicts.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        The exit status: 0.
    """
    from .. import paper

    check_output_dir(args.out, "--out")
    impact = impact_from_args(args)
    zeta = paper.ZETA if args.zeta is None else args.zeta  # paper.run checks it before any work
    with figure_dpi(args):
        results = paper.run(
            args.figure,
            out=args.out,
            quick=args.quick,
            beyond_permissible=args.beyond_permissible,
            execution=execution_from_args(args, progress=sys.stderr.isatty()),
            impact=impact,
            zeta=zeta,
        )
    if args.json:
        inputs = {
            "figure": args.figure,
            "quick": args.quick,
            "beyond_permissible": args.beyond_permissible,
            "impact": impact.name,
            "restitution": impact.restitution,
            "zeta": zeta,
        }
        payload = json.loads(json.dumps({"figures": paper.as_json(results)}, default=paper._plain))
        print(
            json.dumps(
                envelope(
                    payload,
                    inputs,
                    described={
                        "figures.": "per figure: its units, the unit of each number under its found by the "
                        'number\'s dotted name ("1": dimensionless)'
                    },
                )
            )
        )
        return 0
    print(paper.format_table(results))
    print()
    for name, result in results.items():
        print(f"figure {name}: " + ", ".join(str(Path(args.out) / f) for f in result["files"]))
    print(f"findings (all numbers): {Path(args.out) / 'findings.json'}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """Run `rocking demo`: the main job on built-in defaults.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    int
        The exit status: that of :func:`rocking.demo.run`.
    """
    from .. import demo

    check_output_dir(args.out, "--out")
    with figure_dpi(args):
        return demo.run(out_dir=Path(args.out))

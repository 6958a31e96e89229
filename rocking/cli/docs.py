"""The command-line reference, written from the argument parser itself (docs/cli.md prints it
while the site is built), so that the page cannot drift from the commands."""

from __future__ import annotations

import argparse

__all__ = ["reference_markdown", "commands"]


def _subcommands(parser):
    """(name, parser, help) of each sub-command of ``parser``, in the order they were added."""
    for action in parser._actions:  # argparse keeps no public list of them
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help for a in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, sub, helps.get(name, "")


def commands(
    parser: argparse.ArgumentParser | None = None, prefix: str = "rocking"
) -> list[tuple[str, argparse.ArgumentParser, str]]:
    """Every command as (full name, parser, one-line help), sub-commands after their parent.

    Parameters
    ----------
    parser : argparse.ArgumentParser, optional
        The parser whose sub-commands to list; default that of `rocking`.
    prefix : str
        The command line that leads to ``parser`` (e.g. ``"rocking cache"``).

    Returns
    -------
    list of tuple
        (full name, its parser, its one-line help) of each command.
    """
    from .main import build_parser

    parser = parser or build_parser()
    out = []
    for name, sub, help_text in _subcommands(parser):
        full = f"{prefix} {name}"
        out.append((full, sub, help_text))
        out.extend(commands(sub, full))
    return out


def _escape(text):
    return (text or "").replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;")


def _option_rows(parser):
    rows = []
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        if action.option_strings:
            flags = ", ".join(action.option_strings)
            if action.nargs != 0:
                flags += " " + (action.metavar or action.dest.upper())
        else:
            flags = action.metavar or action.dest
        help_text = action.help or ""
        if action.choices and not isinstance(action.choices, dict):
            help_text += f" (one of: {', '.join(str(c) for c in action.choices)})"
        if action.default not in (None, False, argparse.SUPPRESS) and "default" not in help_text:
            help_text += f" (default {action.default})"
        if action.required and action.option_strings:
            help_text += " (required)"
        rows.append(f"| `{_escape(flags)}` | {_escape(help_text)} |")
    return rows


def reference_markdown(parser: argparse.ArgumentParser | None = None) -> str:
    """The reference as Markdown: each command's purpose, usage and a table of its arguments.

    Parameters
    ----------
    parser : argparse.ArgumentParser, optional
        The parser to describe; default that of `rocking`.

    Returns
    -------
    str
        The Markdown, its usage lines wrapped at 88 columns [characters] on every machine.
    """
    import os

    from .main import build_parser

    previous = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "88"  # usage lines wrapped alike on every machine
    try:
        return _reference(parser or build_parser())
    finally:
        if previous is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = previous


def _reference(parser):
    lines = [
        (
            "Every command prints a one-line message and exits with status 2 on bad input. "
            "`--json` objects carry `rocking_version`, `inputs` and `units`. Figures are written "
            "in the format of their suffix (.png, or .pdf and .svg for vector figures); `--dpi` sets "
            "the resolution of PNG files."
        ),
        "",
        "## rocking",
        "",
        "```text",
        parser.format_usage().strip(),
        "```",
        "",
    ]
    lines += ["| argument | meaning |", "| --- | --- |", *_option_rows(parser), ""]
    for full, sub, help_text in commands(parser):
        lines += [
            f"## {full}",
            "",
            _escape(help_text[:1].upper() + help_text[1:]) + ".",
            "",
            "```text",
            sub.format_usage().strip(),
            "```",
            "",
        ]
        rows = _option_rows(sub)
        if rows:
            lines += ["| argument | meaning |", "| --- | --- |", *rows, ""]
    return "\n".join(lines)

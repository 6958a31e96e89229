"""The `rocking cache info` and `rocking cache clear` subcommands: the user's view of the caches.

:func:`add_commands` adds them to the main parser's subparsers (see :mod:`rocking.caches`).
"""

from __future__ import annotations

import argparse
import json

__all__ = ["add_commands"]


def add_commands(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `cache` (with `info` and `clear`) to an argparse subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-command action of the main parser (``parser.add_subparsers()``).
    """
    cache = subparsers.add_parser("cache", help="where the caches are, what they hold; clear them")
    sub = cache.add_subparsers(dest="cache_command", metavar="{info,clear}", required=True)
    info = sub.add_parser("info", help="the cache folder, its size and what is in it")
    info.add_argument("--json", action="store_true", help="print one JSON object (sizes in bytes)")
    info.set_defaults(func=_info)
    clear = sub.add_parser("clear", help="delete the compiled engine and the sweep chunks (rebuilt on demand)")
    clear.add_argument("--yes", action="store_true", help="really delete (without it, say what would go)")
    which = clear.add_mutually_exclusive_group()
    which.add_argument("--engine", action="store_true", help="only the compiled engine builds")
    which.add_argument("--sweeps", action="store_true", help="only the sweep chunks")
    clear.set_defaults(func=_clear)


def _size(n_bytes):
    for unit in ("B", "kB", "MB", "GB"):
        if n_bytes < 1000 or unit == "GB":
            return f"{n_bytes:.0f} {unit}" if unit == "B" else f"{n_bytes:.1f} {unit}"
        n_bytes /= 1000


def _info(args):
    from ..caches import cache_info

    info = cache_info()
    if args.json:
        print(json.dumps(info))
        return 0
    from pathlib import Path

    state = "" if info["exists"] else " (a file, not a folder)" if Path(info["root"]).exists() else " (not created yet)"
    print(f"cache folder: {info['root']}{state} (set ROCKING_CACHE to move it)")
    for entry in info["entries"]:
        print(f"  {entry['name'] + '/':10s} {entry['kind']:26s} {entry['files']:7d} files {_size(entry['bytes']):>10s}")
        for build in entry.get("builds", []):
            print(f"    build {build['key']}" + (f" ({build['compiler']})" if build["compiler"] else ""))
    print(f"  total {_size(info['total_bytes'])}")
    return 0


def _clear(args):
    from ..caches import CACHE_KINDS, cache_info, clear_cache

    kinds = ["engine"] if args.engine else ["sweeps"] if args.sweeps else list(CACHE_KINDS)
    info = cache_info()
    chosen = [e for e in info["entries"] if e["name"] in kinds]
    n_files, n_bytes = sum(e["files"] for e in chosen), sum(e["bytes"] for e in chosen)
    what = " and ".join(CACHE_KINDS[k] for k in kinds)
    if not args.yes:
        raise ValueError(
            f"this would delete the {what} under {info['root']} ({n_files} files, {_size(n_bytes)}); add --yes to do it"
        )
    n_files, n_bytes = clear_cache(kinds)
    print(f"deleted the {what} under {info['root']}: {n_files} files, {_size(n_bytes)}")
    return 0

"""The on-disk caches: where they live, what they hold, how to clear them, how to write to them.

Everything rocking caches sits under one root (:func:`cache_root`): the platform's user cache
folder (``platformdirs``: ``~/.cache/rocking`` on Linux, ``~/Library/Caches/rocking`` on macOS,
``%LOCALAPPDATA%\\rocking\\Cache`` on Windows), or ``$ROCKING_CACHE`` when set. Under it,
``engine/`` holds the compiled engine (one folder per build key), ``sweeps/`` the chunks of
sweeps and ``models/`` the multi-mass models generated on demand (rocking.ondemand). All can
be deleted at any time: they are rebuilt on demand. ``rocking cache info`` and
``rocking cache clear`` show and empty them.
"""

import os
import shutil
import stat
import tempfile
from pathlib import Path
from typing import Any

__all__ = ["cache_root", "cache_info", "clear_cache", "atomic_write", "CACHE_KINDS"]

# mkstemp makes files private (0600); the files written here get the user's usual permissions
_UMASK = os.umask(0o022)
os.umask(_UMASK)

#: The kinds of entries under the cache root, by folder, with what they are.
CACHE_KINDS = {
    "engine": "compiled engine builds",
    "sweeps": "sweep chunks",
    "models": "multi-mass models generated on demand",
}


def cache_root() -> Path:
    """The folder of the on-disk caches.

    Returns
    -------
    pathlib.Path
        ``$ROCKING_CACHE``, else the platform's user cache folder for rocking (platformdirs);
        always absolute, not created here.
    """
    root = os.environ.get("ROCKING_CACHE", "").strip()
    if root:
        return Path(root).expanduser().absolute()
    import platformdirs

    return Path(platformdirs.user_cache_dir("rocking", appauthor=False)).absolute()


def atomic_write(path: str | Path, data: bytes, make_parents: bool = True) -> None:
    """Write a file so that a reader, a crash or a power loss sees the old file or the whole new one.

    A unique temporary name in the same folder, fsync, rename, then fsync of the folder (so
    that the rename itself survives a power loss).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    data : bytes
        Its new contents.
    make_parents : bool
        Create the folder if needed; else it must exist (FileNotFoundError).
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"{path} is a folder, not a file")
    if make_parents:
        path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=path.suffix)
    try:
        os.chmod(tmp, 0o666 & ~_UMASK)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.lexists(tmp):
            os.unlink(tmp)
        raise
    _fsync_dir(path.parent)


def _fsync_dir(directory: Path) -> None:
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return  # a platform that cannot open folders (Windows): the rename is all it offers
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _tree_size(path: Path) -> tuple[int, int]:
    """(number of files, bytes) under ``path``, not following symbolic links."""
    n_files, n_bytes = 0, 0
    for dirpath, _dirs, files in os.walk(path):
        for name in files:
            try:
                info = os.lstat(os.path.join(dirpath, name))
            except OSError:
                continue
            n_files += 1
            n_bytes += info.st_size if stat.S_ISREG(info.st_mode) else 0
    return n_files, n_bytes


def cache_info(root: str | Path | None = None) -> dict[str, Any]:
    """What the caches hold.

    Parameters
    ----------
    root : str or pathlib.Path, optional
        The cache folder; by default :func:`cache_root`.

    Returns
    -------
    dict
        ``root`` (str), ``exists`` (bool), ``total_bytes`` [B] and ``entries``, one per folder
        under the root: name, kind (what it is), files, bytes [B]. For the engine, ``builds``
        lists each build's key and the compiler that made it.
    """
    root = Path(root) if root is not None else cache_root()
    out: dict[str, Any] = {"root": str(root), "exists": root.is_dir(), "entries": [], "total_bytes": 0}
    if not out["exists"]:
        return out
    for child in sorted(root.iterdir()):
        if child.is_dir() and not child.is_symlink():
            n_files, n_bytes = _tree_size(child)
        else:
            n_files, n_bytes = 1, (child.lstat().st_size if child.is_file() and not child.is_symlink() else 0)
        entry: dict[str, Any] = {
            "name": child.name,
            "kind": CACHE_KINDS.get(child.name, "not made by rocking"),
            "files": n_files,
            "bytes": n_bytes,
        }
        if child.name == "engine" and child.is_dir():
            entry["builds"] = [
                {"key": build.name, "compiler": _read_text(build / "compiler.txt")}
                for build in sorted(child.iterdir())
                if build.is_dir()
            ]
        out["entries"].append(entry)
        out["total_bytes"] += n_bytes
    return out


def _read_text(path: Path, limit: int = 200) -> str:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read(limit).strip().splitlines()[0] if path.is_file() else ""
    except (OSError, IndexError):
        return ""


def clear_cache(kinds: list[str] | tuple[str, ...] | None = None, root: str | Path | None = None) -> tuple[int, int]:
    """Delete the caches of the given kinds.

    Only the folders rocking makes are removed, never anything else under the root (it may be
    a folder the user shares).

    Parameters
    ----------
    kinds : list of str, optional
        Folder names of :data:`CACHE_KINDS`; by default all of them.
    root : str or pathlib.Path, optional
        The cache folder; by default :func:`cache_root`.

    Returns
    -------
    tuple of int
        (files, bytes [B]) removed.

    Raises
    ------
    ValueError
        For a kind that is not in :data:`CACHE_KINDS`.
    """
    root = Path(root) if root is not None else cache_root()
    kinds = list(CACHE_KINDS) if kinds is None else list(kinds)
    unknown = set(kinds) - set(CACHE_KINDS)
    if unknown:
        raise ValueError(f"unknown cache kinds {sorted(unknown)}; choose from {sorted(CACHE_KINDS)}")
    n_files, n_bytes = 0, 0
    for kind in kinds:
        folder = root / kind
        if folder.is_symlink() or folder.is_file():
            size = _tree_size(folder) if folder.is_dir() else (1, 0)
            folder.unlink()
        elif folder.is_dir():
            size = _tree_size(folder)
            shutil.rmtree(folder)
        else:
            continue
        n_files, n_bytes = n_files + size[0], n_bytes + size[1]
    return n_files, n_bytes

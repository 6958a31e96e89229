"""Multi-mass models generated on demand: the n-mass tower for numbers of masses that generated/
does not hold (docs: *Model and derivation*, multi-mass structures).

generated/ holds the multi-mass models of ``rocking.derive.catalogue.MULTI_MASS_COUNTS`` (n = 2,
3, 4). A :class:`rocking.MultiMassStructure` of more masses runs on a model made here on its first
use, by the same chain as the shipped ones: ``rocking.derive.catalogue.tower(n)`` defines it by
its Lagrangian, which ``rocking.derive.user`` derives and ``rocking.derive.builder`` writes as its
kernels and its model table (the very functions ``rocking derive`` would write into generated/
for that n), and they are written into
a folder of the cache (``<cache root>/models/``, never the package) and compiled with the engine
into a library of their own, as a user-defined model is (:mod:`rocking.usermodel`). The folder
is keyed by the code version of the derivation (the sources of ``rocking.derive``, SymPy's,
CasADi's and the package's versions), its files are written atomically and their content digest
keys the engine build: a change of the derivation derives anew, never reuses an old model.

Deriving takes seconds (the polynomial normal form of derive.builder; benchmarks/bench_ondemand.py
prints the times) and is announced on stderr; later calls, in this process or another, find the
folder.
"""

from __future__ import annotations

import atexit
import functools
import hashlib
import shutil
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from importlib import resources
from pathlib import Path

from .caches import cache_root
from .model_folders import DamagedModelFolder, GeneratedModel, load_folder, render_files, write_folder

__all__ = [
    "MAX_MASSES",
    "MultiMassModel",
    "cached_model",
    "check_count",
    "code_version",
    "model",
    "model_folder",
    "n_parameters",
    "render",
]

#: The cache folder of the models generated here, under the cache root.
CACHE_FOLDER = "models"


def n_parameters(n: int) -> int:
    """The number of parameters of the n-mass model table [-]: alpha, the n mass, height and
    stiffness ratios and the n (n + 1) / 2 entries of the upper triangle of the damping matrix."""
    return 1 + 3 * n + n * (n + 1) // 2


def _limits():
    from ._engine import layout as L

    return L.MAX_NX, L.MAX_PARAMS


def _max_masses():
    max_nx, max_params = _limits()
    n = 1
    while 2 * (n + 2) <= max_nx and n_parameters(n + 1) <= max_params:
        n += 1
    return n


#: The most masses the engine runs [-]: the state of n masses has 2 (n + 1) entries (at most
#: rocking._engine.layout.MAX_NX) and the model n_parameters(n) parameters (at most MAX_PARAMS).
MAX_MASSES = _max_masses()


def check_count(n: object, what: str = "MultiMassStructure") -> int:
    """``n`` if the engine can run a tower of n masses; else a ValueError that says what limits it.

    Parameters
    ----------
    n : int
        The number of masses [-].
    what : str
        Who asks (the start of the message).

    Returns
    -------
    int
        n.
    """
    if not (isinstance(n, int) and not isinstance(n, bool)) or n < 1:
        raise ValueError(f"{what}: the number of masses must be an integer >= 1, got {n!r}")
    if n > MAX_MASSES:
        max_nx, max_params = _limits()
        raise ValueError(
            f"{what}: the engine runs towers of at most {MAX_MASSES} masses, got {n}: the state of {n} masses has "
            f"{2 * (n + 1)} entries (limit rocking._engine.layout.MAX_NX = {max_nx}) and the model "
            f"{n_parameters(n)} parameters (limit MAX_PARAMS = {max_params}); model the structure with "
            "fewer, lumped masses"
        )
    return n


@functools.cache
def code_version() -> str:
    """The version of the code that derives and writes a model here [hex str]: a digest of the
    sources of ``rocking.derive`` and of the versions of SymPy, CasADi and rocking."""
    from ._version import __version__
    from .derive.codegen import _versions

    h = hashlib.sha256()
    for part in (_versions(), __version__):
        h.update(part.encode())
        h.update(b"\0")
    package = resources.files("rocking.derive")
    for name in sorted(p.name for p in package.iterdir() if p.name.endswith(".py")):
        h.update(name.encode())
        h.update(package.joinpath(name).read_bytes())
        h.update(b"\0")
    here = Path(__file__)
    for writer in (here, here.with_name("model_folders.py"), here.with_name("usermodel.py")):  # they write the files
        h.update(writer.read_bytes())
    return h.hexdigest()[:20]


def model_folder(n: int) -> Path:
    """The cache folder of the generated n-mass model [path] (it may not exist yet)."""
    from .derive.catalogue import multi_mass_model_name

    return _folder(multi_mass_model_name(n))


def _folder(key: str) -> Path:
    """The cache folder of the model ``key`` for this code version [path]."""
    return cache_root() / CACHE_FOLDER / f"{key}-{code_version()}"


class MultiMassModel(GeneratedModel):
    """The n-mass model generated on demand, loaded from its cache folder (see :func:`model`):
    ``n_masses``, ``table`` (the engine's model table), its kernels (:meth:`function`) and its
    own engine build (:attr:`library`)."""

    @property
    def n_masses(self) -> int:
        """The number of masses [-]."""
        return len(self.table["state"]) // 2 - 1


def render(n: int) -> dict[str, str]:
    """{file name: source text} of the generated folder of the n-mass model (deterministic):
    the catalogue's tower ``rocking.derive.catalogue.tower(n)`` as ``rocking derive`` writes it for
    generated/, as kernels.py (every function of the model) and table.py (its model table).

    Parameters
    ----------
    n : int
        The number of masses, 2 <= n <= MAX_MASSES [-].

    Returns
    -------
    dict of str to str
    """
    from .derive import catalogue

    n = check_count(n, "render")
    if n < 2:
        raise ValueError("render: one mass is the `flexible` model of generated/ (FlexibleStructure)")
    functions, spec = catalogue.tower(n).write()
    provenance = (
        f"Generated on demand by rocking.ondemand from rocking.derive.catalogue.tower({n}) -- do not edit by "
        f"hand.\nCode version of the derivation: {code_version()}."
    )
    return render_files(functions, spec, spec.name, spec.title, provenance, cse_prefix="c")


_LOCK = threading.Lock()
_MODELS: dict[tuple[str, str], GeneratedModel] = {}


def _generate(what: str, files_of, folder: Path) -> Path:
    """Derive the model ``what`` names (``files_of()``: its files) and write it into ``folder``
    (each file atomically, the manifest last: a folder with a manifest holds the whole model);
    returns the folder written, a private temporary one when ``folder`` cannot be written (a
    read-only cache: then derived again by each process)."""
    print(
        f"rocking: deriving {what} from its Lagrangian (its first use with this code); "
        f"this takes some seconds and is cached in {folder.parent}",
        file=sys.stderr,
        flush=True,
    )
    start = time.perf_counter()
    files = files_of()
    try:
        write_folder(folder, files)
    except OSError as exc:
        fallback = Path(tempfile.mkdtemp(prefix="rocking-models-")) / folder.name
        atexit.register(shutil.rmtree, fallback.parent, ignore_errors=True)
        print(
            f"rocking: cannot write the model cache {folder.parent} ({exc}); keeping {what} in "
            f"{fallback.parent} for this run (set ROCKING_CACHE to a writable folder to keep it)",
            file=sys.stderr,
        )
        folder = fallback
        write_folder(folder, files)
    print(f"rocking: {what} is derived ({time.perf_counter() - start:.0f} s)", file=sys.stderr, flush=True)
    return folder


def cached_model(
    key: str, what: str, files_of: Callable[[], dict[str, str]], kind: type[GeneratedModel], how: str
) -> GeneratedModel:
    """The model of cache folder ``key`` (plus the code version): read from it, derived and
    written there first if it is missing or damaged (announced on stderr); once per process.

    Parameters
    ----------
    key : str
        The model's folder name before the code version.
    what : str
        The model, for the messages.
    files_of : callable
        Returns {file name: source text} of the model's folder (it derives the model).
    kind : type
        The :class:`GeneratedModel` class to make.
    how : str
        How such a folder is written (for the messages).

    Returns
    -------
    GeneratedModel
        A ``kind``.
    """
    version = code_version()
    with _LOCK:  # one derivation per model in this process; others wait for it
        found = _MODELS.get((key, version))
        if found is not None:
            return found
        folder = _folder(key)
        try:
            loaded = load_folder(folder, kind, how)
        except DamagedModelFolder as exc:
            if folder.exists():  # not the first use: the folder was cut short, edited or damaged
                print(f"rocking: {exc}; deriving it again", file=sys.stderr, flush=True)
            loaded = load_folder(_generate(what, files_of, folder), kind, how)
        _MODELS[(key, version)] = loaded
        return loaded


def model(n: int) -> MultiMassModel:
    """The generated n-mass model: read from its cache folder, derived and written there first if
    it is not yet (announced on stderr; seconds). Its engine is compiled on first use of
    :attr:`MultiMassModel.library` and cached like every engine build.

    Parameters
    ----------
    n : int
        The number of masses, 2 <= n <= MAX_MASSES [-] (also those generated/ holds: the same
        equations, derived again).

    Returns
    -------
    MultiMassModel
    """
    from .derive.catalogue import multi_mass_model_name

    n = check_count(n, "rocking.ondemand.model")
    if n < 2:
        raise ValueError("rocking.ondemand.model: one mass is the `flexible` model (FlexibleStructure)")
    loaded = cached_model(
        multi_mass_model_name(n),
        f"the {n}-mass model",
        lambda: render(n),
        MultiMassModel,
        f"rocking.ondemand.model({n})",
    )
    assert isinstance(loaded, MultiMassModel)
    return loaded

"""The main job on built-in defaults (``rocking demo``).

Checks that generated/ matches the derivation, then simulates the paper's
structure (Sect. 3.1.1: p = 1 rad/s, alpha = 0.15 rad, omega_n = 10 rad/s,
zeta = 0.05) under an M&P wavelet (omega/p = 4, A p/(g tan alpha) = 0.9,
gamma = 1, phi = 0), prints the summary and writes the Fig. 2 style history.

The derivation check first reads the provenance ``rocking derive`` recorded in generated/: the
digest of the derive/ sources and of the SymPy and CasADi versions it was derived from
(``generated.DERIVED_FROM``; generated/ checks its own files against their digests on import).
Where those inputs are the ones installed, generated/ is what deriving them wrote, and the check
passes at once; otherwise (derive/ edited, another SymPy or CasADi) it regenerates generated/
from derive/ and compares (minutes: benchmarks and CI run the full regeneration, ``rocking derive
--check``). A check that passed is remembered under ``rocking._engine.build.cache_root() /
"derivation-check"``, keyed on the derive/ and generated/ sources and the versions.
"""

from __future__ import annotations

import hashlib
import sys
import time
from pathlib import Path

import rocking.generated as generated

__all__ = ["run", "derivation_check_key"]


def _say(message: str) -> None:
    """A progress line, printed at once (the steps take seconds)."""
    print(message, flush=True)


def derivation_check_key() -> str:
    """The key of a passed derivation check.

    Returns
    -------
    str
        32 hex digits of a hash of the bytes of derive/*.py and generated/*.py (names and
        contents) and of the SymPy and CasADi versions.
    """
    import casadi
    import sympy

    import rocking.derive as derive

    h = hashlib.sha256()
    h.update(f"sympy {sympy.__version__}\ncasadi {casadi.__version__}\n".encode())  # type: ignore[attr-defined]
    for package in (derive, generated):
        folder = Path(package.__file__).parent
        for path in sorted(folder.glob("*.py")):
            h.update(f"{folder.name}/{path.name}\n".encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:32]


def _marker(key: str) -> Path:
    from rocking._engine.build import cache_root

    return cache_root() / "derivation-check" / f"{key}.passed"


def check_derivation() -> tuple[bool, str]:
    """Whether generated/ matches derive/: from the remembered check when its key has not
    changed, else by regenerating (and remembering a pass).

    Returns
    -------
    tuple
        (passed, message): a bool and a line to print.
    """
    from rocking.caches import atomic_write
    from rocking.derive import codegen

    key = derivation_check_key()
    marker = _marker(key)
    if marker.is_file():
        return True, (
            f"derivation check: generated/ matches derive/ ({len(generated.BUILDERS)} functions; "
            f"passed before with these sources and versions, not redone)"
        )
    start = time.perf_counter()
    recorded = getattr(generated, "DERIVED_FROM", None) == codegen.derivation_inputs_digest()
    if recorded:
        how = (
            "written by `rocking derive` from these derive/ sources and versions: its recorded digest; "
            "`rocking derive --check` regenerates it in full"
        )
    else:
        _say(
            "derivation check: derive/ or the SymPy/CasADi versions differ from those generated/ was derived "
            "from; regenerating generated/ from derive/ to compare (2-3 minutes on two cores) ..."
        )
        stale = codegen.stale_files(Path(generated.__file__).parent)
        if stale:
            return False, "generated/ is stale: " + ", ".join(stale) + " (run `rocking derive`)"
        how = f"regenerated and compared, {time.perf_counter() - start:.1f} s"
    try:
        stamp = f"passed {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}\n"
        atomic_write(marker, stamp.encode())  # never over a link or a device put there
    except OSError as exc:  # a read-only cache only costs the next run the check
        print(f"note: cannot remember the check in {marker.parent} ({exc.strerror})", file=sys.stderr)
    verdict = "is recorded as derive/'s output" if recorded else "matches derive/"
    return True, f"derivation check: generated/ {verdict} ({len(generated.BUILDERS)} functions; {how})"


def run(out_dir: str | Path = Path("rocking-demo")) -> int:
    """Run the demo.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The folder its figure is written to.

    Returns
    -------
    int
        The exit status: 0, or 1 when generated/ is stale.
    """
    from rocking import FlexibleStructure, MPWavelet, simulate
    from rocking.constants import PAPER_ALPHA, PAPER_OMEGA_N_OVER_P, PAPER_P, PAPER_PULSE, PAPER_ZETA
    from rocking.outputs import check_folder, check_target

    out_dir = check_folder(out_dir, what="the demo's figure")
    figure = out_dir / "demo_history.png"
    if out_dir.is_dir():
        check_target(figure, what="the demo's figure")  # before the minutes of the derivation check
    passed, message = check_derivation()
    _say(message)
    if not passed:
        return 1
    structure = FlexibleStructure.from_dimensionless(
        p=PAPER_P, alpha=PAPER_ALPHA, omega_n_over_p=PAPER_OMEGA_N_OVER_P, zeta=PAPER_ZETA
    )
    pulse = MPWavelet.from_groups(structure, **PAPER_PULSE)
    _say(
        f"structure: H = {structure.H:.3f} m, B = {structure.B:.3f} m, omega_n = {structure.omega_n:g} rad/s, "
        f"zeta = {structure.zeta:g} (p = {structure.p:g} rad/s, alpha = {structure.alpha:g} rad)"
    )
    _say(f"excitation: M&P wavelet A = {pulse.A:.4f} m/s, omega = {pulse.omega:g} rad/s, gamma = 1, phi = 0")
    _say("simulating ...")
    start = time.perf_counter()
    response = simulate(structure, pulse)
    elapsed = time.perf_counter() - start
    for key, value in response.summary().items():
        print(f"  {key}: {value:.6g}" if isinstance(value, float) else f"  {key}: {value}")
    _say(f"  wall time: {elapsed * 1000:.1f} ms (including loading the compiled engine)")
    out_dir.mkdir(parents=True, exist_ok=True)
    response.plot(figure)
    _say(f"output folder: {out_dir.resolve()} (choose another with --out DIR)")
    _say(f"figure: {figure}")
    return 0

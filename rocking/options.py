"""The settings bundles: how the engine integrates, and how a sweep is executed.

Each is a value checked once, when it is made, with its defaults defined here only; every
function that integrates takes ``options=IntegratorOptions(...)`` and every function that
sweeps takes ``execution=Execution(...)`` (None: the defaults).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["IntegratorOptions", "Execution"]


def _real(value: object) -> bool:
    return (
        isinstance(value, (int, float, np.integer, np.floating))
        and not isinstance(value, bool)
        and math.isfinite(value)
    )


@dataclass(frozen=True)
class IntegratorOptions:
    """How the engine integrates (docs: *Phases and transitions*).

    Parameters
    ----------
    rtol : float
        Relative tolerance of the integrator [-].
    atol : float, optional
        Absolute tolerance on the dimensionless state [-]; default ``rtol / 1000``.
    overturn_angle : float
        |theta| at which the structure is taken to overturn [rad].
    return_ratio : float
        Back to full contact after an impact when the amplitude the post-impact rotation rate
        could reach (rigid point-mass estimate) is below ``return_ratio * alpha`` [-]; this ends
        the Zeno tail of ever smaller impacts.
    clearance_ratio : float
        The run stops with an error when the mass comes within ``clearance_ratio * B`` of the
        vertical through the pivot (|u| -> B, where the mass matrix is singular) [-].
    max_steps : int
        The most integration steps before giving up [-].
    stop_when_settled : bool, optional
        End a summary-only run (a sweep's case) as soon as it is certified that its largest
        rocking angle can no longer grow and that it can no longer overturn (docs: *Phases and
        transitions*, "Settled demand"): theta_max, its time and the overturning flag are then
        those of the full run, while the counts and energies are only those up to settling.
        None (default): the caller decides (on in demand maps, bin maps, exceedance maps and
        rocking spectra, whose outputs are theta_max/alpha and overturning; off elsewhere).
        ``simulate()``, which returns the time history, refuses True.
    """

    rtol: float = 1e-6
    atol: float | None = None
    overturn_angle: float = math.pi / 2
    return_ratio: float = 1e-4
    clearance_ratio: float = 1e-3
    max_steps: int = 2_000_000
    stop_when_settled: bool | None = None

    def __post_init__(self) -> None:
        if self.stop_when_settled is not None and not isinstance(self.stop_when_settled, (bool, np.bool_)):
            raise ValueError(f"stop_when_settled must be True, False or None, got {self.stop_when_settled!r}")
        if not (_real(self.rtol) and 1e-14 <= self.rtol < 0.1):
            raise ValueError(f"rtol must be in [1e-14, 0.1), got {self.rtol!r}")
        if self.atol is None:
            object.__setattr__(self, "atol", self.rtol * 1e-3)
        elif not (_real(self.atol) and 0 < self.atol <= 1e-3):
            raise ValueError(f"atol must be in (0, 1e-3] (absolute, on the dimensionless state), got {self.atol!r}")
        if not (_real(self.overturn_angle) and 0 < self.overturn_angle <= math.pi):
            raise ValueError(f"overturn_angle must be in (0, pi] [rad], got {self.overturn_angle!r}")
        for name in ("return_ratio", "clearance_ratio"):
            value = getattr(self, name)
            if not (_real(value) and 0 <= value < 1):
                raise ValueError(f"{name} must be in [0, 1), got {value!r}")
        if (
            isinstance(self.max_steps, bool)
            or not isinstance(self.max_steps, (int, np.integer))
            or not 1 <= self.max_steps <= 10**9
        ):
            raise ValueError(f"max_steps must be an integer in [1, 1e9], got {self.max_steps!r}")

    def settling(self, default: bool) -> IntegratorOptions:
        """These options with ``stop_when_settled`` resolved: ``default`` where it is None.

        Parameters
        ----------
        default : bool
            Whether the caller's runs stop when settled unless the user chose otherwise.

        Returns
        -------
        IntegratorOptions
            The same options with ``stop_when_settled`` True or False.
        """
        if self.stop_when_settled is not None:
            return self
        return dataclasses.replace(self, stop_when_settled=bool(default))

    @classmethod
    def of(cls, options: IntegratorOptions | None) -> IntegratorOptions:
        """``options``, or the defaults for None."""
        if options is None:
            return _default_options() if cls is IntegratorOptions else cls()
        if not isinstance(options, cls):
            raise ValueError(
                f"options must be an IntegratorOptions (e.g. IntegratorOptions(rtol=1e-8)), got {options!r}"
            )
        return options


@functools.cache
def _default_options() -> IntegratorOptions:
    # made and checked once: the options are an immutable value
    return IntegratorOptions()


@dataclass(frozen=True)
class Execution:
    """How a sweep runs and is cached; it never changes the results.

    Parameters
    ----------
    workers : int or executor, optional
        None or 1: this thread; an int: that many threads (the compiled call releases the GIL);
        or an executor with ``submit(fn, *args)``, such as a
        ``concurrent.futures.ProcessPoolExecutor`` or a dask ``distributed.Client`` [-].
    cache_dir : path, optional
        The chunk cache; default ``rocking.sweep.default_cache_dir()``.
    use_cache : bool
        Read and write the cache (False computes everything and stores nothing).
    chunk_size : int, optional
        Cases per compiled call and per cache file [-]; default ``sweep.default_chunk_size``,
        which depends on the number of cases only, so that a sweep resumed with another number
        of workers reuses its cached chunks.
    progress : bool
        Show a progress bar (tqdm).
    """

    workers: Any = None
    cache_dir: str | Path | None = None
    use_cache: bool = True
    chunk_size: int | None = None
    progress: bool = False

    def __post_init__(self) -> None:
        workers = self.workers
        if isinstance(workers, np.integer):
            object.__setattr__(self, "workers", int(workers))
            workers = int(workers)
        if isinstance(workers, bool) or (isinstance(workers, int) and workers < 1):
            raise ValueError(f"workers must be >= 1 (threads), None, or an executor, got {workers!r}")
        if workers is not None and not isinstance(workers, int) and not callable(getattr(workers, "submit", None)):
            raise ValueError(f"workers must be a number of threads or an executor with submit(), got {workers!r}")
        chunk = self.chunk_size
        if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1):
            raise ValueError(f"chunk_size must be an integer >= 1, got {chunk!r}")
        if not isinstance(self.use_cache, (bool, np.bool_)) or not isinstance(self.progress, (bool, np.bool_)):
            raise ValueError("use_cache and progress must be True or False")

    @classmethod
    def of(cls, execution: Execution | None) -> Execution:
        """``execution``, or the defaults for None."""
        if execution is None:
            return cls()
        if not isinstance(execution, cls):
            raise ValueError(f"execution must be an Execution (e.g. Execution(workers=2)), got {execution!r}")
        return execution

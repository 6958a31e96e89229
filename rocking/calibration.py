"""Calibration of a rocking model to measurements, on exact sensitivities (docs: *Sensitivities*).

:func:`calibrate` fits parameters of the structure, the impact law, the excitation or the initial
state (any name of :mod:`rocking.sensitivity`: ``restitution``, ``B``, ``zeta``, a user model's
parameter, ``initial.theta``, ...) to a measured rocking response by least squares
(SciPy's trust-region reflective solver with the parameters' natural bounds), its Jacobian the
engine's forward sensitivities through every impact: no finite differences. The measurement
is either

- a history: theta [rad] at times t [s] (a free-rocking test or a shake-table test, with the
  table's acceleration as the excitation), or
- the peaks of a free-rocking decay: the times [s] and the amplitudes |theta| [rad] of the
  successive extrema after the release, matched one to one with the model's.

The result gives the fitted values, their standard errors and confidence intervals from the
Jacobian at the optimum (s^2 (J^T J)^-1, s^2 the residual variance), the residuals and the
fitted run. With peaks, amplitudes and times are weighted by their own residual scatter
(estimated from a first fit, then fitted again), so that neither unit dominates.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .excitations import GroundAcceleration, as_excitation
from .impact import ImpactLaw

__all__ = ["Calibration", "Measurement", "calibrate"]

KINDS = ("history", "peaks")


@dataclass(frozen=True)
class Measurement:
    """A measured rocking response: theta [rad] at times t [s] (``kind="history"``), or the times
    [s] and amplitudes |theta| [rad] of the successive peaks after the release (``"peaks"``)."""

    t: np.ndarray
    theta: np.ndarray
    kind: str = "history"

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"Measurement: kind must be one of {KINDS}, got {self.kind!r}")
        t = np.asarray(self.t, dtype=float)
        theta = np.asarray(self.theta, dtype=float)
        if t.ndim != 1 or theta.shape != t.shape or len(t) < 2:
            raise ValueError(
                f"Measurement: t and theta must be 1-D arrays of one length >= 2, got {t.shape} and {theta.shape}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(theta))):
            raise ValueError("Measurement: t and theta must be finite (remove or fill the missing samples)")
        if np.any(np.diff(t) <= 0) or t[0] < 0:
            raise ValueError("Measurement: t must increase from t >= 0 [s]")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "theta", np.abs(theta) if self.kind == "peaks" else theta)

    @classmethod
    def from_csv(cls, path: str | Path, kind: str = "history") -> Measurement:
        """A measurement from a CSV file of two columns, t [s] and theta [rad], with a header
        row (its names are not read) [str or pathlib.Path]; only a regular file is read (never a
        FIFO or a device)."""
        import io
        import warnings

        from .caches import read_regular

        limit = 1 << 30
        data = read_regular(path, limit)
        if not data:
            raise ValueError(f"{path}: not a regular file with data (missing, empty, a folder or a device)")
        if len(data) >= limit:
            raise ValueError(f"{path}: larger than 1 GiB; a measurement is two columns of numbers")
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # an empty table is reported below, in one line
                table = np.loadtxt(
                    io.StringIO(data.decode("utf-8", errors="replace")), delimiter=",", skiprows=1, ndmin=2
                )
        except ValueError as exc:
            raise ValueError(f"{path}: not a CSV of two columns t [s], theta [rad] with a header row ({exc})") from None
        if table.size == 0:
            raise ValueError(f"{path}: no data rows below the header (t [s], theta [rad])")
        if table.shape[1] != 2:
            raise ValueError(f"{path}: {table.shape[1]} columns; a measurement has two, t [s] and theta [rad]")
        return cls(table[:, 0], table[:, 1], kind)


@dataclass
class Calibration:
    """The parameters fitted by :func:`calibrate`, in their own units, with their standard errors
    and covariance, the weighted residuals at the optimum (of each group: ``residual_scale`` is
    its scatter, [rad] for amplitudes and histories, [s] for peak times), the degrees of freedom
    of its intervals (of a peak fit: one group's, n - k), the fitted arguments of simulate() and
    the fitted run, and the measurement."""

    names: tuple
    values: np.ndarray
    standard_errors: np.ndarray
    covariance: np.ndarray
    residuals: np.ndarray
    residual_scale: dict
    dof: int
    arguments: dict
    response: Any
    n_runs: int
    message: str
    measured: Measurement | None = None

    def plot(self, path: str | Path | None = None) -> Any:
        """The measurement, the fitted response and the residuals (rocking.plots.response.plot_calibration)."""
        from .plots.response import plot_calibration

        return plot_calibration(self, None if path is None else str(path))

    def interval(self, level: float = 0.95) -> np.ndarray:
        """The two-sided confidence interval of each parameter at ``level`` (Student's t with
        the residual degrees of freedom), one row (low, high) per name [its unit], within the
        parameter's natural range (a restitution in [0, 1], a dimension above 0)."""
        from scipy import stats

        if not 0 < level < 1:
            raise ValueError(f"interval: level must be in (0, 1), got {level!r}")
        half = stats.t.ppf(0.5 + level / 2, self.dof) * self.standard_errors
        low, high = (np.array(side) for side in zip(*(_bounds(n, v) for n, v in zip(self.names, self.values))))
        return np.column_stack([np.maximum(self.values - half, low), np.minimum(self.values + half, high)])

    def summary(self) -> str:
        """The fit as text: each parameter, its standard error and 95 % interval."""
        lines = [f"{'parameter':>16} {'value':>12} {'std. error':>11}  95 % interval"]
        for name, value, se, (lo, hi) in zip(self.names, self.values, self.standard_errors, self.interval()):
            lines.append(f"{name:>16} {value:12.6g} {se:11.3g}  [{lo:.6g}, {hi:.6g}]")
        scatter = ", ".join(f"{k} {v:.3g}" for k, v in self.residual_scale.items())
        lines.append(f"residual scatter: {scatter}; intervals with {self.dof} degrees of freedom; {self.n_runs} runs")
        return "\n".join(lines)


def _bounds(name: str, value: float) -> tuple[float, float]:
    """The natural range of a parameter: a restitution in [0, 1], a damping ratio in [0, 1), a
    positive dimension > 0, an initial state or a phase anywhere."""
    if name == "restitution":
        return 0.0, 1.0
    if name.startswith("initial.") or name in ("excitation.phi", "excitation.t0"):
        return -math.inf, math.inf
    if name.split("[")[0] == "zeta":
        return 0.0, 1.0 - 1e-9
    return (0.0, math.inf) if value > 0 else (-math.inf, math.inf)


def _with(arguments: dict, names: Sequence[str], values: Sequence[float] | np.ndarray) -> dict:
    """simulate()'s arguments with each name set to its value (by the objects' own constructors)."""
    from .sensitivity import _initial_names, _parameter

    args = dict(arguments)
    for name, value in zip(names, values):
        value = float(value)
        if name == "restitution":
            args["impact"] = dataclasses.replace(ImpactLaw.of(args["impact"]), restitution=value)
        elif name.startswith("initial."):
            from .simulate import _prepare

            entries = _initial_names(_prepare(**args))
            start = np.zeros(len(entries)) if args["initial"] is None else np.array(args["initial"], dtype=float)
            start[entries.index(name[len("initial.") :])] = value
            args["initial"] = start
        elif name == "excitation.scale":  # a factor on the record given
            record = arguments["excitation"]
            args["excitation"] = GroundAcceleration(record.t, record.a * value, name=record.name)
        elif name.startswith("excitation."):
            _, make = _parameter(args["excitation"], name[len("excitation.") :], "the excitation")
            args["excitation"] = make(value)
        else:
            _, make = _parameter(args["structure"], name, "the structure")
            args["structure"] = make(value)
    return args


def _value(arguments: dict, name: str) -> float:
    """The current value of ``name`` in simulate()'s arguments [its unit]."""
    from .sensitivity import _initial_names, _parameter
    from .simulate import _prepare

    if name == "restitution":  # the law takes one: seeds_for checked the names first
        return float(ImpactLaw.of(arguments["impact"]).restitution or 0.0)
    if name.startswith("initial."):
        entries = _initial_names(_prepare(**arguments))
        entry = name[len("initial.") :]
        if entry not in entries:
            raise ValueError(f"calibrate: the initial state's entries are {entries}, got {name!r}")
        return 0.0 if arguments["initial"] is None else float(arguments["initial"][entries.index(entry)])
    if name.startswith("excitation."):
        if arguments["excitation"] is None:
            raise ValueError(f"calibrate: {name} names the excitation, and there is none")
        if name == "excitation.scale":
            return 1.0
        return _parameter(arguments["excitation"], name[len("excitation.") :], "the excitation")[0]
    return _parameter(arguments["structure"], name, "the structure")[0]


def _check_start(response: Any, measured: Measurement, t_end: float) -> None:
    """ValueError where the starting model cannot be fitted: it overturns at once, or (peaks)
    it has none to match before t_end."""
    if measured.kind == "history":
        if response.overturned and response.t_overturn < measured.t[len(measured.t) // 10]:
            raise ValueError(
                f"calibrate: the starting model overturns at t = {response.t_overturn:.6g} s, early in the "
                "measurement: start from other values"
            )
        return
    peaks = response.peaks[1]
    if len(peaks) == 0:
        why = (
            f"it overturns at t = {response.t_overturn:.6g} s"
            if response.overturned
            else "it does not rock (give the release with initial=, or another excitation)"
            if not response.events
            else f"it stops rocking before t_end = {t_end:.6g} s"
        )
        raise ValueError(f"calibrate: the starting model has no peaks to match: {why}; start from other values")


def calibrate(
    structure: Any,
    measured: Measurement,
    fit: Sequence[str] | str,
    *,
    excitation: Any = None,
    impact: ImpactLaw | str = "rigid",
    initial: Sequence[float] | None = None,
    t_end: float | None = None,
    options: Any = None,
    max_runs: int = 200,
) -> Calibration:
    """Fit the parameters ``fit`` of a structure to a measured rocking response.

    Parameters
    ----------
    structure : a structure (rocking.structures, a tower, a user model's)
        The model with its starting values of the parameters fitted and the fixed values of the
        others.
    measured : Measurement
        theta(t) (``kind="history"``) or the peaks of a free-rocking decay (``"peaks"``).
    fit : sequence of str or str
        The names to fit (rocking.sensitivity; a comma-separated str is split).
    excitation : optional
        The table's acceleration of a forced test (a Record or Excitation); None: free rocking.
        (The measured peaks of a free-rocking test are those after the release.)
    impact : ImpactLaw or str
        The impact law, with its starting restitution where ``restitution`` is fitted.
    initial : sequence of float, optional
        The initial state (simulate()'s ``initial``), with the starting values of the entries fitted.
    t_end : float, optional
        End of each run [s]; default: the last measured time plus 10 % (peaks: twice the span).
    options : IntegratorOptions, optional
        The integration's tolerances (default rtol = 1e-10: the fit's own error must not show).
    max_runs : int
        The most runs the solver may take [-].

    Returns
    -------
    Calibration

    Raises
    ------
    ValueError for bad input, or a fit that does not converge (the message says why).
    """
    from scipy.optimize import least_squares

    from .options import IntegratorOptions
    from .sensitivity import seeds_for
    from .simulate import _prepare, simulate

    if not isinstance(measured, Measurement):
        raise ValueError(
            f"calibrate: measured must be a rocking.calibration.Measurement, got {type(measured).__name__}"
        )
    names = tuple(n.strip() for n in fit.split(",") if n.strip()) if isinstance(fit, str) else tuple(fit)
    if not names:
        raise ValueError("calibrate: name at least one parameter to fit")
    options = IntegratorOptions(rtol=1e-10) if options is None else options
    if t_end is None:
        span = measured.t[-1] - measured.t[0]
        t_end = measured.t[-1] * 1.1 if measured.kind == "history" else measured.t[-1] + span
    elif not t_end > measured.t[-1]:
        raise ValueError(f"calibrate: t_end = {t_end!r} s must be after the last measured time, {measured.t[-1]:.6g} s")
    if measured.kind == "peaks" and len(measured.t) <= len(names):
        raise ValueError(
            f"calibrate: {len(measured.t)} peaks cannot fit {len(names)} parameters with a scatter to spare; "
            "measure more peaks or fit fewer parameters"
        )
    if excitation is not None:
        excitation = as_excitation(excitation)
    arguments = dict(
        structure=structure,
        excitation=excitation,
        t_end=t_end,
        impact=impact,
        options=options,
        initial=initial,
        vertical=None,
    )
    seeds_for(names, _prepare, arguments)  # the names checked before any run
    start = np.array([_value(arguments, n) for n in names])
    lower, upper = (np.array(side) for side in zip(*(_bounds(n, v) for n, v in zip(names, start))))
    n_measured = len(measured.t)
    runs = {"n": 0}
    cache: dict[bytes, tuple[np.ndarray, np.ndarray, Any]] = {}
    weights = {"amplitude": 1.0, "time": 1.0}

    def model(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, Any]:
        key = np.asarray(x, dtype=float).tobytes()
        if key in cache:
            return cache[key]
        args = _with(arguments, names, x)
        runs["n"] += 1
        if measured.kind == "history":
            response = simulate(**args, t_eval=measured.t, sensitivities=list(names))
            # a trial point that overturns before the end: the rest of the run lies at its last
            # angle (no derivative there), which steers the solver back
            filled = len(response.t)
            theta = np.full(n_measured, response.theta[-1] if filled else 0.0)
            theta[:filled] = response.theta
            residual = theta - measured.theta
            jac = np.zeros((n_measured, len(names)))
            for j, n in enumerate(names):
                jac[:filled, j] = response.sensitivity_history(n)["theta"]
        else:
            response = simulate(**args, sensitivities=list(names))
            t_peaks, peaks = response.peaks
            found = min(len(peaks), n_measured)
            # a trial point whose rocking dies out sooner has fewer peaks: the missing ones count as
            # amplitude 0 at t_end (no derivative), which steers the solver back
            amplitude, at = np.zeros(n_measured), np.full(n_measured, float(t_end))
            amplitude[:found], at[:found] = np.abs(peaks[:found]), t_peaks[:found]
            residual = np.concatenate(
                [(amplitude - measured.theta) / weights["amplitude"], (at - measured.t) / weights["time"]]
            )
            sign = np.sign(peaks[:found])
            jac = np.zeros((2 * n_measured, len(names)))
            for j, n in enumerate(names):
                jac[:found, j] = sign * response.sensitivity("peaks", n)[:found] / weights["amplitude"]
                jac[n_measured : n_measured + found, j] = response.sensitivity("peaks.t", n)[:found] / weights["time"]
        if not (np.all(np.isfinite(residual)) and np.all(np.isfinite(jac))):
            reasons = {
                response.sensitivity_reason("peaks" if measured.kind == "peaks" else "events.t", n) for n in names
            }
            raise ValueError(f"calibrate: no derivative at {dict(zip(names, x))}: {'; '.join(r for r in reasons if r)}")
        cache[key] = (residual, jac, response)
        return cache[key]

    def residuals(x: np.ndarray) -> np.ndarray:
        return model(x)[0]

    def jacobian(x: np.ndarray) -> np.ndarray:
        return model(x)[1]

    def solve(x0: np.ndarray) -> Any:
        cache.clear()
        return least_squares(
            residuals,
            x0,
            jac=jacobian,
            bounds=(lower, upper),
            method="trf",
            x_scale="jac",
            xtol=1e-14,
            ftol=1e-14,
            gtol=1e-14,
            max_nfev=max_runs,
        )

    _check_start(model(start)[2], measured, t_end)
    result = solve(start)
    if measured.kind == "peaks":  # weight amplitudes and times by their own scatter, and fit again
        r = result.fun
        n = n_measured
        dof_each = max(n - len(names) / 2, 1.0)
        weights["amplitude"] = max(math.sqrt(float(r[:n] @ r[:n]) / dof_each), 1e-12)
        weights["time"] = max(math.sqrt(float(r[n:] @ r[n:]) / dof_each), 1e-12)
        result = solve(result.x)
    if result.status <= 0:
        raise ValueError(f"calibrate: the fit did not converge ({result.message}) after {runs['n']} runs")
    residual, jac, response = model(result.x)
    dof = len(residual) - len(names)
    # peaks: each group's scatter is estimated from its own residuals, so an interval has the
    # degrees of freedom of one group (Student's t of n - k, not of 2 n - k)
    interval_dof = n_measured - len(names) if measured.kind == "peaks" else dof
    if dof < 1 or interval_dof < 1:
        raise ValueError(
            f"calibrate: {len(residual)} residuals cannot fit {len(names)} parameters with a scatter to spare"
        )
    s2 = float(residual @ residual) / dof
    # the parameters this measurement cannot tell apart: a (near) null direction of J, judged on
    # J's columns scaled to unit length (so that units do not decide)
    norms = np.linalg.norm(jac, axis=0)
    singular = np.linalg.svd(jac / np.where(norms > 0, norms, 1.0), compute_uv=False)
    if not np.all(norms > 0) or singular[-1] < 1e-8 * singular[0]:
        raise ValueError(
            f"calibrate: this measurement cannot tell the parameters {list(names)} apart (their effects on it "
            "are proportional, or one has none): fit fewer of them"
        )
    covariance = s2 * np.linalg.inv(jac.T @ jac)
    if measured.kind == "peaks":
        scale = {"amplitude [rad]": weights["amplitude"] * math.sqrt(s2), "time [s]": weights["time"] * math.sqrt(s2)}
    else:
        scale = {"theta [rad]": math.sqrt(s2)}
    return Calibration(
        names=names,
        values=np.array(result.x, dtype=float),
        standard_errors=np.sqrt(np.diag(covariance)),
        covariance=covariance,
        residuals=residual,
        residual_scale=scale,
        dof=interval_dof,
        arguments=_with(arguments, names, result.x),
        response=response,
        n_runs=runs["n"],
        message=str(result.message),
        measured=measured,
    )

"""The response history of :func:`rocking.simulate` (the paper's Fig. 2)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .base import panel_letters, save, shorten, subplots

if TYPE_CHECKING:
    from pathlib import Path

    from matplotlib.figure import Figure

    from .._types import ResponseLike

__all__ = ["plot_calibration", "plot_response"]


def _ground_acceleration_samples(response):
    """(t [s], ground acceleration [m/s^2]) to draw: a record's own samples, or an analytic
    excitation evaluated finely enough to show its peaks (at least 20 points a period of p
    and 4000 over the history)."""
    excitation = response.excitation
    t_end = float(response.t[-1]) if len(response.t) else 0.0
    if excitation is None:
        return np.array([0.0, t_end]), np.zeros(2)
    samples = getattr(excitation, "t", None)
    if samples is not None and getattr(excitation, "a", None) is not None:
        return np.asarray(samples, dtype=float), np.asarray(excitation.a, dtype=float)
    stop = max(t_end, float(getattr(excitation, "end", t_end) or t_end))
    omega = float(getattr(excitation, "omega", 0.0) or 0.0)
    n = max(4000, int(40 * stop * max(omega, response.structure.p) / (2 * math.pi)) + 1)
    t = np.linspace(0.0, stop, min(n, 200_000))
    return t, np.asarray(excitation.acceleration(t), dtype=float)


def _structure_title(structure, terms):
    """The model's name and the parameters it has: p and alpha where it rocks, omega_n and zeta
    where it has one of each (the flexible structure, the linear oscillator)."""
    s = structure
    parts = [rf"$p$ = {s.p:.3g} rad/s", rf"$\alpha$ = {terms.alpha:.3g} rad"] if terms.alpha is not None else []
    omega_n, zeta = getattr(s, "omega_n", None), getattr(s, "zeta", None)
    if omega_n is not None and zeta is not None and np.ndim(omega_n) == 0 and np.ndim(zeta) == 0:
        parts += [rf"$\omega_n$ = {s.omega_n:.3g} rad/s", rf"$\zeta$ = {s.zeta:.3g}"]
    n_masses = getattr(s, "n_masses", None)
    if n_masses is not None and n_masses > 1:
        parts.insert(0, f"{n_masses} masses")
    return f"{terms.name}: " + ", ".join(parts)


#: The most coordinates drawn one to a row; more share one row per unit, with a legend.
MAX_COORDINATE_ROWS = 6


def _coordinate_panels(response: Any, terms: Any) -> list[tuple[str, str, list]]:
    """The panels of the coordinates beside theta, as (ylabel, title, [(values, scale, label)]):
    one row per coordinate with its own symbol and unit (the shipped models' u, a tower's u_1,
    u_2, ... in mm; a user model's coordinates by their names and docs, lengths in mm and angles
    in mrad); beyond :data:`MAX_COORDINATE_ROWS` coordinates, one row per unit."""
    n_coordinates = len(terms.spec["state"]) // 2 - (terms.spec["theta_index"] is not None)
    if n_coordinates == 0:
        return []
    u = np.atleast_2d(np.asarray(response.u, dtype=float))
    if terms.coordinates is None:
        names = ["$u$"] if len(u) == 1 else [f"$u_{{{i + 1}}}$" for i in range(len(u))]
        described = [
            (name, "m", "deformation" if len(u) == 1 else f"deformation of mass {i + 1}")
            for i, name in enumerate(names)
        ]
    else:
        import sympy

        # a user model's own names, typeset as SymPy writes them (x_d -> $x_{d}$, psi -> $\\psi$)
        described = [(f"${sympy.latex(sympy.Symbol(name))}$", unit, doc) for name, unit, doc in terms.coordinates]
    shown = {"m": "[mm]", "rad": "[mrad]"}
    if len(described) <= MAX_COORDINATE_ROWS:
        return [
            (f"{name} {shown[unit]}", shorten(doc, 60), [(row, 1000.0, None)])
            for row, (name, unit, doc) in zip(u, described)
        ]
    groups: dict[str, list] = {}
    for row, (name, unit, _doc) in zip(u, described):
        groups.setdefault(unit, []).append((row, 1000.0, name))
    return [(shown[unit], "deformations" if unit == "m" else "coordinates", curves) for unit, curves in groups.items()]


def plot_response(
    response: ResponseLike, path: str | Path | None = None, title: str | None = None, *, dpi: float | None = None
) -> Figure:
    """The ground acceleration [g], theta/alpha [-] and (flexible model) u [mm] against t [s],
    as in the paper's Fig. 2 (its 1st, 3rd and 4th rows).

    The ground acceleration is drawn from the record's own samples (or the analytic pulse), so
    its plotted peak is the record's PGA. The dashed lines theta = +-alpha are labelled; an
    overturning is marked inside the axes at its time.

    Parameters
    ----------
    response : rocking.simulate.Response
        The simulated history: t [s], theta [rad], u [m] and the excitation.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix: .png, .pdf, .svg, ...);
        None returns it unsaved.
    title : str, optional
        The figure's title; default the structure and the peak theta_max/alpha [-].
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    r = response
    s: Any = r.structure  # Response.structure is typed object: any of the structures
    terms = s.model_terms()
    rocking_model = terms.alpha is not None
    panels = _coordinate_panels(r, terms)
    rows = 1 + rocking_model + len(panels)
    fig, axes = subplots(rows, 1, figsize=(7.0, 1.6 + 1.7 * rows), sharex=True, squeeze=False)
    axes = axes[:, 0]
    t_ground, a_ground = _ground_acceleration_samples(r)
    t_stop = max(float(r.t[-1]) if len(r.t) else 0.0, r.t_overturn if r.overturned else 0.0)
    ax = axes[0]
    ax.plot(t_ground, a_ground / s.g, color="0.3", lw=0.7)
    ax.set_ylabel(r"$\ddot u_g$ [g]")
    ax.set_title("ground acceleration", fontsize=9)
    row = 1
    if rocking_model:
        ax = axes[row]
        ax.plot(r.t, r.theta / r.alpha, color="C0", lw=1.0)
        ax.axhline(0, color="0.6", lw=0.5)
        for level in (-1, 1):
            ax.axhline(level, color="C3", lw=0.6, ls="--")
        # labelled at the left, where the history has not yet left them (an overturn is marked at the right)
        ax.text(
            0.005,
            1,
            r"$\theta = +\alpha$",
            transform=ax.get_yaxis_transform(),
            ha="left",
            va="bottom",
            fontsize=7,
            color="C3",
        )
        ax.text(
            0.005,
            -1,
            r"$\theta = -\alpha$",
            transform=ax.get_yaxis_transform(),
            ha="left",
            va="top",
            fontsize=7,
            color="C3",
        )
        low, high = ax.get_ylim()
        ax.set_ylim(min(low, -1.25), max(high, 1.25))
        ax.set_ylabel(r"$\theta/\alpha$ [-]")
        ax.set_title("rotation", fontsize=9)
        if r.overturned:
            ax.axvline(r.t_overturn, color="C3", lw=0.8)
            ax.text(
                r.t_overturn,
                0.5,
                f"overturned at $t$ = {r.t_overturn:.3g} s ",
                color="C3",
                va="center",
                ha="right",
                fontsize=8,
                transform=ax.get_xaxis_transform(),
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
            )
        row += 1
    for ylabel, panel_title, curves in panels:
        ax = axes[row]
        for k, (values, scale, label) in enumerate(curves):
            ax.plot(r.t, values * scale, color=f"C{1 + k}", lw=1.0, label=label)
        if len(curves) > 1:
            ax.legend(fontsize=7, loc="upper right")
        ax.set_ylabel(ylabel)
        ax.set_title(panel_title, fontsize=9)
        row += 1
    axes[-1].set_xlabel(r"$t$ [s]")
    for ax in axes:
        ax.grid(True, lw=0.3, alpha=0.5)
    if t_stop > 0:
        axes[-1].set_xlim(0, t_stop * (1.02 if r.overturned else 1.0))
    if len(axes) > 1:
        panel_letters(axes)
    if title is None:
        title = _structure_title(s, terms)
        if rocking_model and r.overturned:  # no rocking amplitude: the angle reached is the overturning one
            title += "\n" + f"overturned at $t$ = {r.t_overturn:.3g} s, {r.impact_law} impact law"
        elif rocking_model:
            title += "\n" + rf"$\theta_{{max}}/\alpha$ = {r.theta_max_over_alpha:.3f}, {r.impact_law} impact law"
    fig.suptitle(title, fontsize=9)
    return save(fig, path, dpi)


def plot_calibration(fit: Any, path: str | None = None) -> Any:
    """The measurement a :func:`rocking.calibration.calibrate` fit was made to, the fitted
    response, and the residuals.

    Parameters
    ----------
    fit : rocking.calibration.Calibration
        The fit (it keeps its measurement and its fitted run).
    path : str, optional
        Where to save the figure (its format by the suffix).

    Returns
    -------
    matplotlib.figure.Figure
        (a) the measured and fitted theta(t), or peaks |theta| against t [s]; (b) the residuals
        [rad] against t [s] or the peak's number.
    """
    measured, response = fit.measured, fit.response
    fig, (ax1, ax2) = subplots(1, 2, figsize=(10, 3.8))
    if measured.kind == "peaks":
        t_fit, peaks = response.peaks
        n = min(len(measured.t), len(peaks))
        ax1.plot(measured.t, measured.theta, "o", color="tab:blue", ms=5, label="measured")
        ax1.plot(t_fit[:n], np.abs(peaks[:n]), "-", color="0.2", lw=1, label="fitted")
        ax1.set_ylabel(r"peak $|\theta|$ [rad]")
        ax2.plot(np.arange(1, n + 1), np.abs(peaks[:n]) - measured.theta[:n], "o", color="tab:red", ms=5)
        ax2.set_xlabel("peak $N$ [-]")
        ax2.set_ylabel(r"residual of $|\theta|$ [rad]")
    else:
        ax1.plot(measured.t, measured.theta, ".", color="tab:blue", ms=3, label="measured")
        ax1.plot(response.t, response.theta, "-", color="0.2", lw=1, label="fitted")
        ax1.set_ylabel(r"$\theta$ [rad]")
        ax2.plot(measured.t, response.theta - measured.theta, ".", color="tab:red", ms=3)
        ax2.set_xlabel("time $t$ [s]")
        ax2.set_ylabel(r"residual of $\theta$ [rad]")
    ax1.set_xlabel("time $t$ [s]")
    ax1.set_title("The measurement and the fit")
    ax1.legend(loc="upper right")
    ax2.axhline(0.0, color="0.5", lw=0.8)
    ax2.set_title("The residuals")
    panel_letters([ax1, ax2])
    return save(fig, path)

"""Figures of an incremental dynamic analysis (issue 28): the IDA curves with their
resurrections, and the fragility curves with the stripes they are fitted to."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

from .base import legend_below, panel_letters, save, subplots

if TYPE_CHECKING:
    from pathlib import Path

    from matplotlib.figure import Figure

__all__ = ["plot_ida", "plot_fragility"]

#: Where an overturned run is drawn on the demand axis [-]: beyond the cap theta_max/alpha = 1.
OVERTURNED_AT = 1.3


def _state_label(state: Any) -> str:
    return "overturning" if isinstance(state, str) else rf"$\theta_{{max}}/\alpha \geq$ {state:g}"


def plot_ida(result: Any, path: str | Path | None = None, *, stripes: int = 24, dpi: float | None = None) -> Figure:
    """(a) Each record's IDA curve, the intensity [its unit] against theta_max/alpha [-], its
    overturned runs in a column beyond the cap (a curve that leaves it again resurrects); (b)
    the fragility curve of every damage state, fitted (lognormal, maximum likelihood) to the
    fractions of records that exceed it at ``stripes`` intensities, drawn as points.

    Parameters
    ----------
    result : rocking.ida.IDAResult
        An IDA.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    stripes : int
        Intensities at which the curves are read for the fragility fits [-].
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D

    fig, (left, right) = subplots(1, 2, figsize=(10.0, 4.6))
    unit_label = result.measure.label
    for curve in result.usable:
        t = curve.trace
        keep = ~t.failed
        over = t.overturned[keep]
        y = curve.im[keep]
        # the curve through the runs that stood (broken where it overturned: a curve that goes
        # on above its crosses resurrects), the overturned runs as crosses in their column
        x = np.where(over, np.nan, np.minimum(t.demand[keep], 1.15))
        left.plot(x, y, color="0.45", lw=0.7, alpha=0.8)
        left.plot(np.full(over.sum(), OVERTURNED_AT), y[over], ls="none", marker="x", ms=3, color="C3", mew=0.6)
    left.axvspan(1.2, 1.4, color="C3", alpha=0.08, lw=0)
    left.axvline(1.0, color="0.3", lw=0.6, ls="--")
    left.set(
        xlim=(0, 1.4),
        ylim=result.im_range,
        yscale="log",
        xlabel=r"$\theta_{max}/\alpha$ [-]",
        ylabel=unit_label,
    )
    left.set_xticks([0, 0.25, 0.5, 0.75, 1.0, OVERTURNED_AT], ["0", "0.25", "0.5", "0.75", "1", "over-\nturned"])
    left.set_title(f"IDA curves of {len(result.curves)} records", fontsize=9)
    low, high = result.im_range
    im = np.geomspace(low, high, int(stripes))
    fine = np.geomspace(low, high, 300)
    handles = [Line2D([], [], color="0.45", lw=0.7, label="one record's IDA curve (broken where it overturned)")]
    if any(c.trace.overturned.any() for c in result.curves):
        handles.append(Line2D([], [], ls="none", marker="x", color="C3", label="overturned run"))
    handles.append(
        Line2D([], [], ls="none", marker="o", ms=3, color="0.3", label="share of the records exceeding, per stripe")
    )
    unit = "-" if result.measure.unit == "1" else result.measure.unit
    for k, state in enumerate(result.states):
        colour = f"C{k}"
        fraction = result.exceeded(state, im).mean(axis=0)
        right.plot(im, fraction, ls="none", marker="o", ms=3, color=colour)
        try:
            fitted = result.fragility(state, stripes=stripes)
        except ValueError:  # no exceedance, every one, or a split too clean for a finite beta
            continue  # its points are drawn; no curve to list
        right.plot(fine, fitted.probability(fine), color=colour, lw=1.2)
        handles.append(
            Line2D(
                [],
                [],
                color=colour,
                lw=1.2,
                label=f"{_state_label(state)}: median {fitted.median:.3g} [{unit}], " + rf"$\beta$ = {fitted.beta:.2f}",
            )
        )
    right.set(
        xscale="log",
        xlim=result.im_range,
        ylim=(-0.02, 1.02),
        xlabel=unit_label,
        ylabel="probability of exceedance [-]",
    )
    right.set_title("fragility: the stripes (points) and the lognormal fit", fontsize=9)
    for axis in (left.yaxis, right.xaxis):
        _plain_log_axis(axis)
    for ax in (left, right):
        ax.grid(True, lw=0.3, alpha=0.5)
    panel_letters([left, right])
    fig.suptitle(f"{result.structure.split('(')[0]}, {result.impact} impact law, {result.n_runs} runs", fontsize=9)
    legend_below(fig, handles, max_columns=2)
    return save(fig, path, dpi)


def plot_fragility(
    fragility: Any,
    path: str | Path | None = None,
    *,
    im_label: str = "intensity [its unit]",
    level: float | None = 0.95,
    title: str | None = None,
    dpi: float | None = None,
) -> Figure:
    """A fragility curve with its data: the share of analyses that exceeded at each intensity
    (points, their area by the number of analyses), the fit, and the curves at the ends of the
    median's confidence interval (beta held; the lognormal only).

    Parameters
    ----------
    fragility : rocking.fragility.Fragility
        The fit (:func:`rocking.fragility.fit_fragility`).
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    im_label : str
        The intensity axis' label, with its unit in brackets.
    level : float or None
        The confidence level of the interval drawn [-]; None draws none (stripes of one IDA
        are not independent analyses: no interval from them).
    title : str, optional
        The axes' title; default the kind, the median and beta.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D

    fig, ax = subplots(figsize=(6.2, 4.2))
    x, n, z = fragility.intensities, fragility.trials, fragility.exceeded
    low, high = float(x.min()) / 1.5, float(x.max()) * 1.5
    fine = np.geomspace(low, high, 300)
    ax.scatter(x, z / n, s=12 + 60 * n / n.max(), color="0.3", zorder=3)
    ax.plot(fine, fragility.probability(fine), color="C0", lw=1.4)
    handles = [
        Line2D([], [], ls="none", marker="o", color="0.3", label="share exceeding (area: analyses)"),
        Line2D([], [], color="C0", lw=1.4, label=f"{fragility.kind} fit"),
    ]
    if fragility.kind == "lognormal" and level is not None:
        (m_low, m_high), _ = fragility.interval(level)
        for end in (m_low, m_high):
            at_end = dataclasses.replace(fragility, median=end)  # beta held
            ax.plot(fine, at_end.probability(fine), color="C0", lw=0.8, ls="--")
        handles.append(Line2D([], [], color="C0", lw=0.8, ls="--", label=f"median's {100 * level:g} % interval"))
    ax.set(xscale="log", xlim=(low, high), ylim=(-0.02, 1.02), xlabel=im_label, ylabel="probability of exceedance [-]")
    _plain_log_axis(ax.xaxis)
    ax.grid(True, lw=0.3, alpha=0.5)
    shift = f", shift {fragility.shift:.3g}" if fragility.kind == "shifted" else ""
    ax.set_title(
        title or f"{fragility.kind}: median {fragility.median:.3g}, " + rf"$\beta$ = {fragility.beta:.2f}{shift}",
        fontsize=9,
    )
    legend_below(fig, handles, max_columns=3)
    return save(fig, path, dpi)


def _plain_log_axis(axis):
    """A log axis labelled with plain numbers at 1, 2 and 5 of each decade, none at minor ticks
    (matplotlib's 3 x 10^-1 labels at every minor tick overlap)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    axis.set_minor_formatter(NullFormatter())

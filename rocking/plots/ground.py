"""The panel of the paper's Fig. 4: a record's velocity and acceleration with the fitted M&P wavelet."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..constants import G
from ..wavelet import mp_acceleration
from .base import panel_letters, save, shorten, subplots

if TYPE_CHECKING:
    from pathlib import Path

    from matplotlib.figure import Figure

    from ..fitting import WaveletFit
    from ..records import Record

__all__ = ["plot_wavelet_fit"]


def plot_wavelet_fit(
    record: Record,
    fit: WaveletFit,
    path: str | Path | None = None,
    *,
    span: tuple[float, float] | None = None,
    dpi: float | None = None,
) -> Figure:
    """Draw velocity (left) and acceleration (right) of `record` with `fit` and its derivative.

    Parameters
    ----------
    record : rocking.records.Record
        The ground-motion record; its velocity [m/s] and acceleration [g] are drawn in grey.
    fit : rocking.fitting.WaveletFit
        The fitted M&P wavelet; its ``.second`` pulse, if any, is drawn dashed.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (PNG, PDF, ... by suffix); None returns the
        figure unsaved.
    span : tuple of float, optional
        (t1, t2) [s] to show; default the pulse window(s) widened by its own length on
        either side, clipped to the record.
    dpi : float, optional
        Resolution of raster formats [dots per inch] (default
        :data:`rocking.plots.base.DEFAULT_DPI`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = record.time
    windows = [fit.window] + ([fit.second.window] if fit.second is not None else [])
    lo, hi = min(w[0] for w in windows), max(w[1] for w in windows)
    t1, t2 = span if span is not None else (max(t[0], lo - (hi - lo)), min(t[-1], hi + (hi - lo)))
    shown = (t >= t1) & (t <= t2)
    fig, (ax_v, ax_a) = subplots(1, 2, figsize=(10, 3.4))
    ax_v.plot(t[shown], record.velocity()[shown], color="0.6", lw=0.9, label="record")
    ax_a.plot(t[shown], record.acceleration[shown] / G, color="0.6", lw=0.6, label="record")
    pulses = [(fit, "-", "fitted M&P wavelet")]
    if fit.second is not None:
        pulses.append((fit.second, "--", "second pulse"))
    for pulse, style, label in pulses:
        params = (pulse.A, pulse.omega, pulse.gamma, pulse.phi, pulse.t0)
        ax_v.plot(t[shown], pulse.velocity(t[shown]), "k" + style, lw=1.5, label=label)
        ax_a.plot(t[shown], mp_acceleration(t[shown], *params) / G, "k" + style, lw=1.5, label=label)
    ax_v.set(xlabel=r"$t$ [s]", ylabel=r"$\dot u_g$ [m/s]", xlim=(t1, t2), title="ground velocity")
    ax_a.set(xlabel=r"$t$ [s]", ylabel=r"$\ddot u_g$ [g]", xlim=(t1, t2), title="ground acceleration")
    for ax in (ax_v, ax_a):
        ax.axhline(0, color="0.85", lw=0.5, zorder=0)
    text = (
        f"A = {fit.A:.2f} m/s, $\\omega$ = {fit.omega:.2f} rad/s\n"
        f"$\\gamma$ = {fit.gamma:.2f}, $\\phi$ = {fit.phi / math.pi:.2f}$\\pi$ rad\n"
        f"bin {fit.bin or 'outside'}, $E_p$ = {fit.Ep:.2f}, $E_{{th}}$ = {fit.Eth:.2f}"
    )
    ax_v.text(
        0.02,
        0.97,
        text,
        transform=ax_v.transAxes,
        va="top",
        fontsize=8,
        bbox=dict(boxstyle="round", fc="white", ec="0.8", alpha=0.9),
    )
    ax_a.legend(loc="upper right", fontsize=8, frameon=False)
    for ax in (ax_v, ax_a):
        ax.title.set_fontsize(9)
    panel_letters((ax_v, ax_a))
    fig.suptitle(shorten(record.name, 90), fontsize=10)
    return save(fig, path, dpi)

"""Figures of rocking spectra: the paper's Fig. 3 (with the linear oscillator's spectrum beside
it) and Figs. 7-9 (a scaled record against its fitted wavelet, dimensionless).

Ordinates are capped at theta_max/alpha = 1 as in Eq. 2; a case that overturned is marked
with a cross on the cap, one that rocked beyond alpha without overturning with an open circle,
and one that ended at free flight under vertical motion (its ordinate a lower bound) with an
upward triangle; an SDM that integrates such a case reads "SDM >= ...".
"""

from __future__ import annotations

import math
import textwrap
from typing import TYPE_CHECKING

import numpy as np

from ..constants import G
from ..wavelet import mp_acceleration
from .base import legend_below, panel_letters, readable, save, shorten, subplots

if TYPE_CHECKING:
    from collections.abc import Iterable
    from pathlib import Path

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .._types import ComparisonLike, SpectrumLike

__all__ = ["plot_rocking_spectra", "plot_record_wavelet_spectra"]


def _mark_cap(ax, x, raw, overturned, color):
    """Crosses on the cap where the structure overturned, open circles where it rocked beyond alpha."""
    beyond = (np.asarray(raw) >= 1.0) & ~overturned
    if np.any(overturned):
        ax.plot(x[overturned], np.ones(overturned.sum()), "x", color=color, ms=5, mew=1.2)
    if np.any(beyond):
        ax.plot(x[beyond], np.ones(beyond.sum()), "o", mfc="none", color=color, ms=5)


def _mark_free_flight(ax, x, capped, free_flight, color):
    """Upward triangles where a run ended at free flight: its ordinate is a lower bound."""
    if np.any(free_flight):
        ax.plot(x[free_flight], np.asarray(capped)[free_flight], "^", mfc="none", color=color, ms=5)


def _cap_legend(overturned=True, beyond=True, free_flight=False):
    """The legend entries of the cap line and of the markers drawn (a marker that no spectrum
    draws has no entry)."""
    from matplotlib.lines import Line2D

    handles = []
    if free_flight:
        handles.append(
            Line2D([], [], ls="none", marker="^", mfc="none", color="0.3", label="ended at free flight (a lower bound)")
        )
    if overturned:
        handles.append(Line2D([], [], ls="none", marker="x", color="0.3", label="overturned"))
    if beyond:
        handles.append(
            Line2D(
                [],
                [],
                ls="none",
                marker="o",
                mfc="none",
                color="0.3",
                label=r"$\theta_{max} \geq \alpha$, no overturning",
            )
        )
    handles.append(Line2D([], [], color="0.6", lw=0.6, ls="--", label=r"cap $\theta_{max}/\alpha$ = 1 (Eq. 2)"))
    return handles


def _family(spectrum):
    """(x-axis symbol, damping symbol, the structure's name) of a spectrum: omega_n and zeta for
    the paper's single-mass family, omega_1 and zeta_1 (the first mode's) for a structure of
    several modes (a tower, a user model)."""
    structure = getattr(spectrum, "structure", None)
    if structure is None:
        return r"\omega_n", r"\zeta", None
    terms = structure.model_terms()
    several = getattr(structure, "n_masses", 1) > 1 or terms.coordinates is not None
    return (r"\omega_1", r"\zeta_1", terms.name) if several else (r"\omega_n", r"\zeta", terms.name)


def plot_rocking_spectra(
    spectra: Iterable[SpectrumLike],
    path: str | Path | None = None,
    *,
    linear: bool = True,
    title: str | None = None,
    max_legend: int = 12,
    dpi: float | None = None,
) -> Figure:
    """Rocking spectra theta_max/alpha against omega_n [rad/s] (Fig. 3), the linear elastic
    oscillator's peak |u| [mm] beside them.

    Parameters
    ----------
    spectra : iterable of rocking.spectra.RockingSpectrum
        One structure geometry, several records: theta_max/alpha [-] over omega_n [rad/s].
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    linear : bool
        Draw the linear oscillator's spectrum, peak |u| [mm], in a second panel.
    title : str, optional
        The figure's title; default the structure (p [rad/s], alpha [rad], zeta [-], impact law).
    max_legend : int
        Label at most this many spectra [-] (the paper's legend is not comprehensive either).
    dpi : float, optional
        Resolution of raster formats [dots per inch] (default
        :data:`rocking.plots.base.DEFAULT_DPI`).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If ``spectra`` is empty.
    """
    spectra = list(spectra)
    if not spectra:
        raise ValueError("plot_rocking_spectra: no spectra to draw")
    ncols = 2 if linear else 1
    # room under the axes for the legend: two lines an entry, two entries a row
    legend_rows = math.ceil((min(len(spectra), max_legend) + 3) / 2)
    fig, axes = subplots(1, ncols, figsize=(5.2 * ncols, 3.8 + 0.36 * legend_rows), squeeze=False)
    ax = axes[0, 0]
    omega, zeta, name = _family(spectra[0])
    for k, s in enumerate(spectra):
        color = f"C{k % 10}"
        sdm = f"SDM {'>=' if s.sdm_is_lower_bound else '='} {s.sdm:.2f}" if s.sdm is not None else "SDM undefined"
        label = textwrap.fill(readable(f"{shorten(s.label, 84)} ({sdm})"), 48) if k < max_legend else None
        ax.plot(s.omega_n, s.capped, "-", color=color, lw=1.1, label=label)
        _mark_cap(ax, s.omega_n, s.theta_max_over_alpha, s.overturned, color)
        _mark_free_flight(ax, s.omega_n, s.capped, s.free_flight, color)
    ax.set(
        xlabel=rf"${omega}$ [rad/s]",
        ylabel=r"$\theta_{max}/\alpha$ [-]",
        ylim=(0, 1.08),
        xlim=(min(s.omega_n[0] for s in spectra), max(s.omega_n[-1] for s in spectra)),
    )
    _cap_line(ax)
    handles, _ = ax.get_legend_handles_labels()
    ax.set_title("rocking spectrum", fontsize=9)
    if linear:
        ax = axes[0, 1]
        for k, s in enumerate(spectra):
            ax.plot(s.omega_n, 1000 * s.linear(), "-", color=f"C{k % 10}", lw=1.1)
        ax.set(xlabel=rf"${omega}$ [rad/s]", ylabel=r"$\max|u|$ [mm]", yscale="log", xlim=axes[0, 0].get_xlim())
        ax.set_title(rf"linear elastic oscillator ($\zeta$ = {spectra[0].zeta:.3g})", fontsize=9)
    for a in axes.ravel():
        a.grid(True, lw=0.3, alpha=0.5)
    if linear:
        panel_letters(axes)
    drawn_overturned = any(np.any(s.overturned) for s in spectra)
    drawn_beyond = any(np.any((np.asarray(s.theta_max_over_alpha) >= 1.0) & ~s.overturned) for s in spectra)
    drawn_free_flight = any(np.any(s.free_flight) for s in spectra)
    legend_below(fig, handles + _cap_legend(drawn_overturned, drawn_beyond, drawn_free_flight), max_columns=2)
    s = spectra[0]
    default = f"$p$ = {s.p:.3g} rad/s, $\\alpha$ = {s.alpha:.3g} rad, ${zeta}$ = {s.zeta:.3g}, {s.impact} impact law"
    fig.suptitle(title or (f"{name}: {default}" if name else default), fontsize=9)
    return save(fig, path, dpi)


def _cap_line(ax):
    """The cap theta_max/alpha = 1 (Eq. 2), dashed; :func:`_cap_legend` labels it."""
    ax.axhline(1.0, color="0.6", lw=0.6, ls="--", zorder=0)


def _inset(ax, scaled):
    """The (unscaled) record's acceleration [g] around its pulse, grey, and the fitted wavelet's, black."""
    record, fit = scaled.record, scaled.fit
    factor = scaled.factor
    lo, hi = fit.window
    t = record.time
    shown = (t >= lo - 0.5 * (hi - lo)) & (t <= hi + 0.5 * (hi - lo))
    inset = ax.inset_axes([0.55, 0.75, 0.43, 0.19])  # above the cap at theta_max/alpha = 1
    inset.plot(t[shown], record.acceleration[shown] / factor / G, color="0.6", lw=0.5)
    inset.plot(t[shown], mp_acceleration(t[shown], fit.A, fit.omega, fit.gamma, fit.phi, fit.t0) / G, "k", lw=1.0)
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_title(r"$\ddot u_g$, record and wavelet", fontsize=6, pad=2)


def plot_record_wavelet_spectra(
    comparison: ComparisonLike,
    path: str | Path | None = None,
    *,
    title: str | None = None,
    ax: Axes | None = None,
    inset: bool = True,
    dpi: float | None = None,
) -> Figure:
    """Dimensionless spectra theta_max/alpha against omega_n/p of a scaled record (solid) and its
    fitted or representative wavelet (dashed), one colour per target intensity (Figs. 7-9).

    Parameters
    ----------
    comparison : rocking.comparisons.RecordWaveletSpectra
        The record's and the wavelet's theta_max/alpha [-] over omega_n/p [-], per target.
    path : str, pathlib.Path or None
        File to save the figure to [file name]; None returns it unsaved.
    title : str, optional
        The panel's title; default the record's name, alpha [rad] and zeta [-].
    ax : matplotlib.axes.Axes, optional
        Draw into these axes (to compose panels); default a new figure.
    inset : bool
        Draw the inset of the record's and the wavelet's acceleration [g] (as the paper does).
    dpi : float, optional
        Resolution of raster formats [dots per inch] (default
        :data:`rocking.plots.base.DEFAULT_DPI`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on (that of ``ax`` if given).
    """
    c = comparison
    if ax is None:
        fig, ax = subplots(figsize=(8.4, 4.2))
    else:
        fig = ax.figure  # type: ignore[assignment]  # a SubFigure's axes cannot be saved alone anyway
    x = c.omega_n_over_p
    for k, (omega_over_p, amplitude) in enumerate(c.targets):
        color = f"C{k % 10}"
        label = rf"$\omega/p$ = {omega_over_p:g}, $Ap/(g\tan\alpha)$ = {amplitude:g}"
        ax.plot(x, c.record_capped[k], "-", color=color, lw=1.2, label=label)
        ax.plot(x, c.wavelet_capped[k], "--", color=color, lw=1.2)
        _mark_cap(ax, x, c.record[k], c.record_overturned[k], color)
        _mark_cap(ax, x, c.wavelet[k], c.wavelet_overturned[k], color)
    from matplotlib.lines import Line2D

    styles = [
        Line2D([], [], color="0.3", ls="-", label="scaled record"),
        Line2D(
            [],
            [],
            color="0.3",
            ls="--",
            label=rf"M&P wavelet ($\gamma$ = {c.gamma:.2f}, "
            rf"$\phi$ = {c.phi / np.pi:.2f}$\pi$)",
        ),
    ]
    handles, _ = ax.get_legend_handles_labels()
    overturned = np.concatenate([np.ravel(c.record_overturned), np.ravel(c.wavelet_overturned)])
    beyond = np.concatenate(
        [
            np.ravel((np.asarray(c.record) >= 1.0) & ~np.asarray(c.record_overturned)),
            np.ravel((np.asarray(c.wavelet) >= 1.0) & ~np.asarray(c.wavelet_overturned)),
        ]
    )
    ax.legend(
        handles=handles + styles + _cap_legend(bool(overturned.any()), bool(beyond.any())),
        fontsize=7,
        frameon=False,
        loc="center left",
        bbox_to_anchor=(1.02, 0.5),
    )
    _cap_line(ax)
    ax.set(
        xlabel=r"$\omega_n/p$ [-]",
        ylabel=r"$\theta_{max}/\alpha$ [-]",
        ylim=(0, 1.4),
        xlim=(x[0], x[-1]),
        yticks=np.arange(0, 1.01, 0.2),
    )  # the space above 1 is the inset's
    ax.grid(True, lw=0.3, alpha=0.5)
    name = c.scaled[0].record.name if c.scaled else ""
    ax.set_title(title or f"{shorten(name, 80)}\n$\\alpha$ = {c.alpha:g} rad, $\\zeta$ = {c.zeta:g}", fontsize=8)
    if inset and c.scaled:
        _inset(ax, c.scaled[0])
    return save(fig, path, dpi)

"""Figures of the paper that no other plotting module draws: Fig. 5 (fitted pulse parameters
against the ground-motion measures), Fig. 9 (records whose wavelets predict poorly) and the
spectra rows of Figs 13 and 14 (pulse shapes at given intensities).

Each function draws on new axes and, given a path, saves the figure (format by suffix) and
closes it; it always returns the figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .base import panel_letters, pyplot, save, subplots

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from pathlib import Path

    from matplotlib.figure import Figure

    from .._types import ComparisonLike

__all__ = ["plot_pulse_regressions", "plot_record_wavelet_panels", "plot_shape_spectra"]


def plot_pulse_regressions(
    rows: Sequence[Mapping[str, Any]], slopes: Mapping[str, tuple[float, float]], path: str | Path | None = None
) -> Figure:
    """Fig. 5: fitted |A| [m/s] against PGV [m/s] and fitted omega [rad/s] against 2 pi / T_p
    [rad/s], good fits filled and the others open, with the regression lines through the origin.

    Parameters
    ----------
    rows : sequence of dict
        One per record: ``pgv`` [m/s], ``tp`` [s], ``A`` [m/s], ``omega`` [rad/s],
        ``good_fit`` [bool] and ``record``.
    slopes : dict
        ``{"A/PGV": (good, all), "omega/(2 pi/T_p)": (good, all)}``: the slopes [-] of the
        lines through the good fits and through all.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot(path)
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.0), constrained_layout=True)
    good = np.array([r["good_fit"] for r in rows], dtype=bool)
    panels = (
        (np.array([r["pgv"] for r in rows]), np.abs([r["A"] for r in rows]), "A/PGV", "PGV [m/s]", r"$|A|$ [m/s]"),
        (
            2 * np.pi / np.array([r["tp"] for r in rows]),
            np.array([r["omega"] for r in rows]),
            "omega/(2 pi/T_p)",
            r"$2\pi/T_p$ [rad/s]",
            r"$\omega$ [rad/s]",
        ),
    )
    for ax, (x, y, key, xlabel, ylabel) in zip(axes, panels):
        ax.plot(x[good], y[good], "ko", ms=5, label="good fit ($E_p < 0.15$, $E_{th} > 0.6$)")
        ax.plot(x[~good], y[~good], "o", mfc="none", color="0.4", ms=5, label="other fits")
        top = 1.1 * max(x.max(), y.max())
        line = np.array([0.0, top])
        slope_good, slope_all = slopes[key]
        ax.plot(line, slope_good * line, "k-", lw=1, label=f"good fits: slope {slope_good:.2f}")
        ax.plot(line, slope_all * line, "k--", lw=0.8, label=f"all: slope {slope_all:.2f}")
        ax.plot(line, line, color="0.75", lw=0.6, zorder=0)
        ax.set(xlim=(0, top), ylim=(0, top), xlabel=xlabel, ylabel=ylabel, aspect="equal")
        ax.legend(fontsize=7, frameon=False, loc="upper left")
        ax.grid(True, lw=0.3, alpha=0.5)
    panel_letters(axes)
    if path is not None:
        fig.savefig(path, dpi=130)
        plt.close(fig)
    return fig


def plot_record_wavelet_panels(
    comparisons: Sequence[ComparisonLike], titles: Sequence[str], path: str | Path | None = None
) -> Figure:
    """Fig. 9: several scaled records against their fitted wavelets, one panel each
    (each panel as :func:`rocking.plots.spectra.plot_record_wavelet_spectra`).

    Parameters
    ----------
    comparisons : sequence of rocking.comparisons.RecordWaveletSpectra
        One per panel: theta_max/alpha [-] of the record and the wavelet over omega_n/p [-].
    titles : sequence of str
        One title per panel.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .spectra import plot_record_wavelet_spectra

    plt = pyplot(path)
    rows = (len(comparisons) + 1) // 2
    fig, axes = plt.subplots(rows, 2, figsize=(13.0, 3.4 * rows), constrained_layout=True, squeeze=False)
    for ax, comparison, title in zip(axes.ravel(), comparisons, titles):
        plot_record_wavelet_spectra(comparison, ax=ax, title=title)
    for ax in axes.ravel()[len(comparisons) :]:
        ax.set_visible(False)
    panel_letters(axes.ravel()[: len(comparisons)])
    if path is not None:
        fig.savefig(path, dpi=110)
        plt.close(fig)
    return fig


def plot_shape_spectra(
    datasets: Sequence[Any],
    labels: Sequence[str],
    intensities: Sequence[tuple[float, float]],
    path: str | Path | None = None,
) -> Figure:
    """The spectra rows of Figs 13 and 14: theta_max/alpha [-] over omega_n/p [-] of several
    pulse shapes at given intensities, one panel per intensity, with panel letters.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset
        Datasets of :func:`rocking.maps.sdm_map` (their ``demand`` over omega_n_over_p,
        omega_over_p and amplitude), one per shape.
    labels : sequence of str
        The legend's name of each shape.
    intensities : sequence of (float, float)
        (omega/p [-], A p/(g tan alpha) [-]) of each panel, points of the maps' grid.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = subplots(1, len(intensities), figsize=(5.2 * len(intensities), 3.6), squeeze=False)
    axes = axes[0]
    for ax, (w, a) in zip(axes, intensities):
        for ds, label in zip(datasets, labels):
            spectrum = ds["demand"].sel(omega_over_p=w, amplitude=a)
            ax.plot(spectrum["omega_n_over_p"], spectrum, lw=1.0, label=label)
        ax.set(xlabel=r"$\omega_n/p$ [-]", ylabel=r"$\theta_{max}/\alpha$ [-]", ylim=(0, 1.05))
        ax.set_title(rf"$\omega/p$ = {w:.3g}, $Ap/(g\tan\alpha)$ = {a:.3g}", fontsize=9)
        ax.grid(True, lw=0.3, alpha=0.5)
    axes[0].legend(fontsize=7, frameon=False)
    panel_letters(axes)
    return save(fig, path, 110)

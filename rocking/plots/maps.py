"""Figures of the demand maps and of the probability of exceedance (paper Figs 10, 12, 15-18).

Every map has omega/p [-] on x and A p/(g tan alpha) [-] on y, drawn as labelled black contour
lines over light grey fills, with Fig. 10's regions optionally overlaid: the sensitive rocking
region omega/p < 4 (left of a dashed line) and the sensitive uplift region below the dotted
curve A omega/(g tan alpha) = 1.25 (hatched). Each function draws on new axes and, given a
path, saves the figure (format by suffix; ``dpi`` [dots per inch] for raster formats); it
always returns the figure. Each map has a colorbar of its filled levels; a demand map marks
with small crosses the grid points where the structure overturned. A map under a vertical
ratio marks with small open triangles the grid points whose value is a lower bound (a run there
ended at free flight: its ``free_flight``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.text import Text

from .. import bins, maps
from .base import _renderer, legend_below, panel_letters, readable, save, shorten, subplots

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    import xarray as xr
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "plot_demand_map",
    "plot_bin_statistics",
    "plot_mad",
    "plot_sdm_map",
    "plot_sdm_maps",
    "plot_exceedance",
    "plot_bin_probabilities",
    "add_sensitivity_overlay",
    "region_key",
    "DEMAND_LEVELS",
    "MAD_LEVELS",
    "PROBABILITY_LEVELS",
    "SDM_LEVELS",
]

#: Contour levels of theta_max/alpha [-] (the paper singles out 0.9 in Sect. 4.1.3).
DEMAND_LEVELS = (0.05, 0.1, 0.25, 0.5, 0.75, 0.9)
#: Unequally spaced MAD levels [-], as Fig. 16 (values reach 0.4 in the sensitive region).
MAD_LEVELS = (0.01, 0.025, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4)
#: Contour levels of the SDM [-] (Figs 12-14).
SDM_LEVELS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
#: Exceedance probability levels [-] of Fig. 18.
PROBABILITY_LEVELS = (0.1, 0.25, 0.5, 0.75, 0.9)

_XLABEL = r"$\omega/p$ [-]"
_YLABEL = r"$Ap/(g\tan\alpha)$ [-]"


def add_sensitivity_overlay(
    ax: Axes, omega_over_p: Sequence[float] | np.ndarray, amplitude: Sequence[float] | np.ndarray, labels: bool = True
) -> list[Any]:
    """Fig. 10's regions on a map's axes: omega/p < 4 (dashed border) and below
    A omega/(g tan alpha) = 1.25 (dotted border, hatched).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The map's axes; their y limits become the amplitude grid's.
    omega_over_p : sequence of float or numpy.ndarray
        The map's grid of omega/p [-] (its extremes bound the overlay).
    amplitude : sequence of float or numpy.ndarray
        The map's grid of A p/(g tan alpha) [-] (its extremes bound the overlay).
    labels : bool
        Name the regions (sensitive rocking, reliable, sensitive uplift) on the axes; without
        them, :func:`region_key` explains the borders in a legend.

    Returns
    -------
    list of matplotlib.artist.Artist
        The two borders drawn (the lines labels must avoid).
    """
    w = np.linspace(min(omega_over_p), max(omega_over_p), 200)
    top = maps.sensitive_uplift_curve(w)
    a_lo, a_hi = min(amplitude), max(amplitude)
    borders = [
        ax.axvline(maps.SENSITIVE_FREQUENCY, color="k", ls="--", lw=1.2),
        *ax.plot(w, top, color="k", ls=":", lw=1.5),
    ]
    ax.fill_between(w, a_lo, np.clip(top, a_lo, a_hi), facecolor="none", edgecolor="0.6", hatch="//", lw=0)
    if labels:
        style: dict[str, Any] = dict(
            fontsize=7,
            ha="center",
            va="center",
            color="0.15",
            bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8),
        )
        ax.text(0.5 * (min(w) + maps.SENSITIVE_FREQUENCY), 0.92 * a_hi, "sensitive\nrocking", **style)
        ax.text(0.5 * (maps.SENSITIVE_FREQUENCY + max(w)), 0.92 * a_hi, "reliable", **style)
        w_label = min(max(w), 0.5 * (maps.SENSITIVE_FREQUENCY + max(w)))
        ax.text(
            w_label, 0.5 * (a_lo + max(a_lo, float(maps.sensitive_uplift_curve(w_label)))), "sensitive uplift", **style
        )
    ax.set_ylim(a_lo, a_hi)
    return borders


def region_key(fig: Figure) -> None:
    """A legend under the figure that says what the borders of Fig. 10's regions are (once per
    figure: the maps that draw them without naming the regions)."""
    if getattr(fig, "_rocking_region_key", False):
        return
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Line2D([], [], color="k", ls="--", lw=1.2, label=r"$\omega/p$ = 4: sensitive rocking to its left"),
        Line2D([], [], color="k", ls=":", lw=1.5, label=r"$A\omega/(g\tan\alpha)$ = 1.25: sensitive uplift below"),
        Patch(facecolor="none", edgecolor="0.6", hatch="//", label="sensitive uplift"),
    ]
    legend_below(fig, handles, max_columns=3)
    fig._rocking_region_key = True  # type: ignore[attr-defined]


def _label_contours(ax, lines, fmt, avoid):
    """Label each contour line once per stretch long enough to hold a label, where the label is
    farthest from the lines in ``avoid`` (the regions' borders) and from the axes' edges:
    matplotlib's own choice (least curvature) puts labels on the borders."""
    renderer = _renderer(ax.figure)
    to_display = ax.transData
    obstacles = [a.get_transform().transform_path(a.get_path()).vertices for a in avoid]
    box = ax.bbox
    positions = []
    for level, path in zip(lines.levels, lines.get_paths()):
        text = Text(0, 0, fmt % level, fontsize=7, figure=ax.figure)
        size = text.get_window_extent(renderer)
        half = 0.5 * np.hypot(size.width, size.height)
        if path.codes is None:
            stretches = [path.vertices]
        else:
            starts = np.flatnonzero(path.codes == path.MOVETO)
            stretches = np.split(path.vertices, starts[1:])
        for stretch in stretches:
            points = to_display.transform(stretch)
            if len(points) < 2 or np.hypot(*np.ptp(points, axis=0)) < 3 * size.width:
                continue  # too short to carry a label (as matplotlib judges it)
            clearance = (
                np.minimum.reduce(
                    [
                        points[:, 0] - box.x0,
                        box.x1 - points[:, 0],
                        points[:, 1] - box.y0,
                        box.y1 - points[:, 1],
                    ]
                )
                - half
            )
            for obstacle in obstacles:
                clearance = np.minimum(clearance, _distance_to_polyline(points, obstacle) - half)
            for placed in positions:
                clearance = np.minimum(clearance, np.hypot(*(points - placed[1]).T) - 3 * half)
            if clearance.max() <= 0:
                continue  # nowhere on this stretch a label would read: the colorbar gives the level
            best = int(
                np.argmax(np.minimum(clearance, 2 * half) - 1e-3 * np.abs(np.arange(len(points)) - len(points) / 2))
            )
            positions.append((stretch[best], points[best]))
    if positions:
        ax.clabel(lines, fmt=fmt, fontsize=7, inline=True, manual=[tuple(xy) for xy, _ in positions])


def _distance_to_polyline(points, polyline):
    """The distance of each point to a polyline [pixels] (both in display coordinates)."""
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    length2 = np.maximum((ab**2).sum(axis=1), 1e-12)
    ap = points[:, None, :] - a[None, :, :]
    t = np.clip((ap * ab[None]).sum(axis=2) / length2[None], 0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    return np.sqrt(((points[:, None, :] - nearest) ** 2).sum(axis=2)).min(axis=1)


def _contour(ax, field, levels, overlay, label, fmt="%g", fills="Greys", value_range=None, region_labels=False):
    """Filled contours with labelled black lines of ``field`` on ``ax``, and a colorbar titled
    ``label``. The levels are those inside ``value_range`` (min, max), by default the field's own;
    panels meant to be compared share one range, so that a shade means one value in all of them.
    With ``overlay`` Fig. 10's regions are drawn too (named on the axes with ``region_labels``,
    else explained in a legend under the figure) and the contour labels avoid their borders."""
    x = field["omega_over_p"].values
    y = field["amplitude"].values
    z = field.transpose("amplitude", "omega_over_p").values
    low, high = (np.nanmin(z), np.nanmax(z)) if value_range is None else value_range
    levels = [lv for lv in levels if low < lv < high] or list(levels)
    filled = ax.contourf(x, y, z, levels=levels, cmap=fills, alpha=0.35, extend="both")
    # lines only where this panel has them (a shared level outside its values draws none)
    own = [lv for lv in levels if np.nanmin(z) < lv < np.nanmax(z)]
    lines = ax.contour(x, y, z, levels=own, colors="k", linewidths=0.9) if own else None
    bar = ax.figure.colorbar(filled, ax=ax, shrink=0.9, pad=0.02)
    ax.set(xlabel=_XLABEL, ylabel=_YLABEL, xlim=(x.min(), x.max()), ylim=(y.min(), y.max()))
    borders = add_sensitivity_overlay(ax, x, y, labels=region_labels) if overlay else []
    if overlay and not region_labels:
        region_key(ax.figure)
    if lines is not None:  # labelled once every panel is drawn (_save)
        _pending_labels(ax.figure).append((ax, lines, fmt, borders, bar))
    bar.set_label(label, fontsize=8)
    bar.ax.tick_params(labelsize=7)


def _pending_labels(fig):
    """The contour lines of ``fig`` whose labels :func:`_save` still has to place [list]."""
    if not hasattr(fig, "_rocking_contour_labels"):
        fig._rocking_contour_labels = []
    return fig._rocking_contour_labels


def _save(fig, path, dpi):
    """Place the contour labels of every panel where the figure's final layout draws them, then
    :func:`save` it: one layout for all panels (one per panel cost a many-panel figure the square
    of its panels, and placed the early panels' labels by a layout that later colorbars moved)."""
    pending = _pending_labels(fig)
    if pending:
        fig.draw_without_rendering()
        for ax, lines, fmt, borders, bar in pending:
            _label_contours(ax, lines, fmt, borders)
            bar.add_lines(lines)
        pending.clear()
    return save(fig, path, dpi)


def _shared_range(fields):
    """(min, max) over several maps' values: the ``value_range`` of panels meant to be compared."""
    return min(float(f.min()) for f in fields), max(float(f.max()) for f in fields)


def _mark_grid_points(ax, data, name, label, **style):
    """Small markers at the map grid points where ``data`` (a map's Dataset or DataArray) has a
    ``name`` variable or coordinate that is true along any other dimension, and a legend entry
    ``label``: only where one is drawn. Drawn over the axes' edge, where the largest intensities
    are (not clipped)."""
    if name not in data.coords and name not in getattr(data, "data_vars", {}):
        return
    where = data[name].astype(bool)
    where = where.any([d for d in where.dims if d not in ("omega_over_p", "amplitude")])
    if not where.any():
        return
    y, x = np.nonzero(where.transpose("amplitude", "omega_over_p").values)
    ax.plot(
        where["omega_over_p"].values[x],
        where["amplitude"].values[y],
        ms=4,
        ls="none",
        clip_on=False,
        zorder=5,
        label=label,
        **style,
    )
    ax.legend(loc="lower left", fontsize=7, framealpha=0.8)


def _mark_overturned(ax, ds):
    """Small crosses where the structure of a demand map overturned (its demand capped at 1)."""
    _mark_grid_points(ax, ds, "overturned", "overturned", marker="x", color="C0", mew=0.8)


def _mark_free_flight(ax, data):
    """Small open triangles where a run ended at free flight: the value drawn there is a lower bound."""
    _mark_grid_points(
        ax, data, "free_flight", "run ended at free flight: a lower bound", marker="^", mfc="none", mec="C3", mew=0.6
    )


def _vertical_note(data):
    """ ", a_v = k a_h" for a title of a map under a vertical ratio (attribute vertical_ratio), else ""."""
    ratio = data.attrs.get("vertical_ratio")
    return "" if ratio is None else rf", $a_v$ = {float(ratio):g} $a_h$"


def _in_pi(phi):
    """A phase [rad] as a multiple of pi for a title: "0", "0.5$\\pi$", ..."""
    return "0" if phi == 0 else rf"{phi / np.pi:.3g}$\pi$"


def _structure_label(ds):
    if "structure_label" in ds.attrs:  # what the map says of its structure (rocking.maps)
        return ds.attrs["structure_label"]
    s = ds.attrs.get("structure", "")  # a map written before the label was
    if "n_masses" in ds.attrs:
        return rf"{ds.attrs['n_masses']}-mass tower, $\alpha$ = {ds.attrs['alpha']:.3g}"
    if s.startswith("UserStructure"):
        return rf"{ds.attrs.get('model', 'user model')}, $\alpha$ = {ds.attrs['alpha']:.3g}"
    return "rigid" if s.startswith("rigid") else rf"$\omega_n/p$ = {float(s):g}" if s else ""


def _layer_label(layer):
    """The words for one structure layer of an exceedance map: its omega_n/p, a rigid model's
    name, or (a structure's repr) its text shortened."""
    if layer is None:
        return ""
    text = str(layer)
    try:
        return rf"$\omega_n/p$ = {float(text):g}"
    except ValueError:
        return shorten(text, 40)


_DEMAND = r"$\theta_{max}/\alpha$ [-]"


def plot_demand_map(
    ds: xr.Dataset,
    path: str | Path | None = None,
    *,
    variable: str = "demand",
    levels: Sequence[float] = DEMAND_LEVELS,
    overlay: bool = True,
    title: str | None = None,
    dpi: float | None = None,
) -> Figure:
    """One demand map: contours of theta_max/alpha [-] over omega/p [-] and A p/(g tan alpha) [-].

    Parameters
    ----------
    ds : xarray.Dataset
        A Dataset of :func:`rocking.maps.demand_map`.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    variable : str
        The variable of ``ds`` to draw (default ``"demand"``, theta_max/alpha capped [-]).
    levels : sequence of float
        Contour levels [-]; those outside the values drawn are dropped.
    overlay : bool
        Draw Fig. 10's sensitive regions over the map.
    title : str, optional
        The axes' title; default the bin, gamma [-], phi [rad] and the structure.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = subplots(figsize=(5.4, 4.0))
    _contour(ax, ds[variable], levels, overlay, _DEMAND, region_labels=True)
    _mark_overturned(ax, ds)
    _mark_free_flight(ax, ds)
    if title is None:
        shape = f"bin {ds['bin'].item()}" if "bin" in ds.coords and ds["bin"].item() != "custom" else ""
        title = (
            rf"$\theta_{{max}}/\alpha$, {shape} ($\gamma$ = {float(ds.gamma):.3g}, "
            rf"$\phi$ = {_in_pi(float(ds.phi))}), {_structure_label(ds)}{_vertical_note(ds)}"
        )
    ax.set_title(title, fontsize=9)
    return _save(fig, path, dpi)


def plot_bin_statistics(
    statistics: Sequence[xr.Dataset],
    path: str | Path | None = None,
    *,
    levels: Sequence[float] = DEMAND_LEVELS,
    overlay: bool = True,
    dpi: float | None = None,
) -> Figure:
    """Fig. 15: the median (left) and maximum (right) over the 20 bins of theta_max/alpha [-],
    one row per structure.

    Parameters
    ----------
    statistics : sequence of xarray.Dataset
        Datasets of :func:`rocking.maps.bin_statistics`, one per structure (row).
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    levels : sequence of float
        Contour levels of theta_max/alpha [-].
    overlay : bool
        Draw Fig. 10's sensitive regions over each map.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    rows = len(statistics)
    fig, axes = subplots(rows, 2, figsize=(9.6, 3.3 * rows), squeeze=False, sharex=True, sharey=True)
    # one set of levels over every panel: the median and maximum maps are read against each other
    value_range = _shared_range([s[name] for s in statistics for name in ("median", "maximum")])
    for row, stats in zip(axes, statistics):
        for ax, name in zip(row, ("median", "maximum")):
            _contour(ax, stats[name], levels, overlay, _DEMAND, value_range=value_range)
            _mark_free_flight(ax, stats)
            ax.set_title(
                rf"{name} $\theta_{{max}}/\alpha$ of 20 bins, {_structure_label(stats)}{_vertical_note(stats)}",
                fontsize=9,
            )
    panel_letters(axes)
    return _save(fig, path, dpi)


def plot_mad(
    statistics: Sequence[xr.Dataset],
    path: str | Path | None = None,
    *,
    levels: Sequence[float] = MAD_LEVELS,
    overlay: bool = True,
    dpi: float | None = None,
) -> Figure:
    """Fig. 16: the median absolute deviation over the bins of theta_max/alpha [-], one panel per
    structure (unequally spaced contours).

    Parameters
    ----------
    statistics : sequence of xarray.Dataset
        Datasets of :func:`rocking.maps.bin_statistics` (their ``mad`` [-]), one per panel.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    levels : sequence of float
        Contour levels of the MAD [-].
    overlay : bool
        Draw Fig. 10's sensitive regions over each map.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(statistics)
    fig, axes = subplots(1, n, figsize=(4.9 * n, 3.7), squeeze=False)
    value_range = _shared_range([s["mad"] for s in statistics])
    for ax, stats in zip(axes[0], statistics):
        _contour(ax, stats["mad"], levels, overlay, r"MAD of $\theta_{max}/\alpha$ [-]", value_range=value_range)
        ax.set_title(rf"MAD of $\theta_{{max}}/\alpha$, {_structure_label(stats)}", fontsize=9)
    if n > 1:
        panel_letters(axes)
    return _save(fig, path, dpi)


def plot_sdm_map(
    ds: xr.Dataset,
    path: str | Path | None = None,
    *,
    levels: Sequence[float] = SDM_LEVELS,
    overlay: bool = True,
    dpi: float | None = None,
) -> Figure:
    """Fig. 12: contours of the spectral demand measure [-].

    Parameters
    ----------
    ds : xarray.Dataset
        A Dataset of :func:`rocking.maps.sdm_map`.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    levels : sequence of float
        Contour levels of the SDM [-].
    overlay : bool
        Draw Fig. 10's sensitive regions over the map.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = subplots(figsize=(5.4, 4.0))
    _contour(ax, ds["sdm"], levels, overlay, "SDM [-]")
    _mark_free_flight(ax, ds)
    shape = ds.attrs.get("shape", "")
    label = (
        f"bin {shape}"
        if shape and not shape.startswith("(")
        else (rf"$\gamma$ = {ds.attrs['gamma']:.3g}, $\phi$ = {_in_pi(ds.attrs['phi'])}")
    )
    ax.set_title(
        rf"SDM, {label}, $\omega_n/p \in$ [{ds.attrs['omega_n0']:g}, {ds.attrs['omega_nf']:g}]{_vertical_note(ds)}",
        fontsize=9,
    )
    return _save(fig, path, dpi)


def plot_sdm_maps(
    datasets: Sequence[xr.Dataset],
    titles: Sequence[str],
    path: str | Path | None = None,
    *,
    levels: Sequence[float] = SDM_LEVELS,
    overlay: bool = True,
    dpi: float | None = None,
) -> Figure:
    """Figs 13 and 14: SDM maps [-] of several pulse shapes side by side, with one set of levels
    (a shade is one value in every panel, as the paper's panels are meant to be compared) and
    panel letters.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset
        Datasets of :func:`rocking.maps.sdm_map`, one per panel, over the same grid.
    titles : sequence of str
        Each panel's title (after its letter).
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    levels : sequence of float
        Contour levels of the SDM [-].
    overlay : bool
        Draw Fig. 10's sensitive regions over each map.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    if len(datasets) != len(titles) or not datasets:
        raise ValueError(f"plot_sdm_maps: one title per map, got {len(datasets)} maps and {len(titles)} titles")
    value_range = _shared_range([ds["sdm"] for ds in datasets])
    n = len(datasets)
    columns = min(n, 2)
    rows = -(-n // columns)
    fig, axes = subplots(rows, columns, figsize=(5.0 * columns, 3.8 * rows), squeeze=False, sharex=True, sharey=True)
    for ax, ds, title in zip(axes.ravel(), datasets, titles):
        _contour(ax, ds["sdm"], levels, overlay, "SDM [-]", value_range=value_range)
        _mark_free_flight(ax, ds)
        ax.set_title(f"{title}{_vertical_note(ds)}", fontsize=9)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    panel_letters(axes.ravel()[:n])
    first = datasets[0].attrs
    fig.suptitle(rf"SDM, $\omega_n/p \in$ [{first['omega_n0']:g}, {first['omega_nf']:g}]", fontsize=9)
    return _save(fig, path, dpi)


def plot_exceedance(
    ds: xr.Dataset,
    path: str | Path | None = None,
    *,
    levels: Sequence[float] = PROBABILITY_LEVELS,
    overlay: bool = True,
    dpi: float | None = None,
) -> Figure:
    """Fig. 18: contours of lambda(x) [-], one row per structure and one column per threshold x.

    Parameters
    ----------
    ds : xarray.Dataset
        A Dataset of :func:`rocking.probability.exceedance_maps`.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    levels : sequence of float
        Contour levels of the probability of exceedance [-].
    overlay : bool
        Draw Fig. 10's sensitive regions over each map.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    lam = ds["exceedance"]
    structures = lam["structure"].values if "structure" in lam.dims else [None]
    xs = lam["x"].values
    fig, axes = subplots(
        len(structures),
        len(xs),
        figsize=(4.8 * len(xs), 3.4 * len(structures) + 0.4),
        squeeze=False,
        sharex=True,
        sharey=True,
    )
    for row, s in zip(axes, structures):
        layer = lam.sel(structure=s) if s is not None else lam
        for ax, x in zip(row, xs):
            _contour(ax, layer.sel(x=x), levels, overlay, "probability [-]", fills="Greys")
            _mark_free_flight(ax, layer)
            who = _layer_label(s)
            ax.set_title(rf"P($\theta_{{max}}/\alpha$ > {x:g}), {who}{_vertical_note(lam)}", fontsize=9)
    if axes.size > 1:
        panel_letters(axes)
    if "p_bin" in ds:
        fig.suptitle(
            rf"$\sum P$(Bin) = {float(ds['p_bin'].sum()):.3f}; $f(\gamma)$: {readable(ds.attrs.get('f_gamma', '?'))}, "
            rf"$f(\phi)$: {readable(ds.attrs.get('f_phi', '?'))}",
            fontsize=8,
            wrap=True,
        )
    return _save(fig, path, dpi)


def plot_bin_probabilities(p_bin: xr.DataArray, path: str | Path | None = None, *, dpi: float | None = None) -> Figure:
    """P(Bin) [-] (Eq. 11) as a 5 x 4 heat map: gamma bins 1-5 down, phi bins A-D across.

    Parameters
    ----------
    p_bin : xarray.DataArray
        P(Bin) [-] over the coordinate ``bin`` (the 20 names of :data:`rocking.bins.BIN_NAMES`),
        as :func:`rocking.probability.bin_probabilities` gives it.
    path : str, pathlib.Path or None
        File to save the figure to [file name] (format by suffix); None returns it unsaved.
    dpi : float, optional
        Resolution of raster formats [dots per inch].

    Returns
    -------
    matplotlib.figure.Figure
    """
    values = np.array([float(p_bin.sel(bin=name)) for name in bins.BIN_NAMES]).reshape(5, 4)
    fig, ax = subplots(figsize=(5.0, 4.4))
    image = ax.imshow(values, cmap="Greys", vmin=0, vmax=max(values.max(), 1e-12) * 1.25)
    for (i, j), v in np.ndenumerate(values):
        ax.text(j, i, f"{bins.BIN_NAMES[4 * i + j]}\n{v:.3f}", ha="center", va="center", fontsize=8)
    phi_ticks = [
        rf"{lo / np.pi:.3g}$\pi$ to" + "\n" + rf"{hi / np.pi:.3g}$\pi$"  # two lines: they fit
        for lo, hi in (b.phi_range for b in bins.BINS[:4])
    ]
    gamma_ticks = [f"{b.gamma_range[0]:g}-{b.gamma_range[1]:g}" for b in bins.BINS[::4]]
    ax.set_xticks(range(4), phi_ticks, fontsize=7)
    ax.set_yticks(range(5), gamma_ticks, fontsize=7)
    ax.set(xlabel=r"$\phi$ [rad]", ylabel=r"$\gamma$ [-]")
    bar = fig.colorbar(image, ax=ax, shrink=0.8)
    bar.set_label("$P$(Bin) [-]", fontsize=8)
    bar.ax.tick_params(labelsize=7)
    ax.set_title(
        f"$P$(Bin), Eq. 11 (sum {values.sum():.3f})\n" + rf"$f(\gamma)$: {readable(p_bin.attrs.get('f_gamma', '?'))}",
        fontsize=8,
    )
    return _save(fig, path, dpi)

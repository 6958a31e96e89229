"""The shared plotting layer: object-oriented figures, saving at a chosen resolution, and the
checks that no text leaves a figure or overlaps.

Figures are :class:`matplotlib.figure.Figure` objects made without pyplot, so drawing a
figure never switches the session's backend nor registers the figure with pyplot (a
notebook displays a returned figure as usual). Every figure function takes ``path`` [file
name]: the format follows its suffix (``.png``, ``.pdf``, ``.svg``, ``.eps``, ...; PDF and
SVG are vector formats for reports) and ``dpi`` [dots per inch] sets the resolution of
raster formats (default :data:`DEFAULT_DPI`). :func:`output_dpi` sets the resolution for a
whole block of code (the command line's ``--dpi``).
"""

from __future__ import annotations

import contextlib
import contextvars
import io
import itertools
import math
import string
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.figure import Figure

from ..outputs import MACHINE_ERRNOS, check_target, write_bytes

if TYPE_CHECKING:
    from collections.abc import Iterable, Iterator, Sequence

    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.legend import Legend
    from matplotlib.transforms import Bbox

__all__ = [
    "DEFAULT_DPI",
    "new_figure",
    "subplots",
    "save",
    "output_dpi",
    "panel_letters",
    "shorten",
    "legend_below",
    "pyplot",
    "text_outside_figure",
    "overlapping_tick_labels",
]

#: Resolution of raster figures [dots per inch] unless a caller or :func:`output_dpi` says otherwise.
DEFAULT_DPI = 200

_DPI = contextvars.ContextVar("rocking_output_dpi", default=None)


def _check_dpi(dpi):
    if (
        isinstance(dpi, bool)
        or not isinstance(dpi, (int, float, np.integer, np.floating))
        or not math.isfinite(dpi)
        or not 10 <= dpi <= 2400
    ):
        raise ValueError(f"dpi must be a number from 10 to 2400 [dots per inch], got {dpi!r}")
    return float(dpi)


@contextlib.contextmanager
def output_dpi(dpi: float | None) -> Iterator[None]:
    """Within the block, every figure of rocking (the paper's figures too) is saved at ``dpi``.

    Parameters
    ----------
    dpi : float or None
        Resolution of raster formats [dots per inch], from 10 to 2400; None leaves each
        figure's own choice.

    Returns
    -------
    contextlib.AbstractContextManager
        A context manager (``with output_dpi(300): ...``); the setting ends with the block.

    Raises
    ------
    ValueError
        If ``dpi`` is not a number from 10 to 2400.
    """
    token = _DPI.set(None if dpi is None else _check_dpi(dpi))
    try:
        yield
    finally:
        _DPI.reset(token)


class _Figure(Figure):
    """A Figure whose savefig honours :func:`output_dpi` (which overrides the dpi asked for:
    the user's choice on the command line wins over a figure's default)."""

    def savefig(self, fname, *args, **kwargs):
        if _DPI.get() is not None:
            kwargs["dpi"] = _DPI.get()
        elif kwargs.get("dpi") is None:
            kwargs["dpi"] = DEFAULT_DPI
        _check_format(self, fname)
        if isinstance(fname, (str, Path)):
            # never over a device, a link or a file of another kind (rocking.outputs); the figure
            # is drawn in memory and renamed into place, so that a failure leaves no half file
            path = check_target(fname, what="the figure")
            buffer = io.BytesIO()
            kwargs.setdefault("format", path.suffix.lower().lstrip("."))
            result = super().savefig(buffer, *args, **kwargs)
            try:
                write_bytes(path, buffer.getvalue(), what="the figure")
            except OSError as exc:  # a missing folder, no permission: the user's to fix
                if exc.errno in MACHINE_ERRNOS:
                    raise  # a full disk is the machine's failure, not a bad name
                raise ValueError(f"cannot write the figure {fname}: {exc.strerror or exc}") from None
            return result
        try:
            return super().savefig(fname, *args, **kwargs)
        except OSError as exc:  # a missing folder, no permission: the user's to fix
            raise ValueError(f"cannot write the figure {fname}: {exc.strerror or exc}") from None


def _check_format(fig, fname):
    if not isinstance(fname, (str, Path)):
        return  # a file object: matplotlib's format argument rules
    suffix = Path(fname).suffix.lower().lstrip(".")
    supported = fig.canvas.get_supported_filetypes()
    if suffix not in supported:
        raise ValueError(
            f"{fname}: cannot tell the figure format from the suffix {('.' + suffix) if suffix else '(none)'}; "
            f"use one of {', '.join('.' + s for s in sorted(supported))} (e.g. .png, .pdf, .svg)"
        )


def new_figure(figsize: tuple[float, float] | None, **kwargs: Any) -> Figure:
    """A new figure with constrained layout (labels, legends and colorbars kept inside it).

    Parameters
    ----------
    figsize : tuple of float or None
        (width, height) [inches]; None: matplotlib's default size.
    **kwargs
        Passed to :class:`matplotlib.figure.Figure` (``layout`` defaults to ``"constrained"``).

    Returns
    -------
    matplotlib.figure.Figure
        A figure without pyplot, whose ``savefig`` honours :func:`output_dpi`.
    """
    kwargs.setdefault("layout", "constrained")
    return _Figure(figsize=figsize, **kwargs)


def subplots(
    nrows: int = 1,
    ncols: int = 1,
    *,
    figsize: tuple[float, float] | None,
    squeeze: bool = True,
    layout: str | None = "constrained",
    **kwargs: Any,
) -> tuple[Figure, Any]:
    """(figure, axes) like ``pyplot.subplots``, without pyplot.

    Parameters
    ----------
    nrows, ncols : int
        Rows and columns of the grid of axes [-].
    figsize : tuple of float or None
        (width, height) [inches].
    squeeze : bool
        As in ``Figure.subplots``: a single Axes or a 1-D array where the grid allows.
    layout : str or None
        The figure's layout engine (default ``"constrained"``).
    **kwargs
        Passed to ``Figure.subplots`` (``sharex``, ``sharey``, ...).

    Returns
    -------
    tuple
        (matplotlib.figure.Figure, matplotlib.axes.Axes or numpy.ndarray of Axes).
    """
    fig = new_figure(figsize, layout=layout)
    return fig, fig.subplots(nrows, ncols, squeeze=squeeze, **kwargs)


def save(fig: Figure, path: str | Path | None, dpi: float | None = None) -> Figure:
    """Save ``fig`` to ``path``, its format by the suffix; a path of None saves nothing.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to save.
    path : str, pathlib.Path or None
        File to write [file name] (``.png``, ``.pdf``, ``.svg``, ...); None saves nothing.
    dpi : float, optional
        Resolution of raster formats [dots per inch]; default the :func:`output_dpi` in force,
        else :data:`DEFAULT_DPI`.

    Returns
    -------
    matplotlib.figure.Figure
        ``fig`` itself.

    Raises
    ------
    ValueError
        If ``dpi`` is out of range, the suffix names no format matplotlib writes, or the file
        cannot be written.
    """
    if path is not None:
        if dpi is not None:
            _check_dpi(dpi)
        fig.savefig(path, dpi=dpi)
    return fig


def panel_letters(axes: Axes | Iterable[Axes] | np.ndarray, start: int = 0) -> None:
    """Put (a), (b), ... at the left of each panel's title (row by row), as journals ask for
    multi-panel figures; the title already set stays after the letter.

    Parameters
    ----------
    axes : matplotlib.axes.Axes, sequence or numpy.ndarray of Axes
        The panels, in reading order (an array is read row by row).
    start : int
        Index of the first letter [-] (0: "a").
    """
    for k, ax in enumerate(np.ravel(axes)):  # type: ignore[arg-type]  # numpy's stubs know no arrays of Axes
        letter = string.ascii_lowercase[(start + k) % 26]
        title = ax.get_title()
        size = ax.title.get_fontsize()
        ax.set_title("")
        ax.set_title(rf"$\mathbf{{({letter})}}$  {title}".rstrip(), loc="left", fontsize=size)


def shorten(text: object, width: int = 48) -> str:
    """``text`` cut at a word boundary to at most ``width`` characters, with an ellipsis.

    Parameters
    ----------
    text : object
        The text (anything with a ``str``); runs of white space become one space.
    width : int
        The most characters of the result [characters].

    Returns
    -------
    str
    """
    return textwrap.shorten(" ".join(str(text).split()), width=width, placeholder=" …")


def legend_below(fig: Figure, handles: Sequence[Artist], fontsize: float = 7, max_columns: int = 3) -> Legend:
    """A figure legend under the axes, with as many columns as fit the figure's width.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (constrained layout makes room for the legend).
    handles : sequence of matplotlib.artist.Artist
        The legend's entries.
    fontsize : float
        Size of the legend's text [points].
    max_columns : int
        The most columns to try [-].

    Returns
    -------
    matplotlib.legend.Legend
    """
    for ncol in range(min(max_columns, max(len(handles), 1)), 0, -1):
        legend = fig.legend(handles=handles, fontsize=fontsize, frameon=False, loc="outside lower center", ncol=ncol)
        renderer = _renderer(fig)
        if legend.get_window_extent(renderer).width <= 0.98 * fig.bbox.width or ncol == 1:
            return legend
        legend.remove()
    raise AssertionError("unreachable: the loop ends at one column, which is always returned")


def _renderer(fig):
    """A renderer for measuring text; gives a pyplot-less figure an Agg canvas first."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    return fig.canvas.get_renderer()


def text_outside_figure(fig: Figure, tolerance: float = 1.0) -> list[tuple[Artist, Bbox]]:
    """The text artists (titles, labels, tick labels, legends, annotations) that extend beyond
    the figure once drawn.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, drawn here as saving would lay it out.
    tolerance : float
        How far a text may reach past the figure's edge [pixels].

    Returns
    -------
    list of tuple
        (artist, its window extent as a ``matplotlib.transforms.Bbox`` [pixels]) of each text
        that leaves the figure: empty for a figure that reads whole.
    """
    from matplotlib.legend import Legend
    from matplotlib.text import Text

    renderer = _renderer(fig)
    fig.draw(renderer)  # lays out the figure as saving would
    bounds = fig.bbox
    # Tick labels exist for ticks outside the view too; an axis' tight box holds the drawn ones.
    tick_labels: set[int] = set()
    boxes: list[tuple[Artist, Bbox]] = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            for tick in axis.majorTicks + axis.minorTicks:
                tick_labels.update((id(tick.label1), id(tick.label2)))
            if axis.get_visible():
                box = axis.get_tightbbox(renderer)
                if box is not None:
                    boxes.append((axis, box))
    for artist in fig.findobj(lambda a: isinstance(a, (Text, Legend))):
        if (
            id(artist) in tick_labels
            or not artist.get_visible()
            or (isinstance(artist, Text) and not artist.get_text().strip())
        ):
            continue
        if (
            isinstance(artist, Text)
            and artist.get_clip_on()
            and artist.axes is not None
            and artist.get_clip_box() is not None
        ):
            continue  # clipped to its axes: never drawn outside them
        boxes.append((artist, artist.get_window_extent(renderer)))
    return [
        (artist, box)
        for artist, box in boxes
        if box.x0 < bounds.x0 - tolerance
        or box.y0 < bounds.y0 - tolerance
        or box.x1 > bounds.x1 + tolerance
        or box.y1 > bounds.y1 + tolerance
    ]


def overlapping_tick_labels(fig: Figure, tolerance: float = 0.5) -> list[tuple[str, str]]:
    """Pairs of neighbouring tick labels of one axis that overlap once the figure is drawn.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, drawn here.
    tolerance : float
        Overlap allowed between two labels [pixels].

    Returns
    -------
    list of tuple of str
        (text, text) of each overlapping pair: empty for a figure whose ticks read.
    """
    renderer = _renderer(fig)
    fig.draw(renderer)
    pairs = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            if not axis.get_visible():
                continue
            shown = []
            for label in axis.get_ticklabels():
                if not (label.get_visible() and label.get_text().strip()):
                    continue
                box = label.get_window_extent(renderer)
                centre = box.x0 + box.width / 2 if axis is ax.xaxis else box.y0 + box.height / 2
                low, high = (ax.bbox.x0, ax.bbox.x1) if axis is ax.xaxis else (ax.bbox.y0, ax.bbox.y1)
                if low - 1 <= centre <= high + 1:  # a tick inside the view: drawn
                    shown.append((centre, label, box))
            shown.sort(key=lambda item: item[0])
            for (_, a, box_a), (_, b, box_b) in itertools.pairwise(shown):
                if axis is ax.xaxis:
                    overlap = box_a.x1 - tolerance > box_b.x0 and box_a.y0 < box_b.y1 and box_b.y0 < box_a.y1
                else:
                    overlap = box_a.y1 - tolerance > box_b.y0 and box_a.x0 < box_b.x1 and box_b.x0 < box_a.x1
                if overlap:
                    pairs.append((a.get_text(), b.get_text()))
    return pairs


class _Pyplot:
    """The few pyplot calls figure code uses (subplots, figure, close), made without pyplot."""

    @staticmethod
    def subplots(nrows=1, ncols=1, *, figsize=None, constrained_layout=True, squeeze=True, **kwargs):
        fig = new_figure(figsize, layout="constrained" if constrained_layout else None)
        return fig, fig.subplots(nrows, ncols, squeeze=squeeze, **kwargs)

    @staticmethod
    def figure(figsize=None, constrained_layout=True, **kwargs):
        return new_figure(figsize, layout="constrained" if constrained_layout else None, **kwargs)

    @staticmethod
    def close(fig=None):
        """Nothing to release: these figures are not registered with pyplot."""


def pyplot(path: str | Path | None = None) -> type[_Pyplot]:
    """A stand-in for matplotlib.pyplot with subplots, figure and close, whose figures are
    object-oriented (no backend switch, no global figure registry).

    Parameters
    ----------
    path : str, pathlib.Path or None
        Accepted for the callers written against the earlier helper, and ignored [file name].

    Returns
    -------
    type
        A class with the static methods ``subplots``, ``figure`` and ``close``.
    """
    return _Pyplot

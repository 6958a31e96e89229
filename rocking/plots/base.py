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
import re
import string
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.figure import Figure

from ..outputs import MACHINE_ERRNOS, check_target, figure_mark, mark_figure_bytes, write_bytes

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
    "current_dpi",
    "panel_letters",
    "shorten",
    "legend_below",
    "pyplot",
    "text_outside_figure",
    "overlapping_tick_labels",
    "house_style_findings",
    "readable",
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


def current_dpi() -> float | None:
    """The resolution :func:`output_dpi` set for this context [dots per inch], or None."""
    return _DPI.get()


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
            fmt = kwargs.setdefault("format", path.suffix.lower().lstrip("."))
            for option, marks in figure_mark(fmt).items():  # what tells a later run it may replace it
                kwargs[option] = {**(kwargs.get(option) or {}), **marks}
            result = super().savefig(buffer, *args, **kwargs)
            try:
                write_bytes(path, mark_figure_bytes(fmt, buffer.getvalue()), what="the figure")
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


#: A number printed with more significant digits than a reader uses (a title's 9.699844).
_LONG_NUMBER = re.compile(r"(?<![\w.])(\d+\.\d+|\d{5,})(?![\w.])")
#: An axis label's unit, in brackets at its end.
_UNIT_AT_END = re.compile(r"\[[^\[\]]+\]$")
#: Greek letters spelled out where they should be symbols.
_SPELLED_GREEK = re.compile(r"(?<![\\\w])(alpha|gamma|omega|zeta|theta|phi|tau|lambda)(?![a-z])")
#: A single letter outside mathematics, a symbol that should be italic ($t$, not t).
_UPRIGHT_SYMBOL = re.compile(r"(?<![\w$\\])([A-Za-z])(?![\w$])")


def _significant_digits(number: str) -> int:
    digits = number.replace(".", "").lstrip("0")
    return len(digits.rstrip("0")) if "." not in number else len(digits)


def _outside_math(text: str) -> str:
    """``text`` without its $...$ parts (what is typeset upright)."""
    return re.sub(r"\$[^$]*\$", " ", text)


def _panels(fig: Figure) -> list[Axes]:
    return [ax for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>" and ax.axison]


def _line_signature(line: Any) -> tuple[str, str, bool]:
    """(marker, line style, hollow marker?) of a Line2D: what a legend key shows of it (its
    colour aside: a grey key may stand for a style that every colour draws)."""
    from matplotlib.colors import to_rgba

    face = line.get_markerfacecolor()
    hollow = (isinstance(face, str) and face.lower() == "none") or to_rgba(face)[3] == 0
    marker = line.get_marker()
    marker = "None" if marker in (None, "", " ", "none") else str(marker)
    style = line.get_linestyle()
    style = "None" if style in (None, "", " ", "none") else str(style)
    return marker, style, hollow and marker != "None"


def _drawn_signatures(fig: Figure) -> list[tuple[str, Any]]:
    """What the axes draw, as (kind, style) pairs a legend entry can be matched against."""
    from matplotlib.collections import Collection, PathCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    drawn: list[tuple[str, Any]] = []
    for ax in fig.axes:
        for artist in ax.get_children():
            if isinstance(artist, Line2D) and np.size(artist.get_xdata()) and artist.get_visible():
                drawn.append(("line", _line_signature(artist)))
            elif isinstance(artist, PathCollection) and np.size(artist.get_offsets()) and artist.get_visible():
                drawn.append(("scatter", None))
                drawn.append(("collection", None))
            elif isinstance(artist, Collection) and len(artist.get_paths()) and artist.get_visible():
                drawn.append(("collection", None))
            elif isinstance(artist, Patch) and artist.get_visible() and artist is not ax.patch:
                drawn.append(("patch", None))
    return drawn


def _legend_entry_drawn(handle: Any, drawn: list[tuple[str, Any]]) -> bool:
    from matplotlib.collections import Collection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if isinstance(handle, Line2D):
        marker, style, hollow = _line_signature(handle)
        if marker != "None" and style == "None" and any(kind == "scatter" for kind, _ in drawn):
            return True  # a marker key of a scatter
        for kind, signature in drawn:
            if kind != "line":
                continue
            other_marker, other_style, other_hollow = signature
            if marker != "None" and (other_marker, other_hollow) != (marker, hollow):
                continue
            if style != "None" and other_style != style:
                continue
            return True
        return False
    if isinstance(handle, (Collection, Patch)):
        return any(kind in ("collection", "patch") for kind, _ in drawn)
    return True  # another kind of handle: not judged


def _texts_on_lines(fig: Figure, renderer: Any) -> list[str]:
    """Texts inside axes (contour labels, annotations) crossed by a line they do not label."""
    from matplotlib.collections import Collection
    from matplotlib.contour import ContourSet
    from matplotlib.lines import Line2D

    found = []
    for ax in _panels(fig):
        own: dict[int, Any] = {}
        for child in ax.get_children():
            if isinstance(child, ContourSet):
                for label in getattr(child, "labelTexts", []):
                    own[id(label)] = child
        lines = [
            c
            for c in ax.get_children()
            if c.get_visible()
            and (
                (isinstance(c, Line2D) and np.size(c.get_xdata()) and c.get_linestyle() not in ("None", "", " "))
                or (isinstance(c, Collection) and not np.size(c.get_facecolor()) and np.size(c.get_edgecolor()))
                or (isinstance(c, ContourSet) and c.filled is False)
            )
        ]
        for text in ax.texts:
            if not (text.get_visible() and text.get_text().strip()):
                continue
            patch = text.get_bbox_patch()
            if patch is not None and patch.get_alpha() != 0 and float(np.asarray(patch.get_facecolor())[3]) > 0.5:
                continue  # on its own opaque box: it hides what passes under it
            box = text.get_window_extent(renderer).padded(-1.5)
            if box.width <= 0 or box.height <= 0:
                continue
            for line in lines:
                if line is own.get(id(text)):
                    continue
                transform = line.get_transform()
                paths = [line.get_path()] if isinstance(line, Line2D) else list(line.get_paths())
                if any(transform.transform_path(path).intersects_bbox(box, filled=False) for path in paths):
                    found.append(f"the text {text.get_text()!r} lies on a line it does not label")
                    break
    return found


def readable(text: object, digits: int = 3) -> str:
    r"""``text`` (a record's or a density's description) as a figure prints it: numbers of more
    than four significant digits rounded to ``digits``, Greek letters spelled out typeset as
    symbols ("omega = 3" -> "$\omega$ = 3"); the parts already in $...$ are left alone.

    Parameters
    ----------
    text : object
        The text (anything with a ``str``).
    digits : int
        Significant digits of a rounded number [-].

    Returns
    -------
    str
    """

    def plain(part: str) -> str:
        part = _LONG_NUMBER.sub(
            lambda m: f"{float(m.group(1)):.{digits}g}" if _significant_digits(m.group(1)) > 4 else m.group(1), part
        )
        return _SPELLED_GREEK.sub(lambda m: rf"$\{m.group(1)}$", part)

    pieces = re.split(r"(\$[^$]*\$)", str(text))
    return "".join(
        piece if piece.startswith("$") and piece.endswith("$") and len(piece) > 1 else plain(piece) for piece in pieces
    )


def house_style_findings(fig: Figure) -> list[str]:
    r"""What in ``fig`` breaks the house style of rocking's figures, in words (empty: none).

    The style: every panel of a figure of several is lettered (a), (b), ...; every axis label
    and colorbar label ends with its unit in brackets ("[-]" for a dimensionless one); symbols
    are typeset as mathematics (italic $t$, $\theta$, not t or theta); titles and legends print
    at most four significant digits; a legend lists only what the axes draw; a text inside the
    axes does not sit on a line it does not label (unless on its own opaque box).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, drawn here.

    Returns
    -------
    list of str
        One sentence per finding.
    """
    renderer = _renderer(fig)
    fig.draw(renderer)
    found: list[str] = []
    panels = [ax for ax in _panels(fig) if ax.get_xlabel() or ax.get_ylabel()]
    if len(panels) > 1:
        unlettered = [
            ax.get_title(loc="left")
            for ax in panels
            if not re.match(r"\$\\mathbf\{\([a-z]\)\}\$", ax.get_title(loc="left"))
        ]
        if unlettered:
            found.append(f"panels without a letter: {unlettered}")
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            if not label.strip():
                continue
            if not _UNIT_AT_END.search(label.strip()):
                found.append(f"the axis label {label!r} has no unit in brackets at its end")
            quantity = _UNIT_AT_END.sub("", label.strip())
            upright = _outside_math(quantity)
            if _UPRIGHT_SYMBOL.search(upright) or _SPELLED_GREEK.search(upright):
                found.append(f"the axis label {label!r} has a symbol outside mathematics")
    titles = [fig.get_suptitle()]
    for ax in fig.axes:
        titles += [ax.get_title(loc=where) for where in ("left", "center", "right")]
    legends = [*fig.legends, *(legend for ax in fig.axes if (legend := ax.get_legend()) is not None)]
    entries = [t.get_text() for legend in legends for t in legend.get_texts()]
    for text in [*titles, *entries]:
        for number in _LONG_NUMBER.findall(text):
            if _significant_digits(number) > 4:
                found.append(f"{text!r} prints {number} (more than four significant digits)")
        if _SPELLED_GREEK.search(_outside_math(text)):
            found.append(f"{text!r} spells a Greek letter outside mathematics")
    drawn = _drawn_signatures(fig)
    for legend in legends:
        for handle, entry in zip(legend.legend_handles, legend.get_texts()):
            if not _legend_entry_drawn(handle, drawn):
                found.append(f"the legend lists {entry.get_text()!r}, which no axes draw")
    found += _texts_on_lines(fig, renderer)
    return found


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

"""Every figure function renders, nothing of its text leaves the figure, and the shared layer
(dpi, formats, the ground-acceleration panel, the overturning marker) does what it says."""

import math
import re

import numpy as np
import pytest
import xarray as xr

from rocking import (
    Execution,
    FlexibleStructure,
    LinearOscillator,
    MPWavelet,
    MultiMassStructure,
    RigidBlock,
    maps,
    records,
    simulate,
)
from rocking.plots import base as plotting
from rocking.structures import G

from map_fixtures import synthetic_bin_maps


def _assert_reads_whole(fig):
    """Drawn, every title, label, tick label, legend and annotation lies inside the figure, and
    the figure keeps the house style (issue 26: letters, units, symbols, digits, legends, labels
    off lines)."""
    outside = plotting.text_outside_figure(fig)
    assert not outside, [
        (type(a).__name__, getattr(a, "get_text", lambda: "legend")(), box.bounds) for a, box in outside
    ]
    assert not plotting.overlapping_tick_labels(fig)
    assert not plotting.house_style_findings(fig)


@pytest.fixture(scope="module")
def record():
    return records.load("p695:nearfield_pulse:1:a")


@pytest.fixture(scope="module")
def spectra(record):
    from rocking.spectra import rocking_spectrum

    other = records.load("p695:nearfield_pulse:2:a")
    omega_n = np.linspace(2.0, 50.0, 4)
    return [
        rocking_spectrum(r, p=1.0, alpha=0.15, zeta=0.05, omega_n=omega_n, execution=Execution(use_cache=False))
        for r in (record, other)
    ]


def test_map_figures_read_whole_with_colorbars():
    from rocking import probability
    from rocking.plots import maps as plot_maps

    maps_ds = synthetic_bin_maps()
    one = maps_ds.isel(bin=0).assign_coords(gamma=1.0, phi=0.0)
    stats = maps.bin_statistics(maps_ds)
    lam = probability.exceedance(maps_ds, [0.1, 0.25]).expand_dims(structure=["4.0"])
    sdm = xr.Dataset({"sdm": one["demand"]}, attrs={"shape": "1A", "omega_n0": 2.0, "omega_nf": 50.0})
    exceedance = xr.Dataset(
        {"exceedance": lam, "p_bin": probability.bin_probabilities()},
        attrs={"f_gamma": "normal(1.5, 0.5)", "f_phi": "normal(0, 1)"},
    )
    figures = {
        "map": (plot_maps.plot_demand_map(one), 1),
        "fig12": (plot_maps.plot_sdm_map(sdm), 1),
        "fig15": (plot_maps.plot_bin_statistics([stats, stats]), 4),
        "fig16": (plot_maps.plot_mad([stats, stats]), 2),
        "fig18": (plot_maps.plot_exceedance(exceedance), 2),
        "pbin": (plot_maps.plot_bin_probabilities(probability.bin_probabilities()), 1),
    }
    for name, (fig, n_maps) in figures.items():
        _assert_reads_whole(fig)
        colorbars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
        assert len(colorbars) == n_maps, name
        titles = [ax.get_title(loc="left") for ax in fig.axes if ax.get_label() != "<colorbar>"]
        if n_maps > 1 and name != "pbin":
            assert [t[: len(r"$\mathbf{(a)}$")] for t in titles][:2] == [r"$\mathbf{(a)}$", r"$\mathbf{(b)}$"], name
        from matplotlib.text import Text

        text = " ".join(t.get_text() for t in fig.findobj(Text))
        for spelled in ("alpha", "gamma", "omega", "zeta", "theta"):
            assert f"{spelled} " not in text.replace("\\" + spelled, ""), (name, spelled)


def test_the_bounds_check_finds_text_outside():
    """The check itself: a legend wider than its figure and a label pushed off it are found."""
    fig, ax = plotting.subplots(figsize=(3, 2))
    ax.plot([0, 1], [0, 1], label="a label far longer than this small figure is wide, as before")
    fig.legend(loc="lower center", ncol=1)
    ax.text(1.3, 0.5, "off the edge", transform=ax.transAxes, clip_on=False)
    found = {getattr(a, "get_text", lambda: "legend")() for a, _ in plotting.text_outside_figure(fig)}
    assert found == {"legend", "off the edge", ax.get_legend_handles_labels()[1][0]}
    ax.set_xticks([0, 0.5, 1], ["a long tick label", "another long one", "and a third"])
    assert len(plotting.overlapping_tick_labels(fig)) == 2


def test_the_house_style_check_finds_each_departure():
    """The check itself (issue 26): an unlettered panel, a label without its unit, an upright
    symbol, a spelled Greek letter, a title of six digits, a legend entry nothing draws and a
    contour label on a line it does not label are each found; the same figure put right passes."""
    from matplotlib.lines import Line2D

    def figure(right):
        fig, (a, b) = plotting.subplots(1, 2, figsize=(8, 3.5))
        x = np.linspace(0, 4, 60)
        a.plot(x, np.sin(x), color="C0")
        a.set(xlabel=r"$t$ [s]" if right else "t [s]", ylabel=r"$\theta$ [rad]" if right else "theta")
        yy, xx = np.mgrid[0:1:40j, 0:4:40j]
        lines = b.contour(xx, yy, xx, levels=[2.0], colors="k")
        b.clabel(lines, fmt="%g", inline=True, manual=[(2.0, 0.5)])
        if not right:
            b.axhline(0.5, color="k", ls="--")  # through the label
        b.set(xlabel=r"$\omega/p$ [-]", ylabel=r"$Ap/(g\tan\alpha)$ [-]")
        b.set_title("map")
        if right:
            plotting.panel_letters([a, b])
        handles = [Line2D([], [], color="C0", label="response")]
        if not right:
            handles.append(Line2D([], [], ls="none", marker="o", mfc="none", color="0.3", label="never drawn"))
        a.legend(handles=handles, fontsize=7)
        fig.suptitle("H = 9.5 m" if right else "H = 9.699844 m, omega = 3 rad/s", fontsize=9)
        return fig

    found = " | ".join(plotting.house_style_findings(figure(right=False)))
    for expected in (
        "panels without a letter",
        "'t [s]' has a symbol outside mathematics",
        "'theta' has no unit in brackets",
        "'theta' has a symbol outside mathematics",
        "prints 9.699844",
        "spells a Greek letter",
        "lists 'never drawn'",
        "the text '2' lies on a line",
    ):
        assert expected in found, (expected, found)
    assert plotting.house_style_findings(figure(right=True)) == []
    assert plotting.readable("omega = 3.141593 rad/s, $\\gamma$ = 2.5") == r"$\omega$ = 3.14 rad/s, $\gamma$ = 2.5"


def test_spectrum_figures_read_whole(spectra, record):
    from rocking.comparisons import record_wavelet_spectra
    from rocking.plots.spectra import plot_record_wavelet_spectra, plot_rocking_spectra

    # long record names must not push the legend over the figure's edges (they did at 130 dpi)
    fig = plot_rocking_spectra(spectra, title=None)
    _assert_reads_whole(fig)
    legend_text = [t.get_text() for t in fig.legends[0].get_texts()]
    assert all(len(line) <= 48 for t in legend_text for line in t.splitlines())
    assert not any(t.endswith(("Cent", "Arr")) for t in legend_text)  # cut at words, not inside one
    _assert_reads_whole(plot_rocking_spectra(spectra[:1], linear=False))
    comparison = record_wavelet_spectra(
        record, [(5.0, 0.3), (3.0, 0.5)], omega_n_over_p=np.linspace(2, 30, 3), execution=Execution(use_cache=False)
    )
    _assert_reads_whole(plot_record_wavelet_spectra(comparison))


def test_wavelet_fit_figure_reads_whole(record):
    from rocking.fitting import fit_wavelet
    from rocking.plots.ground import plot_wavelet_fit

    fig = plot_wavelet_fit(record, fit_wavelet(record, n_pulses=2))
    _assert_reads_whole(fig)


GROUND = "ground acceleration"


def test_response_figures_read_whole_for_every_model():
    """Every model's history has the panels its state has: the ground, theta/alpha where it
    rocks, u where it deforms (a tower: one curve per mass, in its own panel row)."""
    pulse = MPWavelet(0.9 * G * math.tan(0.15) / 1.0, 4.0, 1.0, 0.0)
    tower = MultiMassStructure(1.0, (4.0, 8.0, 12.0), (1e5, 1e5, 1e5), (4e7,) * 3, 0.05)
    for structure, titles, symbols in (
        (FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05), [GROUND, "rotation", "deformation"], ["$u$"]),
        (RigidBlock.from_dimensionless(1.0, 0.15), [GROUND, "rotation"], []),
        (LinearOscillator(10.0, 0.05), [GROUND, "deformation"], ["$u$"]),
        (
            tower,
            [GROUND, "rotation"] + [f"deformation of mass {i}" for i in (1, 2, 3)],
            ["$u_{1}$", "$u_{2}$", "$u_{3}$"],
        ),
    ):
        response = simulate(structure, pulse)
        fig = response.plot()
        _assert_reads_whole(fig)
        assert [ax.get_title(loc="left").split(None, 1)[1] for ax in fig.axes] == titles, structure
        rows = fig.axes[len(titles) - len(symbols) :]
        # one row per coordinate, each with its own symbol and unit and its one curve
        assert [ax.get_ylabel() for ax in rows] == [f"{symbol} [mm]" for symbol in symbols]
        for ax, u in zip(rows, np.atleast_2d(response.u)):
            (line,) = ax.get_lines()
            np.testing.assert_allclose(line.get_ydata(), 1000 * u)


def test_ground_panel_is_drawn_from_the_record_samples(record):
    """The plotted peak is the record's PGA (it was 0.42 g against 0.442 g from the output grid)."""
    structure = FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    response = simulate(structure, record, t_end=8.0)
    fig = response.plot()
    ground = fig.axes[0].lines[0]
    assert np.max(np.abs(ground.get_ydata())) == pytest.approx(record.pga / G, rel=1e-12)
    np.testing.assert_allclose(ground.get_xdata(), record.time)


def test_overturning_marker_inside_the_axes():
    """A pulse that overturns the rigid block: the marker sits inside the x range shown."""
    block = RigidBlock.from_dimensionless(1.0, 0.15)
    response = simulate(block, MPWavelet(3.0 * G * math.tan(0.15), 3.0, 1.0, 0.0))
    assert response.overturned
    fig = response.plot()
    ax = fig.axes[1]
    lo, hi = ax.get_xlim()
    assert lo <= response.t_overturn <= hi
    marker = [t for t in ax.texts if "overturned" in t.get_text()]
    assert marker
    _assert_reads_whole(fig)
    box = marker[0].get_window_extent(plotting._renderer(fig))
    assert ax.bbox.x0 <= box.x0 and box.x1 <= ax.bbox.x1


def test_pm1_lines_are_labelled():
    fig = simulate(FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05), MPWavelet(0.5, 4.0, 1.0, 0.0)).plot()
    texts = [t.get_text() for t in fig.axes[1].texts]
    assert r"$\theta = +\alpha$" in texts and r"$\theta = -\alpha$" in texts


def test_dpi_and_formats(tmp_path):
    fig = simulate(RigidBlock.from_dimensionless(1.0, 0.15), MPWavelet(0.1, 4.0, 1.0, 0.0)).plot()
    from PIL import Image

    plotting.save(fig, tmp_path / "a.png", dpi=100)
    with plotting.output_dpi(50):
        plotting.save(fig, tmp_path / "b.png", dpi=100)  # the block's choice (the CLI's) wins
    width_a = Image.open(tmp_path / "a.png").size[0]
    width_b = Image.open(tmp_path / "b.png").size[0]
    assert width_a == pytest.approx(2 * width_b, abs=2)
    plotting.save(fig, tmp_path / "c.pdf")
    plotting.save(fig, tmp_path / "c.svg")
    assert (tmp_path / "c.pdf").read_bytes()[:4] == b"%PDF"
    assert b"<svg" in (tmp_path / "c.svg").read_bytes()[:2000]
    with pytest.raises(ValueError, match="suffix"):
        plotting.save(fig, tmp_path / "c.xyz")
    with pytest.raises(ValueError, match="dpi"):
        plotting.save(fig, tmp_path / "d.png", dpi=0)


def test_figures_leave_pyplot_alone():
    import matplotlib

    backend = matplotlib.get_backend()
    simulate(RigidBlock.from_dimensionless(1.0, 0.15), MPWavelet(0.1, 4.0, 1.0, 0.0)).plot()
    assert matplotlib.get_backend() == backend


@pytest.mark.parametrize("figure", ["2", "5", "6", "9", "10", "11", "14", "17"])
def test_paper_figures_read_whole(figure, tmp_path, monkeypatch):
    """The paper's own figure code draws through the shared layer too: each figure it saves
    (at --quick size) keeps its text inside, and a figure of several panels letters them."""
    from rocking import paper

    saved = []
    original = plotting._Figure.savefig

    def keep(self, fname, *args, **kwargs):
        saved.append(self)
        return original(self, fname, *args, **kwargs)

    monkeypatch.setattr(plotting._Figure, "savefig", keep)
    paper.run(figure, out=tmp_path, quick=True, execution=Execution(use_cache=False))
    assert saved
    for fig in saved:
        _assert_reads_whole(fig)
        panels = [ax for ax in fig.axes if ax.get_visible() and ax.get_xlabel() and ax.get_label() != "<colorbar>"]
        if len(panels) > 1:
            lettered = [ax for ax in panels if re.match(r"\$\\mathbf\{\([a-z]\)\}\$", ax.get_title(loc="left"))]
            assert len(lettered) == len(panels), (figure, [ax.get_title(loc="left") for ax in panels])


def test_a_tower_spectrum_says_what_it_sweeps_and_lists_only_what_it_draws():
    """Issue 26: a tower's spectrum runs over its first frequency omega_1 with the first mode's
    damping zeta_1; the title has three significant digits; the legend has no marker no curve
    draws."""
    import re

    from rocking.spectra import structure_spectrum

    tower = MultiMassStructure(2.0, (5.0, 10.0, 15.0), (1e5,) * 3, (4e7, 3e7, 2e7), (0.05, 0.03, 0.03))
    spectrum = structure_spectrum(
        MPWavelet(0.4, 3.0, 2.0, 0.0), tower, omega_n=[4.0, 12.0, 20.0], execution=Execution(use_cache=False)
    )
    fig = spectrum.plot(linear=False)
    _assert_reads_whole(fig)
    assert fig.axes[0].get_xlabel() == r"$\omega_1$ [rad/s]"
    title = fig._suptitle.get_text()
    assert title.startswith("multi-mass:") and r"$\zeta_1$ = 0.05" in title
    assert not re.search(r"\d\.\d{4,}", title), title
    drawn = {line.get_marker() for ax in fig.axes for line in ax.get_lines() if len(line.get_xdata())}
    for text, handle in zip(fig.legends[0].get_texts(), fig.legends[0].legend_handles):
        marker = handle.get_marker() if hasattr(handle, "get_marker") else "None"
        assert marker in ("None", "", None) or marker in drawn, (text.get_text(), marker)


def test_lower_bounds_under_vertical_motion_are_marked_on_spectra_and_maps():
    """Issue 27: a spectrum's runs that ended at free flight are drawn as open triangles with a
    legend entry and its SDM reads 'SDM >='; a map marks exactly its free-flight grid points;
    neither marks anything without vertical motion."""
    import warnings

    from rocking import probability
    from rocking.excitations import SinePulse
    from rocking.plots import maps as plot_maps
    from rocking.spectra import rocking_spectrum

    omega_n = np.linspace(2.0, 50.0, 5)
    kwargs = dict(p=1.0, alpha=0.15, zeta=0.05, omega_n=omega_n, execution=Execution(use_cache=False))
    pulse = MPWavelet(0.3, 3.0, 2.0, 0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        falling = rocking_spectrum(pulse, vertical=SinePulse(-1.3 * G, 1.0), **kwargs)
    plain = rocking_spectrum(pulse, **kwargs)
    assert falling.free_flight.all() and falling.sdm_is_lower_bound and not plain.sdm_is_lower_bound

    def triangles(fig):
        return sum(len(line.get_xdata()) for ax in fig.axes for line in ax.get_lines() if line.get_marker() == "^")

    fig = falling.plot(linear=False)
    _assert_reads_whole(fig)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert triangles(fig) == len(omega_n) and "ended at free flight (a lower bound)" in labels
    assert any("SDM >= " in label for label in labels), labels
    fig = plain.plot(linear=False)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert triangles(fig) == 0 and not any("free flight" in label for label in labels)
    assert any("SDM = " in label for label in labels)

    grid = dict(omega_over_p=[2.0, 3.0, 5.0], amplitude=[0.4, 0.7, 1.0], execution=Execution(use_cache=False))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        shaken = maps.demand_map("1B", 8.0, vertical_ratio=2.0, **grid)
        shaken_bins = maps.bin_maps(8.0, vertical_ratio=2.0, **grid)
    ended = int(shaken["free_flight"].sum())
    assert 0 < ended < 9, "the check needs grid points with and without free flight"
    fig = plot_maps.plot_demand_map(shaken)
    _assert_reads_whole(fig)
    assert triangles(fig) == ended
    assert triangles(plot_maps.plot_demand_map(maps.demand_map("1B", 8.0, **grid))) == 0
    stats = maps.bin_statistics(shaken_bins)
    assert (stats["free_flight"] == shaken_bins["free_flight"].any("bin")).all()
    assert triangles(plot_maps.plot_bin_statistics([stats])) == 2 * int(stats["free_flight"].sum())
    lam = probability.exceedance(shaken_bins, [0.1, 0.5]).expand_dims(structure=["8.0"])
    fig = plot_maps.plot_exceedance(xr.Dataset({"exceedance": lam}))
    _assert_reads_whole(fig)
    assert triangles(fig) == 2 * int(lam["free_flight"].sum())


def test_panels_meant_to_be_compared_share_their_levels():
    """Issue 24 item 5: Figs 13 and 14 draw their SDM maps in one figure with one set of levels
    (a shade is one value in every panel) and panel letters, as do the MAD maps of Fig. 16 and
    the median and maximum maps of Fig. 15, though each panel's values span another range."""
    from rocking.plots import maps as plot_maps

    w, a = np.linspace(1.0, 8.0, 8), np.linspace(0.1, 1.0, 6)
    ww, aa = np.meshgrid(w, a, indexing="ij")

    def sdm(scale):
        values = np.clip(scale * aa / ww, 0, 1)
        return xr.Dataset(
            {"sdm": (("omega_over_p", "amplitude"), values)},
            coords={"omega_over_p": w, "amplitude": a},
            attrs={"omega_n0": 2.0, "omega_nf": 50.0},
        )

    datasets = [sdm(s) for s in (0.5, 1.0, 3.0, 6.0)]
    fig = plot_maps.plot_sdm_maps(datasets, ["one", "two", "three", "four"])
    _assert_reads_whole(fig)
    drawn = [ax for ax in fig.axes if ax.get_title(loc="left")]
    assert [ax.get_title(loc="left").split("$")[1] for ax in drawn] == [rf"\mathbf{{({k})}}" for k in "abcd"]
    filled = [next(c for c in ax.collections if hasattr(c, "levels") and c.filled) for ax in drawn]
    assert all(list(f.levels) == list(filled[0].levels) for f in filled)
    own = [[lv for lv in plot_maps.SDM_LEVELS if float(d.sdm.min()) < lv < float(d.sdm.max())] for d in datasets]
    assert len({tuple(o) for o in own}) > 1, "the panels' own ranges differ: the check needs that"
    with pytest.raises(ValueError, match="one title per map"):
        plot_maps.plot_sdm_maps(datasets, ["one"])

    stats = [
        xr.Dataset(
            dict.fromkeys(("median", "maximum", "mad"), (("omega_over_p", "amplitude"), f * d.sdm.values)),
            coords={"omega_over_p": w, "amplitude": a},
        )
        for f, d in zip((0.3, 1.0), datasets[1:3])
    ]
    for fig in (plot_maps.plot_mad(stats), plot_maps.plot_bin_statistics(stats)):
        levels = [list(c.levels) for ax in fig.axes for c in ax.collections if hasattr(c, "levels") and c.filled]
        assert len(levels) >= 2 and all(lv == levels[0] for lv in levels)


def test_a_demand_map_marks_where_the_structure_overturned():
    from rocking.plots import maps as plot_maps

    grid = dict(omega_over_p=[1.5, 2.0, 3.0, 6.0], amplitude=[0.3, 0.9, 1.5], execution=Execution(use_cache=False))
    ds = maps.demand_map("1A", "rigid", **grid)
    fell = int(ds["overturned"].sum())
    assert 0 < fell < ds["overturned"].size, "the check needs points that overturn and points that do not"
    fig = plot_maps.plot_demand_map(ds)
    _assert_reads_whole(fig)
    crosses = sum(len(line.get_xdata()) for ax in fig.axes for line in ax.get_lines() if line.get_marker() == "x")
    assert crosses == fell
    assert "overturned" in [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]


def test_the_ida_figure_reads_whole_in_the_house_style():
    """Issue 28: the IDA curves (broken where they overturned, the overturned runs as crosses in
    their column) and the fragility curves with their stripes."""
    from rocking.assessment import ida
    from rocking.plots.assessment import OVERTURNED_AT, plot_ida

    result = ida(
        RigidBlock.from_dimensionless(2.0, 0.2),
        ["p695:farfield:3:a", "p695:farfield:5:a"],
        im="pga/(g tan alpha)",
        im_range=(0.5, 6.0),
        resolution=0.1,
        execution=Execution(use_cache=False),
    )
    fig = plot_ida(result)
    _assert_reads_whole(fig)
    crosses = [line for line in fig.axes[0].get_lines() if line.get_marker() == "x"]
    n_overturned = sum(int(c.trace.overturned.sum()) for c in result.curves)
    assert sum(len(line.get_xdata()) for line in crosses) == n_overturned > 0
    assert all(np.all(line.get_xdata() == OVERTURNED_AT) for line in crosses)

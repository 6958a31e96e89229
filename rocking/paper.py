"""Regenerate the paper's figure types and Table 2 from the toolkit (``rocking paper``).

Each figure function draws its PNG(s) into an output folder and returns what it found, as
numbers, beside the paper's own statement, and a verdict computed from those numbers, so that
the docs' gallery can show both honestly, whether they agree or not. ``quick=True`` uses coarse
grids that run in minutes.

Verdicts. Each figure tests the paper's statement by a few checks, each a number and a
criterion stated in the code (the ``criterion`` of each check, printed beside it): the verdict
is ``agrees`` when every check holds, ``differs`` when none does, and ``partly`` otherwise.
Checks are made where the paper makes its claim (e.g. Fig. 14's "generally" over the whole
permissible map); a narrower reading of the toolkit's own is a check of its own, labelled so in
its claim (Fig. 14 in the sensitive region omega/p < 4).

The amplitude axis of every map and of Fig. 11 ends at the paper's permissible range (Sect.
4.1.1, :func:`rocking.maps.permissible_amplitude`: A <= 1.5 m/s, A p/(g tan alpha) <= 1.01 for
the paper's structure); ``beyond_permissible=True`` extends it to 1.5.

The paper's records are not all in the FEMA P695 sets that ship with the toolkit; where a
record is missing, the nearest P695 record of the same event or kind stands in, and the
finding says which.
"""

import dataclasses
import json
import math
import re
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from . import bins, comparisons, maps, paper_numbers, probability, records, spectra, sweep
from ._version import __version__
from .constants import PAPER_ALPHA, PAPER_OMEGA_N, PAPER_P, PAPER_ZETA, G
from .excitations import MPWavelet
from .fitting import fit_wavelet
from .impact import ImpactLaw
from .intensity import intensity_measures, pulse_period
from .options import Execution
from .outputs import check_folder, check_target, write_text
from .paper_units import finding_units
from .plots.base import panel_letters, pyplot, readable
from .scaling import scale_record
from .simulate import simulate
from .structures import FlexibleStructure, LinearOscillator

#: The paper's structure (Sect. 3.1.1).
P, ALPHA, OMEGA_N, ZETA = PAPER_P, PAPER_ALPHA, PAPER_OMEGA_N, PAPER_ZETA

#: Stand-ins from the P695 sets: the paper's EC Diff Array is not there. Fig. 2 uses the P695
#: record of the same event (Imperial Valley 1979) whose published pulse period is nearest the
#: EC Diff Array's (Baker 2007: EC Diff Array 5.9 s; El Centro #7 4.2 s, #6 3.8 s), scaled with
#: Record.scaled to the EC Diff Array's PGV; El Centro #6 unscaled (PGV 1.12 m/s) overturns the
#: paper's structure, the opposite of the figure's point.
NONPULSE_RECORD = "p695:nearfield_no_pulse:16:a"  # Imperial Valley 1979, Bonds Corner, FN
FIG2_PULSE_RECORD = "p695:nearfield_pulse:2:a"  # Imperial Valley 1979, El Centro Array #7, FN
#: The PGV [m/s] of the paper's EC Diff Array record (Table 2), to which Fig. 2's stand-in is scaled.
EC_DIFF_ARRAY_PGV = 0.71
PULSE_RECORD = "p695:nearfield_pulse:1:a"  # Imperial Valley 1979, El Centro Array #6, FN (Figs 6, 7)
PULSE_SET = [f"p695:nearfield_pulse:{i}:a" for i in range(1, 10)]
NONPULSE_SET = [f"p695:nearfield_no_pulse:{i}:a" for i in range(15, 24)]
FIT_RECORDS = [
    "p695:nearfield_pulse:8:a",
    "p695:nearfield_pulse:9:a",
    "p695:nearfield_pulse:1:a",
    "p695:nearfield_pulse:12:a",
]  # Lucerne, Rinaldi, El Centro #6, TCU065
#: Fig. 5's sample: the P695 near-field pulse records, fault normal (the toolkit's Table 3).
FIG5_RECORDS = [f"p695:nearfield_pulse:{i}:a" for i in range(1, 15)]
#: Fig. 9's records, those of the paper's that the P695 sets hold (Pacoima Dam is in none of
#: them): (address, omega/p, what the paper shows with it, the direction it states, see
#: :func:`fig9_checks`). El Centro #7 (bin 3B, a good fit) stands in for the paper's unnamed 3B
#: record of the sensitive region; the Cape Mendocino record is the paper's station, its
#: fault-parallel component (the paper's "Cape Mendocino (FP)"), from the P695 no-pulse set.
FIG9_RECORDS = [
    ("p695:nearfield_pulse:2:a", 3.0, "sensitive region (omega/p < 4), bin 3B", "sensitive"),
    ("p695:nearfield_pulse:4:a", 5.0, "a low-frequency acceleration pulse precedes the pulse", "either"),
    ("p695:nearfield_no_pulse:22:b", 5.0, "a large acceleration pulse (E_p > 0.15)", "below"),
    ("p695:nearfield_pulse:3:a", 5.0, "two coherent pulses (E_th < 0.6)", "poor"),
]
#: Fig. 9's record of the paper that no P695 set holds.
FIG9_MISSING = "Pacoima Dam (E_th = 0.5: a single coherent pulse of a relatively high frequency)"
#: Fig. 9's bar: a mean signed gap (wavelet - record) of the capped demand beyond this [-] is an
#: over- or underestimate; Fig. 7's good prediction stays within it (its mean |gap| <= 0.1).
FIG9_BAR = 0.1
#: Fig. 9's "stiff structures" of its top-left panel: omega_n/p above this [-].
FIG9_STIFF = 6.0

#: Fig. 6: the record's structure is this many times the size R of the wavelet's [-] ("almost
#: nine times larger and three times more flexible": p and omega_n a third).
SIZE_RATIO_FIG6 = 9.0

#: What the paper says each figure shows (its Sects. 3 and 4), for the gallery.
PAPER_STATEMENTS = {
    "2": "The non-pulse record (Bonds Corner) causes repeated uplift and small rocking; the pulse-type "
    "record (EC Diff Array) causes larger rocking for a much smaller PGA, governed by its coherent pulse; elastic "
    "deformations excited at impacts are quickly damped out (base isolation).",
    "3": "Pulse-type records induce larger rocking than non-pulse records of similar PGA; non-pulse "
    "rocking is typically limited to about 0.1 alpha.",
    "4": "The M&P wavelet captures the coherent velocity pulse; large acceleration pulses distort the fit.",
    "5": "For good fits (E_p < 0.15, E_th > 0.6), least-squares lines through the origin give an almost one "
    "to one relation between A and PGV and between omega and 2 pi/T_p; with all fits A = 0.87 PGV; "
    "omega lies in 0.75-6.0 rad/s.",
    "6": "Two structures of different size under the scaled record and a wavelet with the same "
    "dimensionless groups respond differently in dimensional terms but alike in dimensionless terms.",
    "7": "For a record with a good fit the wavelet's dimensionless spectra follow the record's within 0.1 alpha.",
    "8": "Records of one bin scaled to one intensity give similar dimensionless spectra to the bin's "
    "representative wavelet, for omega/p >= 4.",
    "9": "In the sensitive region (omega/p < 4) the 3B wavelet underestimates the rocking of stiff "
    "structures (omega_n/p > 6) at A p/(g tan alpha) = 0.3, as it does not predict uplift, and "
    "overestimates it at 0.9; where a low-frequency acceleration pulse precedes the coherent pulse "
    "(Parachute Test Site) the response may be over- or underestimated depending on the intensity; a "
    "large acceleration pulse (Cape Mendocino, E_p = 0.51) decreases the response in both cases; with two "
    "long coherent pulses (Sturno, E_th = 0.35) a single pulse may be inadequate.",
    "10": "Pulse analysis is sensitive for omega/p < 4 and below A omega/(g tan alpha) = 1.25.",
    "11": "Low-frequency pulses (1.5 < omega/p < 3) are the most detrimental; for omega/p < 1.5 only "
    "flexible structures rock and overturn.",
    "12": "The SDM map shows where a pulse shape is destructive over the whole range of omega_n.",
    "13": "Increasing gamma generally increases the rocking demand, most for omega/p < 4, less smoothly.",
    "14": "The asymmetric pulse (phi = 0) generally causes much more rocking than the symmetric one "
    "(phi = pi/2), but not uniformly.",
    "15": "The maximum over the 20 bins is notably above the median, especially for omega/p < 4; the "
    "omega_n/p = 24 and rigid maps are nearly identical.",
    "16": "The median absolute deviation over the bins reaches 0.4 alpha in the sensitive region and "
    "up to 0.15 alpha elsewhere.",
    "17": "f(gamma) and f(phi) are Gaussians (Halldorsson et al. 2011; their parameters are not in our "
    "copy): the toolkit fits Gaussians to its own M&P fits of the P695 near-field pulse records.",
    "18": "Exceedance probabilities of theta_max/alpha > x over the bins, for omega_n/p = 4 and 24.",
    "table2": "For non-pulse records PGV and MIV correlate best with the SDM; for pulse-type records "
    "PGV has the highest rank correlation.",
    "impact-laws": "The impact model is Acikgoz & DeJong (2012)'s; for the paper's slender structure "
    "(alpha = 0.15) low energy dissipation is expected at impacts (Housner's mechanism).",
}

#: The verdicts, from best to worst; "describes" where no check can fail (only descriptions), "not
#: reproducible" where the paper's inputs are not available and the figure shows the toolkit's own.
VERDICTS = ("agrees", "partly", "differs", "describes", "not reproducible")
#: The kinds of check. "model": a verdict on the rocking model, which a wrong model flips
#: (tests/test_paper_verdicts.py runs every figure under wrong ones: the `restitution` law with
#: r = 0.7, the `sticking` law, zeta = 0.2); "data": a verdict on the records and their fits, in
#: which no structural model enters (the same under every model; it fails with other data or
#: another fit); "description": a property of the figure that holds under every wrong model
#: tried, shown but not counted in the verdict.
CHECK_KINDS = ("model", "data", "description")
#: The kinds that count in a verdict.
VERDICT_KINDS = ("model", "data")


def check(
    claim: str,
    value: Any,
    holds: bool,
    criterion: str,
    kind: str = "model",
    printed: bool = False,
    unit: str | dict[str, str] | tuple[str, ...] | None = None,
) -> dict[str, Any]:
    """One test of a paper's statement.

    Parameters
    ----------
    claim : str
        The paper's claim.
    value : float or dict
        The measured value (a number or a dict of numbers), in the unit the claim states.
    holds : bool
        Whether it holds.
    criterion : str
        What it was judged by.
    kind : str
        One of :data:`CHECK_KINDS`: "model", "data" (both count in the verdict) or "description".
    printed : bool
        Whether the check compares with a number the paper prints (a table's cell, a value its
        text gives), against the tolerance its criterion states.
    unit : str, dict, tuple of str or None
        The unit of the value [UDUNITS unit string, "1" dimensionless]: one for every number of
        it, one per entry's name (a dict), one per position (a list), or None where the names
        of its entries say it (:mod:`rocking.paper_units`).

    Returns
    -------
    dict
        claim, value, holds, criterion, kind, printed, unit.
    """
    if kind not in CHECK_KINDS:
        raise ValueError(f"a check's kind is one of {CHECK_KINDS}, got {kind!r}")
    return {
        "claim": claim,
        "value": value,
        "holds": bool(holds),
        "criterion": criterion,
        "kind": kind,
        "printed": bool(printed),
        "unit": unit,
    }


def verdict(checks: list[dict[str, Any]], not_reproducible: str | None = None) -> str:
    """The verdict on a figure from its checks.

    Parameters
    ----------
    checks : list of dict
        As :func:`check` makes them.
    not_reproducible : str, optional
        Why the paper's figure cannot be reproduced here (then the verdict says so).

    Returns
    -------
    str
        'not reproducible' if so; else over the checks that count (:data:`VERDICT_KINDS`):
        'agrees' if every one holds, 'differs' if none does, 'partly' otherwise, and 'describes'
        where there is none (the figure is shown, its checks describe it).
    """
    if not_reproducible:
        return "not reproducible"
    held = [c["holds"] for c in checks if c["kind"] in VERDICT_KINDS]
    if not held:
        return "describes"
    if all(held):
        return "agrees"
    return "partly" if any(held) else "differs"


def _grids(quick, beyond=False):
    """(omega/p grid, amplitude grid up to the permissible bound, omega_n grid [rad/s] for
    spectra, n omega_n for SDM maps)."""
    n = 8 if quick else 30
    amplitude = maps.amplitude_grid(n, p=P, alpha=ALPHA, beyond_permissible=beyond)
    if quick:
        return np.linspace(1, 8, 8), amplitude, np.linspace(2, 50, 13), 9
    return np.linspace(1, 8, 30), amplitude, np.linspace(2, 50, 49), 49


def _amplitude_top(options):
    return maps.EXTENDED_AMPLITUDE_MAX if options.get("beyond_permissible") else maps.permissible_amplitude(P, ALPHA)


def _zeta(options):
    """The damping ratio of the run [-]: the paper's, or the one :func:`run` was given."""
    return options.get("zeta", ZETA)


def _paper_structure(options):
    return FlexibleStructure.from_dimensionless(P, ALPHA, OMEGA_N / P, _zeta(options))


def figure_2(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Time histories of a non-pulse and a pulse-type record and the responses (Fig. 2).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    plt = pyplot(out)
    structure = _paper_structure(options)
    fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex="col", constrained_layout=True)
    found: dict[str, dict[str, Any]] = {}
    pulse = records.load(FIG2_PULSE_RECORD)
    factor = EC_DIFF_ARRAY_PGV / pulse.pgv
    cases = (
        (NONPULSE_RECORD, records.load(NONPULSE_RECORD), "non-pulse"),
        (FIG2_PULSE_RECORD, pulse.scaled(factor), "pulse"),
    )
    for col, (address, rec, kind) in enumerate(cases):
        r = simulate(structure, rec, t_end=rec.duration, **_law(options))
        lin = simulate(LinearOscillator(OMEGA_N, _zeta(options)), rec, t_end=rec.duration)
        t = rec.time
        axes[0, col].plot(t, rec.acceleration / G, color="0.3", lw=0.6)
        scale = (
            f", scaled x{factor:.3f} to PGV {EC_DIFF_ARRAY_PGV} m/s (stand-in for EC Diff Array)"
            if kind == "pulse"
            else ""
        )
        axes[0, col].set_title(textwrap.fill(rec.name + scale, 60), fontsize=8)
        axes[1, col].plot(t, rec.velocity(), color="0.3", lw=0.8)
        axes[2, col].plot(r.t, r.theta / ALPHA, lw=0.9)
        if r.overturned:
            axes[2, col].set_ylim(-1.5, 1.5)
            axes[2, col].axvline(r.t_overturn, color="C3", lw=0.8)
            axes[2, col].text(r.t_overturn, 1.2, " overturns", color="C3", fontsize=8)
        axes[3, col].plot(lin.t, lin.u * 1000, color="0.6", lw=0.7, label="linear oscillator")
        axes[3, col].plot(r.t, r.u * 1000, color="C1", lw=0.9, label="rocking structure")
        found[kind] = dict(
            address=address,
            record=rec.name,
            scale_factor=factor if kind == "pulse" else 1.0,
            pga_g=rec.pga / G,
            pgv=rec.pgv,
            theta_max_over_alpha=r.theta_max_over_alpha,
            n_uplifts=r.n_uplifts,
            n_impacts=r.n_impacts,
            u_max_rocking_mm=float(np.max(np.abs(r.u)) * 1000),
            u_max_linear_mm=float(np.max(np.abs(lin.u)) * 1000),
            overturned=r.overturned,
        )
    for ax, label in zip(axes[:, 0], (r"$\ddot u_g$ [g]", r"$\dot u_g$ [m/s]", r"$\theta/\alpha$ [-]", r"$u$ [mm]")):
        ax.set_ylabel(label)
    axes[3, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel(r"$t$ [s]")
    panel_letters(axes)
    fig.savefig(out / "fig2.png", dpi=110)
    plt.close(fig)
    n, pu = found["non-pulse"], found["pulse"]
    checks = [
        check(
            "the non-pulse record causes repeated uplift",
            n["n_uplifts"],
            n["n_uplifts"] >= 3,
            ">= 3 uplifts",
            kind="description",
            unit="1",
        ),
        check(
            "the pulse-type record causes larger rocking for a smaller PGA",
            {
                "theta_max/alpha pulse": pu["theta_max_over_alpha"],
                "theta_max/alpha non-pulse": n["theta_max_over_alpha"],
                "PGA pulse [g]": pu["pga_g"],
                "PGA non-pulse [g]": n["pga_g"],
            },
            pu["theta_max_over_alpha"] > n["theta_max_over_alpha"]
            and pu["pga_g"] < n["pga_g"]
            and not pu["overturned"],
            "larger theta_max/alpha, smaller PGA, no overturning",
        ),
        check(
            "rocking limits the elastic deformation (base isolation)",
            {
                "pulse": pu["u_max_rocking_mm"] / pu["u_max_linear_mm"],
                "non-pulse": n["u_max_rocking_mm"] / n["u_max_linear_mm"],
            },
            pu["u_max_rocking_mm"] < pu["u_max_linear_mm"] and n["u_max_rocking_mm"] < n["u_max_linear_mm"],
            "max|u| rocking / max|u| linear < 1 for both records",
            kind="description",
            unit="1",
        ),
    ]
    why = (
        f"the paper's EC Diff Array is not in the P695 sets; {pulse.name} is the P695 record of the same event "
        "whose published pulse period (Baker 2007: 4.2 s) is nearest the EC Diff Array's (5.9 s), scaled by "
        f"Record.scaled x{factor:.3f} to the EC Diff Array's PGV of {EC_DIFF_ARRAY_PGV} m/s (El Centro #6, "
        "unscaled, overturns the paper's structure, the opposite of the figure's point)"
    )
    return {"files": ["fig2.png"], "found": {"stand-in": why, **found, "checks": checks}}


def _spectra_of(addresses, omega_n, **options):
    return [
        spectra.rocking_spectrum(
            records.load(a),
            p=P,
            alpha=ALPHA,
            zeta=_zeta(options),
            omega_n=omega_n,
            **_sweep_options(options),
            **_law(options),
        )
        for a in addresses
    ]


def _law(options):
    return {k: v for k, v in options.items() if k == "impact"}


def stand_in_sets() -> str:
    """What stands in for the eighteen records of the paper's Fig. 3 and Table 2: the FEMA P695
    near-field sets (:data:`PULSE_SET`, :data:`NONPULSE_SET`), and which of their records are the
    paper's own (the same station and component, :data:`rocking.paper_numbers.TABLE2_COUNTERPARTS`).

    Returns
    -------
    str
        The sentence the findings give.
    """
    from .paper_numbers import TABLE2_COUNTERPARTS

    ours = set(PULSE_SET) | set(NONPULSE_SET)
    shared = [station for _, station, address, _, _ in TABLE2_COUNTERPARTS if address in ours]
    return (
        f"the FEMA P695 near-field records stand in for the paper's eighteen: pulse-type {PULSE_SET[0]} to "
        f"{PULSE_SET[-1]}, non-pulse {NONPULSE_SET[0]} to {NONPULSE_SET[-1]} (fault normal); {len(shared)} of "
        f"the {len(ours)} are records of the paper's ({', '.join(shared)})"
    )


def figure_3(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Rocking spectra of nine pulse-type and nine non-pulse records (Fig. 3).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.spectra import plot_rocking_spectra

    omega_n = _grids(quick)[2]
    pulse = _spectra_of(PULSE_SET, omega_n, **options)
    nonpulse = _spectra_of(NONPULSE_SET, omega_n, **options)
    plot_rocking_spectra(pulse, out / "fig3_pulse.png", title="pulse-type records (P695 near-field pulse)")
    plot_rocking_spectra(nonpulse, out / "fig3_nonpulse.png", title="non-pulse records (P695 near-field no pulse)")
    mean_pulse = float(np.mean([s.sdm for s in pulse]))
    mean_nonpulse = float(np.mean([s.sdm for s in nonpulse]))
    median_max = float(np.median([np.max(s.capped) for s in nonpulse]))
    checks = [
        check(
            "pulse-type records induce larger rocking than non-pulse records",
            {"mean SDM pulse": mean_pulse, "mean SDM non-pulse": mean_nonpulse},
            mean_pulse > mean_nonpulse,
            "mean SDM pulse > mean SDM non-pulse",
            kind="description",
            unit="1",
        ),
        check(
            "non-pulse rocking is typically limited to about 0.1 alpha",
            median_max,
            median_max <= 0.2,
            "median over the non-pulse records of max theta_max/alpha <= 0.2",
            unit="1",
        ),
    ]
    return {
        "files": ["fig3_pulse.png", "fig3_nonpulse.png"],
        "found": {
            "stand-in": stand_in_sets(),
            "mean_sdm_pulse": mean_pulse,
            "mean_sdm_nonpulse": mean_nonpulse,
            "median_of_max_demand_nonpulse": median_max,
            "sdm": {a: float(s.sdm) for a, s in zip(PULSE_SET + NONPULSE_SET, pulse + nonpulse)},
            "checks": checks,
        },
    }


def figure_4(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Velocity and acceleration of pulse records with their fitted M&P wavelets (Fig. 4).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.ground import plot_wavelet_fit

    files, found = [], {}
    for i, address in enumerate(FIT_RECORDS):
        rec = records.load(address)
        fit = fit_wavelet(rec)
        name = f"fig4_{i + 1}.png"
        plot_wavelet_fit(rec, fit, out / name)
        files.append(name)
        found[address] = dict(
            record=rec.name,
            good_fit=fit.good_fit,
            **{k: v for k, v in fit.as_dict().items() if k in ("A", "omega", "gamma", "phi", "Ep", "Eth", "bin")},
        )
    good = [f["good_fit"] for f in found.values()]
    distorted = [f["Ep"] >= 0.15 for f in found.values()]
    checks = [
        check(
            "the M&P wavelet captures the coherent velocity pulse",
            float(np.mean(good)),
            np.mean(good) >= 0.5,
            "at least half the fits good (E_p < 0.15 and E_th > 0.6)",
            kind="data",
            unit="1",
        ),
        check(
            "large acceleration pulses distort the fit of some records",
            int(np.sum(distorted)),
            any(distorted),
            "at least one fit with E_p >= 0.15",
            kind="data",
            unit="1",
        ),
    ]
    return {"files": files, "found": {**found, "checks": checks}}


def _through_origin(x, y):
    """Least-squares slope [-] of y = b x (the paper's regression with the intercept fixed at 0)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return float(np.dot(x, y) / np.dot(x, x))


def figure_5(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Fitted A and omega against PGV and 2 pi / T_p, with the regressions through the origin (Fig. 5).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.paper import plot_pulse_regressions

    rows: list[dict[str, Any]] = []
    fits = {}
    for address in FIG5_RECORDS:
        rec = records.load(address)
        fit = fits[address] = fit_wavelet(rec)
        rows.append(
            dict(
                address=address,
                record=rec.name,
                pgv=rec.pgv,
                tp=pulse_period(rec),
                A=fit.A,
                omega=fit.omega,
                good_fit=fit.good_fit,
            )
        )
    good = [r for r in rows if r["good_fit"]]
    slopes = {
        "A/PGV": tuple(_through_origin([r["pgv"] for r in sel], [abs(r["A"]) for r in sel]) for sel in (good, rows)),
        "omega/(2 pi/T_p)": tuple(
            _through_origin([2 * math.pi / r["tp"] for r in sel], [r["omega"] for r in sel]) for sel in (good, rows)
        ),
    }
    plot_pulse_regressions(rows, slopes, out / "fig5.png")
    omegas = [r["omega"] for r in rows]
    checks = [
        check(
            "A ~ PGV for good fits (almost one to one)",
            slopes["A/PGV"][0],
            0.85 <= slopes["A/PGV"][0] <= 1.15,
            "slope of |A| on PGV through 0 within [0.85, 1.15]",
            kind="data",
            unit="1",
        ),
        check(
            "omega ~ 2 pi/T_p for good fits (almost one to one)",
            slopes["omega/(2 pi/T_p)"][0],
            0.85 <= slopes["omega/(2 pi/T_p)"][0] <= 1.15,
            "slope of omega on 2 pi/T_p through 0 within [0.85, 1.15]",
            kind="data",
            unit="1",
        ),
        check(
            "with all fits A = 0.87 PGV",
            slopes["A/PGV"][1],
            abs(slopes["A/PGV"][1] - 0.87) <= 0.1,
            "slope of |A| on PGV over all fits within 0.87 +/- 0.1",
            kind="data",
            printed=True,
            unit="1",
        ),
        check(
            "omega lies in 0.75-6.0 rad/s",
            [min(omegas), max(omegas)],
            0.75 <= min(omegas) and max(omegas) <= 6.0,
            "every fitted omega in [0.75, 6.0] rad/s",
            kind="data",
            printed=True,
            unit="rad/s",
        ),
    ]
    table3_checks, table3 = _table3_printed_checks(fits)
    checks += table3_checks
    return {
        "files": ["fig5.png"],
        "found": {
            "Table 3 as printed": table3,
            "n_records": len(rows),
            "n_good_fits": len(good),
            "slopes (good fits, all fits)": {k: list(v) for k, v in slopes.items()},
            "records": {
                r["address"]: {k: r[k] for k in ("record", "pgv", "tp", "A", "omega", "good_fit")} for r in rows
            },
            "checks": checks,
        },
    }


def _table3_printed_checks(fits: dict[str, Any]) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """One check per legible row of Table 3 whose record the toolkit fits: the fitted wavelet
    (|A| [m/s], omega [rad/s], gamma [-], phi [rad], E_p, E_th [-], bin) against the printed one,
    within rocking.paper_numbers.TABLE3_TOLERANCES; and the numbers compared."""
    checks, found = [], {}
    for station, address in paper_numbers.TABLE3_COUNTERPARTS:
        printed = next(row for row in paper_numbers.TABLE3 if row["station"] == station)
        fit = fits[address].as_dict()
        mine = {"A": abs(fit["A"]), **{k: fit[k] for k in ("omega", "gamma", "phi", "Ep", "Eth")}}
        off = []
        for key, (kind, tolerance) in paper_numbers.TABLE3_TOLERANCES.items():
            reference = abs(printed[key]) if key == "A" else printed[key]
            gap = mine[key] / reference - 1 if kind == "relative" else mine[key] - reference
            if abs(gap) > tolerance:
                off.append(f"{key} {mine[key]:.3g} against {reference:g}")
        if fit["bin"] != printed["bin"]:
            off.append(f"bin {fit['bin']} against {printed['bin']}")
        polarity = "the same" if (fit["A"] > 0) == (printed["A"] > 0) else "the opposite (a record's sign)"
        found[station] = {
            "address": address,
            "toolkit": {**mine, "A (signed)": fit["A"], "bin": fit["bin"]},
            "paper": {k: printed[k] for k in ("A", "omega", "gamma", "phi", "Ep", "Eth", "bin")},
            "polarity": polarity,
            "outside the tolerances": off,
        }
        checks.append(
            check(
                f"Table 3, {station}: the fitted M&P wavelet is the printed one (A = {printed['A']:g} m/s, "
                f"omega = {printed['omega']:g} rad/s, gamma = {printed['gamma']:g}, phi = {printed['phi']:g} rad, "
                f"E_p = {printed['Ep']:g}, E_th = {printed['Eth']:g}, bin {printed['bin']})",
                {**{k: round(v, 3) for k, v in mine.items()}, "bin": fit["bin"]},
                not off,
                "|A| and omega within 5 %, gamma and phi within 0.05, E_p and E_th within 0.03, the same bin "
                f"(rocking.paper_numbers.TABLE3_TOLERANCES); polarity {polarity}"
                + (f"; outside: {', '.join(off)}" if off else ""),
                kind="data",
                printed=True,
            )
        )
    return checks, found


def figure_6(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """One record scaled for one structure, a wavelet for another, alike in dimensionless terms (Fig. 6).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    plt = pyplot(out)
    rec = records.load(PULSE_RECORD)
    fit = fit_wavelet(rec)
    target = dict(omega_over_p=4.0, amplitude=0.5, alpha=ALPHA, omega_n_over_p=10.0, zeta=_zeta(options))
    scaled = scale_record(rec, fit=fit, **target)
    # the paper's second structure, under the wavelet: the record's is "almost nine times larger
    # and three times more flexible", so this one has three times its p (p^2 = 3 g / (4 R)) and its
    # omega_n, the same omega_n/p
    p2 = SIZE_RATIO_FIG6**0.5 * scaled.p
    s2 = FlexibleStructure.from_dimensionless(p2, ALPHA, 10.0, _zeta(options))
    wavelet = MPWavelet(math.copysign(0.5 * G * math.tan(ALPHA) / p2, fit.A), 4.0 * p2, fit.gamma, fit.phi)
    assert scaled.structure is not None  # scale_record sizes a structure when omega_n/p is given
    # both run on until the structure is at rest: 60 in tau past the end of the ground motion
    r1 = simulate(scaled.structure, scaled.record, t_end=scaled.record.duration + 60 / scaled.p, **_law(options))
    r2 = simulate(s2, wavelet, t_end=wavelet.end + 60 / p2, **_law(options))
    fig = plt.figure(figsize=(10, 6), constrained_layout=True)
    grid = fig.add_gridspec(2, 2)
    top = [fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])]
    top[0].plot(r1.t, r1.theta, lw=0.9)
    top[0].set_title(f"scaled record, p = {scaled.p:.3g} rad/s, factor {scaled.factor:.3g}", fontsize=9)
    top[1].plot(r2.t, r2.theta, color="C1", lw=0.9)
    top[1].set_title(f"M&P wavelet, p = {p2:.3g} rad/s", fontsize=9)
    for ax in top:
        ax.set_xlabel(r"$t$ [s]")
        ax.set_ylabel(r"$\theta$ [rad]")
    shift = (fit.t0 - math.pi * fit.gamma / fit.omega) * scaled.p  # align the pulses' starts in tau
    ax = fig.add_subplot(grid[1, :])
    ax.plot(r1.tau - shift, r1.theta / ALPHA, lw=0.9, label="scaled record")
    ax.plot(r2.tau, r2.theta / ALPHA, lw=0.9, ls="--", label="wavelet")
    ax.set_xlabel(r"$\tau = p t$, the pulse starting at 0 [-]")
    ax.set_ylabel(r"$\theta/\alpha$ [-]")
    ax.set_xlim(-5, 40)
    ax.legend(fontsize=8)
    panel_letters([*top, ax])
    fig.savefig(out / "fig6.png", dpi=110)
    plt.close(fig)
    gap = abs(r1.theta_max_over_alpha - r2.theta_max_over_alpha)
    checks = [
        check(
            "the scaled record and the wavelet respond alike in dimensionless terms",
            gap,
            gap <= 0.1,
            "|theta_max/alpha record - wavelet| <= 0.1",
            kind="description",
            unit="1",
        ),
    ]
    return {
        "files": ["fig6.png"],
        "found": dict(
            record=rec.name,
            record_theta_max_over_alpha=r1.theta_max_over_alpha,
            wavelet_theta_max_over_alpha=r2.theta_max_over_alpha,
            p_record=scaled.p,
            p_wavelet=p2,
            size_ratio=(p2 / scaled.p) ** 2,  # R of the record's structure over the wavelet's [-]
            scale_factor=scaled.factor,
            checks=checks,
        ),
    }


def _gaps(comparison):
    """(max, mean) over omega_n/p and targets of |record - wavelet| of the capped demand [-]."""
    gap = np.abs(comparison.record_capped - comparison.wavelet_capped)
    return float(np.nanmax(gap)), float(np.nanmean(gap))


def figure_7(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Dimensionless spectra of the scaled record and its fitted wavelet (Fig. 7).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.spectra import plot_record_wavelet_spectra

    rec = records.load(PULSE_RECORD)
    fit = fit_wavelet(rec)
    grid = np.linspace(2, 30, 15 if quick else 57)
    found: dict[str, Any] = {"record": rec.name, "Ep": fit.Ep, "Eth": fit.Eth}
    files = []
    for name, targets in (
        ("fig7_amplitude.png", [(5.0, a) for a in (0.3, 0.5, 0.7, 0.9)]),
        ("fig7_frequency.png", [(w, 0.5) for w in (3.0, 4.0, 5.0, 6.0)]),
    ):
        comparison = comparisons.record_wavelet_spectra(
            rec,
            targets,
            alpha=ALPHA,
            zeta=_zeta(options),
            omega_n_over_p=grid,
            fit=fit,
            **_sweep_options(options),
            **_law(options),
        )
        plot_record_wavelet_spectra(comparison, out / name)
        files.append(name)
        found[name] = dict(zip(("max |record - wavelet|", "mean |record - wavelet|"), _gaps(comparison)))
    means = [found[f]["mean |record - wavelet|"] for f in files]
    maxima = [found[f]["max |record - wavelet|"] for f in files]
    checks = [
        check(
            "the wavelet's spectra follow the record's within 0.1 alpha (on average)",
            max(means),
            max(means) <= 0.1,
            "mean |record - wavelet| of the capped demand <= 0.1 in both panels",
            kind="description",
            unit="1",
        ),
        check(
            "... and everywhere",
            max(maxima),
            max(maxima) <= 0.1,
            "max |record - wavelet| of the capped demand <= 0.1 in both panels",
            unit="1",
        ),
    ]
    return {"files": files, "found": {**found, "checks": checks}}


def figure_8(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Records of one bin and the bin's representative wavelet (Fig. 8).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.spectra import plot_record_wavelet_spectra

    grid = np.linspace(2, 30, 15 if quick else 57)
    by_bin: dict[str, list[Any]] = {}
    for row in records.list_records("nearfield_pulse"):
        rec = records.load(row["address"])
        fit = fit_wavelet(rec)
        if fit.good_fit and fit.bin:
            by_bin.setdefault(fit.bin, []).append((rec, fit))
    files, found, means = [], {}, []
    for name in sorted(by_bin)[: 3 if quick else 6]:
        shape = bins.wavelet_shape(name)
        for k, (rec, fit) in enumerate(by_bin[name][:2]):
            comparison = comparisons.record_wavelet_spectra(
                rec,
                [(5.0, 0.3), (5.0, 0.9)],
                alpha=ALPHA,
                zeta=_zeta(options),
                omega_n_over_p=grid,
                fit=fit,
                shape=shape,
                **_sweep_options(options),
                **_law(options),
            )
            fname = f"fig8_{name}_{k + 1}.png"
            plot_record_wavelet_spectra(comparison, out / fname, title=f"bin {name}: {rec.name}")
            files.append(fname)
            gap_max, gap_mean = _gaps(comparison)
            found[fname] = {"max |record - bin wavelet|": gap_max, "mean |record - bin wavelet|": gap_mean}
            means.append(gap_mean)
    share = float(np.mean(np.array(means) <= 0.1)) if means else float("nan")
    checks = [
        check(
            "records of one bin and the bin's wavelet give similar spectra for omega/p >= 4",
            share,
            share >= 0.75,
            "at omega/p = 5: mean |record - bin wavelet| <= 0.1 in >= 75 % of the comparisons",
            kind="description",
            unit="1",
        )
    ]
    return {
        "files": files,
        "found": {"bins_with_good_fits": {b: len(v) for b, v in by_bin.items()}, **found, "checks": checks},
    }


def figure_9(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Records whose fitted wavelets predict their response poorly (Fig. 9), each judged by the
    direction the paper states (:func:`fig9_checks`), beside Fig. 7's good record at the same
    targets, which the bar must not call poor.

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.paper import plot_record_wavelet_panels

    grid = np.linspace(2, 30, 15 if quick else 57)

    def compare(address, omega_over_p):
        rec = records.load(address)
        fit = fit_wavelet(rec)
        comparison = comparisons.record_wavelet_spectra(
            rec,
            [(omega_over_p, 0.3), (omega_over_p, 0.9)],
            alpha=ALPHA,
            zeta=_zeta(options),
            omega_n_over_p=grid,
            fit=fit,
            **_sweep_options(options),
            **_law(options),
        )
        return rec, fit, comparison

    panels, titles = [], []
    found: dict[str, Any] = {}
    for address, omega_over_p, why, direction in FIG9_RECORDS:
        rec, fit, comparison = compare(address, omega_over_p)
        panels.append(comparison)
        titles.append(f"{rec.name}\n{readable(why)}\n$E_p$ = {fit.Ep:.2f}, $E_{{th}}$ = {fit.Eth:.2f}, bin {fit.bin}")
        gap_max, gap_mean = _gaps(comparison)
        found[address] = {
            "record": rec.name,
            "case": why,
            "direction": direction,
            "Ep": fit.Ep,
            "Eth": fit.Eth,
            "bin": fit.bin,
            "max |record - wavelet|": gap_max,
            "mean |record - wavelet|": gap_mean,
            **_signed_gaps(comparison),
        }
    plot_record_wavelet_panels(panels, titles, out / "fig9.png")
    good, _, comparison = compare(PULSE_RECORD, 5.0)
    found["Fig. 7's good record"] = {"record": good.name, **_signed_gaps(comparison)}
    found["missing"] = FIG9_MISSING
    found["stand-in"] = (
        "El Centro Array #7 (FN, bin 3B) for the paper's unnamed 3B record; the Cape Mendocino station's "
        "fault-parallel record from the P695 no-pulse set (the paper's Cape Mendocino (FP)); "
        f"not in the P695 sets: {FIG9_MISSING}"
    )
    return {"files": ["fig9.png"], "found": {**found, "checks": fig9_checks(found)}}


def _signed_gaps(comparison):
    """The mean signed gaps (wavelet - record) of the capped demand [-] of a comparison at
    A p/(g tan alpha) = 0.3 and 0.9 (its two targets), over every omega_n/p and over the stiff
    structures (omega_n/p > FIG9_STIFF) alone."""
    gap = comparison.wavelet_capped - comparison.record_capped
    stiff = np.asarray(comparison.omega_n_over_p) > FIG9_STIFF
    out = {}
    for k, (_, amplitude) in enumerate(comparison.targets):
        out[f"mean (wavelet - record) at {amplitude:g}"] = float(np.nanmean(gap[k]))
        out[f"mean (wavelet - record) at {amplitude:g}, omega_n/p > {FIG9_STIFF:g}"] = float(np.nanmean(gap[k, stiff]))
    return out


def fig9_checks(found: dict[str, Any]) -> list[dict[str, Any]]:
    """Fig. 9's statements, each in the direction the paper states, judged by mean signed gaps
    (wavelet - record) of the capped demand against FIG9_BAR [-]:

    * "sensitive" (the 3B record at omega/p = 3): the wavelet underestimates the stiff
      structures (omega_n/p > 6) at A p/(g tan alpha) = 0.3 and overestimates at 0.9;
    * "either" (Parachute Test Site): over- or underestimated depending on the intensity (gaps
      of opposite signs beyond the bar);
    * "below" (Cape Mendocino): the large acceleration pulse decreases the response (the record
      below its wavelet at both intensities);
    * "poor" (Sturno): a single pulse is inadequate (the gap beyond the bar at an intensity);

    and, not counted, that the bar does not call Fig. 7's good record poor.

    Parameters
    ----------
    found : dict
        :func:`figure_9`'s numbers: per record address its ``direction``, ``record`` and the
        gaps of :func:`_signed_gaps`; "Fig. 7's good record" its gaps.

    Returns
    -------
    list of dict
        The checks (:func:`check`).
    """
    low, high = "mean (wavelet - record) at 0.3", "mean (wavelet - record) at 0.9"
    low_stiff = f"{low}, omega_n/p > {FIG9_STIFF:g}"
    bar = FIG9_BAR
    checks = []
    for entry in found.values():
        direction = entry.get("direction") if isinstance(entry, dict) else None
        if direction is None:
            continue
        name, d_low, d_high = entry["record"], entry[low], entry[high]
        values = {"at 0.3": d_low, "at 0.9": d_high}
        if direction == "sensitive":
            checks.append(
                check(
                    f"the 3B wavelet underestimates {name} for stiff structures at A p/(g tan alpha) = 0.3",
                    entry[low_stiff],
                    entry[low_stiff] < -bar,
                    f"mean (wavelet - record) over omega_n/p > {FIG9_STIFF:g} < -{bar}",
                    # the record lifts these structures and the wavelet does not: it holds under
                    # every impact law and damping tried (tests/test_paper_verdicts.py)
                    kind="description",
                    unit="1",
                )
            )
            checks.append(
                check(
                    "... and overestimates it at 0.9",
                    d_high,
                    d_high > bar,
                    f"mean (wavelet - record) > {bar}",
                    unit="1",
                )
            )
        elif direction == "either":
            checks.append(
                check(
                    f"the wavelet over- or underestimates {name} depending on the intensity",
                    values,
                    d_low * d_high < 0 and min(abs(d_low), abs(d_high)) > bar,
                    f"mean (wavelet - record) at 0.3 and 0.9 of opposite signs, both beyond +/-{bar}",
                    unit="1",
                )
            )
        elif direction == "below":
            checks.append(
                check(
                    f"the large acceleration pulse decreases the response of {name} in both cases",
                    values,
                    min(d_low, d_high) > bar,
                    f"mean (wavelet - record) > {bar} at 0.3 and at 0.9",
                    unit="1",
                )
            )
        elif direction == "poor":
            checks.append(
                check(
                    f"one pulse is inadequate for {name} (two coherent pulses)",
                    values,
                    max(abs(d_low), abs(d_high)) > bar,
                    f"|mean (wavelet - record)| > {bar} at 0.3 or 0.9",
                    unit="1",
                )
            )
    good = found.get("Fig. 7's good record")
    if good is not None:
        worst = max(abs(good[low]), abs(good[high]), abs(good[low_stiff]))
        checks.append(
            check(
                f"the bar does not call Fig. 7's good prediction ({good['record']}) poor",
                worst,
                worst <= bar,
                f"its |mean (wavelet - record)| <= {bar} at 0.3 and 0.9, and for omega_n/p > {FIG9_STIFF:g}",
                kind="description",
                unit="1",
            )
        )
    return checks


def figure_10(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """The regions where pulse analysis is sensitive (Fig. 10), and the sensitivity measured on a map.

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import add_sensitivity_overlay

    plt = pyplot(out)
    top = _amplitude_top(options)
    w, a = np.linspace(1, 8, 200), np.linspace(0.1, top, 200)
    fig, ax = plt.subplots(figsize=(5.5, 4.2), constrained_layout=True)
    add_sensitivity_overlay(ax, w, a)
    ax.set_xlim(1, 8)
    ax.set_ylim(0.1, top)
    ax.set_xlabel(r"$\omega/p$ [-]")
    ax.set_ylabel(r"$Ap/(g\tan\alpha)$ [-]")
    fig.savefig(out / "fig10.png", dpi=110)
    plt.close(fig)
    regions = maps.sensitivity_regions(w, a)
    # the sensitivity itself: how fast the bin-1A demand changes with the amplitude, on either side of omega/p = 4
    grid_w, grid_a, _, _ = _grids(quick, options.get("beyond_permissible", False))
    demand = maps.demand_map(
        "1A", OMEGA_N / P, grid_w, grid_a, alpha=ALPHA, zeta=_zeta(options), **_law(options), **_sweep_options(options)
    )["demand"]
    slope = abs(demand.differentiate("amplitude"))
    low = float(slope.sel(omega_over_p=slope.omega_over_p[slope.omega_over_p < maps.SENSITIVE_FREQUENCY]).mean())
    high = float(slope.sel(omega_over_p=slope.omega_over_p[slope.omega_over_p >= maps.SENSITIVE_FREQUENCY]).mean())
    checks = [
        check(
            "the demand is more sensitive to the intensity for omega/p < 4",
            {"omega/p < 4": low, "omega/p >= 4": high},
            low > high,
            "mean |d demand / d(A p/(g tan alpha))| of the bin-1A map (omega_n/p = 10) larger at "
            "omega/p < 4 than at omega/p >= 4",
            kind="description",
            unit="1",
        )
    ]
    return {
        "files": ["fig10.png"],
        "found": {
            **{
                f"share of the (omega/p, A p/(g tan alpha)) box that is {name}": float(regions[name].mean())
                for name in ("sensitive_rocking", "sensitive_uplift", "reliable")
            },
            "amplitude axis top": top,
            "checks": checks,
        },
    }


def figure_11(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Dimensionless spectra for bin-1A wavelets over intensities (Fig. 11).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    plt = pyplot(out)
    ratios = np.linspace(2, 30, 15 if quick else 57)
    w_list = [1.0, 1.5, 2.0, 3.0, 4.0, 6.0]
    top = _amplitude_top(options)
    amps = [round(a, 4) for a in np.linspace(0.2, top, 5)]
    cases = sweep.wavelet_cases(
        dict(omega_n_over_p=ratios, omega_over_p=w_list, amplitude=amps, gamma=1.0, phi=0.0),
        alpha=ALPHA,
        zeta=_zeta(options),
        **_law(options),
        options=sweep.summary_options(None),  # Fig. 11 reads theta_max/alpha and overturning only
    )
    ds = sweep.run_sweep(cases, options.get("execution"), description="Fig. 11").to_dataset()
    demand = maps.capped_demand(ds.theta_max_over_alpha, ds.overturned > 0.5)
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, sharey=True, constrained_layout=True)
    fell = ds.overturned > 0.5
    for ax, w in zip(axes.ravel(), w_list):
        for k, a in enumerate(amps):
            ax.plot(ratios, demand.sel(omega_over_p=w, amplitude=a), color=f"C{k}", label=f"{a:.2f}")
            where = fell.sel(omega_over_p=w, amplitude=a).values
            if where.any():  # overturned: the demand is capped at 1 there
                ax.plot(ratios[where], np.ones(where.sum()), "x", color=f"C{k}", ms=5, mew=1.0, clip_on=False)
        ax.set_title(rf"$\omega/p$ = {w:g}", fontsize=9)
    legend = axes[0, 0].legend(title=r"$Ap/(g\tan\alpha)$ [-]", fontsize=7)
    if bool(fell.any()):
        from matplotlib.lines import Line2D

        axes[0, 0].add_artist(legend)
        axes[0, 1].legend(
            handles=[Line2D([], [], ls="none", marker="x", color="0.3", label="overturned")],
            fontsize=7,
            loc="lower right",
        )
    for ax in axes[-1]:
        ax.set_xlabel(r"$\omega_n/p$ [-]")
    for ax in axes[:, 0]:
        ax.set_ylabel(r"$\theta_{max}/\alpha$ [-]")
    panel_letters(axes)
    fig.savefig(out / "fig11.png", dpi=110)
    plt.close(fig)
    mean_by_w = {f"{w:g}": float(demand.sel(omega_over_p=w).mean()) for w in w_list}
    at_1 = demand.sel(omega_over_p=1.0)
    stiff = float(at_1.sel(omega_n_over_p=slice(15, None)).max())
    flexible = float(at_1.sel(omega_n_over_p=slice(None, 4)).max())
    worst = max(mean_by_w, key=lambda w: mean_by_w[w])
    checks = [
        check(
            "low-frequency pulses (1.5 < omega/p < 3) are the most detrimental",
            mean_by_w,
            1.5 <= float(worst) <= 3.0,
            "the omega/p of the largest mean demand lies in [1.5, 3]",
            kind="description",
            unit="1",
        ),
        check(
            "for omega/p < 1.5 stiff structures do not rock",
            stiff,
            stiff < 0.01,
            "max demand at omega/p = 1, omega_n/p >= 15, <= 0.01 over the amplitude axis",
            kind="description",
            unit="1",
        ),
        check(
            "... and flexible ones do",
            flexible,
            flexible >= 0.01,
            "max demand at omega/p = 1, omega_n/p <= 4, >= 0.01",
            kind="description",
            unit="1",
        ),
    ]
    return {
        "files": ["fig11.png"],
        "found": {
            "amplitudes": amps,
            "mean_demand_by_omega_over_p": mean_by_w,
            "max_demand_omega_over_p_1_stiff (omega_n/p >= 15)": stiff,
            "max_demand_omega_over_p_1_flexible (omega_n/p <= 4)": flexible,
            "checks": checks,
        },
    }


def _sweep_options(options):
    """The execution of the sweeps (an Execution, or None for the defaults) as keyword arguments."""
    return {"execution": options.get("execution")}


def _sdm(shape, quick, options):
    w, a, _, n = _grids(quick, options.get("beyond_permissible", False))
    return maps.sdm_map(
        shape, w, a, n_omega_n=n, alpha=ALPHA, zeta=_zeta(options), **_law(options), **_sweep_options(options)
    )


def _sensitive(field):
    """The field where the paper makes its claims about sensitivity: omega/p < 4."""
    return field.sel(omega_over_p=field.omega_over_p[field.omega_over_p < maps.SENSITIVE_FREQUENCY])


def _reliable(field):
    return field.sel(omega_over_p=field.omega_over_p[field.omega_over_p >= maps.SENSITIVE_FREQUENCY])


def figure_12(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """The SDM map of bin 1A (Fig. 12).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import plot_sdm_map

    ds = _sdm("1A", quick, options)
    plot_sdm_map(ds, out / "fig12.png")
    sdm = ds.sdm
    grows = float((sdm.isel(amplitude=-1) >= sdm.isel(amplitude=0)).mean())
    destructive = sdm.where(sdm > 0.5)
    share_destructive = float((sdm > 0.5).mean())
    where = float(sdm.omega_over_p.where(destructive.notnull()).mean()) if destructive.notnull().any() else float("nan")
    checks = [
        check(
            "the SDM grows with the pulse amplitude",
            grows,
            grows == 1.0,
            "SDM at the top of the amplitude axis >= SDM at its bottom, at every omega/p",
            kind="description",
            unit="1",
        ),
        check(
            "destructive pulses (SDM > 0.5) are the low-frequency ones",
            where,
            math.isfinite(where) and where < maps.SENSITIVE_FREQUENCY,
            "mean omega/p of the points with SDM > 0.5 is below 4",
            kind="description",
            unit="1",
        ),
    ]
    return {
        "files": ["fig12.png"],
        "found": {
            "mean_sdm": float(sdm.mean()),
            "max_sdm": float(sdm.max()),
            "share of the map with SDM > 0.5": share_destructive,
            "mean omega/p where SDM > 0.5": where,
            "checks": checks,
        },
    }


def figure_13(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """SDM maps for gamma = 1, 1.5, 2, 2.5 with phi = 0 (Fig. 13).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import plot_sdm_maps

    found, low, high, datasets = {}, [], [], []
    gammas = (1.0, 1.5, 2.0, 2.5)
    for gamma in gammas:
        ds = _sdm((gamma, 0.0), quick, options)
        datasets.append(ds)
        low.append(float(_sensitive(ds.sdm).mean()))
        high.append(float(_reliable(ds.sdm).mean()))
        found[f"gamma={gamma:g}"] = {
            "mean_sdm": float(ds.sdm.mean()),
            "mean_sdm_omega_over_p<4": low[-1],
            "mean_sdm_omega_over_p>=4": high[-1],
        }
    rises = int(np.sum(np.diff(low) > 0))
    checks = [
        check(
            "increasing gamma generally increases the demand (omega/p < 4)",
            rises,
            rises >= 2,
            "mean SDM at omega/p < 4 rises in at least 2 of the 3 steps of gamma",
            kind="description",
            unit="1",
        ),
        check(
            "... most for omega/p < 4",
            {"omega/p < 4": low[-1] - low[0], "omega/p >= 4": high[-1] - high[0]},
            low[-1] - low[0] > high[-1] - high[0],
            "the rise of the mean SDM from gamma 1 to 2.5 is larger at omega/p < 4 than at >= 4",
            kind="description",
            unit="1",
        ),
    ]
    titles = [rf"$\gamma$ = {gamma:g}, $\phi$ = 0" for gamma in gammas]
    plot_sdm_maps(datasets, titles, out / "fig13.png")
    points, spectra = _shape_spectra(datasets, titles, out, "fig13_spectra.png")
    # any pair: the spectrum of a lower gamma above that of a higher one
    lower_wins = max(
        _above_somewhere(datasets[i], datasets[j], points)
        for i in range(len(datasets))
        for j in range(i + 1, len(datasets))
    )
    found["spectra rows at (omega/p, A p/(g tan alpha))"] = points
    checks.append(
        check(
            "... but not at every intensity and natural frequency: a lower gamma can rock more",
            lower_wins,
            lower_wins >= SPECTRA_MARGIN,
            f"in the spectra rows a lower gamma's theta_max/alpha exceeds a higher one's by >= {SPECTRA_MARGIN} "
            "at some omega_n/p",
            kind="description",
            unit="1",
        )
    )
    return {"files": ["fig13.png", spectra], "found": {**found, "checks": checks}}


#: The intensities (omega/p [-], A p/(g tan alpha) [-]) of the spectra rows of Figs 13 and 14,
#: the nearest points of the maps' grid: the toolkit's choice, in the sensitive region where
#: the paper discusses them (its text does not give the ones it drew).
SHAPE_SPECTRA_INTENSITIES = ((3.0, 0.5), (3.0, 0.9))
#: A shape's spectrum "above" another's somewhere: by at least this in theta_max/alpha [-].
SPECTRA_MARGIN = 0.05


def _shape_spectra(datasets, labels, out, name):
    """The spectra rows of Figs 13 and 14 (:func:`rocking.plots.paper.plot_shape_spectra`) at
    the grid points nearest :data:`SHAPE_SPECTRA_INTENSITIES`; returns those points and the file."""
    from .plots.paper import plot_shape_spectra

    grid = datasets[0]
    points = [
        (
            float(grid.omega_over_p.sel(omega_over_p=w, method="nearest")),
            float(grid.amplitude.sel(amplitude=a, method="nearest")),
        )
        for w, a in SHAPE_SPECTRA_INTENSITIES
    ]
    plot_shape_spectra(datasets, labels, points, out / name)
    return points, name


def _above_somewhere(first, second, points):
    """The largest margin [-] by which the spectrum of ``first`` exceeds that of ``second`` (two
    sdm_map Datasets) at any omega_n/p of the spectra rows' intensities ``points``."""
    return max(
        float(
            (first["demand"].sel(omega_over_p=w, amplitude=a) - second["demand"].sel(omega_over_p=w, amplitude=a)).max()
        )
        for w, a in points
    )


#: Fig. 14: "much higher" read as a ratio of mean SDMs of at least this [-] ...
MUCH_HIGHER = 1.2
#: ... and "much rocking" as an SDM above this [-] (the paper's high contour, Sect. 4.1.3).
HIGH_SDM = 0.7


def figure_14(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """SDM maps for bins 1A-1D (phi = 0, pi/4, pi/2, 3 pi/4) (Fig. 14), compared where the paper
    makes its claim ("generally": the whole permissible map) and, as the toolkit's reading, in
    the sensitive region omega/p < 4 of it.

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import plot_sdm_maps

    found: dict[str, Any] = {}
    whole: dict[str, Any] = {}
    datasets = []
    names = ("1A", "1B", "1C", "1D")
    for name in names:
        ds = _sdm(name, quick, options)
        datasets.append(ds)
        whole[name] = _permissible(ds.sdm)
        sensitive = _sensitive(whole[name])
        found[name] = {
            "mean SDM (whole permissible map)": float(whole[name].mean()),
            "mean SDM (omega/p < 4)": float(sensitive.mean()),
            f"share with SDM > {HIGH_SDM} (whole permissible map)": float((whole[name] > HIGH_SDM).mean()),
            f"share with SDM > {HIGH_SDM} (omega/p < 4)": float((sensitive > HIGH_SDM).mean()),
        }
    phases = ("0", r"$\pi$/4", r"$\pi$/2", r"3$\pi$/4")
    titles = [rf"bin {name} ($\gamma$ = 1, $\phi$ = {phi})" for name, phi in zip(names, phases)]
    plot_sdm_maps(datasets, titles, out / "fig14.png")
    points, spectra = _shape_spectra(datasets, titles, out, "fig14_spectra.png")
    symmetric_wins = _above_somewhere(datasets[2], datasets[0], points)
    found["spectra rows at (omega/p, A p/(g tan alpha))"] = points
    found["checks"] = [
        *fig14_checks(whole["1A"], whole["1C"]),
        check(
            "at certain intensities and natural frequencies symmetric pulses cause a larger response (the spectra)",
            symmetric_wins,
            symmetric_wins >= SPECTRA_MARGIN,
            f"in the spectra rows 1C's theta_max/alpha exceeds 1A's by >= {SPECTRA_MARGIN} at some omega_n/p",
            kind="description",
            unit="1",
        ),
    ]
    return {"files": ["fig14.png", spectra], "found": found}


def _permissible(sdm):
    """The SDM over the permissible range, A p/(g tan alpha) up to the permissible bound."""
    inside = sdm.amplitude <= maps.permissible_amplitude(P, ALPHA) * (1 + 1e-9)
    return sdm.sel(amplitude=sdm.amplitude[inside])


def fig14_checks(sdm_asymmetric: Any, sdm_symmetric: Any) -> list[dict[str, Any]]:
    """Fig. 14's claim tested on two SDM maps over the permissible range (bin 1A, phi = 0, against
    1C, phi = pi/2): over the whole of it, where the paper's "generally" makes it, and in its
    sensitive region omega/p < 4, the toolkit's reading (labelled so in the claim).

    Parameters
    ----------
    sdm_asymmetric, sdm_symmetric : xarray.DataArray
        The SDM [-] of bins 1A and 1C over the same (omega_over_p, amplitude) grid, permissible
        amplitudes only.

    Returns
    -------
    list of dict
        The checks (:func:`check`).
    """
    checks = []
    for where, a, c in (
        ("the whole permissible map", sdm_asymmetric, sdm_symmetric),
        (
            "the toolkit's reading: the sensitive region omega/p < 4 only",
            _sensitive(sdm_asymmetric),
            _sensitive(sdm_symmetric),
        ),
    ):
        mean_a, mean_c = float(a.mean()), float(c.mean())
        high_a, high_c = float((a > HIGH_SDM).mean()), float((c > HIGH_SDM).mean())
        checks += [
            check(
                f"phi = 0 generally causes much higher rocking than phi = pi/2 ({where})",
                {"mean SDM 1A": mean_a, "mean SDM 1C": mean_c, "ratio": mean_a / mean_c if mean_c else float("inf")},
                mean_a >= MUCH_HIGHER * mean_c,
                f"mean SDM of 1A >= {MUCH_HIGHER} x that of 1C",
                unit="1",
            ),
            check(
                f"... over a larger area of high demand ({where})",
                {f"share SDM > {HIGH_SDM}, 1A": high_a, "1C": high_c},
                high_a > high_c,
                f"share with SDM > {HIGH_SDM} larger for 1A",
                unit="1",
            ),
        ]
    exceptions = float((sdm_symmetric > sdm_asymmetric).mean())
    checks.append(
        check(
            "... but not uniformly (the whole permissible map)",
            exceptions,
            exceptions > 0,
            "some points where 1C's SDM exceeds 1A's",
            kind="description",
            unit="1",
        )
    )
    return checks


def _statistics(quick, options, structures):
    """The bin statistics of each of ``structures``; a rigid one is Housner's block whatever law
    the flexible ones are run under (the paper's reference, not a model under test)."""
    w, a, _, _ = _grids(quick, options.get("beyond_permissible", False))
    return [
        maps.bin_statistics(
            maps.bin_maps(
                s,
                w,
                a,
                alpha=ALPHA,
                zeta=_zeta(options),
                **({} if s in ("rigid", "rigid-block") else _law(options)),
                **_sweep_options(options),
            )
        )
        for s in structures
    ]


#: Fig. 15: "nearly identical" read as a mean |difference| of the medians of at most this [-] ...
NEARLY_IDENTICAL_MEAN = 0.02
#: ... and a 95th percentile of at most this [-].
NEARLY_IDENTICAL_P95 = 0.05


def fig15_difference(median_a: Any, median_b: Any) -> dict[str, float]:
    """Mean, 95th percentile and maximum of |median_a - median_b| over a map (Fig. 15's last rows).

    Parameters
    ----------
    median_a, median_b : xarray.DataArray
        Two maps of the median theta_max/alpha [-] on one grid.

    Returns
    -------
    dict of str to float
        mean, p95 and max of the absolute difference [-].
    """
    gap = np.abs(np.asarray(median_a, dtype=float) - np.asarray(median_b, dtype=float)).ravel()
    gap = gap[np.isfinite(gap)]
    return {"mean": float(gap.mean()), "p95": float(np.percentile(gap, 95)), "max": float(gap.max())}


def figure_15(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Median and maximum of theta_max/alpha over the 20 bins (Fig. 15).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import plot_bin_statistics

    structures = [4.0, 10.0, 24.0, "rigid"]
    stats = _statistics(quick, options, structures)
    plot_bin_statistics(stats, out / "fig15.png")
    found, checks = {}, []
    for s, st in zip(structures, stats):
        gap = st["maximum"] - st["median"]
        low, high = float(_sensitive(gap).mean()), float(_reliable(gap).mean())
        found[str(s)] = {"mean(max - median), omega/p < 4": low, "mean(max - median), omega/p >= 4": high}
        checks.append(
            check(
                f"omega_n/p = {s}: the maximum over the bins is notably above the median, most for omega/p < 4",
                {"omega/p < 4": low, "omega/p >= 4": high},
                low >= 0.1 and low > high,
                "mean(max - median) >= 0.1 at omega/p < 4, and larger there than at omega/p >= 4",
                unit="1",
            )
        )
    difference = fig15_difference(stats[2]["median"], stats[3]["median"])
    found["|median(24) - median(rigid)|"] = difference
    checks.append(
        check(
            "the omega_n/p = 24 and rigid maps are nearly identical",
            difference,
            difference["mean"] <= NEARLY_IDENTICAL_MEAN and difference["p95"] <= NEARLY_IDENTICAL_P95,
            f"|median(24) - median(rigid)|: mean <= {NEARLY_IDENTICAL_MEAN} and 95th percentile <= "
            f"{NEARLY_IDENTICAL_P95}",
            unit="1",
        )
    )
    return {"files": ["fig15.png"], "found": {**found, "checks": checks}}


def figure_16(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Median absolute deviation over the bins for omega_n/p = 4 and 24 (Fig. 16).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import plot_mad

    stats = _statistics(quick, options, [4.0, 24.0])
    plot_mad(stats, out / "fig16.png")
    found, sensitive, other = {}, [], []
    for s, st in zip((4, 24), stats):
        sensitive.append(float(_sensitive(st["mad"]).max()))
        other.append(float(_reliable(st["mad"]).max()))
        found[str(s)] = {"max MAD, omega/p < 4": sensitive[-1], "max MAD, omega/p >= 4": other[-1]}
    checks = [
        check(
            "the MAD reaches 0.4 alpha in the sensitive region",
            max(sensitive),
            0.3 <= max(sensitive) <= 0.5,
            "largest MAD at omega/p < 4 in [0.3, 0.5]",
            unit="1",
        ),
        check(
            "... and up to 0.15 alpha elsewhere",
            max(other),
            0.1 <= max(other) <= 0.2,
            "largest MAD at omega/p >= 4 in [0.1, 0.2]",
            kind="description",
            unit="1",
        ),
    ]
    return {"files": ["fig16.png"], "found": {**found, "checks": checks}}


#: Why Figs 17 and 18 are not the paper's: its shape densities come from Halldorsson et al.'s
#: record set, which the toolkit does not have.
HALLDORSSON_MISSING = (
    "not reproducible: the paper's Halldorsson densities f(gamma), f(phi) are not available; the "
    "toolkit's own densities (M&P fits of its P695 pulse records) are shown"
)


def figure_17(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """The densities f(gamma), f(phi) fitted to the P695 near-field pulse records, and P(Bin) (Fig. 17).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import plot_bin_probabilities

    plt = pyplot(out)
    fitted = probability.fit_shape_densities()
    fg, fp = probability.DEFAULT_F_GAMMA, probability.DEFAULT_F_PHI
    gammas = [r["gamma"] for r in fitted["rows"]]
    phis = [r["phi"] for r in fitted["rows"]]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.2), constrained_layout=True)
    g = np.linspace(0.0, 5.0, 300)
    ph = np.linspace(-math.pi / 2, 1.25 * math.pi, 300)
    for ax, x, f, sample, label in ((a1, g, fg, gammas, r"$\gamma$ [-]"), (a2, ph, fp, phis, r"$\phi$ [rad]")):
        ax.hist(sample, bins=7, density=True, color="0.85", edgecolor="0.5", label=f"M&P fits (n = {fitted['n']})")
        ax.plot(x, f.pdf(x), "k", label=f"N({f.mean():.3f}, {f.std():.3f})")
        ax.set_xlabel(label)
        ax.legend(fontsize=7, frameon=False)
    a1.set_ylabel(r"$f(\gamma)$ [-]")
    a2.set_ylabel(r"$f(\phi)$ [1/rad]")
    panel_letters((a1, a2))
    fig.savefig(out / "fig17.png", dpi=110)
    plt.close(fig)
    p_bin = probability.bin_probabilities()
    plot_bin_probabilities(p_bin, out / "fig17_p_bin.png")
    same = all(
        abs(fitted[k].mean() - d.mean()) <= 1e-4 and abs(fitted[k].std() - d.std()) <= 1e-4
        for k, d in (("f_gamma", fg), ("f_phi", fp))
    )
    checks = [
        check(
            "f(gamma) is a Gaussian",
            fitted["shapiro_gamma"][1],
            fitted["shapiro_gamma"][1] >= 0.05,
            "Shapiro-Wilk p-value of the fitted gammas >= 0.05 (normality not rejected)",
            kind="data",
            unit="1",
        ),
        check(
            "f(phi) is a Gaussian",
            fitted["shapiro_phi"][1],
            fitted["shapiro_phi"][1] >= 0.05,
            "Shapiro-Wilk p-value of the fitted phases >= 0.05 (normality not rejected)",
            kind="data",
            unit="1",
        ),
        check(
            "the defaults are this fit",
            same,
            same,
            "DEFAULT_F_GAMMA/PHI equal the refit to 1e-4",
            "description",
            unit="1",
        ),
    ]
    return {
        "not_reproducible": HALLDORSSON_MISSING,
        "files": ["fig17.png", "fig17_p_bin.png"],
        "found": {
            "sample": f"{fitted['n']} M&P fits of {', '.join(probability.SHAPE_SAMPLE[:1])} ... "
            f"{probability.SHAPE_SAMPLE[-1]}",
            "n": fitted["n"],
            "f_gamma": p_bin.attrs["f_gamma"],
            "f_phi": p_bin.attrs["f_phi"],
            "fitted (gamma, phi [rad]) by record": {r["record"]: [r["gamma"], r["phi"]] for r in fitted["rows"]},
            "sum P(Bin) (Eq. 11, not normalised)": float(p_bin.sum()),
            "most likely bin": str(p_bin.idxmax().values),
            "checks": checks,
        },
    }


def figure_18(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Exceedance probability maps for omega_n/p = 4, 24 and x = 0.1, 0.25 (Fig. 18).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    from .plots.maps import plot_exceedance

    w, a, _, _ = _grids(quick, options.get("beyond_permissible", False))
    ds = probability.exceedance_maps(
        [4.0, 24.0], [0.1, 0.25], w, a, alpha=ALPHA, zeta=_zeta(options), **_law(options), **_sweep_options(options)
    )
    plot_exceedance(ds, out / "fig18.png")
    lam = ds["exceedance"]
    total = ds.attrs["sum_p_bin"]
    span = {
        s: [float(lam.sel(structure=s, x=0.1).min()), float(lam.sel(structure=s, x=0.1).max())] for s in ("4.0", "24.0")
    }
    checks = [
        check(
            f"omega_n/p = {s}: the maps span the probabilities, from no bin to every bin exceeding x = 0.1",
            v,
            v[0] == 0 and v[1] >= total - 1e-9,
            f"min lambda(0.1) = 0 and max = sum P(Bin) = {total:.3f}",
            "description",
            unit="1",
        )
        for s, v in span.items()
    ]
    return {
        "not_reproducible": HALLDORSSON_MISSING,
        "files": ["fig18.png"],
        "found": {
            "mean exceedance": {
                f"{dims}": float(v)
                for dims, v in zip(
                    ["(4, 0.1)", "(4, 0.25)", "(24, 0.1)", "(24, 0.25)"],
                    lam.mean(dim=("omega_over_p", "amplitude")).values.ravel(),
                )
            },
            "sum P(Bin)": total,
            "checks": checks,
        },
    }


def _table2_sdms(addresses, omega_n, options, impact="rigid"):
    opts = {**_sweep_options(options)}
    return [
        spectra.rocking_spectrum(
            records.load(a), p=P, alpha=ALPHA, zeta=_zeta(options), omega_n=omega_n, impact=impact, **opts
        ).sdm
        for a in addresses
    ]


#: The omega_n grid [rad/s] of the SDMs compared with Table 2's printed values: the paper's, at
#: either resolution (a few records: the quick grid would move the SDM by several per cent).
PRINTED_SDM_OMEGA_N = np.linspace(2.0, 50.0, 49)


def _table2_printed_checks(options: dict[str, Any]) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Two checks per row of Table 2 whose record the toolkit holds (the IMs of its copy; the
    SDM under the model run), within rocking.paper_numbers.TABLE2_TOLERANCES; and every number
    compared, the rows of another component reported only."""
    checks, found = [], {}
    for set_name, station, address, judged, note in paper_numbers.TABLE2_COUNTERPARTS:
        printed = next(row for row in paper_numbers.TABLE2[set_name] if row["station"] == station)
        measures = intensity_measures(records.load(address))
        sdm = _table2_sdms([address], PRINTED_SDM_OMEGA_N, options, **_law(options))[0]
        mine = {**{k: float(measures[k]) for k in paper_numbers.TABLE2_IMS}, "sdm": float(sdm)}
        gaps = {k: mine[k] / printed[k] - 1 for k in mine}
        found[station] = {
            "set": set_name,
            "address": address,
            "note": note,
            "toolkit": mine,
            "paper": {k: printed[k] for k in mine},
            "relative difference": gaps,
        }
        if not judged:
            continue
        tolerance = paper_numbers.TABLE2_TOLERANCES
        off = [k for k in paper_numbers.TABLE2_IMS if abs(gaps[k]) > tolerance[k]]
        checks.append(
            check(
                f"Table 2, {station}: the IMs of the P695 copy are the printed ones ("
                + ", ".join(f"{k} {printed[k]:g}" for k in paper_numbers.TABLE2_IMS)
                + ")",
                {k: round(mine[k], 3) for k in paper_numbers.TABLE2_IMS},
                not off,
                "each within its relative tolerance (PGA, MIV, PGV, T_m, T_p 10 %; a_rms, T_vs 15 %: "
                f"rocking.paper_numbers.TABLE2_TOLERANCES); {note}"
                + (f"; outside: {', '.join(f'{k} {gaps[k]:+.0%}' for k in off)}" if off else ""),
                kind="data",
                printed=True,
            )
        )
        checks.append(
            check(
                f"Table 2, {station}: SDM = {printed['sdm']:g}",
                round(mine["sdm"], 4),
                abs(gaps["sdm"]) <= tolerance["sdm"],
                "within 10 % of the printed SDM (the copies' PGV differ by up to 10 %), over the paper's "
                f"omega_n grid (2-50 rad/s, 49 points) whatever the resolution; {gaps['sdm']:+.1%}",
                printed=True,
                unit="1",
            )
        )
    return checks, found


def table_2(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """Intensity measures and SDM of nine pulse-type and nine non-pulse records, with Kendall's tau.

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    omega_n = _grids(quick)[2]
    rows, found, checks = [], {}, []
    for label, addresses in (("pulse", PULSE_SET), ("non-pulse", NONPULSE_SET)):
        recs = [records.load(a) for a in addresses]
        sdms = _table2_sdms(addresses, omega_n, options, **_law(options))
        ims = [intensity_measures(r) for r in recs]
        for a, r, im, sdm in zip(addresses, recs, ims, sdms):
            rows.append({"set": label, "address": a, "record": r.name, **im, "sdm": float(sdm)})
        table = comparisons.kendall_table(ims, sdms)
        found[label] = {k: {"tau": v.tau, "p_value": v.p_value} for k, v in table.items()}
        taus = {k: v.tau for k, v in table.items() if math.isfinite(v.tau)}
        best = ("pgv",) if label == "pulse" else ("pgv", "miv")
        others = [t for k, t in taus.items() if k not in best]
        holds = all(k in taus for k in best) and min(taus[k] for k in best) >= max(others, default=-1.0)
        # a tie is reported as one: the IMs whose tau equals the best's
        tied = sorted(k for k, t in taus.items() if k not in best and holds and t == min(taus[b] for b in best))
        checks.append(
            check(
                f"{label} records: {' and '.join(b.upper() for b in best)} correlate best with the SDM",
                taus,
                holds,
                f"Kendall tau of {' and '.join(b.upper() for b in best)} >= that of "
                "every other IM (ties count as best)" + (f"; a tie with {', '.join(tied)}" if tied else ""),
                # the pulse records' ordering held under every wrong model tried (r = 0.7, sticking, zeta 0.2)
                kind="description" if label == "pulse" else "model",
                unit="1",
            )
        )
    printed_checks, found["as printed"] = _table2_printed_checks(options)
    checks += printed_checks
    _write_json(out / "table2.json", {"rows": rows})
    keys = ["record", "pga_g", "a_rms_g", "miv", "pgv", "tm", "tvs", "tp", "sdm"]
    lines = ["| set | " + " | ".join(keys) + " |", "|" + "---|" * (len(keys) + 1)]
    for row in rows:
        lines.append(
            f"| {row['set']} | "
            + " | ".join(f"{row[k]:.3g}" if isinstance(row[k], float) else str(row[k]) for k in keys)
            + " |"
        )
    _write_markdown(out / "table2.md", lines, "table2")
    return {
        "files": ["table2.md", "table2.json"],
        "found": {"stand-in": stand_in_sets(), "kendall_tau": found, "checks": checks},
    }


#: The impact laws compared on Table 2's records (``rocking paper impact-laws``).
COMPARED_LAWS = ("rigid", "momentum", "sticking")


def impact_laws(out: Path, quick: bool, **options: Any) -> dict[str, Any]:
    """The SDM of Table 2's records under each impact law, per record (docs/impact-laws.md).

    Parameters
    ----------
    out : pathlib.Path
        The folder the figure is written to.
    quick : bool
        A coarser, faster version (smaller grids, fewer records).
    **options
        beyond_permissible, execution, impact and zeta (as :func:`run`).

    Returns
    -------
    dict
        files (the figures written) and found (the numbers measured and the checks).
    """
    omega_n = _grids(quick)[2]
    addresses = PULSE_SET + NONPULSE_SET
    sdm = {law: _table2_sdms(addresses, omega_n, options, impact=law) for law in COMPARED_LAWS}
    rows = [
        {
            "set": "pulse" if a in PULSE_SET else "non-pulse",
            "address": a,
            "record": records.load(a).name,
            **{law: float(sdm[law][k]) for law in COMPARED_LAWS},
        }
        for k, a in enumerate(addresses)
    ]
    lines = [
        "| set | record | " + " | ".join(f"SDM `{law}`" for law in COMPARED_LAWS) + " |",
        "|---|---|" + "---:|" * len(COMPARED_LAWS),
    ]
    for row in rows:
        lines.append(
            f"| {row['set']} | {row['record']} | " + " | ".join(f"{row[law]:.3f}" for law in COMPARED_LAWS) + " |"
        )
    means = {law: float(np.mean(sdm[law])) for law in COMPARED_LAWS}
    lines.append("| | **mean** | " + " | ".join(f"**{means[law]:.3f}**" for law in COMPARED_LAWS) + " |")
    _write_markdown(out / "impact_laws.md", lines, "impact-laws")
    _write_json(out / "impact_laws.json", {"rows": rows})
    gap_momentum = float(np.mean(np.abs(np.subtract(sdm["momentum"], sdm["rigid"]))))
    gap_sticking = float(np.mean(np.abs(np.subtract(sdm["sticking"], sdm["rigid"]))))
    kept = impact_energy_ratios()
    housner = math.cos(2 * ALPHA) ** 2
    checks = [
        check(
            "the laws with Housner's loss (rigid, momentum) give the same SDMs",
            gap_momentum,
            gap_momentum <= 0.05,
            "mean |SDM momentum - SDM rigid| over the 18 records <= 0.05",
            unit="1",
        ),
        check(
            "the default law loses little energy at impacts, as the paper expects for alpha = 0.15",
            {"rigid": kept["rigid"], "Housner cos^2(2 alpha)": housner},
            kept["rigid"] >= 0.85,
            "mean E+/E- over the impacts of Fig. 2's pulse response under `rigid` >= 0.85",
            kind="description",
            unit="1",
        ),
    ]
    return {
        "files": ["impact_laws.md", "impact_laws.json"],
        "found": {
            "mean SDM": means,
            "mean |momentum - rigid|": gap_momentum,
            "mean |sticking - rigid|": gap_sticking,
            "mean E+/E- per impact (Fig. 2 pulse)": kept,
            "checks": checks,
        },
    }


def impact_energy_ratios(laws: tuple[str, ...] = COMPARED_LAWS) -> dict[str, float]:
    """Mean energy kept at an impact, E+/E-, of the paper's structure under Fig. 2's pulse
    record, for each impact law.

    Parameters
    ----------
    laws : tuple of str
        The impact laws.

    Returns
    -------
    dict of str to float
        law -> mean E+/E- [-].
    """
    rec = records.load(FIG2_PULSE_RECORD)
    rec = rec.scaled(EC_DIFF_ARRAY_PGV / rec.pgv)
    out = {}
    for law in laws:
        r = simulate(_paper_structure({}), rec, t_end=rec.duration, impact=law)
        ratios = [e.energy_after / e.energy_before for e in r.impacts if e.energy_before > 0]
        out[law] = float(np.mean(ratios)) if ratios else float("nan")
    return out


FIGURES = {
    "2": figure_2,
    "3": figure_3,
    "4": figure_4,
    "5": figure_5,
    "6": figure_6,
    "7": figure_7,
    "8": figure_8,
    "9": figure_9,
    "10": figure_10,
    "11": figure_11,
    "12": figure_12,
    "13": figure_13,
    "14": figure_14,
    "15": figure_15,
    "16": figure_16,
    "17": figure_17,
    "18": figure_18,
    "table2": table_2,
    "impact-laws": impact_laws,
}
#: What ``all`` runs: every figure and Table 2 (the impact-law comparison runs on its own).
ALL = [name for name in FIGURES if name != "impact-laws"]


def run(
    figure: str,
    out: str | Path = "paper",
    quick: bool = False,
    *,
    beyond_permissible: bool = False,
    execution: Execution | None = None,
    impact: ImpactLaw | str = "rigid",
    zeta: float = ZETA,
) -> dict[str, dict[str, Any]]:
    """Draw a figure of the paper and test its statements; writes ``out/findings.json`` (merged
    with earlier runs).

    Under another model than the paper's (``impact``, ``zeta``) the figures and their checks run
    as they are: a check that still holds under a wrong model does not tell that model from the
    paper's (``tests/test_paper_verdicts.py`` runs every figure so).

    Parameters
    ----------
    figure : str
        A key of :data:`FIGURES`, or "all".
    out : str or pathlib.Path
        The folder the figures and findings.json are written to.
    quick : bool
        A coarser, faster version.
    beyond_permissible : bool
        Extend the amplitude axes past the paper's permissible range (to 1.5).
    execution : Execution, optional
        Workers, cache and progress of the sweeps (as :func:`rocking.sweep.run_sweep`). For
        ``all`` with ``workers`` = N >= 2 threads, the figures are drawn on up to N spawned
        processes at once (:data:`FIGURE_GROUPS`), each figure's sweeps on 2 N / processes
        threads; a script that does so needs the ``if __name__ == "__main__":`` guard that
        ``multiprocessing`` asks for.
    impact : ImpactLaw or str
        The impact law of every structure that rocks (the paper's: `rigid`); e.g.
        ``ImpactLaw("restitution", 0.7)``. Housner's rigid models take it as :func:`rocking.simulate`
        does.
    zeta : float
        The damping ratio of the flexible structure [-], 0 <= zeta < 1 (the paper's: 0.05).

    Returns
    -------
    dict
        figure -> result, each with files, found (the numbers and the checks), paper (the
        paper's statement), verdict, quick and model (the impact law and zeta it ran under).
    """
    names = ALL if figure == "all" else [str(figure)]
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ValueError(f"unknown figure {unknown[0]!r}; choose from {', '.join(FIGURES)} or all")
    law = ImpactLaw.of(impact)
    if isinstance(zeta, bool) or not isinstance(zeta, (int, float)) or not (0.0 <= zeta < 1.0):
        raise ValueError(f"zeta must be a damping ratio 0 <= zeta < 1 [-], got {zeta!r}")
    model = {"impact": law.name, "restitution": law.restitution, "zeta": float(zeta)}
    model["paper's"] = law.name == "rigid" and float(zeta) == ZETA
    out = check_output_folder(out)
    out.mkdir(parents=True, exist_ok=True)
    findings_path = out / "findings.json"
    findings = json.loads(findings_path.read_text()).get("figures", {}) if findings_path.exists() else {}
    options = {"beyond_permissible": beyond_permissible, "impact": law, "zeta": float(zeta)}
    produced: dict[str, dict[str, Any]] = {}
    for done in _figures_done(names, out, quick, options, Execution.of(execution)):
        for name, result in done.items():
            result["paper"] = PAPER_STATEMENTS[name]
            result["verdict"] = verdict(result["found"]["checks"], result.get("not_reproducible"))
            result["units"] = finding_units(result["found"], name)
            result["quick"] = quick
            result["beyond_permissible"] = beyond_permissible
            result["model"] = model
            produced[name] = findings[name] = result
        _write_json(findings_path, {"figures": _ordered_findings(findings)})
    return {name: produced[name] for name in names}


def _ordered_findings(findings: dict[str, Any]) -> dict[str, Any]:
    """``findings`` in the order of :data:`FIGURES` (whatever order they were done in)."""
    order = {name: k for k, name in enumerate(FIGURES)}
    return dict(sorted(findings.items(), key=lambda item: order.get(item[0], len(order))))


#: How ``all`` shares its figures between processes: each group runs on one process, in order,
#: the groups longest first. The figures that fit wavelets share one process's memory of fits
#: (rocking.fitting), and Fig. 13 follows Fig. 12, whose bin-1A map it reads from the chunk cache.
#: Fig. 14 reads that map too when it is there by then (on two processes it starts after Fig.
#: 15's group, which outlasts Fig. 12); otherwise it computes the same map again.
FIGURE_GROUPS = (
    ("12", "13"),
    ("15",),
    ("14",),
    ("8", "5", "4", "6", "7", "9"),
    ("3",),
    ("2",),
    ("18",),
    ("table2",),
    ("16",),
    ("11",),
    ("17",),
    ("10",),
)

#: Sweep threads per figure process, over the cores each process has on average: a process that
#: draws leaves its share of the cores to its neighbours' sweeps.
_THREADS_PER_CORE = 2


def _figure_processes(names: list[str], execution: Execution) -> int:
    """How many processes draw ``names`` at once [-]: for several figures and ``workers`` >= 2
    threads, one per thread, at most one per group; else 1 (this process, figure by figure)."""
    workers = execution.workers
    if len(names) < 2 or not isinstance(workers, int) or workers < 2:
        return 1
    return min(workers, len(_groups_of(names)))


def _groups_of(names: list[str]) -> list[tuple[str, ...]]:
    """FIGURE_GROUPS restricted to ``names`` (each name in exactly one group)."""
    groups = [tuple(n for n in group if n in names) for group in FIGURE_GROUPS]
    grouped = {n for group in groups for n in group}
    return [g for g in groups if g] + [(n,) for n in names if n not in grouped]


def _figures_done(
    names: list[str], out: Path, quick: bool, options: dict[str, Any], execution: Execution
) -> Iterator[dict[str, dict[str, Any]]]:
    """Each figure's raw result ({name: result}) as it is done: here one by one, or, for several
    figures with ``workers`` >= 2 threads, by groups on that many spawned processes (the results
    are the same: every figure is deterministic and the chunk cache is safe for concurrent
    writers). A figure that fails stops the run after the figures done before it are given; the
    other processes are ended."""
    processes = _figure_processes(names, execution)
    if processes == 1:
        for name in names:
            yield {name: FIGURES[name](out, quick, execution=execution, **options)}
        return
    import concurrent.futures
    import multiprocessing

    from ._engine import build as engine
    from .outputs import replacing_is_allowed
    from .plots.base import current_dpi

    engine.load()  # built once here, not by each process at once
    threads = max(1, _THREADS_PER_CORE * execution.workers // processes)
    # the processes' sweeps show no bars of their own (they would interleave)
    task_execution = dataclasses.replace(execution, workers=threads, progress=False)
    settings = (current_dpi(), replacing_is_allowed())
    bar = _progress_bar(len(names), execution.progress)
    pool = concurrent.futures.ProcessPoolExecutor(processes, mp_context=multiprocessing.get_context("spawn"))
    finished = False
    try:
        pending = [
            pool.submit(_figure_group, group, out, quick, options, task_execution, settings)
            for group in _groups_of(names)
        ]
        for future in concurrent.futures.as_completed(pending):
            done, error = future.result()
            bar.update(len(done))
            yield done
            if error is not None:
                raise error
        finished = True
    finally:
        bar.close()
        if not finished:  # an error or an interrupt: the other figures are not waited for
            for process in list((getattr(pool, "_processes", None) or {}).values()):
                process.terminate()
        pool.shutdown(wait=finished, cancel_futures=True)


def _figure_group(
    group: tuple[str, ...],
    out: Path,
    quick: bool,
    options: dict[str, Any],
    execution: Execution,
    settings: tuple[float | None, bool],
) -> tuple[dict[str, dict[str, Any]], BaseException | None]:
    """The raw results of a group of figures drawn one after the other in this process, under
    the caller's ``settings`` (the output_dpi [dots per inch] and whether replacing is allowed),
    and the exception that stopped it (None when every figure was drawn)."""
    from .outputs import replacing_allowed
    from .plots.base import output_dpi

    dpi, replacing = settings
    done: dict[str, dict[str, Any]] = {}
    with output_dpi(dpi), replacing_allowed(replacing):
        for name in group:
            try:
                done[name] = FIGURES[name](out, quick, execution=execution, **options)
            except Exception as error:  # given back with the figures done before it
                return done, error
    return done, None


def _progress_bar(total: int, show: bool):
    """A bar over the figures (tqdm; it moves as each group is done), or one that shows nothing."""
    from tqdm.auto import tqdm

    return tqdm(total=total, desc="figures", unit="figure", disable=not show)


#: The names of the files :func:`run` may write in its folder (each figure's, the tables, the findings).
OUTPUT_NAME = re.compile(r"(fig\d+\w*\.png|table2\.(md|json)|impact_laws\.(md|json)|findings\.json)$")


def check_output_folder(out: str | Path) -> Path:
    """The folder ``out`` if :func:`run` may write into it: a folder (or one it can make) in which
    every file of a name it writes is one it wrote before (:mod:`rocking.outputs`). Checked
    before any work.

    Parameters
    ----------
    out : str or pathlib.Path
        The output folder [folder name].

    Returns
    -------
    pathlib.Path
        ``out``.

    Raises
    ------
    rocking.outputs.OutputRefused
        For a folder that is not one, or a file there of a name :func:`run` writes that rocking
        did not write (a device, a link, a file of another kind, unless replacing is allowed).
    """
    out = check_folder(out, what="the paper's figures")
    if out.is_dir():
        for entry in sorted(out.iterdir()):
            if OUTPUT_NAME.match(entry.name):
                check_target(entry, what="the paper's output")
    return out


def _write_json(path: Path, payload: dict[str, Any]) -> None:
    """``payload`` as JSON at ``path``, with the rocking_version that marks it as rocking's."""
    write_text(path, json.dumps({"rocking_version": __version__, **payload}, indent=1, default=_plain) + "\n")


def _write_markdown(path: Path, lines: list[str], command: str) -> None:
    """A Markdown table at ``path``, its first line saying what generated it."""
    stamp = f"<!-- generated by rocking {__version__} (`rocking paper {command}`); do not edit -->"
    write_text(path, "\n".join([stamp, *lines]) + "\n")


def _plain(value):
    """JSON for numpy scalars and the like."""
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    return float(value)


def as_json(results: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    """The ``rocking paper --json`` content.

    Parameters
    ----------
    results : dict
        What :func:`run` returns.

    Returns
    -------
    list of dict
        One object per figure with figure, paper, found, units (the unit of every number under
        found, by its dotted name: :func:`rocking.paper_units.finding_units`), verdict,
        not_reproducible (why, or None) and model (the impact law and zeta the figure ran under).
    """
    return [
        {
            "figure": name,
            "paper": r["paper"],
            "found": r["found"],
            "units": r["units"],
            "verdict": r["verdict"],
            "not_reproducible": r.get("not_reproducible"),
            "model": r.get("model"),
        }
        for name, r in results.items()
    ]


def model_label(model: dict[str, Any] | None) -> str:
    """The model a result ran under, in words (the paper's, or the law and zeta it was given)."""
    if not model or model.get("paper's", True):
        return "the paper's model (rigid law, zeta = 0.05)"
    law = model["impact"] + (f" r = {model['restitution']:g}" if model.get("restitution") is not None else "")
    return f"NOT the paper's model: {law}, zeta = {model['zeta']:g}"


def _short(value):
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.3g}"
    if isinstance(value, dict):
        return ", ".join(f"{k} {_short(v)}" for k, v in value.items())
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    return str(value)


def _title(name):
    return {"table2": "Table 2", "impact-laws": "Impact laws"}.get(name, f"Fig. {name}")


def format_table(results: dict[str, dict[str, Any]], width: int = 100) -> str:
    """The verdicts as a readable console table.

    Parameters
    ----------
    results : dict
        What :func:`run` returns.
    width : int
        Line width [characters].

    Returns
    -------
    str
        Per figure its verdict, the paper's statement and each check (holds or not, the claim,
        the measured value and the criterion).
    """
    import textwrap

    models = {model_label(r.get("model")) for r in results.values()}
    lines = [f"under {', '.join(sorted(models))}", f"{'figure':<12} {'verdict':<8} checks held", "-" * width]
    for name, r in results.items():
        checks = r["found"]["checks"]
        verdicts = [c for c in checks if c["kind"] in VERDICT_KINDS]
        lines.append(f"{_title(name):<12} {r['verdict']:<8} {sum(c['holds'] for c in verdicts)} of {len(verdicts)}")
        lines += textwrap.wrap("paper: " + r["paper"], width, initial_indent="  ", subsequent_indent="    ")
        if r.get("not_reproducible"):
            lines += textwrap.wrap(r["not_reproducible"], width, initial_indent="  ", subsequent_indent="    ")
        for c in checks:
            mark = ("[x]" if c["holds"] else "[ ]") if c["kind"] in VERDICT_KINDS else "(description)"
            lines += textwrap.wrap(
                f"{mark} {c['claim']}: {_short(c['value'])} (criterion: {c['criterion']}"
                + ("; against a printed number)" if c.get("printed") else ")"),
                width,
                initial_indent="  ",
                subsequent_indent="      ",
            )
    return "\n".join(lines)


def gallery_table(result: dict[str, Any]) -> str:
    """One figure's checks as an HTML table (the docs' gallery).

    Parameters
    ----------
    result : dict
        One figure's result, as :func:`run` returns it.

    Returns
    -------
    str
        The HTML table.
    """
    import html

    rows = "".join(
        f"<tr><td>{html.escape(c['claim'])}</td><td>{html.escape(_short(c['value']))}</td>"
        f"<td>{html.escape(c['criterion'])}</td><td>{'holds' if c['holds'] else 'does not hold'}"
        f"{' (a description, not a verdict)' if c['kind'] == 'description' else ''}"
        f"{' (against a printed number)' if c.get('printed') else ''}</td></tr>"
        for c in result["found"]["checks"]
    )
    reason = result.get("not_reproducible")
    return (
        (f"<p><strong>{html.escape(reason)}</strong></p>" if reason else "")
        + "<table><thead><tr><th>claim</th><th>found</th><th>criterion</th><th></th></tr></thead>"
        f"<tbody>{rows}</tbody></table>"
    )

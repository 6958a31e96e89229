"""Regenerate the paper's figure types and Table 2 from the toolkit (``rocking paper``).

Each figure function draws its PNG(s) into an output folder and returns what it found, as
numbers, beside the paper's own qualitative statement, so that the docs' gallery can show both
honestly, whether they agree or not. ``quick=True`` uses coarse grids that run in minutes.

The paper's records are not all in the FEMA P695 sets that ship with the toolkit; where a
record is missing, the nearest P695 record of the same event or kind stands in, and the
finding says which.
"""

import json
import math
from pathlib import Path

import numpy as np

from . import maps, probability, records, spectra, sweep
from .excitations import MPWavelet
from .fitting import fit_wavelet
from .intensity import intensity_measures
from .plotting import pyplot
from .scaling import scale_record
from .simulate import simulate
from .structures import G, FlexibleStructure, LinearOscillator

#: The paper's structure (Sect. 3.1.1).
P, ALPHA, OMEGA_N, ZETA = 1.0, 0.15, 10.0, 0.05

#: Stand-ins from the P695 sets: the paper's EC Diff Array is not there, El Centro #6 is.
NONPULSE_RECORD = "p695:nearfield_no_pulse:16:a"   # Imperial Valley 1979, Bonds Corner, FN
PULSE_RECORD = "p695:nearfield_pulse:1:a"          # Imperial Valley 1979, El Centro Array #6, FN
PULSE_SET = [f"p695:nearfield_pulse:{i}:a" for i in range(1, 10)]
NONPULSE_SET = [f"p695:nearfield_no_pulse:{i}:a" for i in range(15, 24)]
FIT_RECORDS = ["p695:nearfield_pulse:8:a", "p695:nearfield_pulse:9:a", "p695:nearfield_pulse:1:a",
               "p695:nearfield_pulse:12:a"]   # Lucerne, Rinaldi, El Centro #6, TCU065

#: What the paper says each figure shows (its Sects. 3 and 4), for the gallery.
PAPER_STATEMENTS = {
    "2": "The non-pulse record (Bonds Corner) causes repeated uplift and small rocking; the pulse-type "
         "record causes a smoother, larger response governed by its coherent pulse; elastic "
         "deformations excited at impacts are quickly damped out (base isolation).",
    "3": "Pulse-type records induce larger rocking than non-pulse records of similar PGA; non-pulse "
         "rocking is typically limited to about 0.1 alpha.",
    "4": "The M&P wavelet captures the coherent velocity pulse; large acceleration pulses distort the fit.",
    "6": "Two structures of different size under the scaled record and a wavelet with the same "
         "dimensionless groups respond differently in dimensional terms but alike in dimensionless terms.",
    "7": "For a record with a good fit the wavelet's dimensionless spectra follow the record's within 0.1 alpha.",
    "8": "Records of one bin scaled to one intensity give similar dimensionless spectra to the bin's "
         "representative wavelet, for omega/p >= 4.",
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
    "17": "f(gamma) and f(phi) are Gaussians (Halldorsson et al. 2011); the toolkit's defaults are "
          "PROVISIONAL placeholders, since the paper's parameters are not in our copy.",
    "18": "Exceedance probabilities of theta_max/alpha > x over the bins, for omega_n/p = 4 and 24.",
    "table2": "For non-pulse records PGV and MIV correlate best with the SDM; for pulse-type records "
              "PGV has the highest rank correlation.",
}


def _grids(quick):
    """(omega/p grid, amplitude grid, omega_n grid [rad/s] for spectra, n omega_n for SDM maps)."""
    if quick:
        return np.linspace(1, 8, 8), np.linspace(0.1, 1.5, 8), np.linspace(2, 50, 13), 9
    return np.linspace(1, 8, 30), np.linspace(0.1, 1.5, 30), np.linspace(2, 50, 49), 49


def _paper_structure():
    return FlexibleStructure.from_dimensionless(P, ALPHA, OMEGA_N / P, ZETA)


def figure_2(out, quick, **options):
    """Time histories of a non-pulse and a pulse-type record and the responses (Fig. 2)."""
    plt = pyplot(out)
    structure = _paper_structure()
    fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex="col", constrained_layout=True)
    found = {}
    for col, address in enumerate((NONPULSE_RECORD, PULSE_RECORD)):
        rec = records.load(address)
        r = simulate(structure, rec, t_end=rec.duration)
        lin = simulate(LinearOscillator(OMEGA_N, ZETA), rec, t_end=rec.duration)
        t = rec.time
        axes[0, col].plot(t, rec.acceleration / G, color="0.3", lw=0.6)
        axes[0, col].set_title(rec.name, fontsize=9)
        axes[1, col].plot(t, rec.velocity(), color="0.3", lw=0.8)
        axes[2, col].plot(r.t, r.theta / ALPHA, lw=0.9)
        if r.overturned:
            axes[2, col].set_ylim(-1.5, 1.5)
            axes[2, col].axvline(r.t_overturn, color="C3", lw=0.8)
            axes[2, col].text(r.t_overturn, 1.2, " overturns", color="C3", fontsize=8)
        axes[3, col].plot(lin.t, lin.u * 1000, color="0.6", lw=0.7, label="linear oscillator")
        axes[3, col].plot(r.t, r.u * 1000, color="C1", lw=0.9, label="rocking structure")
        found[address] = dict(record=rec.name, theta_max_over_alpha=r.theta_max_over_alpha,
                              n_uplifts=r.n_uplifts, n_impacts=r.n_impacts,
                              u_max_rocking_mm=float(np.max(np.abs(r.u)) * 1000),
                              u_max_linear_mm=float(np.max(np.abs(lin.u)) * 1000), overturned=r.overturned)
    for ax, label in zip(axes[:, 0], (r"$\ddot u_g$ [g]", r"$\dot u_g$ [m/s]", r"$\theta/\alpha$", r"$u$ [mm]")):
        ax.set_ylabel(label)
    axes[3, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.savefig(out / "fig2.png", dpi=110)
    plt.close(fig)
    return {"files": ["fig2.png"], "found": found}


def _spectra_of(addresses, omega_n, **options):
    return [spectra.rocking_spectrum(records.load(a), p=P, alpha=ALPHA, zeta=ZETA, omega_n=omega_n, **options)
            for a in addresses]


def figure_3(out, quick, **options):
    """Rocking spectra of nine pulse-type and nine non-pulse records (Fig. 3)."""
    from .plot_spectra import plot_rocking_spectra

    omega_n = _grids(quick)[2]
    pulse = _spectra_of(PULSE_SET, omega_n, **options)
    nonpulse = _spectra_of(NONPULSE_SET, omega_n, **options)
    plot_rocking_spectra(pulse, out / "fig3_pulse.png", title="pulse-type records (P695 near-field pulse)")
    plot_rocking_spectra(nonpulse, out / "fig3_nonpulse.png", title="non-pulse records (P695 near-field no pulse)")
    return {"files": ["fig3_pulse.png", "fig3_nonpulse.png"], "found": {
        "mean_sdm_pulse": float(np.mean([s.sdm for s in pulse])),
        "mean_sdm_nonpulse": float(np.mean([s.sdm for s in nonpulse])),
        "median_of_max_demand_nonpulse": float(np.median([np.max(s.capped) for s in nonpulse])),
        "sdm": {a: float(s.sdm) for a, s in zip(PULSE_SET + NONPULSE_SET, pulse + nonpulse)}}}


def figure_4(out, quick, **options):
    """Velocity and acceleration of pulse records with their fitted M&P wavelets (Fig. 4)."""
    from .plot_ground import plot_wavelet_fit

    files, found = [], {}
    for i, address in enumerate(FIT_RECORDS):
        rec = records.load(address)
        fit = fit_wavelet(rec)
        name = f"fig4_{i + 1}.png"
        plot_wavelet_fit(rec, fit, out / name)
        files.append(name)
        found[address] = dict(record=rec.name, **{k: v for k, v in fit.as_dict().items()
                                                 if k in ("A", "omega", "gamma", "phi", "Ep", "Eth", "bin")})
    return {"files": files, "found": found}


def figure_6(out, quick, **options):
    """One record scaled for one structure, a wavelet for another, alike in dimensionless terms (Fig. 6)."""
    plt = pyplot(out)
    rec = records.load(PULSE_RECORD)
    fit = fit_wavelet(rec)
    target = dict(omega_over_p=4.0, amplitude=0.5, alpha=ALPHA, omega_n_over_p=10.0, zeta=ZETA)
    scaled = scale_record(rec, fit=fit, **target)
    # a second structure, twice the record's p (a quarter of its size), under the wavelet
    p2 = 2 * scaled.p
    s2 = FlexibleStructure.from_dimensionless(p2, ALPHA, 10.0, ZETA)
    wavelet = MPWavelet(math.copysign(0.5 * G * math.tan(ALPHA) / p2, fit.A), 4.0 * p2, fit.gamma, fit.phi)
    r1 = simulate(scaled.structure, scaled.record, t_end=scaled.record.duration)
    r2 = simulate(s2, wavelet, t_end=wavelet.end + 20 / p2)
    fig = plt.figure(figsize=(10, 6), constrained_layout=True)
    grid = fig.add_gridspec(2, 2)
    top = [fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])]
    top[0].plot(r1.t, r1.theta, lw=0.9)
    top[0].set_title(f"scaled record, p = {scaled.p:.3g} rad/s, factor {scaled.factor:.3g}", fontsize=9)
    top[1].plot(r2.t, r2.theta, color="C1", lw=0.9)
    top[1].set_title(f"M&P wavelet, p = {p2:.3g} rad/s", fontsize=9)
    for ax in top:
        ax.set_xlabel("t [s]")
        ax.set_ylabel(r"$\theta$ [rad]")
    shift = (fit.t0 - math.pi * fit.gamma / fit.omega) * scaled.p  # align the pulses' starts in tau
    ax = fig.add_subplot(grid[1, :])
    ax.plot(r1.tau - shift, r1.theta / ALPHA, lw=0.9, label="scaled record")
    ax.plot(r2.tau, r2.theta / ALPHA, lw=0.9, ls="--", label="wavelet")
    ax.set_xlabel(r"$\tau = p t$ (pulse start at 0)")
    ax.set_ylabel(r"$\theta/\alpha$")
    ax.set_xlim(-5, 40)
    ax.legend(fontsize=8)
    fig.savefig(out / "fig6.png", dpi=110)
    plt.close(fig)
    return {"files": ["fig6.png"], "found": dict(
        record=rec.name, record_theta_max_over_alpha=r1.theta_max_over_alpha,
        wavelet_theta_max_over_alpha=r2.theta_max_over_alpha, p_record=scaled.p, p_wavelet=p2,
        scale_factor=scaled.factor)}


def figure_7(out, quick, **options):
    """Dimensionless spectra of the scaled record and its fitted wavelet (Fig. 7)."""
    from .plot_spectra import plot_record_wavelet_spectra

    rec = records.load(PULSE_RECORD)
    fit = fit_wavelet(rec)
    grid = np.linspace(2, 30, 15 if quick else 57)
    found = {"record": rec.name, "Ep": fit.Ep, "Eth": fit.Eth}
    files = []
    for name, targets in (("fig7_amplitude.png", [(5.0, a) for a in (0.3, 0.5, 0.7, 0.9)]),
                          ("fig7_frequency.png", [(w, 0.5) for w in (3.0, 4.0, 5.0, 6.0)])):
        comparison = spectra.record_wavelet_spectra(rec, targets, alpha=ALPHA, zeta=ZETA, omega_n_over_p=grid,
                                                    fit=fit, **options)
        plot_record_wavelet_spectra(comparison, out / name)
        files.append(name)
        found[name] = float(np.nanmax(np.abs(comparison.record_capped - comparison.wavelet_capped)))
    return {"files": files, "found": {**found, "note": "max |record - wavelet| of the capped demand"}}


def figure_8(out, quick, **options):
    """Records of one bin and the bin's representative wavelet (Fig. 8)."""
    from .plot_spectra import plot_record_wavelet_spectra

    grid = np.linspace(2, 30, 15 if quick else 57)
    by_bin = {}
    for row in records.list_records("nearfield_pulse"):
        rec = records.load(row["address"])
        fit = fit_wavelet(rec)
        if fit.good_fit and fit.bin:
            by_bin.setdefault(fit.bin, []).append((rec, fit))
    files, found = [], {}
    for name in sorted(by_bin)[: 3 if quick else 6]:
        shape = maps.wavelet_shape(name)
        for k, (rec, fit) in enumerate(by_bin[name][:2]):
            comparison = spectra.record_wavelet_spectra(rec, [(5.0, 0.3), (5.0, 0.9)], alpha=ALPHA, zeta=ZETA,
                                                        omega_n_over_p=grid, fit=fit, shape=shape, **options)
            fname = f"fig8_{name}_{k + 1}.png"
            plot_record_wavelet_spectra(comparison, out / fname, title=f"bin {name}: {rec.name}")
            files.append(fname)
            found[fname] = float(np.nanmax(np.abs(comparison.record_capped - comparison.wavelet_capped)))
    return {"files": files, "found": {"bins_with_good_fits": {b: len(v) for b, v in by_bin.items()}, **found,
                                      "note": "max |record - bin wavelet| of the capped demand"}}


def figure_10(out, quick, **options):
    """The regions where pulse analysis is sensitive (Fig. 10)."""
    from .plot_maps import add_sensitivity_overlay

    plt = pyplot(out)
    w, a = np.linspace(1, 8, 200), np.linspace(0.1, 1.5, 200)
    fig, ax = plt.subplots(figsize=(5.5, 4.2), constrained_layout=True)
    add_sensitivity_overlay(ax, w, a)
    ax.set_xlim(1, 8)
    ax.set_ylim(0.1, 1.5)
    ax.set_xlabel(r"$\omega/p$")
    ax.set_ylabel(r"$Ap/(g\tan\alpha)$")
    fig.savefig(out / "fig10.png", dpi=110)
    plt.close(fig)
    regions = maps.sensitivity_regions(w, a)
    return {"files": ["fig10.png"], "found": {
        f"share of the (omega/p, A p/(g tan alpha)) box that is {name}": float(regions[name].mean())
        for name in ("sensitive_rocking", "sensitive_uplift", "reliable")}}


def figure_11(out, quick, **options):
    """Dimensionless spectra for bin-1A wavelets over intensities (Fig. 11)."""
    plt = pyplot(out)
    ratios = np.linspace(2, 30, 15 if quick else 57)
    w_list = [1.0, 1.5, 2.0, 3.0, 4.0, 6.0]
    amps = [0.3, 0.6, 0.9, 1.2, 1.5]
    cases = sweep.wavelet_cases(dict(omega_n_over_p=ratios, omega_over_p=w_list, amplitude=amps, gamma=1.0,
                                     phi=0.0), alpha=ALPHA, zeta=ZETA)
    ds = sweep.run_sweep(cases, description="Fig. 11", **_sweep_options(options)).to_dataset()
    demand = maps.capped_demand(ds.theta_max_over_alpha, ds.overturned > 0.5)
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, sharey=True, constrained_layout=True)
    for ax, w in zip(axes.ravel(), w_list):
        for a in amps:
            ax.plot(ratios, demand.sel(omega_over_p=w, amplitude=a), label=f"{a:g}")
        ax.set_title(rf"$\omega/p$ = {w:g}", fontsize=9)
    axes[0, 0].legend(title=r"$Ap/(g\tan\alpha)$", fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel(r"$\omega_n/p$")
    for ax in axes[:, 0]:
        ax.set_ylabel(r"$\theta_{max}/\alpha$")
    fig.savefig(out / "fig11.png", dpi=110)
    plt.close(fig)
    mean_by_w = {f"{w:g}": float(demand.sel(omega_over_p=w).mean()) for w in w_list}
    stiff_low = float(demand.sel(omega_over_p=1.0).sel(omega_n_over_p=slice(15, None)).max())
    return {"files": ["fig11.png"], "found": {"mean_demand_by_omega_over_p": mean_by_w,
                                              "max_demand_omega_over_p_1_stiff (omega_n/p >= 15)": stiff_low}}


def _sweep_options(options):
    return {k: v for k, v in options.items() if k in ("workers", "cache_dir", "use_cache", "progress")}


def _sdm(shape, quick, options):
    w, a, _, n = _grids(quick)
    return maps.sdm_map(shape, w, a, n_omega_n=n, **_sweep_options(options))


def figure_12(out, quick, **options):
    """The SDM map of bin 1A (Fig. 12)."""
    from .plot_maps import plot_sdm_map

    ds = _sdm("1A", quick, options)
    plot_sdm_map(ds, out / "fig12.png")
    return {"files": ["fig12.png"], "found": {"mean_sdm": float(ds.sdm.mean()), "max_sdm": float(ds.sdm.max())}}


def figure_13(out, quick, **options):
    """SDM maps for gamma = 1, 1.5, 2, 2.5 with phi = 0 (Fig. 13)."""
    from .plot_maps import plot_sdm_map

    files, found = [], {}
    for gamma in (1.0, 1.5, 2.0, 2.5):
        ds = _sdm((gamma, 0.0), quick, options)
        name = f"fig13_gamma{gamma:g}.png"
        plot_sdm_map(ds, out / name)
        files.append(name)
        low = ds.sdm.sel(omega_over_p=ds.omega_over_p[ds.omega_over_p < 4])
        found[f"gamma={gamma:g}"] = {"mean_sdm": float(ds.sdm.mean()), "mean_sdm_omega_over_p<4": float(low.mean())}
    return {"files": files, "found": found}


def figure_14(out, quick, **options):
    """SDM maps for bins 1A-1D (phi = 0, pi/4, pi/2, 3 pi/4) (Fig. 14)."""
    from .plot_maps import plot_sdm_map

    files, found = [], {}
    for name in ("1A", "1B", "1C", "1D"):
        ds = _sdm(name, quick, options)
        plot_sdm_map(ds, out / f"fig14_{name}.png")
        files.append(f"fig14_{name}.png")
        found[name] = float(ds.sdm.mean())
    return {"files": files, "found": {"mean_sdm": found}}


def _statistics(quick, options, structures):
    w, a, _, _ = _grids(quick)
    return [maps.bin_statistics(maps.bin_maps(s, w, a, **_sweep_options(options))) for s in structures]


def figure_15(out, quick, **options):
    """Median and maximum of theta_max/alpha over the 20 bins (Fig. 15)."""
    from .plot_maps import plot_bin_statistics

    structures = [4.0, 10.0, 24.0, "rigid"]
    stats = _statistics(quick, options, structures)
    plot_bin_statistics(stats, out / "fig15.png")
    found = {}
    for s, st in zip(structures, stats):
        gap = (st["maximum"] - st["median"])
        low = gap.sel(omega_over_p=gap.omega_over_p[gap.omega_over_p < 4])
        high = gap.sel(omega_over_p=gap.omega_over_p[gap.omega_over_p >= 4])
        found[str(s)] = {"mean(max - median), omega/p < 4": float(low.mean()),
                         "mean(max - median), omega/p >= 4": float(high.mean())}
    found["max |median(24) - median(rigid)|"] = float(np.nanmax(np.abs(stats[2]["median"] - stats[3]["median"])))
    return {"files": ["fig15.png"], "found": found}


def figure_16(out, quick, **options):
    """Median absolute deviation over the bins for omega_n/p = 4 and 24 (Fig. 16)."""
    from .plot_maps import plot_mad

    stats = _statistics(quick, options, [4.0, 24.0])
    plot_mad(stats, out / "fig16.png")
    found = {}
    for s, st in zip((4, 24), stats):
        mad = st["mad"]
        sensitive = mad.sel(omega_over_p=mad.omega_over_p[mad.omega_over_p < 4])
        other = mad.sel(omega_over_p=mad.omega_over_p[mad.omega_over_p >= 4])
        found[str(s)] = {"max MAD, omega/p < 4": float(sensitive.max()), "max MAD, omega/p >= 4": float(other.max())}
    return {"files": ["fig16.png"], "found": found}


def figure_17(out, quick, **options):
    """The densities f(gamma), f(phi) and P(Bin) (Fig. 17); the defaults are PROVISIONAL."""
    from .plot_maps import plot_bin_probabilities

    plt = pyplot(out)
    fg, fp = probability.PROVISIONAL_F_GAMMA, probability.PROVISIONAL_F_PHI
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.2), constrained_layout=True)
    g = np.linspace(0.5, 4.5, 300)
    ph = np.linspace(-math.pi / 4, math.pi, 300)
    a1.plot(g, fg.pdf(g))
    a1.set_xlabel(r"$\gamma$")
    a1.set_ylabel(r"$f(\gamma)$ (PROVISIONAL)")
    a2.plot(ph, fp.pdf(ph))
    a2.set_xlabel(r"$\phi$ [rad]")
    a2.set_ylabel(r"$f(\phi)$ (PROVISIONAL)")
    fig.savefig(out / "fig17.png", dpi=110)
    plt.close(fig)
    p_bin = probability.bin_probabilities()
    plot_bin_probabilities(p_bin, out / "fig17_p_bin.png")
    return {"files": ["fig17.png", "fig17_p_bin.png"],
            "found": {"sum P(Bin)": float(p_bin.sum()), "most likely bin": str(p_bin.idxmax().values),
                      "f_gamma": p_bin.attrs["f_gamma"], "f_phi": p_bin.attrs["f_phi"]}}


def figure_18(out, quick, **options):
    """Exceedance probability maps for omega_n/p = 4, 24 and x = 0.1, 0.25 (Fig. 18)."""
    from .plot_maps import plot_exceedance

    w, a, _, _ = _grids(quick)
    ds = probability.exceedance_maps([4.0, 24.0], [0.1, 0.25], w, a, **_sweep_options(options))
    plot_exceedance(ds, out / "fig18.png")
    lam = ds["exceedance"]
    return {"files": ["fig18.png"], "found": {"mean exceedance": {
        f"{dims}": float(v) for dims, v in zip(["(4, 0.1)", "(4, 0.25)", "(24, 0.1)", "(24, 0.25)"],
                                               lam.mean(dim=("omega_over_p", "amplitude")).values.ravel())}}}


def table_2(out, quick, **options):
    """Intensity measures and SDM of nine pulse-type and nine non-pulse records, with Kendall's tau."""
    omega_n = _grids(quick)[2]
    rows, found = [], {}
    for label, addresses in (("pulse", PULSE_SET), ("non-pulse", NONPULSE_SET)):
        recs = [records.load(a) for a in addresses]
        sdms = [spectra.rocking_spectrum(r, p=P, alpha=ALPHA, zeta=ZETA, omega_n=omega_n, **options).sdm
                for r in recs]
        ims = [intensity_measures(r) for r in recs]
        for a, r, im, sdm in zip(addresses, recs, ims, sdms):
            rows.append({"set": label, "address": a, "record": r.name, **im, "sdm": float(sdm)})
        table = spectra.kendall_table(ims, sdms)
        found[label] = {k: {"tau": v.tau, "p_value": v.p_value} for k, v in table.items()}
    (out / "table2.json").write_text(json.dumps(rows, indent=1, default=float))
    keys = ["record", "pga_g", "a_rms_g", "miv", "pgv", "tm", "tvs", "tp", "sdm"]
    lines = ["| set | " + " | ".join(keys) + " |", "|" + "---|" * (len(keys) + 1)]
    for row in rows:
        lines.append(f"| {row['set']} | " + " | ".join(
            f"{row[k]:.3g}" if isinstance(row[k], float) else str(row[k]) for k in keys) + " |")
    (out / "table2.md").write_text("\n".join(lines) + "\n")
    return {"files": ["table2.md", "table2.json"], "found": {"kendall_tau": found}}


FIGURES = {"2": figure_2, "3": figure_3, "4": figure_4, "6": figure_6, "7": figure_7, "8": figure_8,
           "10": figure_10, "11": figure_11, "12": figure_12, "13": figure_13, "14": figure_14,
           "15": figure_15, "16": figure_16, "17": figure_17, "18": figure_18, "table2": table_2}


def run(figure, out="paper", quick=False, **options):
    """Draw ``figure`` (a key of FIGURES, or "all") into ``out`` [path]; returns {figure: result}
    and writes ``out/findings.json`` (merged with earlier runs)."""
    names = list(FIGURES) if figure == "all" else [str(figure)]
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ValueError(f"unknown figure {unknown[0]!r}; choose from {', '.join(FIGURES)} or all")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    findings_path = out / "findings.json"
    findings = json.loads(findings_path.read_text()) if findings_path.exists() else {}
    results = {}
    for name in names:
        result = FIGURES[name](out, quick, **options)
        result["paper"] = PAPER_STATEMENTS[name]
        result["quick"] = quick
        results[name] = findings[name] = result
        tmp = findings_path.with_suffix(".tmp")
        tmp.write_text(json.dumps(findings, indent=1, default=float))
        tmp.replace(findings_path)
    return results

"""What the paper compares rocking spectra with: the intensity measures of records (Table 2's
rank correlations) and the M&P wavelet fitted to each record (Sect. 3.3.2, Figs. 7-9).

Each comparison is built from the sweeps of :mod:`rocking.spectra` and :mod:`rocking.sweep`;
nothing here loops over simulations.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from . import sweep
from .constants import PAPER_ALPHA, PAPER_ZETA, G
from .fitting import fit_wavelet
from .impact import ImpactLaw
from .intensity import intensity_measures
from .options import Execution, IntegratorOptions
from .records import Record
from .scaling import scale_record
from .spectra import _grid, _small_chunks, capped_demand

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

    from .fitting import WaveletFit

__all__ = [
    "RankCorrelation",
    "kendall_table",
    "RecordWaveletSpectra",
    "record_wavelet_spectra",
    "DEFAULT_OMEGA_N_OVER_P",
    "TABLE2_IMS",
]

#: omega_n/p of the dimensionless spectra [-]: 2 to 30 (covers the paper's 4, 10 and 24), steps of 0.5.
DEFAULT_OMEGA_N_OVER_P = np.linspace(2.0, 30.0, 57)
#: The intensity measures of Table 2, as named by :func:`rocking.intensity.intensity_measures`.
TABLE2_IMS = ("pga_g", "a_rms_g", "miv", "pgv", "tm", "tvs", "tp")


# ---- Kendall's tau (Table 2) ------------------------------------------------------------------


@dataclass(frozen=True)
class RankCorrelation:
    """Kendall's rank correlation tau (tau-b, which allows ties) [-], its two-sided p-value [-]
    under no association, and the number of records n."""

    tau: float
    p_value: float
    n: int


def kendall_table(
    records: Sequence[Record | Mapping[str, float]],
    sdm_values: ArrayLike,
    ims: Sequence[str] | None = None,
    **im_options: Any,
) -> dict[str, RankCorrelation]:
    """Kendall's rank correlation between each intensity measure and the SDM over a set of records
    (the bottom lines of Table 2).

    Parameters
    ----------
    records : sequence of Record or mapping
        Records, or mappings from IM names to values (e.g. the dicts of
        :func:`rocking.intensity.intensity_measures`).
    sdm_values : array_like
        The SDM of each record [-].
    ims : sequence of str, optional
        Names of the intensity measures (default TABLE2_IMS: PGA, a_rms, MIV, PGV, T_m, T_vs, T_p).
    **im_options
        Passed to :func:`rocking.intensity.intensity_measures` for Records.

    Returns
    -------
    dict
        IM name -> RankCorrelation. An IM that is the same for every record has no ranking: its
        tau is NaN.
    """
    from scipy.stats import kendalltau

    ims = TABLE2_IMS if ims is None else tuple(ims)
    records = list(records)
    sdm = np.asarray(sdm_values, dtype=float)
    if sdm.shape != (len(records),):
        raise ValueError(f"kendall_table: {len(records)} records but sdm_values of shape {sdm.shape}")
    if len(records) < 2:
        raise ValueError("kendall_table: a rank correlation needs at least two records")
    if not np.all(np.isfinite(sdm)):
        raise ValueError("kendall_table: every SDM must be finite (a failed spectrum has a NaN SDM)")
    table: list[Mapping[str, float]] = []
    for k, r in enumerate(records):
        if isinstance(r, Record):
            table.append(intensity_measures(r, **im_options))
        elif isinstance(r, Mapping):
            table.append(r)
        else:
            raise ValueError(f"kendall_table: record {k} is a {type(r).__name__}, not a Record or a mapping of IMs")
    out = {}
    for name in ims:
        missing = [k for k, row in enumerate(table) if name not in row]
        if missing:
            raise ValueError(
                f"kendall_table: no intensity measure {name!r} for record {missing[0]}; "
                f"known: {sorted(table[missing[0]])}"
            )
        values = np.array([row[name] for row in table], dtype=float)
        if np.all(values == values[0]):
            out[name] = RankCorrelation(math.nan, math.nan, len(values))
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a constant SDM: scipy warns and gives NaN
            res = kendalltau(values, sdm)
        out[name] = RankCorrelation(float(res.statistic), float(res.pvalue), len(values))
    return out


# ---- scaled record against its wavelet (Figs. 7-9) -------------------------------------------------


@dataclass(frozen=True)
class RecordWaveletSpectra:
    """Dimensionless spectra theta_max/alpha over omega_n/p of a record scaled to target intensities
    and of the M&P wavelet with the same groups.

    omega_n_over_p : the grid [-]
    targets : ((omega/p [-], A p/(g tan alpha) [-]), ...), one row of the arrays each
    record, wavelet : raw theta_max/alpha [-], shape (n_targets, n_points)
    record_overturned, wavelet_overturned : bool arrays of that shape
    scaled : the ScaledRecord of each target (the scaled record, its p [rad/s] and factor [-])
    gamma [-], phi [rad] : the wavelet's shape (the fit's, or a bin's representative)
    alpha [rad], zeta [-], impact (an ImpactLaw) : the structure and impact law
    """

    omega_n_over_p: np.ndarray
    targets: tuple
    record: np.ndarray
    wavelet: np.ndarray
    record_overturned: np.ndarray
    wavelet_overturned: np.ndarray
    scaled: tuple
    gamma: float
    phi: float
    alpha: float
    zeta: float
    impact: ImpactLaw

    @property
    def record_capped(self) -> np.ndarray:
        """The record's spectra capped at 1 (1 where overturned) [-]."""
        return capped_demand(self.record, self.record_overturned)

    @property
    def wavelet_capped(self) -> np.ndarray:
        """The wavelet's spectra capped at 1 (1 where overturned) [-]."""
        return capped_demand(self.wavelet, self.wavelet_overturned)

    def to_dataset(self) -> xr.Dataset:
        """An xarray Dataset on (target, omega_n_over_p) with the targets, p [rad/s] and factors as coordinates."""
        import xarray as xr

        dims = ("target", "omega_n_over_p")
        w, a = np.array(self.targets, dtype=float).T
        return xr.Dataset(
            {
                "record_theta_max_over_alpha": (dims, self.record, {"units": "1"}),
                "wavelet_theta_max_over_alpha": (dims, self.wavelet, {"units": "1"}),
                "record_overturned": (dims, self.record_overturned),
                "wavelet_overturned": (dims, self.wavelet_overturned),
            },
            coords={
                "omega_n_over_p": ("omega_n_over_p", self.omega_n_over_p, {"units": "1"}),
                "omega_over_p": ("target", w, {"units": "1"}),
                "amplitude": ("target", a, {"units": "1"}),
                "p": ("target", [s.p for s in self.scaled], {"units": "rad/s"}),
                "factor": ("target", [s.factor for s in self.scaled], {"units": "1"}),
            },
            attrs=dict(
                gamma=self.gamma,
                phi=self.phi,
                alpha=self.alpha,
                zeta=self.zeta,
                impact=self.impact.name,
                record=self.scaled[0].record.name if self.scaled else "",
            ),
        )

    def plot(self, path: str | Path | None = None, *, title: str | None = None) -> Figure:
        """Draw the spectra in the style of Figs. 7-9 (see :func:`rocking.plots.spectra.plot_record_wavelet_spectra`)."""
        from .plots.spectra import plot_record_wavelet_spectra

        return plot_record_wavelet_spectra(self, path, title=title)


def record_wavelet_spectra(
    record: Record,
    targets: Sequence[tuple[float, float]],
    *,
    alpha: float = PAPER_ALPHA,
    zeta: float = PAPER_ZETA,
    omega_n_over_p: ArrayLike = DEFAULT_OMEGA_N_OVER_P,
    fit: WaveletFit | None = None,
    shape: tuple[float, float] | None = None,
    impact: ImpactLaw | str = "rigid",
    g: float = G,
    p_max: float | None = None,
    options: IntegratorOptions | None = None,
    execution: Execution | None = None,
) -> RecordWaveletSpectra:
    """Dimensionless rocking spectra of `record`, scaled to each target intensity, and of the M&P
    wavelet with the same groups (the paper's Figs. 7-9).

    For each target (omega/p, A p/(g tan alpha)) the record is scaled and the structure
    sized by :func:`rocking.scaling.scale_record` from its fitted wavelet; the record's
    spectrum is a sweep over omega_n/p at that p. The wavelet's spectrum is a sweep of the
    dimensionless wavelet (rocking.sweep.wavelet_cases) with the target groups, the fit's
    sign of A and the given shape.

    Parameters
    ----------
    record : Record
        The ground motion.
    targets : sequence of (float, float)
        (omega/p [-], A p/(g tan alpha) [-]) pairs.
    alpha, zeta : float
        The structure's slenderness [rad] and damping ratio [-] (the paper's 0.15 and 0.05).
    omega_n_over_p : array_like
        The grid [-] (default DEFAULT_OMEGA_N_OVER_P).
    fit : WaveletFit, optional
        The record's fit (default: fitted here).
    shape : (float, float), optional
        (gamma [-], phi [rad]) of the wavelet, e.g. a bin's representative (Fig. 8); default the
        fit's.
    impact, g, options, execution
        As in :func:`rocking.spectra.rocking_spectrum` (g [m/s^2]).
    p_max : float, optional
        Largest acceptable p [rad/s] (see :func:`rocking.scaling.scale_record`).

    Returns
    -------
    RecordWaveletSpectra
    """
    if not isinstance(record, Record):
        raise ValueError(f"record_wavelet_spectra needs a Record, got {type(record).__name__}")
    impact = ImpactLaw.of(impact)
    grid = _grid(omega_n_over_p, "omega_n_over_p", "-")
    try:
        targets = tuple((float(w), float(a)) for w, a in targets)
    except (TypeError, ValueError):
        raise ValueError("record_wavelet_spectra: targets must be (omega/p, A p/(g tan alpha)) pairs") from None
    if not targets:
        raise ValueError("record_wavelet_spectra: give at least one target (omega/p, A p/(g tan alpha))")
    fit = fit_wavelet(record) if fit is None else fit
    gamma, phi = (fit.gamma, fit.phi) if shape is None else (float(shape[0]), float(shape[1]))
    run = _small_chunks(execution)
    rows = []
    for omega_over_p, amplitude in targets:  # one compiled sweep per target (each its own scaled record)
        scaled = scale_record(
            record, omega_over_p=omega_over_p, amplitude=amplitude, alpha=alpha, fit=fit, g=g, p_max=p_max
        )
        rec = sweep.run_sweep(
            sweep.excitation_cases(
                scaled.record,
                p=scaled.p,
                alpha=alpha,
                omega_n_over_p=grid,
                g=g,
                zeta=zeta,
                impact=impact,
                options=sweep.summary_options(options),
            ),
            run,
            description=f"{record.name} at omega/p = {omega_over_p:g}, A p/(g tan alpha) = {amplitude:g}",
        )
        coords = dict(
            omega_n_over_p=grid,
            omega_over_p=omega_over_p,
            amplitude=math.copysign(amplitude, fit.A),
            gamma=gamma,
            phi=phi,
        )
        wav = sweep.run_sweep(
            sweep.wavelet_cases(coords, alpha=alpha, zeta=zeta, impact=impact, options=sweep.summary_options(options)),
            run,
            description=f"wavelet at omega/p = {omega_over_p:g}",
        )
        rows.append((scaled, rec, wav))
    field = lambda results, name: np.array([r.field(name) for r in results])  # noqa: E731
    recs, wavs = [r[1] for r in rows], [r[2] for r in rows]
    return RecordWaveletSpectra(
        omega_n_over_p=grid,
        targets=targets,
        record=field(recs, "theta_max") / alpha,
        wavelet=field(wavs, "theta_max") / alpha,
        record_overturned=field(recs, "overturned") == 1,
        wavelet_overturned=field(wavs, "overturned") == 1,
        scaled=tuple(r[0] for r in rows),
        gamma=gamma,
        phi=phi,
        alpha=float(alpha),
        zeta=float(zeta),
        impact=impact,
    )

"""The probability of exceeding a rocking demand given a pulse's intensity (paper Sect. 4.2.1).

lambda(x) = P(theta_max/alpha > x | A, omega) (Eq. 8) with the pulse shape (gamma, phi)
uncertain, of independent densities f(gamma), f(phi) (Eq. 9). With the bins of Table 3
(Eq. 10-12):

    P(Bin) = int_{bin} f(gamma) dgamma  int_{bin} f(phi) dphi                 (Eq. 11)
    lambda(x) = sum_Bin H(demand_Bin(A, omega) - x) P(Bin)                     (Eq. 12)

with the demand of each bin's representative wavelet from :func:`rocking.maps.bin_maps`
and H(y) = 1 for y > 0, else 0 (a demand equal to x does not exceed it). Because the bins
cover gamma in [0.75, 4] and phi in [-pi/8, 7pi/8) only, lambda <= sum P(Bin) <= 1: pulses
outside the bins are not counted, as in the paper. :func:`exceedance_quadrature`
evaluates Eq. 9 itself, by Gauss-Legendre quadrature inside each bin, to show what the
binning changes.

The default densities are Gaussians fitted to the toolkit's own M&P fits
(:func:`rocking.fitting.fit_wavelet`) of the 14 FEMA P695 near-field pulse records, fault-normal
components (``p695:nearfield_pulse:1..14:a``), every fit counted (the paper's Table 3 lists good
and poor fits alike). The paper takes Gaussians from Halldorsson et al. (2011), whose parameters
are not in our copy of the paper; ours come from :func:`fit_shape_densities` (``rocking paper
17`` prints the sample, its size and the fit, and draws them):

    f(gamma) = N(mean 2.142, sd 0.947)        n = 14, Shapiro-Wilk p = 0.17
    f(phi)   = N(mean 1.228, sd 0.743) [rad]  n = 14, Shapiro-Wilk p = 1.00

(mean and unbiased sample standard deviation; phi reduced to [-pi/8, 7pi/8) with the sign in
A, as Table 3). User-supplied densities replace them: pass ``f_gamma`` / ``f_phi``
(scipy.stats frozen distributions, or callables returning a density) to every function here.
Results record which densities they used.

Eq. 11's sum of P(Bin) is below 1 (0.87 with the defaults): the Gaussians put mass outside the
bins' ranges. Eq. 12 as the paper writes it does not renormalise, so neither do the defaults;
every result states the sum (``sum_p_bin``), and ``normalize=True`` divides P(Bin) by it, which
reads lambda as the exceedance probability given that the pulse shape lies inside the bins.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any, TypeAlias

import numpy as np
from numpy.typing import ArrayLike
from scipy import stats
from scipy.integrate import quad

from . import bins, maps, sweep
from ._engine.terms import StructureLike
from .bins import GAMMA_BINS, PHI_BINS
from .impact import ImpactLaw

if TYPE_CHECKING:
    import xarray as xr

#: A shape density: a scipy.stats frozen distribution (its cdf and pdf are used) or a callable pdf
#: (scipy publishes no types for frozen distributions, hence Any).
Density: TypeAlias = Any

__all__ = [
    "DEFAULT_F_GAMMA",
    "DEFAULT_F_PHI",
    "SHAPE_SAMPLE",
    "fit_shape_densities",
    "bin_probabilities",
    "exceedance",
    "exceedance_maps",
    "exceedance_quadrature",
    "mass_inside_bins",
]

#: The records whose M&P fits the default densities are fitted to: the FEMA P695 near-field
#: pulse set, fault-normal components.
SHAPE_SAMPLE = tuple(f"p695:nearfield_pulse:{i}:a" for i in range(1, 15))
#: f(gamma) [-]: the Gaussian of :func:`fit_shape_densities` over SHAPE_SAMPLE (mean, unbiased sd).
DEFAULT_F_GAMMA = stats.norm(loc=2.1424, scale=0.9469)
#: f(phi) [1/rad]: the Gaussian of :func:`fit_shape_densities` over SHAPE_SAMPLE (mean, unbiased sd).
DEFAULT_F_PHI = stats.norm(loc=1.2284, scale=0.7425)


def fit_shape_densities(sample: Iterable[str] = SHAPE_SAMPLE) -> dict[str, Any]:
    """Fit the Gaussians f(gamma), f(phi) to the M&P fits of records; the default densities are
    this function's result.

    Parameters
    ----------
    sample : iterable of str
        Record addresses (at least 3); by default :data:`SHAPE_SAMPLE`.

    Returns
    -------
    dict
        f_gamma, f_phi (scipy.stats frozen normals: sample mean and unbiased standard
        deviation), n, rows (address, record, gamma [-], phi [rad], good_fit, bin) and the
        Shapiro-Wilk normality test of each sample (shapiro_gamma, shapiro_phi: statistic, p).
    """
    from . import records
    from .fitting import fit_wavelet

    sample = list(sample)
    if len(sample) < 3:
        raise ValueError(f"fit_shape_densities needs at least 3 records to fit a Gaussian, got {len(sample)}")
    rows = []
    for address in sample:
        rec = records.load(address)
        fit = fit_wavelet(rec)
        rows.append(
            {
                "address": address,
                "record": rec.name,
                "gamma": fit.gamma,
                "phi": fit.phi,
                "good_fit": fit.good_fit,
                "bin": fit.bin,
            }
        )
    gamma = np.array([r["gamma"] for r in rows])
    phi = np.array([r["phi"] for r in rows])
    return {
        "f_gamma": stats.norm(gamma.mean(), gamma.std(ddof=1)),
        "f_phi": stats.norm(phi.mean(), phi.std(ddof=1)),
        "n": len(rows),
        "rows": rows,
        "shapiro_gamma": tuple(float(v) for v in stats.shapiro(gamma)),
        "shapiro_phi": tuple(float(v) for v in stats.shapiro(phi)),
    }


_GAMMA_SPAN = (GAMMA_BINS[0][0], GAMMA_BINS[-1][1])
_PHI_SPAN = (PHI_BINS[0][0], PHI_BINS[-1][1])


def _densities(f_gamma, f_phi):
    return (DEFAULT_F_GAMMA if f_gamma is None else f_gamma, DEFAULT_F_PHI if f_phi is None else f_phi)


def _describe(f):
    if f is DEFAULT_F_GAMMA or f is DEFAULT_F_PHI:
        return f"default N({f.mean():.6g}, {f.std():.6g}) (fitted to the P695 near-field pulse records)"
    dist = getattr(f, "dist", None)
    if dist is not None:
        return f"{dist.name}{tuple(float(a) for a in f.args)}{dict(f.kwds) if f.kwds else ''}"
    return getattr(f, "__name__", repr(f))


def _mass(f, lo, hi):
    """Probability of [lo, hi] under f: by its cdf if it has one, else by adaptive quadrature of the
    density (to quad's default ~1.5e-8 relative accuracy)."""
    if hasattr(f, "cdf"):
        return float(f.cdf(hi) - f.cdf(lo))
    if not callable(f):
        raise ValueError(f"a shape density must be a scipy.stats frozen distribution or a callable pdf, got {f!r}")
    value = quad(lambda s: float(f(s)), lo, hi)[0]
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(
            f"the density {_describe(f)} integrates to {value!r} over [{lo}, {hi}]; a density must be finite and >= 0"
        )
    return value


def _pdf(f, values):
    density = f.pdf(values) if hasattr(f, "pdf") else np.array([float(f(v)) for v in values])
    density = np.asarray(density, dtype=float)
    if np.any(~np.isfinite(density)) or np.any(density < 0):
        raise ValueError(f"the density {_describe(f)} is negative or not finite at some of {values}")
    return density


def bin_probabilities(
    f_gamma: Density | None = None, f_phi: Density | None = None, *, normalize: bool = False
) -> xr.DataArray:
    """P(Bin) of Eq. 11 for the 20 bins.

    Parameters
    ----------
    f_gamma : scipy.stats frozen distribution or callable, optional
        Density of gamma [-]: a frozen distribution (its cdf is used) or a callable pdf
        (integrated numerically); None for the default (see the module notes).
    f_phi : scipy.stats frozen distribution or callable, optional
        Density of phi [1/rad], likewise.
    normalize : bool
        Divide by the sum, so that the P(Bin) add up to 1 (default False: Eq. 11 as the paper
        writes it; the sum is in the attribute ``sum_p_bin`` either way).

    Returns
    -------
    xarray.DataArray
        P(Bin) over ``bin`` [-].
    """
    import xarray as xr

    f_gamma, f_phi = _densities(f_gamma, f_phi)
    gamma_mass = {r: _mass(f_gamma, *r) for r in GAMMA_BINS}
    phi_mass = {r: _mass(f_phi, *r) for r in PHI_BINS}
    p = np.array([gamma_mass[b.gamma_range] * phi_mass[b.phi_range] for b in bins.BINS])
    total = float(p.sum())
    if normalize:
        if not total > 0:
            raise ValueError(
                f"cannot normalise P(Bin): the densities put no mass inside the bins "
                f"(f_gamma {_describe(f_gamma)}, f_phi {_describe(f_phi)})"
            )
        p = p / total
    return xr.DataArray(
        p,
        dims="bin",
        coords={"bin": list(bins.BIN_NAMES)},
        name="p_bin",
        attrs={
            "units": "1",
            "long_name": "P(Bin), Eq. 11" + (", normalised" if normalize else ""),
            "f_gamma": _describe(f_gamma),
            "f_phi": _describe(f_phi),
            "sum_p_bin": total,
            "normalized": int(normalize),
        },
    )


def mass_inside_bins(f_gamma: Density | None = None, f_phi: Density | None = None) -> float:
    """The probability that (gamma, phi) falls inside the bins' ranges.

    Parameters
    ----------
    f_gamma, f_phi : scipy.stats frozen distribution or callable, optional
        The densities, as in :func:`bin_probabilities`.

    Returns
    -------
    float
        P(gamma in [0.75, 4], phi in [-pi/8, 7pi/8)) [-]: the most that sum P(Bin), and so
        lambda, can reach.
    """
    f_gamma, f_phi = _densities(f_gamma, f_phi)
    return _mass(f_gamma, *_GAMMA_SPAN) * _mass(f_phi, *_PHI_SPAN)


def _thresholds(x):
    x = np.atleast_1d(np.asarray(x, dtype=float))
    if x.ndim != 1 or x.size == 0 or np.any(~np.isfinite(x)) or np.any(x < 0):
        raise ValueError(f"thresholds x must be finite numbers >= 0 (theta_max/alpha [-]), got {x!r}")
    return x


def _heaviside_sum(demand, weights, x, dim):
    """sum over dim of H(demand - x) weights, NaN wherever a demand along dim is NaN."""
    import xarray as xr

    thresholds = xr.DataArray(x, dims="x", coords={"x": x}, attrs={"units": "1", "long_name": "threshold x"})
    exceeds = (demand > thresholds).astype(float)
    lam = (exceeds * weights).sum(dim)
    return lam.where(demand.notnull().all(dim)).transpose("x", ...)


def _marked_where_free_flight(lam: xr.DataArray, maps_ds: xr.Dataset, dim: str) -> xr.DataArray:
    """lambda of maps under a vertical ratio (rocking.maps: a ``free_flight`` variable) with the
    coordinate ``free_flight`` [bool] over the map grid, where any run along ``dim`` ended at free
    flight (its demand a lower bound, and so lambda there), and the attribute vertical_ratio [-]."""
    if "free_flight" not in maps_ds:
        return lam
    ended = maps_ds["free_flight"].any(dim)
    ended = ended.drop_vars([c for c in ended.coords if c not in ended.dims]).assign_attrs(
        note="where a run of a bin ended at free flight (the vertical ground acceleration reached -g): "
        "its demand is a lower bound, and so is the exceedance"
    )
    return lam.assign_coords(free_flight=ended).assign_attrs(vertical_ratio=maps_ds.attrs["vertical_ratio"])


def exceedance(
    maps_ds: xr.Dataset, x: ArrayLike, probabilities: xr.DataArray | None = None, *, variable: str = "demand"
) -> xr.DataArray:
    """lambda(x) of Eq. 12 on the map grid.

    Parameters
    ----------
    maps_ds : xarray.Dataset
        The maps of :func:`rocking.maps.bin_maps` (one structure).
    x : array_like
        Thresholds of theta_max/alpha, >= 0 [-]. With the capped ``demand`` (1 for theta_max
        >= alpha or overturning, Sect. 3.1.2) every x >= 1 gives lambda = 0; pass
        ``variable="theta_max_over_alpha"`` for the uncapped rocking angle.
    probabilities : xarray.DataArray, optional
        P(Bin) along ``bin`` [-]; by default :func:`bin_probabilities` with the default densities.
    variable : str
        The variable of ``maps_ds`` compared with x.

    Returns
    -------
    xarray.DataArray
        lambda(x) over (x, omega_over_p, amplitude) [-]; of maps under a vertical ratio, with the
        coordinate ``free_flight`` [bool] where it is a lower bound (a run ended at free flight)
        and the attribute vertical_ratio [-].
    """
    x = _thresholds(x)
    if "bin" not in maps_ds.dims:
        raise ValueError("exceedance needs the maps of the bins (a `bin` dimension), e.g. rocking.maps.bin_maps()")
    p = bin_probabilities() if probabilities is None else probabilities
    missing = sorted(set(maps_ds.bin.values.tolist()) - set(p.bin.values.tolist()))
    if missing:
        raise ValueError(f"no P(Bin) for bins {missing}")
    weights = p.sel(bin=maps_ds.bin).drop_vars([c for c in ("gamma", "phi") if c in p.coords])
    lam = _heaviside_sum(maps_ds[variable], weights, x, "bin")
    lam = _marked_where_free_flight(lam.drop_vars([c for c in ("gamma", "phi") if c in lam.coords]), maps_ds, "bin")
    return lam.rename("exceedance").assign_attrs(
        units="1",
        long_name="P(theta_max/alpha > x | A, omega), Eq. 12",
        f_gamma=p.attrs.get("f_gamma", "given"),
        f_phi=p.attrs.get("f_phi", "given"),
        sum_p_bin=float(weights.sum()),
        structure=maps_ds.attrs.get("structure", ""),
    )


def exceedance_maps(
    omega_n_over_p: float | str | Sequence[float | str] | None = None,
    x: ArrayLike | None = None,
    omega_over_p: ArrayLike | None = None,
    amplitude: ArrayLike | None = None,
    *,
    structure: StructureLike | Sequence[StructureLike] | None = None,
    f_gamma: Density | None = None,
    f_phi: Density | None = None,
    normalize: bool = False,
    **map_options: Any,
) -> xr.Dataset:
    """lambda(x) (Eq. 12) for one or several structures (Fig. 18).

    Parameters
    ----------
    omega_n_over_p : float, str or sequence of them, optional
        The paper's grid: omega_n/p [-] and/or "rigid" / "rigid-block"; each is one sweep of
        the 20 bins (:func:`rocking.maps.bin_maps`).
    x : array_like
        Thresholds of theta_max/alpha [-].
    structure : a rocking structure or a sequence of them, optional
        Instead of ``omega_n_over_p``: the structures themselves (towers, user models, ...),
        each the maps of its own dimensionless groups.
    omega_over_p, amplitude : array_like, optional
        The map grid, omega/p [-] and A p/(g tan alpha) [-]; by default the maps' own.
    f_gamma, f_phi : scipy.stats frozen distribution or callable, optional
        The densities, as in :func:`bin_probabilities`.
    normalize : bool
        As in :func:`bin_probabilities`.
    **map_options
        alpha, zeta, impact, restitution, vertical_ratio, execution, ...
        (:func:`rocking.maps.bin_maps`).

    Returns
    -------
    xarray.Dataset
        ``exceedance`` over (structure, x, omega_over_p, amplitude) [-] and ``p_bin`` over bin [-].
    """
    import xarray as xr

    if x is None:
        raise ValueError("exceedance_maps needs the thresholds x of theta_max/alpha [-]")
    x = _thresholds(x)
    if (omega_n_over_p is None) == (structure is None):
        raise ValueError("exceedance_maps needs omega_n_over_p (the paper's grid) or structure=, one of the two")
    given: Any = omega_n_over_p if structure is None else structure
    one = isinstance(given, (str, int, float)) or sweep.is_structure(given)
    structures = [given] if one else list(given)
    if not structures:
        raise ValueError("exceedance_maps needs at least one omega_n/p or structure")
    key = "omega_n_over_p" if structure is None else "structure"
    p = bin_probabilities(f_gamma, f_phi, normalize=normalize)
    layers = [
        exceedance(maps.bin_maps(omega_over_p=omega_over_p, amplitude=amplitude, **{key: s}, **map_options), x, p)
        for s in structures
    ]
    # coords="all": free_flight (under a vertical ratio) is one per structure even for one
    lam = xr.concat(layers, dim="structure", coords="all", combine_attrs="drop_conflicts")
    lam = lam.assign_coords(structure=[str(s) for s in structures])
    out = xr.Dataset({"exceedance": lam, "p_bin": p})
    out.attrs.update(
        f_gamma=p.attrs["f_gamma"],
        f_phi=p.attrs["f_phi"],
        sum_p_bin=p.attrs["sum_p_bin"],
        normalized=p.attrs["normalized"],
        **{k: v for k, v in map_options.items() if k in ("alpha", "zeta", "vertical_ratio") and v is not None},
        impact=ImpactLaw.of(map_options.get("impact", "rigid")).name,
    )
    return out


def exceedance_quadrature(
    omega_n_over_p: float | str,
    x: ArrayLike,
    omega_over_p: ArrayLike | None = None,
    amplitude: ArrayLike | None = None,
    *,
    f_gamma: Density | None = None,
    f_phi: Density | None = None,
    nodes: tuple[int, int] = (2, 2),
    **map_options: Any,
) -> xr.Dataset:
    """lambda(x) of Eq. 9 by Gauss-Legendre quadrature over (gamma, phi) inside each bin [-].

    Each bin holds nodes[0] x nodes[1] Gauss-Legendre nodes in (gamma, phi); the response at
    every node comes from one sweep (20 nodes[0] nodes[1] wavelet shapes), weighted by
    f(gamma) f(phi) and the quadrature weight. Compare with :func:`exceedance` (one
    representative wavelet per bin) to see how much the binning changes the answer. The
    integrand is a step in (gamma, phi), so the quadrature converges slowly: treat the
    difference as an indication, not as an error bound.

    Parameters
    ----------
    omega_n_over_p : float or str
        omega_n/p [-], or "rigid" / "rigid-block".
    x : array_like
        Thresholds of theta_max/alpha [-].
    omega_over_p, amplitude : array_like, optional
        The map grid, omega/p [-] and A p/(g tan alpha) [-].
    f_gamma, f_phi : scipy.stats frozen distribution or callable, optional
        The densities, as in :func:`bin_probabilities`.
    nodes : tuple of int
        Gauss-Legendre nodes per bin in (gamma, phi).
    **map_options
        As in :func:`exceedance_maps`.

    Returns
    -------
    xarray.Dataset
        ``exceedance`` over (x, omega_over_p, amplitude) [-] and ``weight`` over the nodes
        (whose sum approximates sum P(Bin)) [-]; under a vertical ratio, ``free_flight`` as in
        :func:`exceedance`.
    """
    import xarray as xr

    x = _thresholds(x)
    n_gamma, n_phi = (int(n) for n in nodes)
    if n_gamma < 1 or n_phi < 1:
        raise ValueError(f"nodes must be two integers >= 1 (per bin, in gamma and phi), got {nodes!r}")
    f_gamma, f_phi = _densities(f_gamma, f_phi)
    ug, wg = np.polynomial.legendre.leggauss(n_gamma)
    uf, wf = np.polynomial.legendre.leggauss(n_phi)
    shapes, weights, labels = [], [], []
    for b in bins.BINS:
        (g0, g1), (f0, f1) = b.gamma_range, b.phi_range
        gammas = 0.5 * (g0 + g1) + 0.5 * (g1 - g0) * ug
        phis = 0.5 * (f0 + f1) + 0.5 * (f1 - f0) * uf
        w_gamma = 0.5 * (g1 - g0) * wg * _pdf(f_gamma, gammas)
        w_phi = 0.5 * (f1 - f0) * wf * _pdf(f_phi, phis)
        for i, g in enumerate(gammas):
            for j, f in enumerate(phis):
                shapes.append((g, f))
                weights.append(w_gamma[i] * w_phi[j])
                labels.append(f"{b.name}:{i}:{j}")
    node_maps = maps.bin_maps_of(shapes, labels, omega_n_over_p, omega_over_p, amplitude, dim="node", **map_options)
    w = xr.DataArray(np.array(weights), dims="node", coords={"node": labels})
    lam = _heaviside_sum(node_maps["demand"], w, x, "node")
    lam = _marked_where_free_flight(lam.drop_vars([c for c in ("gamma", "phi") if c in lam.coords]), node_maps, "node")
    out = xr.Dataset(
        {
            "exceedance": lam.assign_attrs(
                units="1", long_name="P(theta_max/alpha > x | A, omega), Eq. 9 by Gauss-Legendre quadrature"
            ),
            "weight": w.assign_coords(gamma=("node", [s[0] for s in shapes]), phi=("node", [s[1] for s in shapes])),
        }
    )
    out.attrs.update(
        f_gamma=_describe(f_gamma),
        f_phi=_describe(f_phi),
        nodes_per_bin=f"{n_gamma}x{n_phi}",
        structure=str(omega_n_over_p),
    )
    return out

"""P(Bin) (Eq. 11), lambda(x) (Eq. 12) and the quadrature of Eq. 9."""

import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import example, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import stats

from rocking import Execution, bins, maps, probability

GAMMA_SPAN, PHI_SPAN = (0.75, 4.0), (-math.pi / 8, 7 * math.pi / 8)
# quad's default accuracy is ~1.5e-8 relative per interval; 1e-7 leaves room for 9 intervals.
QUAD_RTOL = 1e-7


@pytest.mark.parametrize(
    "f_gamma, f_phi",
    [
        (None, None),  # the fitted defaults
        (stats.norm(1.4, 0.5), stats.norm(0.2, 0.6)),  # a user's, mostly below the bins
        (stats.lognorm(0.4, scale=2.0), stats.uniform(-1.0, 3.0)),
    ],
)
def test_p_bin_sums_to_the_mass_inside_the_bins(f_gamma, f_phi):
    p = probability.bin_probabilities(f_gamma, f_phi)
    assert p.dims == ("bin",) and list(p.bin.values) == list(bins.BIN_NAMES)
    fg, ff = (probability.DEFAULT_F_GAMMA, probability.DEFAULT_F_PHI) if f_gamma is None else (f_gamma, f_phi)
    inside = (fg.cdf(4.0) - fg.cdf(0.75)) * (ff.cdf(PHI_SPAN[1]) - ff.cdf(PHI_SPAN[0]))
    assert float(p.sum()) == pytest.approx(inside, rel=1e-12)  # a telescoping sum: rounding only
    assert probability.mass_inside_bins(f_gamma, f_phi) == pytest.approx(inside, rel=1e-12)
    assert float(p.sum()) < 1.0 and bool((p >= 0).all())


def test_p_bin_of_uniform_densities_is_each_bins_share_of_the_area():
    p = probability.bin_probabilities(stats.uniform(0.75, 3.25), stats.uniform(-math.pi / 8, math.pi))
    for b in bins.BINS:
        share = (b.gamma_range[1] - b.gamma_range[0]) / 3.25 * 0.25
        assert float(p.sel(bin=b.name)) == pytest.approx(share, rel=1e-12)
    assert float(p.sum()) == pytest.approx(1.0, rel=1e-12)


def test_a_callable_pdf_gives_the_cdf_answer():
    by_cdf = probability.bin_probabilities()
    by_pdf = probability.bin_probabilities(lambda g: probability.DEFAULT_F_GAMMA.pdf(g), probability.DEFAULT_F_PHI.pdf)
    np.testing.assert_allclose(by_pdf.values, by_cdf.values, rtol=QUAD_RTOL)
    with pytest.raises(ValueError, match=">= 0"):
        probability.bin_probabilities(lambda g: -1.0)
    with pytest.raises(ValueError, match="frozen distribution or a callable"):
        probability.bin_probabilities(3.0)


def test_defaults_are_labelled_with_their_provenance():
    p = probability.bin_probabilities()
    assert "P695" in p.attrs["f_gamma"] and "P695" in p.attrs["f_phi"]
    assert "Halldorsson" in probability.__doc__ and "fit_shape_densities" in probability.__doc__


def test_default_densities_are_the_fit_of_the_p695_pulse_records():
    """Regression (issue 11): the defaults were placeholders; they are now the Gaussians of the
    toolkit's own M&P fits of the 14 P695 near-field pulse records, and the fit reproduces them
    (to the 4 decimals the constants carry)."""
    fitted = probability.fit_shape_densities()
    assert fitted["n"] == len(probability.SHAPE_SAMPLE) == 14
    for name, default in (("f_gamma", probability.DEFAULT_F_GAMMA), ("f_phi", probability.DEFAULT_F_PHI)):
        assert fitted[name].mean() == pytest.approx(default.mean(), abs=1e-4)
        assert fitted[name].std() == pytest.approx(default.std(), abs=1e-4)
    assert all(0.75 <= r["gamma"] <= 4.0 for r in fitted["rows"])  # the sample lies in the bins' span
    assert 0 < fitted["shapiro_gamma"][1] <= 1 and 0 < fitted["shapiro_phi"][1] <= 1
    with pytest.raises(ValueError, match="at least 3"):
        probability.fit_shape_densities(probability.SHAPE_SAMPLE[:2])


def test_eq11_sum_is_stated_and_can_be_normalised():
    p = probability.bin_probabilities()
    assert p.attrs["sum_p_bin"] == pytest.approx(float(p.sum()), rel=1e-12) and float(p.sum()) < 1
    q = probability.bin_probabilities(normalize=True)
    assert float(q.sum()) == pytest.approx(1.0, rel=1e-12)
    assert q.attrs["sum_p_bin"] == p.attrs["sum_p_bin"] and q.attrs["normalized"] == 1
    np.testing.assert_allclose(q.values, p.values / float(p.sum()), rtol=1e-12)


def _maps(demand):
    """A bin-maps Dataset from a (20, ...) array of demands."""
    dims = ("bin", "omega_over_p", "amplitude")[: demand.ndim]
    coords = {"bin": list(bins.BIN_NAMES)}
    return xr.Dataset({"demand": (dims, demand)}, coords=coords)


def test_exceedance_on_known_demands():
    demand = np.zeros((20, 2))
    demand[:5, 0] = 0.3  # bins 1A..2A exceed 0.1 and 0.25 at point 0
    demand[5:, 0] = 0.2  # the rest exceed 0.1 only
    demand[:, 1] = 0.25  # equal to x = 0.25 does not exceed it
    p = probability.bin_probabilities()
    lam = probability.exceedance(_maps(demand).rename(omega_over_p="point"), [0.1, 0.25], p)
    total, first5 = float(p.sum()), float(p[:5].sum())
    np.testing.assert_allclose(lam.sel(x=0.1), [total, total], rtol=1e-12)
    np.testing.assert_allclose(lam.sel(x=0.25), [first5, 0.0], rtol=1e-12)


def test_exceedance_is_nan_where_a_bin_failed():
    demand = np.full((20, 2), 0.5)
    demand[7, 1] = np.nan
    lam = probability.exceedance(_maps(demand), [0.1])
    assert np.isfinite(lam[0, 0]) and np.isnan(lam[0, 1])


def test_exceedance_input_errors():
    with pytest.raises(ValueError, match="thresholds"):
        probability.exceedance(_maps(np.zeros((20, 1))), [-0.1])
    with pytest.raises(ValueError, match="bin"):
        probability.exceedance(_maps(np.zeros((20, 1))).isel(bin=0), [0.1])


demands = arrays(float, (20, 3), elements=st.sampled_from([0.0, 0.1, 0.25, 0.5, 1.0]) | st.floats(0, 1))


@given(demands, st.floats(0, 1.2), st.floats(0, 1.2))
@example(np.full((20, 3), 0.25), 0.25, 0.0)  # a threshold equal to the demands
def test_lambda_never_increases_with_x_and_stays_in_range(demand, x1, x2):
    lo, hi = sorted((x1, x2))
    p = probability.bin_probabilities()
    lam = probability.exceedance(_maps(demand), [lo, hi], p)
    assert bool((lam.isel(x=0) >= lam.isel(x=1)).all())
    assert bool((lam >= 0).all()) and bool((lam <= float(p.sum()) * (1 + 1e-12)).all())


def test_one_node_per_bin_with_uniform_densities_is_the_binned_answer(tmp_path):
    """Gauss-Legendre with 1 x 1 node per bin is the midpoint rule: the node is the representative
    wavelet and, for uniform densities, its weight is exactly P(Bin), so Eq. 9 becomes Eq. 12."""
    f_gamma, f_phi = stats.uniform(0.75, 3.25), stats.uniform(-math.pi / 8, math.pi)
    grid = ([2.0, 3.0], [0.5, 1.0])
    q = probability.exceedance_quadrature(
        4.0, [0.1, 0.25], *grid, f_gamma=f_gamma, f_phi=f_phi, nodes=(1, 1), execution=Execution(cache_dir=tmp_path)
    )
    p = probability.bin_probabilities(f_gamma, f_phi)
    np.testing.assert_allclose(q.weight.values, p.values, rtol=1e-12)
    binned = probability.exceedance(maps.bin_maps(4.0, *grid, execution=Execution(cache_dir=tmp_path)), [0.1, 0.25], p)
    np.testing.assert_allclose(q.exceedance.values, binned.values, rtol=1e-12)
    assert float(binned.max()) > 0
    with pytest.raises(ValueError, match="nodes"):
        probability.exceedance_quadrature(4.0, [0.1], *grid, nodes=(0, 2))

"""Spectra, sweeps and demand maps over multi-mass structures (issue 13): each point of a sweep is
the single simulation of its structure and pulse."""

import math

import numpy as np
import pytest

import rocking as R
from rocking import sweep
from rocking.spectra import rocking_spectrum, structure_spectrum, with_first_frequency

NO_CACHE = R.Execution(use_cache=False)


@pytest.fixture(scope="module")
def tower():
    return R.MultiMassStructure(2.0, (5.0, 10.0, 15.0), (1e5, 1e5, 1e5), (4e7, 3e7, 2e7), (0.05, 0.03, 0.02))


@pytest.fixture(scope="module")
def record():
    return R.records.load("p695:nearfield_pulse:1:a")


def test_a_family_keeps_the_groups_but_the_first_frequency(tower):
    other = with_first_frequency(tower, 7.5)
    assert other.modal_frequencies[0] == pytest.approx(7.5, rel=1e-12)
    # one factor on every stiffness: the frequency ratios, p and alpha are kept
    np.testing.assert_allclose(
        other.modal_frequencies / other.modal_frequencies[0],
        tower.modal_frequencies / tower.modal_frequencies[0],
        rtol=1e-12,
    )
    assert (other.p, other.alpha, other.zeta) == (tower.p, tower.alpha, tower.zeta)
    with pytest.raises(ValueError, match="FlexibleStructure, a MultiMassStructure or a user model"):
        with_first_frequency(R.RigidBlock(10.0, 2.0), 5.0)


def test_the_single_mass_family_is_the_papers_spectrum(record):
    s = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    w = np.linspace(2.0, 50.0, 7)
    family = structure_spectrum(record, s, omega_n=w, execution=NO_CACHE)
    paper = rocking_spectrum(record, p=1.0, alpha=0.15, zeta=0.05, omega_n=w, execution=NO_CACHE)
    np.testing.assert_allclose(family.theta_max_over_alpha, paper.theta_max_over_alpha, rtol=1e-12, atol=0)
    assert family.sdm == pytest.approx(paper.sdm, rel=1e-12)


def test_each_point_of_a_tower_spectrum_is_its_simulation(tower, record):
    w = np.array([3.0, 9.0, 27.0])
    spectrum = structure_spectrum(record, tower, omega_n=w, impact="momentum", execution=NO_CACHE)
    assert spectrum.structure is tower and spectrum.zeta == 0.05 and spectrum.alpha == tower.alpha
    for k, omega in enumerate(w):
        r = R.simulate(with_first_frequency(tower, omega), record, impact="momentum")
        assert spectrum.theta_max_over_alpha[k] == pytest.approx(r.theta_max_over_alpha, rel=1e-9, abs=1e-12)
        assert bool(spectrum.overturned[k]) == r.overturned
    assert np.max(spectrum.theta_max_over_alpha) > 0.05  # the record rocks the tower


def test_each_point_of_a_tower_map_is_its_simulation(tower):
    b = R.bins.get_bin("1B")
    ds = R.maps.demand_map("1B", tower, [2.0, 4.0], [0.3, 0.8], execution=NO_CACHE)
    assert ds.attrs["alpha"] == tower.alpha and ds.attrs["model"] == "multi-mass"
    for w, a in [(2.0, 0.8), (4.0, 0.8), (4.0, 0.3)]:
        r = R.simulate(tower, R.MPWavelet.from_groups(tower, w, a, b.gamma, b.phi))
        point = float(ds["theta_max_over_alpha"].sel(omega_over_p=w, amplitude=a))
        assert point == pytest.approx(r.theta_max_over_alpha, rel=1e-9, abs=1e-12)
    assert float(ds["theta_max_over_alpha"].max()) > 0.1


def test_a_tower_map_depends_on_its_groups_only(tower):
    """Eq. 7 for the multi-mass groups: a tower twice as tall and wide, with masses and stiffnesses
    scaled so that every group is kept, has the same dimensionless map."""
    scale, mass = 2.0, 3.0
    big = R.MultiMassStructure(
        tower.B * scale,
        tuple(h * scale for h in tower.heights),
        tuple(m * mass for m in tower.masses),
        tuple(k * mass / scale for k in tower.stiffnesses),
        tower.zeta,
    )
    assert big.p == pytest.approx(tower.p / math.sqrt(scale), rel=1e-12)
    a = R.maps.demand_map("2C", tower, [2.0, 5.0], [0.5, 0.9], execution=NO_CACHE)
    b = R.maps.demand_map("2C", big, [2.0, 5.0], [0.5, 0.9], execution=NO_CACHE)
    np.testing.assert_allclose(a["theta_max_over_alpha"], b["theta_max_over_alpha"], rtol=1e-9, atol=1e-12)


def test_bad_tower_sweeps_are_clear_errors(tower, record):
    with pytest.raises(ValueError, match="its own slenderness"):
        R.maps.demand_map("1B", tower, [2.0], [0.3], alpha=0.15)
    other = R.MultiMassStructure(3.0, (5.0, 10.0, 15.0), (1e5, 1e5, 1e5), (4e7, 3e7, 2e7), 0.05)
    with pytest.raises(ValueError, match="one model, one p and one g"):
        sweep.structure_cases([tower, other], record)
    with pytest.raises(ValueError, match="one model, one p and one g"):
        sweep.structure_cases([tower, R.FlexibleStructure(10.0, 2.0, 8.0, 0.05)], record)
    with pytest.raises(ValueError, match="at least one structure"):
        sweep.structure_cases([], record)


def test_exceedance_over_a_tower(tower):
    ds = R.probability.exceedance_maps(tower, [0.1], [2.0, 4.0], [0.5, 0.9], execution=NO_CACHE)
    lam = ds["exceedance"]
    assert lam.dims[0] == "structure" and np.all((lam >= 0) & (lam <= 1))


def test_a_structure_is_its_own_argument_to_maps_and_exceedance(tower):
    """structure= names what a map or an exceedance map is of, beside omega_n_over_p= for the
    paper's grid: the same sweep as the structure in the omega_n_over_p place."""
    grid = dict(omega_over_p=[2.0, 4.0], amplitude=[0.5, 0.9], execution=NO_CACHE)
    by_keyword = R.maps.demand_map("1B", structure=tower, **grid)
    by_place = R.maps.demand_map("1B", tower, **grid)
    np.testing.assert_array_equal(by_keyword["theta_max_over_alpha"].values, by_place["theta_max_over_alpha"].values)
    assert by_keyword.attrs["structure_label"].startswith("3-mass tower")
    lam = R.probability.exceedance_maps(x=[0.1], structure=tower, **grid)["exceedance"]
    alone = R.probability.exceedance(R.maps.bin_maps(structure=tower, **grid), [0.1], R.probability.bin_probabilities())
    np.testing.assert_array_equal(lam.isel(structure=0).values, alone.values)
    for call, message in [
        (lambda: R.maps.demand_map("1B", 4.0, structure=tower, **grid), "not both"),
        (lambda: R.maps.demand_map("1B", **grid), "needs omega_n_over_p"),
        (lambda: R.maps.demand_map("1B", structure=4.0, **grid), "takes a rocking structure"),
        (lambda: R.probability.exceedance_maps(x=[0.1], **grid), "one of the two"),
        (lambda: R.probability.exceedance_maps(structure=tower, **grid), "thresholds"),
    ]:
        with pytest.raises(ValueError, match=message):
            call()

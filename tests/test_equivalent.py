"""Equivalent models (rocking/equivalent.py): the first mode's coupled rocking oscillator and
the higher modes' linear oscillators, against the full multi-mass model."""

import math

import numpy as np
import pytest
from hypothesis import given, settings

import rocking
from rocking.equivalent import compare_equivalent, effective_modal_masses, equivalent_model

import strategies


@given(strategies.multi_mass_groups())
@settings(deadline=None)
def test_modal_effective_masses_sum_to_the_total_mass(groups):
    alpha, mu, eta, kappa, zetas = groups
    s = rocking.MultiMassStructure.from_dimensionless(1.3, alpha, mu, eta, kappa, zetas, total_mass=7.0)
    masses = effective_modal_masses(s)
    assert masses.sum() == pytest.approx(s.total_mass, rel=1e-10)
    assert np.all(masses > 0)
    # sum_j M_j h_j = M h_c: the modes together carry the whole overturning moment
    phi = s.mode_shapes
    m, h = np.array(s.masses), np.array(s.heights)
    moment_heights = (phi.T @ (m * h)) * (phi.T @ m)  # M_j h_j = Gamma_j sum_i m_i phi_ij h_i
    assert moment_heights.sum() == pytest.approx(s.total_mass * s.centroid_height, rel=1e-10)
    model = equivalent_model(s)
    assert model.effective_height == pytest.approx(moment_heights[0] / masses[0], rel=1e-12)
    assert model.rocking.alpha == pytest.approx(s.alpha, rel=1e-12)  # the whole structure's slenderness
    assert model.rocking.omega_n == pytest.approx(s.modal_frequencies[0], rel=1e-12)
    assert [o.omega_n for o in model.higher] == pytest.approx(list(s.modal_frequencies[1:]), rel=1e-12)


def test_one_mass_equivalent_model_is_the_full_model():
    s = rocking.MultiMassStructure(1.0, (10.0,), (3.0,), (3.0 * 64.0,), 0.05)
    model = equivalent_model(s)
    r = model.rocking
    assert (r.H, r.B, r.omega_n, r.zeta) == pytest.approx((10.0, 1.0, 8.0, 0.05), rel=1e-14)
    assert model.higher == () and model.effective_masses == pytest.approx([3.0])
    c = compare_equivalent(s, rocking.excitations.SinePulse(amplitude=0.1 * 9.81, omega=2.0))
    assert c.full.n_impacts > 0
    for name in ("theta", "base_shear", "top_acceleration", "top_displacement"):
        full, equivalent = getattr(c, f"{name}_full"), getattr(c, f"{name}_equivalent")
        np.testing.assert_allclose(equivalent, full, atol=1e-9 * np.abs(full).max(), err_msg=name)


def _stiff_tower():
    """Three masses close together on a nearly rigid strut (omega_1/p about 280)."""
    return rocking.MultiMassStructure(1.0, (9.6, 9.8, 10.0), (1e5, 1e5, 1e5), (4e10,) * 3, 0.05)


@pytest.mark.parametrize("amplitude", [1.3, 1.6])
def test_nearly_rigid_tower_rocks_as_its_equivalent_model(amplitude):
    s = _stiff_tower()
    pulse = rocking.excitations.SinePulse(amplitude=amplitude * math.tan(s.alpha) * s.g, omega=4 * s.p)
    c = compare_equivalent(s, pulse, options=rocking.IntegratorOptions(rtol=1e-8))
    assert c.full.n_impacts > 0 and c.rocking.n_impacts > 0
    peaks = c.peaks()
    assert peaks["theta"]["ratio"] == pytest.approx(1.0, abs=0.02)
    # before the first uplift both are the linear shear building: the modal superposition is exact
    before = c.t < c.full.uplifts[0].t
    for name in ("base_shear", "top_acceleration", "top_displacement"):
        full, equivalent = getattr(c, f"{name}_full"), getattr(c, f"{name}_equivalent")
        np.testing.assert_allclose(
            equivalent[before], full[before], atol=1e-6 * np.abs(full[before]).max(), err_msg=name
        )


def test_flexible_tower_in_full_contact_is_the_modal_superposition():
    s = rocking.MultiMassStructure(1.5, (4.0, 8.0, 12.0), (1e5, 1e5, 1e5), (1e7,) * 3, (0.05, 0.03, 0.02))
    pulse = rocking.excitations.SinePulse(amplitude=0.5 * math.tan(s.alpha) * s.g, omega=2 * s.p)
    c = compare_equivalent(s, pulse, options=rocking.IntegratorOptions(rtol=1e-9))
    assert c.full.n_uplifts == 0 and c.rocking.n_uplifts == 0
    for name in ("base_shear", "top_acceleration", "top_displacement"):
        full, equivalent = getattr(c, f"{name}_full"), getattr(c, f"{name}_equivalent")
        np.testing.assert_allclose(equivalent, full, atol=1e-6 * np.abs(full).max(), err_msg=name)
    np.testing.assert_array_equal(c.theta_equivalent, 0.0)


def test_comparison_dataset_plot_and_bad_input(tmp_path):
    s = rocking.MultiMassStructure(1.5, (4.0, 8.0, 12.0), (1e5, 1e5, 1e5), (4e7,) * 3, 0.05)
    pulse = rocking.excitations.SinePulse(amplitude=1.3 * math.tan(s.alpha) * s.g, omega=4 * s.p)
    c = compare_equivalent(s, pulse, impact="momentum")
    ds = c.to_dataset()
    assert ds["base_shear"].dims == ("model", "t") and list(ds["model"].values) == ["full", "equivalent"]
    assert ds["base_shear"].attrs["units"] == "N"
    np.testing.assert_array_equal(ds["theta"].sel(model="equivalent").values, c.theta_equivalent)
    assert c.full.impact_law == c.rocking.impact_law == "momentum"
    c.plot(tmp_path / "eq.png")
    assert (tmp_path / "eq.png").stat().st_size > 0
    with pytest.raises(ValueError, match="MultiMassStructure"):
        equivalent_model(rocking.FlexibleStructure(H=10.0, B=1.0, omega_n=8.0, zeta=0.05))
    with pytest.raises(ValueError, match="ImpactLaw"):
        compare_equivalent(s, pulse, impact=0.5)

"""Scaling a record to target pulse intensities (Sect. 3.3.2), and similitude at the sweep level."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rocking import Execution, MPWavelet, sweep
from rocking.comparisons import record_wavelet_spectra
from rocking.fitting import fit_wavelet
from rocking.records import Record, load
from rocking.scaling import pulse_groups, scale_record

ALPHA = 0.15

# The groups pass through p = omega/target, R0 = g/p^2, H = R0 cos(alpha), B = R0 sin(alpha) and
# back through hypot, atan2 and sqrt: a dozen roundings, so a few 1e-16 each.
ROUND_OFF = 1e-14


@pytest.fixture(scope="module")
def record():
    return load("p695:nearfield_pulse:1:a")  # El Centro Array #6 FN: a good fit (Ep 0.04, Eth 0.92)


@pytest.fixture(scope="module")
def fit(record):
    return fit_wavelet(record)


@given(
    omega_over_p=st.floats(0.5, 20.0),
    amplitude=st.floats(0.05, 3.0),
    alpha=st.floats(0.05, 0.4),
    omega_n_over_p=st.floats(1.0, 50.0),
)
def test_scaling_hits_the_target_groups(record, fit, omega_over_p, amplitude, alpha, omega_n_over_p):
    s = scale_record(
        record, omega_over_p=omega_over_p, amplitude=amplitude, alpha=alpha, omega_n_over_p=omega_n_over_p, fit=fit
    )
    structure = s.structure
    # Measured on the structure as built, not on the numbers that built it.
    w, a = pulse_groups(s.wavelet.A, s.wavelet.omega, structure.p, structure.alpha, structure.g)
    assert w == pytest.approx(omega_over_p, rel=ROUND_OFF)
    assert abs(a) == pytest.approx(amplitude, rel=ROUND_OFF)
    assert s.groups == (w, a)
    assert structure.alpha == pytest.approx(alpha, rel=ROUND_OFF)
    assert structure.omega_n_over_p == pytest.approx(omega_n_over_p, rel=ROUND_OFF)


def test_scaled_record_and_wavelet(record, fit):
    s = scale_record(record, omega_over_p=5.0, amplitude=0.5, alpha=ALPHA, fit=fit)
    assert s.structure is None and s.p == fit.omega / 5.0
    assert s.factor > 0 and math.copysign(1, s.wavelet.A) == math.copysign(1, fit.A)
    np.testing.assert_array_equal(s.record.acceleration, record.acceleration * s.factor)
    assert (s.wavelet.omega, s.wavelet.gamma, s.wavelet.phi, s.wavelet.t0) == (fit.omega, fit.gamma, fit.phi, fit.t0)
    assert s.record.metadata["scale"] == s.factor


def test_refitting_the_scaled_record_finds_the_scaled_wavelet(record, fit):
    """The fit is a least-squares problem equivariant under amplitude scaling: refitting the scaled
    record must give the scaled wavelet, to the optimiser's tolerance (xtol 1e-12; measured 1e-10)."""
    s = scale_record(record, omega_over_p=4.0, amplitude=0.7, alpha=ALPHA, fit=fit)
    refit = fit_wavelet(s.record)
    assert refit.A == pytest.approx(s.wavelet.A, rel=1e-7)
    assert refit.omega == pytest.approx(fit.omega, rel=1e-7)
    assert (refit.gamma, refit.phi, refit.t0) == pytest.approx((fit.gamma, fit.phi, fit.t0), abs=1e-7)


def test_bad_input(record, fit):
    good = dict(omega_over_p=5.0, amplitude=0.5, alpha=ALPHA, fit=fit)
    with pytest.raises(ValueError, match="above p_max"):
        scale_record(record, **{**good, "omega_over_p": 0.5}, p_max=1.0)  # p = 1.68/0.5 = 3.4 rad/s
    for key, value in (("amplitude", 0.0), ("omega_over_p", -1.0), ("alpha", 2.0), ("omega_n_over_p", math.nan)):
        with pytest.raises(ValueError, match=key):
            scale_record(record, **{**good, key: value})
    with pytest.raises(ValueError, match="needs a Record"):
        scale_record(record.as_ground_acceleration(), **good)
    with pytest.raises(ValueError, match="cannot be scaled"):
        scale_record(record, **{**good, "fit": dataclasses.replace(fit, A=0.0)})


def test_scaled_wavelet_on_its_structure_is_the_dimensionless_wavelet(record, fit):
    """The dimensional wavelet on the structure of size p (excitation_cases) and the dimensionless
    wavelet with the target groups (wavelet_cases) are one problem for the engine. Measured: 7e-15
    (the groups differ by round-off only); 1e-12 leaves room for the integrator to amplify it."""
    s = scale_record(record, omega_over_p=5.0, amplitude=0.5, alpha=ALPHA, fit=fit)
    grid = np.linspace(2.0, 30.0, 8)
    w = s.wavelet
    starts_at_zero = MPWavelet(w.A, w.omega, w.gamma, w.phi)  # the fit's t0 only delays it
    dimensional = sweep.run_sweep(
        sweep.excitation_cases(starts_at_zero, p=s.p, alpha=ALPHA, omega_n_over_p=grid),
        execution=Execution(use_cache=False),
    ).field("theta_max")
    coords = dict(
        omega_n_over_p=grid, omega_over_p=5.0, amplitude=math.copysign(0.5, fit.A), gamma=fit.gamma, phi=fit.phi
    )
    dimensionless = sweep.run_sweep(
        sweep.wavelet_cases(coords, alpha=ALPHA), execution=Execution(use_cache=False)
    ).field("theta_max")
    assert np.max(dimensionless) > 0.2 * ALPHA  # it rocks: the comparison is not of zeros
    np.testing.assert_allclose(dimensional / ALPHA, dimensionless / ALPHA, rtol=0, atol=1e-12)


def test_similitude_of_two_scalings_of_one_record(record, fit):
    """Eq. 7 at the sweep level: a record stretched in time by s and in amplitude by c is reached
    from its own fit with another p and factor, yet the same targets give the same dimensionless
    spectra.

    With the fit transformed exactly (A c s, omega/s, t0 s) the engine sees the same
    dimensionless input to round-off (measured 6e-13 on theta_max/alpha). Refitted independently,
    p and the factor move by the fit's tolerance (1e-10 relative): measured 1e-9; 1e-6 (the
    integrator's rtol) is the bound."""
    c, s = 2.7, 1.9
    stretched = Record(record.acceleration * c, record.dt * s, "stretched El Centro #6")
    targets = [(5.0, 0.5), (3.0, 0.9)]
    grid = np.linspace(2.0, 30.0, 8)
    base = record_wavelet_spectra(record, targets, omega_n_over_p=grid, fit=fit, execution=Execution(use_cache=False))
    exact_fit = dataclasses.replace(fit, A=fit.A * c * s, omega=fit.omega / s, t0=fit.t0 * s)
    exact = record_wavelet_spectra(
        stretched, targets, omega_n_over_p=grid, fit=exact_fit, execution=Execution(use_cache=False)
    )
    refit = record_wavelet_spectra(stretched, targets, omega_n_over_p=grid, execution=Execution(use_cache=False))
    p_base, p_other = base.scaled[0].p, exact.scaled[0].p
    assert p_other == pytest.approx(p_base / s, rel=1e-14)  # a different structure size
    assert base.scaled[0].factor != pytest.approx(exact.scaled[0].factor, rel=0.1)  # and another factor
    assert np.any((base.record > 0.1) & (base.record < 1))  # rocking that is neither nil nor capped
    np.testing.assert_allclose(exact.record, base.record, rtol=0, atol=1e-10)
    np.testing.assert_allclose(refit.record, base.record, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(exact.record_overturned, base.record_overturned)

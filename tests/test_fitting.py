"""M&P wavelet fitting: synthetic wavelets (property-based), bins, Eqs. 4-5, stability on real records."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from rocking.fitting import PHI_RANGE, fit_velocity, fit_wavelet, pulse_bin, quality_of_fit
from rocking.records import Record, load
from rocking.wavelet import mp_support, mp_velocity

DT = 0.01   # [s]

amplitude = st.one_of(st.sampled_from([0.5, -1.0]), st.floats(0.2, 1.5).flatmap(
    lambda a: st.sampled_from([a, -a])))                                  # A [m/s]
omega = st.one_of(st.sampled_from([2.0, 5.0]), st.floats(1.5, 12.0))      # [rad/s]: T = 0.5-4 s
gamma = st.one_of(st.sampled_from([1.0, 2.0]), st.floats(1.0, 3.5))       # [-]
phase = st.one_of(st.sampled_from([0.0, math.pi / 4]), st.floats(*PHI_RANGE).filter(lambda p: p < PHI_RANGE[1]))
lead = st.floats(1.0, 6.0)                                                # quiet time before the pulse [s]


def _synthetic(A, w, g, p, lead, extra=None):
    """(t, v) of one wavelet with `lead` s of quiet before and 3 s after; extra(t) added to v."""
    half = math.pi * g / w
    t0 = lead + half
    t = np.arange(0, t0 + half + 3.0, DT)
    v = mp_velocity(t, A, w, g, p, t0)
    return t, (v if extra is None else v + extra(t)), t0


def _same_pulse(fit, A, w, g, p, t0, rel, phase_abs, t0_abs):
    assert fit.omega == pytest.approx(w, rel=rel)
    assert fit.gamma == pytest.approx(g, rel=rel)
    # A e^{i phi} is the same for (A, phi) and (-A, phi + pi): compare it, so that a phase at the
    # edge of [-pi/8, 7pi/8) may come back at the other edge with the sign of A flipped.
    assert abs(fit.A * np.exp(1j * fit.phi) - A * np.exp(1j * p)) <= rel * abs(A) + phase_abs * abs(A)
    assert fit.t0 == pytest.approx(t0, abs=t0_abs)
    assert PHI_RANGE[0] <= fit.phi < PHI_RANGE[1]


@given(amplitude, omega, gamma, phase, lead)
@example(1.0, 2 * math.pi, 1.0, 0.0, 2.0)
@example(-0.7, 3.0, 2.5, 7 * math.pi / 8 - 1e-9, 3.0)
def test_pure_wavelet_is_recovered(A, w, g, p, lead):
    t, v, t0 = _synthetic(A, w, g, p, lead)
    fit = fit_velocity(t, v)
    # Exact data: least squares converges to round-off in the parameters (1e-6 leaves room for
    # the conditioning of gamma against omega), and Ep, Eth to round-off of the energies.
    _same_pulse(fit, A, w, g, p, t0, rel=1e-6, phase_abs=1e-6, t0_abs=1e-6)
    assert fit.Ep < 1e-12
    assert fit.Eth == pytest.approx(1.0, abs=1e-9)
    assert fit.converged and fit.good_fit


@settings(max_examples=15)
@given(amplitude, omega, gamma, phase, lead, st.integers(0, 2 ** 32 - 1))
def test_noisy_wavelet_is_recovered(A, w, g, p, lead, seed):
    # White noise (3 % of |A|) and a 10 % superposed harmonic at 6 Hz, far above the pulse
    # (<= 1.9 Hz): the fit sees through both. Tolerances: 5 % on omega and gamma, 0.1 |A| on
    # A e^{i phi}, 5 % of a period on t0 (observed well within).
    rng = np.random.default_rng(seed)
    t, v, t0 = _synthetic(A, w, g, p, lead, extra=lambda t: abs(A) * (
        0.03 * rng.standard_normal(t.size) + 0.1 * np.sin(2 * np.pi * 6.0 * t)))
    fit = fit_velocity(t, v)
    _same_pulse(fit, A, w, g, p, t0, rel=0.05, phase_abs=0.1, t0_abs=0.05 * 2 * np.pi / w)
    assert fit.Ep < 0.1     # the noise's share of the pulse window's energy, about 0.03^2 + 0.1^2 / 2 / E


def test_fit_wavelet_on_an_integrated_record():
    # The same wavelet through Record: acceleration -> trapezoidal velocity, O(dt^2) close to Eq. 3.
    from rocking.wavelet import mp_acceleration
    t = np.arange(0, 20, 0.005)
    r = Record.from_arrays(0.005, mp_acceleration(t, 0.9, 3.0, 1.8, 0.6, 8.0), units="m/s^2")
    fit = fit_wavelet(r)
    _same_pulse(fit, 0.9, 3.0, 1.8, 0.6, 8.0, rel=1e-3, phase_abs=1e-3, t0_abs=1e-3)
    assert fit.bin == "3B"


def test_two_pulses():
    # A second, later and smaller pulse is found on the residual; the Eth of both add to ~1.
    t = np.arange(0, 40, DT)
    v = mp_velocity(t, 1.0, 3.0, 2.0, 0.3, 10.0) + mp_velocity(t, -0.5, 1.5, 1.5, 1.0, 25.0)
    r = Record.from_arrays(DT, np.gradient(v, DT), units="m/s^2")
    fit = fit_velocity(t, v)
    assert fit.A == pytest.approx(1.0, rel=1e-6) and fit.t0 == pytest.approx(10.0, abs=1e-6)
    both = fit_wavelet(r, n_pulses=2)
    assert both.second is not None
    assert both.second.t0 == pytest.approx(25.0, abs=0.05)
    assert both.second.A * np.exp(1j * both.second.phi) == pytest.approx(-0.5 * np.exp(1j * 1.0), abs=0.02)
    assert both.Eth + both.second.Eth == pytest.approx(1.0, abs=0.02)   # np.gradient's O(dt^2) error


def test_quality_of_fit_definitions():
    # Record = 2 x the pulse: residual = the pulse, so Ep = 1/4 and Eth = 1/4 (Eqs. 4, 5).
    t = np.arange(0, 20, DT)
    v = 2 * mp_velocity(t, 0.5, 2.0, 2.0, 0.0, 8.0)
    ep, eth = quality_of_fit(t, v, 0.5, 2.0, 2.0, 0.0, 8.0)
    assert ep == pytest.approx(0.25, rel=1e-12) and eth == pytest.approx(0.25, rel=1e-9)
    # Energy outside the pulse window lowers Eth but not Ep.
    lo, hi = mp_support(2.0, 2.0, 8.0)
    v2 = v + np.where(t > hi + 1, 0.3, 0.0)
    ep2, eth2 = quality_of_fit(t, v2, 0.5, 2.0, 2.0, 0.0, 8.0)
    assert ep2 == pytest.approx(ep, rel=1e-12) and eth2 < eth


@pytest.mark.parametrize("gamma, phi, expected", [
    (1.0, math.pi / 4, "1B"), (0.75, -math.pi / 8, "1A"), (1.25, math.pi / 8, "2B"),
    (4.0, 0.0, "5A"), (2.0, 7 * math.pi / 8 - 1e-12, "3D"),
    (2.0, 7 * math.pi / 8, "3A"),               # 7pi/8 is -pi/8 with A's sign flipped
    (1.0, math.pi / 4 + math.pi, "1B"),         # phi + pi: the same bin
    (0.7, 0.0, None), (4.01, 0.0, None),
])
def test_bins(gamma, phi, expected):
    assert pulse_bin(gamma, phi) == expected


@pytest.fixture(scope="module")
def pulse_records():
    # Rinaldi FN and Lucerne FN (paper Fig. 4, bin 1B in Fig. 8), El Centro #6 FN.
    return {a: load(a) for a in ("p695:nearfield_pulse:9:a", "p695:nearfield_pulse:8:a",
                                 "p695:nearfield_pulse:1:a")}


def test_stable_under_window_and_initial_estimates(pulse_records):
    # The paper: "reasonable changes in the initial estimates of gamma, phi, or the optimization
    # time window did not influence the final results". Here: first windows of 1.5-3 T_p around
    # the PGV, and gamma, phi given by hand (+/-0.3, +/-0.3 rad off the fit) instead of the grid
    # search. Same fixed point to 1e-4 (the window iteration stops at 1e-3 of a sample).
    for address, r in pulse_records.items():
        ref = fit_wavelet(r)
        variants = [fit_wavelet(r, window_factor=k) for k in (1.5, 3.0)]
        variants += [fit_wavelet(r, initial={"gamma": ref.gamma + dg, "phi": ref.phi + dp})
                     for dg, dp in ((0.3, 0.3), (-0.3, -0.3))]
        for fit in variants:
            for name in ("A", "omega", "gamma", "phi", "t0"):
                assert getattr(fit, name) == pytest.approx(getattr(ref, name), rel=1e-4, abs=1e-4), \
                    (address, name)


def test_paper_bins_of_lucerne_and_el_centro(pulse_records):
    # Lucerne FN is in bin 1B (paper Fig. 8); both are good fits of a dominant pulse.
    lucerne = fit_wavelet(pulse_records["p695:nearfield_pulse:8:a"])
    assert lucerne.bin == "1B" and lucerne.good_fit
    assert lucerne.A > 0 and 0.8 < lucerne.omega < 1.0        # T = 2 pi / omega of about 7 s
    el_centro = fit_wavelet(pulse_records["p695:nearfield_pulse:1:a"])
    assert el_centro.good_fit


def test_bad_input():
    t = np.arange(0, 10, DT)
    with pytest.raises(ValueError, match="identically zero"):
        fit_velocity(t, np.zeros_like(t))
    with pytest.raises(ValueError, match="unknown initial estimates"):
        fit_velocity(t, np.sin(t), initial={"T": 1.0})
    with pytest.raises(ValueError, match="n_pulses must be 1 or 2"):
        fit_wavelet(Record.from_arrays(DT, np.sin(t)), n_pulses=3)
    with pytest.raises(ValueError, match="finite"):
        fit_velocity(t, np.full_like(t, np.nan))

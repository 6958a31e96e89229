"""Intensity measures: signals with known answers, and real records against eqsig and pyrotd."""

import math

import numpy as np
import pytest

from rocking import intensity as im
from rocking.records import G, Record, load
from rocking.wavelet import mp_acceleration

F = 2.0  # harmonic frequency [Hz]
A0 = 3.0  # harmonic amplitude [m/s^2]
CYCLES = 40
DT = 1 / (F * 200)  # 200 samples a cycle, so that the peaks fall on samples


@pytest.fixture(scope="module")
def harmonic():
    """a = A0 sin(2 pi F t) over a whole number of cycles."""
    t = np.arange(round(CYCLES / F / DT) + 1) * DT
    return Record.from_arrays(DT, A0 * np.sin(2 * np.pi * F * t), units="m/s^2")


@pytest.fixture(scope="module")
def rinaldi():
    return load("p695:nearfield_pulse:9:a")


def test_harmonic_peaks(harmonic):
    assert im.pga(harmonic) == pytest.approx(A0, rel=1e-12)  # a peak is sampled
    # v = A0/w (1 - cos w t) from rest: PGV = 2 A0 / w; trapezoid error O((w dt)^2 / 12) = 8e-5.
    assert im.pgv(harmonic) == pytest.approx(2 * A0 / (2 * np.pi * F), rel=2e-4)
    # One half cycle's area 2 A0 / w, same discretisation error.
    assert im.miv(harmonic) == pytest.approx(2 * A0 / (2 * np.pi * F), rel=2e-4)


def test_harmonic_energy_measures(harmonic):
    duration = CYCLES / F
    # The trapezoidal sum of sin^2 over whole periods is exactly half the length (to round-off).
    assert im.arias_intensity(harmonic) == pytest.approx(np.pi / (2 * G) * A0**2 * duration / 2, rel=1e-12)
    assert im.rms_acceleration(harmonic, window="full") == pytest.approx(A0 / math.sqrt(2), rel=1e-12)
    # Husid of sin^2 is t/T - sin(4 pi F t)/(4 pi F T): each end is off by at most 1/(4 pi F) [s].
    assert im.significant_duration(harmonic) == pytest.approx(0.9 * duration, abs=2 / (4 * np.pi * F))
    # The 5-95 % window cuts through cycles: within 1 % of A0/sqrt(2) for 40 cycles.
    assert im.rms_acceleration(harmonic) == pytest.approx(A0 / math.sqrt(2), rel=1e-2)
    assert im.rms_acceleration(harmonic, window=(0.0, 1 / F)) == pytest.approx(A0 / math.sqrt(2), rel=1e-12)


def test_harmonic_periods(harmonic):
    # A whole number of cycles (without the closing sample) puts all the Fourier energy in the
    # bin at F: T_m = 1/F to round-off.
    assert im.mean_period(harmonic.acceleration[:-1], DT) == pytest.approx(1 / F, rel=1e-9)
    # Resonance: the 5 % PSV peaks at the forcing period, to the grid's 1.4 % spacing
    # (plus the O(zeta^2) shift of the peak, 0.25 %).
    assert im.velocity_spectrum_period(harmonic) == pytest.approx(1 / F, rel=0.02)
    assert im.velocity_spectrum_period(harmonic, kind="sv") == pytest.approx(1 / F, rel=0.02)


def test_mean_period_band_is_a_choice(harmonic):
    # Above the Nyquist frequency (1 / (2 DT) = 200 Hz) there is no bin.
    with pytest.raises(ValueError, match="no Fourier amplitude between 300 and 400 Hz"):
        im.mean_period(harmonic, f_min=300, f_max=400)
    # A band that excludes F gives a different answer: the band is really used.
    assert im.mean_period(harmonic, f_min=2.5) < 1 / 2.5


def test_pulse_period_of_a_symmetric_wavelet():
    # M&P with phi = 0: the central velocity lobe runs between the zero crossings of cos(w x),
    # +/- pi/(2 w) around t0, so T_p = 2 pi / w exactly; crossings interpolated: 1e-4 rel.
    omega, dt = 4.0, 0.002
    t = np.arange(0, 12, dt)
    r = Record.from_arrays(dt, mp_acceleration(t, 0.8, omega, 2.0, 0.0, 6.0), units="m/s^2")
    assert im.pulse_period(r, method="half-cycle") == pytest.approx(2 * np.pi / omega, rel=1e-4)
    # the robust ends (lines through 20 % and 50 % of the PGV) sit within 0.4 % of a half period
    # of the crossings for a sine-like lobe
    assert im.pulse_period(r) == pytest.approx(2 * np.pi / omega, rel=1e-2)
    assert im.pulse_period(r) <= im.pulse_period(r, method="half-cycle")


def test_robust_pulse_period_leaves_out_low_velocity_before_the_pulse():
    """Regression (issue 11): a stretch of low velocity that does not cross zero before the pulse
    was swallowed by the half cycle (Lucerne FN: 15.9 s, against about 5 s published)."""
    dt = 0.002
    t = np.arange(0, 20, dt)
    # from rest to 0.05 m/s (5 % of the pulse), 8 s of it, a 1 m/s half-sine lobe of 1 s
    # (a 2 s pulse period), then a small opposite lobe that crosses zero at t ~ 9.08 s
    v = (
        0.05 * np.minimum(t / 0.5, 1.0)
        + np.where((t >= 8) & (t < 9), np.sin(np.pi * (t - 8)), 0.0)
        - np.where((t >= 9) & (t < 10), 0.2 * np.sin(np.pi * (t - 9)), 0.0)
    )
    a = np.gradient(v, dt)
    half_cycle = im.pulse_period(a, dt, method="half-cycle")
    assert half_cycle > 15  # the literal rule takes in the 8 s of low velocity
    # between twice the lobe's own length (2 s) and twice the stretch from its start to the crossing
    # (2.16 s): the 8 s of low velocity are left out
    assert 1.98 <= im.pulse_period(a, dt) <= 2.17
    with pytest.raises(ValueError, match="method"):
        im.pulse_period(a, dt, method="nope")
    with pytest.raises(ValueError, match="levels"):
        im.pulse_period(a, dt, levels=(0.5, 0.2))


def test_robust_pulse_period_of_lucerne_is_near_the_published_one():
    lucerne = Record.from_p695("nearfield_pulse", 8, "a")
    assert im.pulse_period(lucerne, method="half-cycle") > 15
    assert im.pulse_period(lucerne) == pytest.approx(im.BAKER_2007_PULSE_PERIODS[8], rel=0.1)


def test_miv_of_a_single_pulse():
    # One half-sine acceleration pulse of height a and length d: area 2 a d / pi.
    dt, d, a = 0.001, 0.5, 2.0
    t = np.arange(0, 2, dt)
    acc = np.where(t < d, a * np.sin(np.pi * t / d), 0.0)
    assert im.miv(acc, dt) == pytest.approx(2 * a * d / np.pi, rel=1e-5)


def test_response_spectrum_against_eqsig_nigam_jennings(rinaldi):
    # Same method (exact piecewise-linear recurrence, at rest at the first sample); eqsig writes
    # 2 pi to 8 digits and its coefficients in another closed form: 1e-7 (5e-9 observed).
    eqsig = pytest.importorskip("eqsig")
    periods = np.array([0.1, 0.3, 0.5, 1.0, 2.0, 4.0])
    s = im.response_spectrum(rinaldi, periods=periods)
    u, v, _ = eqsig.sdof.nigam_and_jennings_response(rinaldi.acceleration, rinaldi.dt, periods, 0.05)
    np.testing.assert_allclose(s["sd"], np.abs(u).max(axis=1), rtol=1e-7)
    np.testing.assert_allclose(s["sv"], np.abs(v).max(axis=1), rtol=1e-7)


def test_response_spectrum_against_pyrotd(rinaldi):
    # pyrotd works in the frequency domain: it upsamples (so finds peaks between samples, which we
    # do not: 2 % at 0.1 s) and wraps long-period responses around the record's end (9 % at 2 s on
    # this 20 s record). Compared where neither matters, 0.2-1 s, to 1 % (0.5 % observed).
    pyrotd = pytest.importorskip("pyrotd")
    periods = np.array([0.2, 0.5, 1.0])
    s = im.response_spectrum(rinaldi, periods=periods)
    ref = pyrotd.calc_spec_accels(rinaldi.dt, rinaldi.acceleration, 1 / periods, 0.05).spec_accel
    np.testing.assert_allclose(s["psa"], ref, rtol=1e-2)


def test_arias_and_duration_against_eqsig(rinaldi):
    eqsig = pytest.importorskip("eqsig")
    signal = eqsig.AccSignal(rinaldi.acceleration, rinaldi.dt)
    # Same trapezoidal integral and the same g (9.81): to round-off.
    assert im.arias_intensity(rinaldi) == pytest.approx(eqsig.im.calc_arias_intensity(signal)[-1], rel=1e-12)
    # eqsig picks whole samples, we interpolate between them: within one step at each end.
    assert im.significant_duration(rinaldi) == pytest.approx(eqsig.im.calc_sig_dur(signal), abs=2 * rinaldi.dt)


def test_intensity_measures_keys_and_units(rinaldi):
    d = im.intensity_measures(rinaldi)
    assert set(d) == {"pga_g", "a_rms_g", "miv", "pgv", "tm", "tvs", "tp", "arias", "d5_95"}
    assert d["pga_g"] == pytest.approx(rinaldi.pga / G) and d["pgv"] == pytest.approx(rinaldi.pgv)
    assert all(math.isfinite(x) and x > 0 for x in d.values())
    assert d["a_rms_g"] < d["pga_g"]
    # Rinaldi FN is a short forward-directivity pulse: T_p of about 1.2 s (Baker 2007: 1.2 s).
    assert 0.9 < d["tp"] < 1.6


def test_intensity_measures_are_labelled_with_units(rinaldi):
    d = im.intensity_measures(rinaldi)
    assert isinstance(d, im.IntensityMeasures)
    assert d.units == {
        "pga_g": "g",
        "a_rms_g": "g",
        "miv": "m/s",
        "pgv": "m/s",
        "tm": "s",
        "tvs": "s",
        "tp": "s",
        "arias": "m/s",
        "d5_95": "s",
    }
    assert d.pgv == d["pgv"] and d.unit("tp") == "s" and d.label("pga_g") == "PGA"
    assert dict(d) == d.as_dict() and {**d}["tm"] == d.tm
    assert rinaldi.name in repr(d) and "m/s" in repr(d)
    with pytest.raises(AttributeError, match="no measure"):
        _ = d.sa_1s
    with pytest.raises(TypeError):
        d["pgv"] = 1.0  # read only


def test_bad_inputs():
    with pytest.raises(ValueError, match="pass dt"):
        im.pga(np.ones(4))
    with pytest.raises(ValueError, match="identically zero"):
        im.significant_duration(np.zeros(10), 0.01)
    with pytest.raises(ValueError, match="window must be"):
        im.rms_acceleration(np.ones(10), 0.01, window="half")
    with pytest.raises(ValueError, match="must lie inside the record"):
        im.rms_acceleration(np.ones(10), 0.01, window=(0.0, 5.0))
    with pytest.raises(ValueError, match="kind must be"):
        im.velocity_spectrum_period(np.ones(10), 0.01, kind="psa")
    with pytest.raises(ValueError, match="needs a Record"):
        im.intensity_measures(np.ones(10))

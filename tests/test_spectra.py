"""Rocking spectra, the SDM (Eq. 2), the linear oscillator's spectrum, the figures and the
`spectrum` command."""

import json
import math

import numpy as np
import pytest

from rocking import (
    Execution,
    FlexibleStructure,
    ImpactLaw,
    IntegratorOptions,
    LinearOscillator,
    MPWavelet,
    RectangularPulse,
    simulate,
)
from rocking.cli.options import parse_range
from rocking.records import load
from rocking.spectra import DEFAULT_OMEGA_N, capped_demand, linear_spectrum, rocking_spectrum, spectral_demand_measure

from cli_helper import run

P, ALPHA, ZETA = 1.0, 0.15, 0.05  # the paper's structure (Sect. 3.1.1)
G = 9.81


@pytest.fixture(scope="module")
def record():
    return load("p695:nearfield_pulse:1:a")


# ---- Eq. 2 ------------------------------------------------------------------------------------


def test_sdm_known_answers():
    w = DEFAULT_OMEGA_N
    assert spectral_demand_measure(w, np.zeros_like(w)) == 0.0
    assert spectral_demand_measure(w, np.full_like(w, 7.3)) == 1.0  # beyond alpha: capped
    assert spectral_demand_measure(w, np.full_like(w, 0.2), overturned=np.ones(w.size, bool)) == 1.0
    # A linear ordinate: the trapezoidal rule is exact, the mean of 0 and 0.5 is 0.25.
    assert spectral_demand_measure(w, 0.5 * (w - 2) / 48) == pytest.approx(0.25, rel=1e-15)
    # Half the range beyond alpha (capped to 1), half at 0.2, on a grid whose nodes hold the jump.
    ramp = np.where(w <= 26, 0.2, 3.0)
    step = spectral_demand_measure(w, ramp)
    assert step == pytest.approx((24 * 0.2 + 0.5 * (0.2 + 1.0) + 23 * 1.0) / 48, rel=1e-15)


def test_sdm_bounds_between_grid_points():
    """Bounds inside the grid are interpolated on the same piecewise-linear spectrum: a linear
    ordinate still integrates exactly."""
    w = np.linspace(0.5, 61.0, 23)  # 2 and 50 fall between nodes
    y = 0.01 * w
    assert spectral_demand_measure(w, y, 2.0, 50.0) == pytest.approx(0.01 * 26.0, rel=1e-14)


def test_sdm_bad_input():
    w = DEFAULT_OMEGA_N
    with pytest.raises(ValueError, match="does not cover"):
        spectral_demand_measure(w[1:], np.zeros(w.size - 1))
    with pytest.raises(ValueError, match="strictly increasing"):
        spectral_demand_measure(w[::-1], np.zeros(w.size))
    with pytest.raises(ValueError, match="one length"):
        spectral_demand_measure(w, np.zeros(3))
    with pytest.raises(ValueError, match="omega_n0 < omega_nf"):
        spectral_demand_measure(w, np.zeros(w.size), 30.0, 10.0)
    y = np.zeros(w.size)
    y[10] = np.nan  # a failed case poisons the integral, visibly
    assert math.isnan(spectral_demand_measure(w, y))


def test_capped_demand():
    np.testing.assert_array_equal(
        capped_demand([0.3, 1.0, 4.0, np.nan], [False, False, False, False]), [0.3, 1.0, 1.0, np.nan]
    )
    np.testing.assert_array_equal(capped_demand([0.3, 0.5], [True, False]), [1.0, 0.5])


# ---- spectra from the engine ----------------------------------------------------------------------


def test_no_uplift_gives_zero_sdm():
    """A pulse whose peak acceleration is a tenth of g tan(alpha): even with the dynamic
    amplification of the elastic mode (below 1/(2 zeta) = 10 in steady state, far less for one
    pulse) it stays below uplift at every omega_n."""
    amplitude = 0.05 * G * math.tan(ALPHA) / 4.0  # A omega = 0.05 g tan(alpha), peak ~ 0.1 g tan(alpha)
    spectrum = rocking_spectrum(
        MPWavelet(amplitude, 4.0, 1.0, 0.0),
        p=P,
        alpha=ALPHA,
        zeta=ZETA,
        omega_n=np.linspace(2, 50, 13),
        execution=Execution(use_cache=False),
    )
    assert np.all(spectrum.theta_max_over_alpha == 0) and spectrum.sdm == 0.0
    assert np.all(spectrum.result.field("n_uplifts") == 0)


def test_overturning_everywhere_gives_sdm_one():
    """A rectangular pulse of 5 g tan(alpha) for 10/p: the rigid criterion (model.md section 8) needs
    a/(g alpha) >= 1/(1 - exp(-10)) ~ 1, so every structure overturns."""
    spectrum = rocking_spectrum(
        RectangularPulse(5 * G * math.tan(ALPHA), 10.0 / P),
        p=P,
        alpha=ALPHA,
        zeta=ZETA,
        omega_n=np.linspace(2, 50, 13),
        execution=Execution(use_cache=False),
    )
    assert np.all(spectrum.overturned) and spectrum.sdm == 1.0
    np.testing.assert_allclose(spectrum.theta_max_over_alpha, (math.pi / 2) / ALPHA)  # stopped at pi/2


def test_spectrum_point_equals_single_simulation(record):
    """The same compiled engine with the same configuration: the sweep's point equals simulate()
    to round-off (the structure rebuilt by from_dimensionless differs from the sweep's groups by
    a few 1e-16; measured: equal)."""
    omega_n = np.array([5.0, 15.0, 34.0])  # all three rock below alpha without overturning
    spectrum = rocking_spectrum(
        record, p=P, alpha=ALPHA, zeta=ZETA, omega_n=omega_n, execution=Execution(use_cache=False)
    )
    assert np.all((spectrum.theta_max_over_alpha > 0.5) & (spectrum.theta_max_over_alpha < 1))
    for w, ratio in zip(omega_n, spectrum.theta_max_over_alpha):
        response = simulate(FlexibleStructure.from_dimensionless(P, ALPHA, w / P, ZETA), record)
        assert response.theta_max_over_alpha == pytest.approx(ratio, rel=1e-12)
        assert not response.overturned


def test_spectrum_result_views(record, tmp_path):
    omega_n = np.linspace(4.0, 20.0, 5)
    spectrum = rocking_spectrum(
        record, p=P, alpha=ALPHA, zeta=ZETA, omega_n=omega_n, execution=Execution(cache_dir=tmp_path / "c")
    )
    again = rocking_spectrum(
        record, p=P, alpha=ALPHA, zeta=ZETA, omega_n=omega_n, execution=Execution(cache_dir=tmp_path / "c")
    )
    assert again.result.n_cached_chunks >= 1 and again.result.n_computed_chunks == 0
    np.testing.assert_array_equal(again.theta_max_over_alpha, spectrum.theta_max_over_alpha)
    assert spectrum.sdm_bounds == (4.0, 20.0)
    assert spectrum.sdm == spectral_demand_measure(
        omega_n, spectrum.theta_max_over_alpha, 4.0, 20.0, overturned=spectrum.overturned
    )
    ds = spectrum.to_dataset()
    np.testing.assert_array_equal(ds["omega_n"], omega_n)
    assert ds["omega_n"].attrs["units"] == "rad/s" and ds.attrs["sdm"] == spectrum.sdm
    np.testing.assert_array_equal(ds["theta_max_over_alpha_capped"], spectrum.capped)
    d = spectrum.as_dict()
    assert json.loads(json.dumps(d))["omega_n"] == list(omega_n)
    png = tmp_path / "fig3.png"
    spectrum.plot(png)
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_spectrum_bad_input(record):
    base = dict(p=P, alpha=ALPHA, zeta=ZETA)
    with pytest.raises(ValueError, match="strictly increasing"):
        rocking_spectrum(record, **base, omega_n=[10.0, 5.0])
    with pytest.raises(ValueError, match="restitution"):
        rocking_spectrum(record, impact=ImpactLaw("rigid", 0.8), **base)
    with pytest.raises(ValueError, match="excitation must be"):
        rocking_spectrum("p695:nearfield_pulse:1:a", **base)
    with pytest.raises(ValueError, match="does not cover"):
        rocking_spectrum(record, **base, omega_n=[5.0, 10.0], sdm_bounds=(2.0, 50.0))
    with pytest.raises(ValueError, match="zeta"):
        rocking_spectrum(record, p=P, alpha=ALPHA, zeta=1.5)


# ---- the linear oscillator ------------------------------------------------------------------------


def test_linear_spectrum_equals_the_engine_on_a_record(record):
    """The exact recurrence (intensity.response_spectrum) against the engine's linear model sampled
    at the record's samples (and one period of free vibration). The only error is the
    integrator's (rtol 1e-6 relative to the state): measured 6e-7 at 40 rad/s, 2e-10 at 10."""
    omega_n = np.array([3.0, 10.0, 40.0])
    u_max = linear_spectrum(record, omega_n, ZETA)
    for w, u in zip(omega_n, u_max):
        n = record.acceleration.size + math.ceil(2 * math.pi / w / record.dt) + 1
        t = record.dt * np.arange(n)
        response = simulate(LinearOscillator(w, ZETA), record, t_eval=t, t_end=float(t[-1]))
        assert np.max(np.abs(response.u)) == pytest.approx(u, rel=1e-5)


def test_linear_spectrum_of_a_wavelet():
    """A pulse given by a formula is sampled at >= 200 points per period of the fastest motion; the
    piecewise-linear samples follow a sinusoid to (2 pi/200)^2/8 = 1.2e-4 relative (measured 7e-5)
    against the engine on a fine output grid."""
    wavelet = MPWavelet(0.3, 6.0, 1.5, 0.5)
    for w in (3.0, 10.0, 40.0):
        u = linear_spectrum(wavelet, [w], ZETA)[0]
        t = np.linspace(0, wavelet.end + 2 * math.pi / w, 100_001)
        response = simulate(
            LinearOscillator(w, ZETA), wavelet, t_eval=t, t_end=float(t[-1]), options=IntegratorOptions(rtol=1e-8)
        )
        assert np.max(np.abs(response.u)) == pytest.approx(u, rel=2e-4)


# ---- the `spectrum` command ------------------------------------------------------------------------


def test_cli_spectrum_json_wavelet(capsys):
    status, out, _ = run(
        ["spectrum", "wavelet:0.5,4,1,0", "--omega-n", "4:20:5", "--json", "--no-cache", "--linear"], capsys
    )
    d = json.loads(out)
    assert status == 0
    assert d["omega_n"] == [4.0, 8.0, 12.0, 16.0, 20.0] and len(d["theta_max_over_alpha"]) == 5
    direct = rocking_spectrum(
        MPWavelet(0.5, 4.0, 1.0, 0.0),
        p=1.0,
        alpha=0.15,
        zeta=0.05,
        omega_n=np.linspace(4, 20, 5),
        execution=Execution(use_cache=False),
    )
    assert d["theta_max_over_alpha"] == list(direct.theta_max_over_alpha) and d["sdm"] == direct.sdm
    assert d["sdm_bounds"] == [4.0, 20.0] and len(d["u_max_linear"]) == 5


def test_overturned_cases_are_shown_as_overturned_not_as_a_number(capsys):
    """Regression (issue 11): overturned cases printed theta/alpha = (pi/2)/alpha = 10.47; they say
    "overturned" (text) or null (JSON), and the Eq. 2 ordinate stays capped at 1."""
    spectrum = rocking_spectrum(
        RectangularPulse(5 * G * math.tan(ALPHA), 10.0 / P),
        p=P,
        alpha=ALPHA,
        zeta=ZETA,
        omega_n=np.linspace(2, 50, 3),
        execution=Execution(use_cache=False),
    )
    d = spectrum.as_dict()
    assert all(d["overturned"]) and d["theta_max_over_alpha"] == [None] * 3 and d["demand"] == [1.0] * 3
    status, out, _ = run(["spectrum", "wavelet:3.0,2,1,0", "--omega-n", "2:50:3", "--no-cache"], capsys)
    assert status == 0 and "10.47" not in out
    status, out, _ = run(["spectrum", "wavelet:3.0,2,1,0", "--omega-n", "2:50:3", "--no-cache", "--json"], capsys)
    d = json.loads(out)
    assert any(d["overturned"]), "the test needs an overturning case"
    for theta, overturned, demand in zip(d["theta_max_over_alpha"], d["overturned"], d["demand"]):
        assert (theta is None) == overturned and (demand == 1.0 if overturned else demand == min(theta, 1.0))


def test_cli_spectrum_record_text_and_plot(capsys, tmp_path):
    png = tmp_path / "spectrum.png"
    status, out, _ = run(
        [
            "spectrum",
            "p695:nearfield_pulse:1:a",
            "--omega-n",
            "5:15:3",
            "--workers",
            "2",
            "--cache",
            str(tmp_path / "cache"),
            "--plot",
            str(png),
        ],
        capsys,
    )
    assert status == 0 and "SDM (Eq. 2" in out and "figure:" in out
    assert png.read_bytes()[:4] == b"\x89PNG"
    status, out, _ = run(
        ["spectrum", "p695:nearfield_pulse:1:a", "--omega-n", "5:15:3", "--json", "--cache", str(tmp_path / "cache")],
        capsys,
    )
    d = json.loads(out)
    assert status == 0 and d["omega_n"] == [5.0, 10.0, 15.0] and 0 <= d["sdm"] <= 1


@pytest.mark.parametrize(
    "argv, message",
    [
        (["wavelet:1,2"], "wavelet:A,omega,gamma,phi"),
        (["wavelet:0.5,-4,1,0"], "omega must be > 0"),
        (["p695:nowhere:1:a"], "unknown record set"),
        (["no-such-file.txt"], "neither a file"),
        (["wavelet:0.5,4,1,0", "--omega-n", "20:5:4"], "0 < START < STOP"),
        (["wavelet:0.5,4,1,0", "--omega-n", "2:50"], "START:STOP:N"),
        (["wavelet:0.5,4,1,0", "--omega-n", "2:50:1"], "at least 2"),
        (["wavelet:0.5,4,1,0", "--restitution", "0.8"], "--restitution goes with"),
        (["wavelet:0.5,4,1,0", "--alpha", "2"], "alpha"),
        (["wavelet:0.5,4,1,0", "--workers", "0"], "--workers"),
    ],
)
def test_cli_spectrum_bad_input_exits_2(capsys, argv, message):
    status, _, err = run(["spectrum", *argv], capsys)
    assert status == 2 and message in err and len(err.strip().splitlines()) == 1


def test_parse_range():
    np.testing.assert_array_equal(parse_range("2:50:49"), DEFAULT_OMEGA_N)

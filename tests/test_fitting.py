"""M&P wavelet fitting: synthetic wavelets (property-based), bins, Eqs. 4-5, stability on real records."""

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from rocking.bins import PHI_RANGE, pulse_bin
from rocking.fitting import fit_velocity, fit_wavelet, outside_record, quality_of_fit
from rocking.records import Record, load
from rocking.wavelet import mp_support, mp_velocity

DT = 0.01  # [s]

amplitude = st.one_of(
    st.sampled_from([0.5, -1.0]), st.floats(0.2, 1.5).flatmap(lambda a: st.sampled_from([a, -a]))
)  # A [m/s]
omega = st.one_of(st.sampled_from([2.0, 5.0]), st.floats(1.5, 12.0))  # [rad/s]: T = 0.5-4 s
gamma = st.one_of(st.sampled_from([1.0, 2.0]), st.floats(1.0, 3.5))  # [-]
phase = st.one_of(st.sampled_from([0.0, math.pi / 4]), st.floats(*PHI_RANGE).filter(lambda p: p < PHI_RANGE[1]))
lead = st.floats(1.0, 6.0)  # quiet time before the pulse [s]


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


def _linearised_errors(t, A, w, g, p, t0, sigma, extra):
    """First-order least-squares error of (A, omega, gamma, phi, t0) over the true pulse window.

    Returns (sd, bias, reach): sd the Cramer-Rao standard deviations for white noise of standard
    deviation sigma (sigma^2 (J^T J)^-1, J the Jacobian of Eq. 3), bias = (J^T J)^-1 J^T extra
    the shift the deterministic disturbance `extra` (samples over the window) causes, and reach
    the norm of extra's projection on the columns of J (how far it can move the fitted waveform).
    """
    q = np.array([A, w, g, p, t0])
    lo, hi = mp_support(w, g, t0)
    inside = (t >= lo) & (t <= hi)
    columns = []
    for k in range(5):
        h = np.zeros(5)
        h[k] = 1e-6 * max(1.0, abs(q[k]))
        columns.append((mp_velocity(t[inside], *(q + h)) - mp_velocity(t[inside], *(q - h))) / (2 * h[k]))
    jac = np.array(columns).T
    cov = np.linalg.inv(jac.T @ jac)
    bias = cov @ jac.T @ extra[inside]
    return sigma * np.sqrt(np.diag(cov)), bias, float(np.linalg.norm(jac @ bias))


def _high_frequency(A, w, g, multiple):
    """10 % of |A| at `multiple` x omega (1 + 1/gamma): the pulse's band reaches ~omega (1 + 1/gamma)."""
    return lambda t: 0.1 * abs(A) * np.sin(multiple * w * (1 + 1 / g) * t)


NOISE = 0.01  # white noise of the recovery test [|A|]
K_SD = 20  # parameter tolerance [linear sd], see the test
CHI2_5 = 30.0  # P(chi^2_5 > 30) = 1.6e-5


@given(amplitude, omega, gamma, phase, lead, st.floats(6.0, 12.0), st.integers(0, 2**32 - 1))
# Counterexamples of the former construction (3 % noise, a fixed 6 Hz harmonic), with the
# high-frequency content at its lowest multiple:
@example(0.5, 10.0, 1.0, math.pi / 4, 1.0, 6.0, 2)  # was the omega 6 / gamma 0.5 twin
@example(0.5, 5.0, 1.0, math.pi / 4, 1.5, 6.0, 480055425)  # was gamma 0.948
@example(0.5, 2.0, 1.0, 1.0, 2.0, 6.0, 14212433)  # gamma -6.9 %: 6.5 linear sd, the valley's tail
def test_noisy_wavelet_is_recovered(A, w, g, p, lead, multiple, seed):
    """White noise (1 % of |A|) and 10 % high-frequency content far above the pulse's band.

    The content is a sine at 6-12 x omega (1 + 1/gamma), the band of Eq. 3 reaching ~omega (1 + 1/gamma):
    least squares then barely sees it (its first-order shift of the parameters, `bias`, stays
    within ~2 sd). At 1 % noise the linear (Cramer-Rao) sd of gamma for short pulses near gamma = 1
    is ~1 % at phi = pi/4 (3-4 % at 3 % noise, with heavy tails; see the Limits in rocking.fitting)
    and ~10 % near phi = pi/2, where omega and gamma are nearly degenerate.

    Tolerances, with their reasons:
    - the fitted waveform, over the true pulse window, is within the noise's reach of the true one:
      sum (v_fit - v_true)^2 <= (sqrt(30) sigma + |P extra|)^2, the noise's projection on the 5
      parameters being sigma^2 chi^2_5 (P(> 30) = 1.6e-5) and |P extra| that of the
      high-frequency content. Measured: at most 0.63 of the bound in 4300 draws. This catches
      a fit in a twin (omega and gamma off by 40-60 %, the waveform still within 0.1 % of the
      pulse's energy): 6-150 x the bound;
    - omega, gamma: 5 %, or where larger 20 linear sd + |bias|. Where the problem is well
      conditioned the errors stay within 4 sd; near gamma = 1, phi = pi/2 +/- 0.6 the least-squares
      valley of Eq. 3 curves toward the twin and errors of up to 15.6 linear sd (omega -19 %,
      gamma -27 %) were measured in 4300 draws, with the waveform well inside its bound;
    - A e^{i phi}: 0.1 |A|, or 20 sd; t0: 5 % of a period, or 20 sd (the same valley).
    """
    rng = np.random.default_rng(seed)
    extra = _high_frequency(A, w, g, multiple)
    sigma = NOISE * abs(A)
    t, v, t0 = _synthetic(A, w, g, p, lead, extra=lambda t: sigma * rng.standard_normal(t.size) + extra(t))
    sd, bias, reach = _linearised_errors(t, A, w, g, p, t0, sigma, extra(t))
    allow = K_SD * sd + np.abs(bias)
    fit = fit_velocity(t, v)
    lo, hi = mp_support(w, g, t0)
    inside = (t >= lo) & (t <= hi)
    distance = np.sum((fit.velocity(t) - mp_velocity(t, A, w, g, p, t0))[inside] ** 2)
    assert distance <= (math.sqrt(CHI2_5) * sigma + reach) ** 2, (fit.omega, fit.gamma)
    assert fit.omega == pytest.approx(w, rel=max(0.05, allow[1] / w))
    assert fit.gamma == pytest.approx(g, rel=max(0.05, allow[2] / g))
    assert abs(fit.A * np.exp(1j * fit.phi) - A * np.exp(1j * p)) <= max(
        0.1 * abs(A), math.hypot(allow[0], abs(A) * allow[3])
    )
    assert fit.t0 == pytest.approx(t0, abs=max(0.05 * 2 * np.pi / w, allow[4]))
    assert PHI_RANGE[0] <= fit.phi < PHI_RANGE[1]
    assert fit.Ep < 0.05  # the disturbance's share of the window's energy: about (0.01^2 + 0.1^2 / 2) / E


def test_harmonic_in_the_pulse_band():
    # Documented behaviour (rocking.fitting, Limits): a disturbance inside the pulse's band moves the
    # least-squares optimum of Eq. 3 itself. The draw A=0.5, omega=10, gamma=1, phi=pi/4, lead=1,
    # seed=2 of the former recovery test (3 % noise, 10 % at a fixed 6 Hz): 6 Hz = 37.7 rad/s is
    # inside the band of this 0.63 s pulse, which reaches ~omega (1 + 1/gamma) = 20 rad/s and has
    # content beyond (first order: omega -3.7 %, gamma -11 %), and the fit (the paper's procedure,
    # unfiltered) ends at a near twin, omega ~ 6, gamma at its bound 0.5. Not a search failure: it
    # fits the data better than the true pulse, is reached from the true parameters too, and is the
    # same waveform to 0.2 % of its energy. Without the harmonic the pulse is recovered.
    A, w, g, p, lead, seed = 0.5, 10.0, 1.0, math.pi / 4, 1.0, 2
    t, truth, t0 = _synthetic(A, w, g, p, lead)
    noise = 0.03 * abs(A) * np.random.default_rng(seed).standard_normal(t.size)
    v = truth + noise + 0.1 * abs(A) * np.sin(2 * np.pi * 6.0 * t)
    fit = fit_velocity(t, v)
    assert fit.gamma == pytest.approx(0.5) and fit.omega == pytest.approx(6.0, abs=0.1)
    assert np.sum((fit.velocity(t) - truth) ** 2) < 2e-3 * np.sum(truth**2)
    lo, hi = mp_support(w, g, t0)
    inside = (t >= lo) & (t <= hi)
    assert np.sum((fit.velocity(t) - v)[inside] ** 2) < np.sum((truth - v)[inside] ** 2)
    from_truth = fit_velocity(t, v, initial={"A": A, "omega": w, "gamma": g, "phi": p, "t0": t0})
    assert from_truth.omega == pytest.approx(fit.omega, rel=1e-6)
    no_harmonic = fit_velocity(t, truth + noise)  # gamma 0.936: 1.5 sd of the 3 % noise
    assert no_harmonic.omega == pytest.approx(w, rel=0.05) and no_harmonic.gamma == pytest.approx(g, rel=0.1)


@pytest.mark.parametrize(
    "A, w, g, p, lead, multiple, seed",
    [
        (1.0505, 2.1802, 1.5897, 1.5284, 5.1867, 8.0015, 1428662122),
        (0.5, 3.0, 1.5, 1.75, 1.0, 8.0, 0),  # found by the recovery test (dev profile)
    ],
)
def test_three_starts_see_through_the_twin_that_one_start_falls_into(monkeypatch, A, w, g, p, lead, multiple, seed):
    """Draws of the recovery test's construction (1 % noise, 10 % at 8 x omega (1 + 1/gamma), far
    above the band) where the content's zero crossings shorten the initial T_p (the half cycle
    around the PGV), and the best coarse-grid wavelet, at gamma 1 and a lower omega, lies in the
    basin of the twin (gamma near 0.5, omega about half the truth's): from it alone the fit ends
    there, a local optimum worse than the one at the truth (docs: rocking.fitting, Limits). The
    fit's three starts recover the pulse; so does one start without the content."""
    import rocking.fitting as fitting

    rng = np.random.default_rng(seed)
    extra = _high_frequency(A, w, g, multiple)
    t, truth, _ = _synthetic(A, w, g, p, lead)
    noise = NOISE * abs(A) * rng.standard_normal(t.size)
    v = truth + noise + extra(t)
    fit = fit_velocity(t, v)
    assert fit.omega == pytest.approx(w, rel=0.01) and fit.gamma == pytest.approx(g, rel=0.01)
    monkeypatch.setattr(fitting, "_GRID_STARTS", 1)
    single = fit_velocity(t, v)
    assert single.gamma < 0.6 and single.omega < 0.6 * w, "one start ends in the twin"
    lo, hi = min(fit.window[0], single.window[0]), max(fit.window[1], single.window[1])
    inside = (t >= lo) & (t <= hi)
    assert np.sum((single.velocity(t) - v)[inside] ** 2) > 1.1 * np.sum((fit.velocity(t) - v)[inside] ** 2)
    no_content = fit_velocity(t, truth + noise)
    assert no_content.omega == pytest.approx(w, rel=0.01) and no_content.gamma == pytest.approx(g, rel=0.01)


def test_fit_wavelet_on_an_integrated_record():
    # The same wavelet through Record: acceleration -> trapezoidal velocity, O(dt^2) close to Eq. 3.
    from rocking.wavelet import mp_acceleration

    t = np.arange(0, 20, 0.005)
    r = Record.from_arrays(0.005, mp_acceleration(t, 0.9, 3.0, 1.8, 0.6, 8.0), units="m/s^2")
    fit = fit_wavelet(r)
    _same_pulse(fit, 0.9, 3.0, 1.8, 0.6, 8.0, rel=1e-3, phase_abs=1e-3, t0_abs=1e-3)
    assert fit.bin == "3B"


def test_a_fit_is_kept_for_the_same_samples_and_options_only():
    """fit_wavelet keeps its fits in memory (the paper's figures fit the same records): a record of
    the same samples and clock, under another name, gets the same fit; other samples, another
    clock or other options get their own."""
    from rocking.wavelet import mp_acceleration

    t = np.arange(0, 20, 0.01)
    a = mp_acceleration(t, 0.7, 2.5, 1.6, 0.4, 7.0)
    first = fit_wavelet(Record.from_arrays(0.01, a, units="m/s^2", name="one"))
    assert fit_wavelet(Record.from_arrays(0.01, a.copy(), units="m/s^2", name="two")) is first
    changed = a.copy()
    changed[500] += 0.05
    assert fit_wavelet(Record.from_arrays(0.01, changed, units="m/s^2")) is not first
    later = Record(a, 0.01, t_start=3.0)
    assert fit_wavelet(later).t0 == pytest.approx(first.t0 + 3.0, abs=1e-6)
    assert fit_wavelet(Record.from_arrays(0.01, a, units="m/s^2"), window_factor=3.0) is not first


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
    assert both.Eth + both.second.Eth == pytest.approx(1.0, abs=0.02)  # np.gradient's O(dt^2) error


def test_quality_of_fit_definitions():
    # Record = 2 x the pulse: residual = the pulse, so Ep = 1/4 and Eth = 1/4 (Eqs. 4, 5).
    t = np.arange(0, 20, DT)
    v = 2 * mp_velocity(t, 0.5, 2.0, 2.0, 0.0, 8.0)
    ep, eth = quality_of_fit(t, v, 0.5, 2.0, 2.0, 0.0, 8.0)
    assert ep == pytest.approx(0.25, rel=1e-12) and eth == pytest.approx(0.25, rel=1e-9)
    # Energy outside the pulse window lowers Eth but not Ep.
    _lo, hi = mp_support(2.0, 2.0, 8.0)
    v2 = v + np.where(t > hi + 1, 0.3, 0.0)
    ep2, eth2 = quality_of_fit(t, v2, 0.5, 2.0, 2.0, 0.0, 8.0)
    assert ep2 == pytest.approx(ep, rel=1e-12) and eth2 < eth


@pytest.mark.parametrize(
    "gamma, phi, expected",
    [
        (1.0, math.pi / 4, "1B"),
        (0.75, -math.pi / 8, "1A"),
        (1.25, math.pi / 8, "2B"),
        (4.0, 0.0, "5A"),
        (2.0, 7 * math.pi / 8 - 1e-12, "3D"),
        (2.0, 7 * math.pi / 8, "3A"),  # 7pi/8 is -pi/8 with A's sign flipped
        (1.0, math.pi / 4 + math.pi, "1B"),  # phi + pi: the same bin
        (0.7, 0.0, None),
        (4.01, 0.0, None),
    ],
)
def test_bins(gamma, phi, expected):
    assert pulse_bin(gamma, phi) == expected


@pytest.fixture(scope="module")
def pulse_records():
    # Rinaldi FN and Lucerne FN (paper Fig. 4, bin 1B in Fig. 8), El Centro #6 FN.
    return {a: load(a) for a in ("p695:nearfield_pulse:9:a", "p695:nearfield_pulse:8:a", "p695:nearfield_pulse:1:a")}


def test_stable_under_window_and_initial_estimates(pulse_records):
    # The paper: "reasonable changes in the initial estimates of gamma, phi, or the optimization
    # time window did not influence the final results". Here: first windows of 1.5-3 T_p around
    # the PGV, and gamma, phi given by hand (+/-0.3, +/-0.3 rad off the fit) instead of the grid
    # search. Same fixed point to 1e-4 (the window iteration stops at 1e-3 of a sample).
    for address, r in pulse_records.items():
        ref = fit_wavelet(r)
        variants = [fit_wavelet(r, window_factor=k) for k in (1.5, 3.0)]
        variants += [
            fit_wavelet(r, initial={"gamma": ref.gamma + dg, "phi": ref.phi + dp})
            for dg, dp in ((0.3, 0.3), (-0.3, -0.3))
        ]
        for fit in variants:
            for name in ("A", "omega", "gamma", "phi", "t0"):
                assert getattr(fit, name) == pytest.approx(getattr(ref, name), rel=1e-4, abs=1e-4), (address, name)


def test_paper_bins_of_lucerne_and_el_centro(pulse_records):
    # Lucerne FN is in bin 1B (paper Fig. 8); both are good fits of a dominant pulse.
    lucerne = fit_wavelet(pulse_records["p695:nearfield_pulse:8:a"])
    assert lucerne.bin == "1B" and lucerne.good_fit
    assert lucerne.A > 0 and 0.8 < lucerne.omega < 1.0  # T = 2 pi / omega of about 7 s
    el_centro = fit_wavelet(pulse_records["p695:nearfield_pulse:1:a"])
    assert el_centro.good_fit and el_centro.outside_record is None


def test_a_pulse_mostly_outside_a_record_cut_short_is_never_a_good_fit(pulse_records):
    # regression: El Centro #6's first 2 s fitted T = 2430 s, window +-9275 s, "good fit: yes"
    short = pulse_records["p695:nearfield_pulse:1:a"].trimmed(t_end=2.0)
    fit = fit_wavelet(short)
    assert fit.Ep < 0.15 and fit.Eth > 0.6  # the paper's numbers alone would call it good
    assert not fit.good_fit and "of its window" in fit.outside_record


@pytest.mark.parametrize(
    "t_range, omega, gamma, t0, reason",
    [
        ((0.0, 10.0), 2.0, 2.0, 5.0, None),
        ((0.0, 10.0), 2.0, 2.0, 12.0, "centre"),
        ((0.0, 10.0), 2.0, 2.0, 9.5, None),  # 58 % of its window inside
        ((0.0, 10.0), 0.2, 1.0, 5.0, "of its window"),
        ((0.0, 10.0), 0.5, 0.5, 5.0, "period"),
    ],
)
def test_outside_record_says_why(t_range, omega, gamma, t0, reason):
    found = outside_record(t_range, omega, gamma, t0)
    assert found is None if reason is None else reason in found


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

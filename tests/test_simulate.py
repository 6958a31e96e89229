"""simulate(): analytic oracles (model.md section 8), similitude, energy at impacts, the rigid limit."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import rocking as R
from rocking import ImpactLaw, IntegratorOptions

import strategies as rst

G = 9.81


def _wavelet(ratio, omega_over_p, gamma, phi, structure):
    """An M&P wavelet with A p/(g tan alpha) = ratio and omega/p = omega_over_p."""
    return R.MPWavelet.from_groups(structure, omega_over_p, ratio, gamma, phi)


# --- Oracles -------------------------------------------------------------------


@pytest.mark.parametrize("theta0_over_alpha", [0.2, 0.6, 0.95])
def test_free_rocking_quarter_period_nonlinear(theta0_over_alpha):
    """From rest at theta0, theta reaches 0 after the nonlinear quarter period."""
    alpha, p = 0.2, 1.7
    block = R.RigidBlock.from_dimensionless(p, alpha)
    th0 = theta0_over_alpha * alpha
    r = R.simulate(block, None, t_end=20 / p, initial=(0, th0, 0, 0), options=IntegratorOptions(rtol=1e-10))
    quarter, _ = quad(
        lambda th: 1 / math.sqrt(2 * p**2 * (math.cos(alpha - th0) - math.cos(alpha - th))), 0, th0, limit=200
    )
    # rtol 1e-10 on the state; the event is located to 1e-14 on the dense output
    assert r.impacts[0].t == pytest.approx(quarter, rel=1e-8)


def test_free_rocking_quarter_period_linearised():
    """For a slender block the linearised quarter period arccosh(1/(1 - theta0/alpha))/p holds
    to O(alpha^2): within 0.1 % at alpha = 0.02."""
    alpha, p, ratio = 0.02, 1.0, 0.5
    r = R.simulate(
        R.RigidBlock.from_dimensionless(p, alpha),
        None,
        t_end=10,
        initial=(0, ratio * alpha, 0, 0),
        options=IntegratorOptions(rtol=1e-10),
    )
    assert r.impacts[0].t == pytest.approx(math.acosh(1 / (1 - ratio)) / p, rel=1e-3)
    # and the history follows theta/alpha = 1 - (1 - theta0/alpha) cosh(p t) before the impact
    before = r.t < r.impacts[0].t
    lin = 1 - (1 - ratio) * np.cosh(p * r.t[before])
    np.testing.assert_allclose(r.theta[before] / alpha, lin, atol=2e-4)


@pytest.mark.parametrize("kind", ["point-mass", "rectangular"])
def test_amplitude_after_one_impact(kind):
    """cos(alpha - theta1) = cos(alpha) + r^2 [cos(alpha - theta0) - cos(alpha)], exact for a
    rigid block with Housner's r (velocity ratio)."""
    alpha, p, th0 = 0.25, 2.0, 0.15
    block = R.RigidBlock.from_dimensionless(p, alpha, kind)
    r_coeff = math.cos(2 * alpha) if kind == "point-mass" else 1 - 1.5 * math.sin(alpha) ** 2
    first = R.simulate(block, None, t_end=10 / p, initial=(0, th0, 0, 0), options=IntegratorOptions(rtol=1e-10))
    t1, t2 = first.impacts[0].t, first.impacts[1].t
    grid = np.linspace(t1, t2, 20001)
    r = R.simulate(block, None, t_end=t2, t_eval=grid, initial=(0, th0, 0, 0), options=IntegratorOptions(rtol=1e-10))
    theta1 = np.max(np.abs(r.theta))
    expect = alpha - math.acos(math.cos(alpha) + r_coeff**2 * (math.cos(alpha - th0) - math.cos(alpha)))
    # grid spacing 5e-5 s at a flat peak: error ~ theta'' dt^2 / 2 < 1e-9
    assert theta1 == pytest.approx(expect, rel=1e-7)
    assert first.impacts[0].state_after[3] / first.impacts[0].state_before[3] == pytest.approx(r_coeff, rel=1e-12)


@pytest.mark.parametrize("omega_n_over_p", [3.0, 10.0, 40.0])
def test_slow_ramp_uplift_threshold_of_flexible_model(omega_n_over_p):
    """Under a slowly growing ug'' > 0 the structure lifts (on the left corner) at
    |ug''|/(g tan alpha) = 1 / (1 + (p/omega_n)^2 / cos(alpha)).

    The ramp is exact under linear interpolation; its transient is of relative size
    (ramp time scale * omega_n)^-1, kept below 1e-4 by the slow rate and zeta = 0.3.
    """
    alpha, p = 0.15, 1.0
    s = R.FlexibleStructure.from_dimensionless(p, alpha, omega_n_over_p, 0.3)
    a_end = 1.5 * G * math.tan(alpha)
    t = np.linspace(0, 2000 / s.omega_n, 201)
    ramp = R.GroundAcceleration(t, a_end * t / t[-1])
    r = R.simulate(s, ramp, t_end=t[-1], options=IntegratorOptions(rtol=1e-9))
    uplift = r.uplifts[0]
    assert uplift.phase_after == -1
    measured = a_end * uplift.t / t[-1] / (G * math.tan(alpha))
    expect = 1 / (1 + (1 / omega_n_over_p) ** 2 / math.cos(alpha))
    assert measured == pytest.approx(expect, rel=1e-3)


def test_rectangular_pulse_overturning_threshold_of_rigid_block():
    """Linearised (alpha = 0.05): the block overturns iff a/(g alpha) >= 1/(1 - exp(-p t1)).

    The nonlinear model differs from the linearised threshold by O(alpha^2) ~ 0.1 %, so the
    check is at +/- 2 %.
    """
    alpha, p, t1 = 0.05, 2.0, 0.5
    block = R.RigidBlock.from_dimensionless(p, alpha, "rectangular")
    threshold = G * alpha / (1 - math.exp(-p * t1))
    assert R.simulate(block, R.RectangularPulse(1.02 * threshold, t1), t_end=20).overturned
    assert not R.simulate(block, R.RectangularPulse(0.98 * threshold, t1), t_end=20).overturned


@pytest.mark.parametrize("kind", ["point-mass", "rectangular"])
def test_rigid_uplift_time_closed_form(kind):
    """Under a_p sin(omega t) a rigid block lifts when a_p sin(omega t) = g tan(alpha), on the left."""
    alpha, p = 0.2, 1.5
    block = R.RigidBlock.from_dimensionless(p, alpha, kind)
    a_p, omega = 2.0 * G * math.tan(alpha), 3.0
    r = R.simulate(block, R.SinePulse(a_p, omega), options=IntegratorOptions(rtol=1e-10))
    assert r.uplifts[0].t == pytest.approx(math.asin(G * math.tan(alpha) / a_p) / omega, rel=1e-10)
    assert r.uplifts[0].phase_after == -1


def test_linear_oscillator_matches_duhamel_closed_form():
    """Undamped oscillator under a rectangular pulse a: u = -(a/omega^2)(1 - cos(omega t)) inside it."""
    omega_n, a, t1 = 7.0, 1.3, 2.0
    t = np.linspace(0, t1, 401)
    r = R.simulate(
        R.LinearOscillator(omega_n, 0.0),
        R.RectangularPulse(a, t1 + 1),
        t_end=t1,
        t_eval=t,
        options=IntegratorOptions(rtol=1e-10),
    )
    np.testing.assert_allclose(r.u, -(a / omega_n**2) * (1 - np.cos(omega_n * t)), atol=1e-10)


# --- Similitude (Eq. 7) --------------------------------------------------------


@given(
    alpha=rst.alpha,
    omega_n_over_p=rst.omega_n_over_p,
    zeta=st.floats(0.02, 0.2),
    omega_over_p=st.floats(1.0, 8.0),
    ratio=st.floats(0.1, 1.5),
    gamma=st.floats(0.75, 4.0),
    phi=st.floats(-math.pi / 8, 7 * math.pi / 8),
    p1=rst.p,
    p2=rst.p,
)
@settings(max_examples=rst.scaled(25))
@example(alpha=0.15, omega_n_over_p=10.0, zeta=0.05, omega_over_p=4.0, ratio=0.9, gamma=1.0, phi=0.0, p1=1.0, p2=3.0)
# the pulse's start rounds to tau = 1.8e-15: once stalled the integrator (step clobbered by the kink)
@example(
    alpha=0.1,
    omega_n_over_p=4.0,
    zeta=0.125,
    omega_over_p=1.0,
    ratio=1.0,
    gamma=3.235281104086493,
    phi=0.0,
    p1=0.5,
    p2=2.457024922557228,
)
def test_similitude_dimensional_structures_agree_in_dimensionless_terms(
    alpha, omega_n_over_p, zeta, omega_over_p, ratio, gamma, phi, p1, p2
):
    """Two structures with equal groups, built dimensionally, give the same theta/alpha(tau).

    Both integrate the same dimensionless problem (every engine threshold is dimensionless),
    so they differ only by round-off in the parameters, amplified along the event sequence;
    1e3 rtol bounds that with a wide margin (measured: <= 2e-11 at rtol 1e-9 for zeta >= 0.02;
    undamped cases are left out because their impact sequences amplify round-off without bound).
    """
    assume(abs(p1 - p2) > 0.05)
    rtol = 1e-9
    tau = np.linspace(0, 30, 301)
    runs = []
    for p in (p1, p2):
        R0 = G / p**2
        s = R.FlexibleStructure(H=R0 * math.cos(alpha), B=R0 * math.sin(alpha), omega_n=omega_n_over_p * p, zeta=zeta)
        w = R.MPWavelet(A=ratio * G * math.tan(alpha) / p, omega=omega_over_p * p, gamma=gamma, phi=phi)
        runs.append(R.simulate(s, w, t_end=30 / p, t_eval=tau / p, options=IntegratorOptions(rtol=rtol)))
    a, b = runs
    assert a.overturned == b.overturned
    if a.overturned:
        assert a.t_overturn * p1 == pytest.approx(b.t_overturn * p2, rel=1e-6)
        return
    np.testing.assert_allclose(a.theta / alpha, b.theta / alpha, atol=1e3 * rtol)
    np.testing.assert_allclose(a.u / a.structure.R0, b.u / b.structure.R0, atol=1e3 * rtol)


# --- Energy at impacts and the energy audit ------------------------------------


def _drawn_response(alpha, omega_n_over_p, zeta, omega_over_p, ratio, gamma, phi, law, rtol=1e-8):
    s = R.FlexibleStructure.from_dimensionless(1.0, alpha, omega_n_over_p, zeta)
    return R.simulate(s, _wavelet(ratio, omega_over_p, gamma, phi, s), impact=law, options=IntegratorOptions(rtol=rtol))


_drawn = dict(
    alpha=rst.alpha,
    omega_n_over_p=rst.omega_n_over_p,
    zeta=rst.zeta,
    omega_over_p=st.floats(1.0, 8.0),
    ratio=st.floats(0.3, 1.5),
    gamma=st.floats(0.75, 4.0),
    phi=st.floats(-math.pi / 8, 7 * math.pi / 8),
)


@given(law=st.sampled_from(["rigid", "sticking"]), **_drawn)
@settings(max_examples=rst.scaled(25))
def test_rigid_and_sticking_impacts_lose_energy(law, alpha, omega_n_over_p, zeta, omega_over_p, ratio, gamma, phi):
    r = _drawn_response(alpha, omega_n_over_p, zeta, omega_over_p, ratio, gamma, phi, law)
    scale = G * r.structure.R0
    for e in r.impacts:
        # energies are per unit mass [J/kg]; round-off of a few ulps of the total energy g R0
        assert e.energy_after <= e.energy_before + 1e-12 * scale
        assert not e.energy_gain


@given(law=st.sampled_from(["rigid", "momentum"]), **_drawn)
@settings(max_examples=rst.scaled(25))
def test_rigid_and_momentum_conserve_angular_momentum_about_the_impacting_corner(
    law, alpha, omega_n_over_p, zeta, omega_over_p, ratio, gamma, phi
):
    r = _drawn_response(alpha, omega_n_over_p, zeta, omega_over_p, ratio, gamma, phi, law)
    scale = r.structure.R0**2 * r.structure.p
    for e in r.impacts:
        if e.inadmissible or e.returned_to_contact:
            continue  # these went to full contact with the `sticking` velocities instead
        assert e.angular_momentum_after == pytest.approx(e.angular_momentum_before, abs=1e-12 * scale)


#: The audit residual is the integration error of E against the integrated powers; with
#: rtol 1e-8 (and atol 1e-11) it stays near 1e-7 of the largest energy; 1e-5 leaves a margin.
AUDIT_BOUND = 1e-5


@given(law=st.sampled_from(list(R.IMPACT_LAWS)), **_drawn)
@settings(max_examples=rst.scaled(25))
@example(law="rigid", alpha=0.15, omega_n_over_p=10.0, zeta=0.05, omega_over_p=4.0, ratio=0.9, gamma=1.0, phi=0.0)
def test_energy_audit_residual_is_small(law, alpha, omega_n_over_p, zeta, omega_over_p, ratio, gamma, phi):
    s = R.FlexibleStructure.from_dimensionless(1.0, alpha, omega_n_over_p, zeta)
    r = R.simulate(
        s,
        _wavelet(ratio, omega_over_p, gamma, phi, s),
        impact=ImpactLaw(law, 0.9 if law == "restitution" else None),
        options=IntegratorOptions(rtol=1e-8),
    )
    assert r.energy_balance_residual < AUDIT_BOUND
    # the balance on the grid: E(t) - E(0) = W - D - impact losses
    balance = r.energy - r.energy[0] - (r.ground_work - r.damping_work - r.impact_loss)
    assert np.max(np.abs(balance)) <= AUDIT_BOUND * max(np.max(r.energy), 1e-30) * 1.0001


def _assert_energy_gains_flagged(response):
    """Every impact that gains energy is flagged, the summary counts them, and there is at least
    one: without that, the first two checks would pass on a run with no gain at all."""
    gains = [e for e in response.impacts if e.energy_after > e.energy_before]
    assert gains, "no impact gained energy: this case no longer exercises the flag"
    assert [e.energy_gain for e in gains] == [True] * len(gains)
    assert response.summary()["n_energy_gaining_impacts"] == len(gains)


def _momentum_gain_case(impact="momentum"):
    """u' opposing a slow rotation: about half of its 269 impacts gain energy under `momentum`."""
    s = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 4.0, 0.0)
    return R.simulate(s, _wavelet(1.2, 6.0, 2.0, 0.5, s), impact=impact, options=IntegratorOptions(rtol=1e-8))


def test_momentum_law_reports_energy_gain():
    """u' opposing a slow rotation gains energy under `momentum`: such impacts are flagged."""
    _assert_energy_gains_flagged(_momentum_gain_case())


@pytest.mark.parametrize("breakage", ["flags cleared", "no gain"])
def test_momentum_law_energy_gain_check_fails_when_the_property_breaks(breakage):
    """The check above fails when the flag is lost (the events' flags cleared, as an engine that
    stopped reporting them would give) and when the case gains nothing (the `rigid` law, which
    never gains energy), so that it cannot pass vacuously."""
    if breakage == "flags cleared":
        r = _momentum_gain_case()
        r.events[:] = [dataclasses.replace(e, energy_gain=False) for e in r.events]
    else:
        r = _momentum_gain_case(impact="rigid")
    with pytest.raises(AssertionError):
        _assert_energy_gains_flagged(r)


# --- The rigid limit -------------------------------------------------------------


@given(omega_over_p=st.floats(1.5, 3.5), ratio=st.floats(0.6, 1.2), alpha=st.floats(0.1, 0.25))
@settings(max_examples=rst.scaled(6))
@example(omega_over_p=2.0, ratio=0.8, alpha=0.15)
def test_rigid_limit_flexible_approaches_housner_point_mass(omega_over_p, ratio, alpha):
    """As omega_n/p grows the flexible response converges to Housner's point mass (same p,
    alpha, `rigid` law with restitution cos 2 alpha): closer at 1000 than at 100, and within
    2 % of alpha at 1000 (measured: ~1e-4). Draws stay away from overturning and from small
    rocking, where theta_max is sensitive to the details of uplift."""
    p = 1.0
    rigid = R.simulate(
        R.RigidBlock.from_dimensionless(p, alpha),
        _wavelet(ratio, omega_over_p, 1.0, 0.0, R.RigidBlock.from_dimensionless(p, alpha)),
        t_end=30,
    )
    assume(not rigid.overturned and 0.2 < rigid.theta_max_over_alpha < 0.8)
    errors = []
    for omega_n_over_p in (100.0, 1000.0):
        s = R.FlexibleStructure.from_dimensionless(p, alpha, omega_n_over_p, 0.05)
        flex = R.simulate(s, _wavelet(ratio, omega_over_p, 1.0, 0.0, s), t_end=30)
        assert not flex.overturned
        errors.append(abs(flex.theta_max_over_alpha - rigid.theta_max_over_alpha))
    assert errors[1] < errors[0]
    assert errors[1] < 0.02


def test_a_record_that_starts_late_with_a_jump_is_integrated_exactly():
    """The steps stop at the first sample of a record that starts at t0 > 0 with a non-zero value:
    the undamped oscillator then follows the step response -(a/omega^2)(1 - cos(omega (t - t0)))."""
    t0, a, omega_n = 2.0, 3.0, 7.0
    t = t0 + np.arange(0, 3, 0.01)
    grid = np.linspace(t0, 4.0, 201)
    r = R.simulate(
        R.LinearOscillator(omega_n, 0.0),
        R.GroundAcceleration(t, np.full_like(t, a)),
        t_end=4.0,
        t_eval=grid,
        options=IntegratorOptions(rtol=1e-10),
    )
    np.testing.assert_allclose(r.u, -(a / omega_n**2) * (1 - np.cos(omega_n * (grid - t0))), atol=1e-9)


# --- Extrema located exactly ----------------------------------------------------


@pytest.mark.parametrize("omega_n_over_p", [4.0, 40.0])
def test_u_max_is_located_exactly_not_read_off_the_grid(omega_n_over_p):
    """u_max is the root of u' on the dense output: at least the largest |u| on any grid, and
    equal to the maximum on a grid fine enough to resolve the elastic oscillation."""
    s = R.FlexibleStructure.from_dimensionless(1.0, 0.15, omega_n_over_p, 0.05)
    w = R.MPWavelet(0.9 * G * math.tan(0.15), 4.0, 1.0, 0.0)
    coarse = R.simulate(s, w)
    fine = R.simulate(s, w, t_eval=np.linspace(0, coarse.t[-1], 400_001))
    assert coarse.u_max == fine.u_max
    assert coarse.u_max >= np.max(np.abs(coarse.u)) and coarse.u_max >= np.max(np.abs(fine.u))
    # the largest |u| is at a root of u' or at an impact, where u' jumps: a grid of step dt is
    # within |u'| dt of it there, i.e. omega_n dt relative
    dt = fine.t[1] - fine.t[0]
    assert np.max(np.abs(fine.u)) == pytest.approx(coarse.u_max, rel=s.omega_n * dt)
    assert coarse.summary()["u_max"] == coarse.u_max


# --- Wrong answers that must not come back (issue "Reliability") ------------------


def test_a_record_that_starts_before_zero_is_simulated_from_its_first_sample():
    """The record's time origin is its own: shifting it shifts the response, nothing is lost."""
    record = R.records.load("p695:farfield:3:b").as_ground_acceleration()
    s = R.FlexibleStructure.from_dimensionless(1.5, 0.15, 10.0, 0.05)
    a = R.simulate(s, record)
    b = R.simulate(s, R.GroundAcceleration(record.t - 5.0, record.a))
    assert a.theta_max > 0.1 * s.alpha and not a.overturned
    assert b.theta_max == pytest.approx(a.theta_max, rel=1e-9)
    assert b.t_theta_max == pytest.approx(a.t_theta_max - 5.0, rel=1e-9)
    assert b.t[0] == pytest.approx(record.t[0] - 5.0) and b.t[-1] == pytest.approx(a.t[-1] - 5.0)
    assert [e.t for e in b.impacts] == pytest.approx([e.t - 5.0 for e in a.impacts], rel=1e-9)


def test_a_wavelet_that_starts_before_zero_is_refused():
    s = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    with pytest.raises(ValueError, match="starts before t = 0"):
        R.simulate(s, R.MPWavelet(0.5, 4.0, 1.0, 0.0, t0=0.1))


def test_an_initial_angle_past_overturning_has_overturned():
    block = R.RigidBlock.from_dimensionless(1.0, 0.2)
    r = R.simulate(block, None, t_end=5.0, initial=(0.0, 2.0, 0.0, 0.0))
    assert r.overturned and r.t_overturn == 0.0


def test_a_run_cut_while_falling_says_so():
    """Past the vertical through the pivot with the ground at rest: falling, not standing."""
    block = R.RigidBlock.from_dimensionless(1.0, 0.2)
    with pytest.warns(RuntimeWarning, match="falling"):
        r = R.simulate(block, None, t_end=0.5, initial=(0.0, 0.25, 0.0, 0.0))
    assert r.falling_at_end and not r.overturned and r.summary()["falling_at_end"]
    assert not R.simulate(block, None, t_end=0.5, initial=(0.0, 0.1, 0.0, 0.0)).falling_at_end


@pytest.mark.parametrize("strength", [1.0001, 1.01, 2.0])
def test_energy_residual_is_relative_to_the_energy_scale_of_the_run(strength):
    """A block barely lifted used to show a residual of 3000 (a tiny peak energy as the scale)."""
    block = R.RigidBlock.from_dimensionless(1.0, 0.15)
    r = R.simulate(block, R.RectangularPulse(strength * G * math.tan(0.15), 0.5))
    assert r.theta_max > 0 and r.energy_balance_residual < 1e-6


def test_a_large_energy_residual_is_reported():
    s = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    w = R.MPWavelet(0.9 * G * math.tan(0.15), 4.0, 1.0, 0.0)
    with pytest.warns(RuntimeWarning, match="energy balance does not close"):
        r = R.simulate(s, w, options=IntegratorOptions(rtol=0.05, atol=1e-3))
    assert r.energy_balance_residual > 1e-3 and r.warnings


def test_restitution_one_on_housner_gains_no_energy_by_round_off():
    block = R.RigidBlock.from_dimensionless(1.0, 0.15)
    r = R.simulate(block, None, t_end=20.0, initial=(0, 0.05, 0, 0), impact=ImpactLaw("restitution", 1.0))
    assert r.n_impacts >= 5 and not any(e.energy_gain for e in r.impacts)


@pytest.mark.parametrize(
    "options, message",
    [
        (dict(atol=10.0), "atol"),
        (dict(atol=0.0), "atol"),
        (dict(atol=math.nan), "atol"),
        (dict(max_steps=0), "max_steps"),
        (dict(rtol=1e-20), "rtol"),
        (dict(overturn_angle=4.0), "overturn_angle"),
    ],
)
def test_integrator_options_are_validated(options, message):
    with pytest.raises(ValueError, match=message):
        IntegratorOptions(**options)


def test_a_run_too_long_is_refused():
    s = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    with pytest.raises(ValueError, match="too long"):
        R.simulate(s, None, t_end=1e12)


def test_an_overturned_summary_shows_no_demand_number():
    """Issue "Fidelity": (pi/2)/alpha = 10.47 is not a demand; the summary says overturned."""
    block = R.RigidBlock.from_dimensionless(1.0, 0.2)
    r = R.simulate(block, R.RectangularPulse(3.0 * G * math.tan(0.2), 2.0))
    assert r.overturned and r.summary()["theta_max_over_alpha"] is None and r.summary()["overturned"]
    # the dataset says the same: no demand (NaN), overturned, theta_max the angle it reached
    attrs = r.to_dataset().attrs
    assert math.isnan(attrs["theta_max_over_alpha"]) and attrs["overturned"] == 1
    assert attrs["theta_max"] == pytest.approx(r.theta_max)


def test_a_step_limit_on_a_valid_input_says_which_scale_and_what_to_do():
    from rocking.options import IntegratorOptions

    stiff = R.FlexibleStructure.from_dimensionless(2.0, 0.15, 1e5, 0.05)
    pulse = R.MPWavelet(A=1.0, omega=6.0, gamma=2.0, phi=0.0)
    with pytest.raises(R.SimulationError, match=r"maximum number of steps") as caught:
        R.simulate(stiff, pulse, options=IntegratorOptions(max_steps=2000))
    message = str(caught.value)
    assert "1e+05 times faster than rocking" in message and "(p/omega_n)^2 = 1.0e-10" in message
    assert "rtol = 1e-05" in message and "max_steps" in message and "\n" not in message
    # and the advice is right: the rigid model runs, and rocks as the stiff structure does
    rigid = R.RigidBlock.from_dimensionless(2.0, 0.15, kind="point-mass")
    flexible = R.simulate(R.FlexibleStructure.from_dimensionless(2.0, 0.15, 1e3, 0.05), pulse)
    assert R.simulate(rigid, pulse).theta_max == pytest.approx(flexible.theta_max, rel=1e-3)

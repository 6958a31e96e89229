"""The free vibration in full contact, finished in closed form (docs: *Phases and transitions*).

Once the ground is at rest for good, the uplift margins show that the structure never lifts
again and no coordinate can beat its largest |value| so far, the engine computes the rest of a
run as x(t) = exp(A (t - t_s)) x(t_s) with the contact_matrix kernel's A. These tests check it
against the closed form of a damped oscillator and the SciPy reference, on even, uneven and
coarse output grids, for every model that has the kernels, and that it is not taken where the
certificate cannot hold.
"""

import math

import numpy as np
import pytest

import rocking as R
from rocking import IntegratorOptions
from rocking.testing.reference import reference_simulate

ALPHA = 0.15


def damped(t, u0, omega_n, zeta):
    """u(t) of u'' + 2 zeta omega_n u' + omega_n^2 u = 0 from (u0, 0) [m]."""
    omega_d = omega_n * math.sqrt(1 - zeta**2)
    decay = np.exp(-zeta * omega_n * t)
    return decay * u0 * (np.cos(omega_d * t) + zeta * omega_n / omega_d * np.sin(omega_d * t))


def structure(omega_n_over_p=10.0, zeta=0.05):
    return R.FlexibleStructure.from_dimensionless(1.0, ALPHA, omega_n_over_p, zeta)


@pytest.mark.parametrize(
    "grid",
    ["even", "uneven", "coarse"],
)
def test_a_free_vibration_in_contact_is_the_closed_form_on_any_grid(grid):
    """From u0 (a tenth of what lifts the structure) with the ground at rest: the closed-form
    finish takes over after the first steps, and u(t) is the damped oscillator's to 1e-9 of u0
    on an even grid, on uneven times with repeats, and on a grid of 2/p (long exp(A dt))."""
    s = structure()
    u0 = 0.1 * s.g * math.tan(ALPHA) / s.omega_n**2
    t_end = 30.0
    t = {
        "even": np.linspace(0.0, t_end, 3001),
        "uneven": np.sort(np.concatenate([np.random.default_rng(1).uniform(0, t_end, 500), [0.0, 3.0, 3.0, t_end]])),
        "coarse": np.arange(0.0, t_end + 1e-9, 2.0),
    }[grid]
    r = R.simulate(s, None, t_end=t_end, t_eval=t, initial=(u0, 0, 0, 0), options=IntegratorOptions(rtol=1e-11))
    assert r.n_uplifts == 0 and r.stats["t_free_contact"] is not None and r.stats["t_free_contact"] < 2.0
    np.testing.assert_allclose(r.u, damped(r.t, u0, s.omega_n, s.zeta), rtol=0, atol=1e-9 * u0)
    assert np.all(r.theta == 0)
    # the damping's work is what the energy lost: the balance closes
    np.testing.assert_allclose(r.damping_work, r.energy[0] - r.energy, rtol=0, atol=1e-9 * r.energy[0])
    assert r.u_max == pytest.approx(u0, rel=1e-12)


def test_the_finish_after_rocking_agrees_with_the_reference():
    """A wavelet that rocks the structure (impacts, then full contact): the output after the
    closed form took over agrees with the SciPy reference at rtol 1e-10 as closely as the
    integrated part before it (1e-6 of the structure's scales)."""
    s = structure(4.0)
    wavelet = R.MPWavelet.from_groups(s, 4.0, 0.3)
    t = np.linspace(0.0, 40.0, 2001)
    r = R.simulate(s, wavelet, t_end=40.0, t_eval=t, options=IntegratorOptions(rtol=1e-9))
    ref = reference_simulate(s, wavelet, t_end=40.0, t_eval=t, rtol=1e-10)
    t_switch = r.stats["t_free_contact"]
    assert r.n_impacts > 2 and t_switch is not None and t_switch < 20.0
    after = r.t > t_switch
    scale = s.g * math.tan(ALPHA) / s.omega_n**2
    assert np.max(np.abs(r.u[after] - ref.u[after])) < 1e-6 * scale
    assert np.max(np.abs(r.u - ref.u)) < 1e-6 * scale
    assert np.all(r.theta[after] == 0) and np.all(r.phase[after] == 0)
    assert r.theta_max == pytest.approx(ref.theta_max, rel=1e-6)


def test_a_block_that_never_lifts_finishes_when_the_pulse_ends():
    """The rigid block under a pulse below g tan(alpha): in closed form (at rest) from the first
    step after the pulse's end on."""
    block = R.RigidBlock.from_dimensionless(1.0, ALPHA)
    pulse = R.SinePulse(0.5 * block.g * math.tan(ALPHA), 4.0)
    r = R.simulate(block, pulse, t_end=100.0)
    pulse_end = 2 * math.pi / 4.0
    assert r.n_uplifts == 0 and pulse_end < r.stats["t_free_contact"] < pulse_end + 0.1  # the next step
    assert np.all(r.theta == 0) and r.t[-1] == 100.0
    assert r.stats["n_steps"] < 60  # the pulse's 40 steps and the start


def test_a_tower_finishes_in_closed_form_and_agrees_with_the_reference():
    """A three-mass tower displaced at rest: its modes in contact, in closed form after the first
    steps, against the SciPy reference at rtol 1e-10."""
    tower = R.MultiMassStructure(1.0, (4.0, 8.0, 12.0), (1e5, 8e4, 6e4), (4e7, 4e7, 4e7), 0.05)
    u0 = 1e-3 * tower.B
    initial = (u0, 0.5 * u0, 0.2 * u0, 0.0, 0.0, 0.0, 0.0, 0.0)
    t = np.linspace(0.0, 20.0, 801)
    r = R.simulate(tower, None, t_end=20.0, t_eval=t, initial=initial, options=IntegratorOptions(rtol=1e-10))
    ref = reference_simulate(tower, None, t_end=20.0, t_eval=t, initial=initial, rtol=1e-10)
    assert r.n_uplifts == 0 and r.stats["t_free_contact"] is not None
    np.testing.assert_allclose(r.u, ref.u, rtol=0, atol=1e-8 * u0)


def test_without_damping_the_free_vibration_is_integrated():
    """zeta = 0: the energy of the vibration never falls below that of its first peak, so no
    coordinate is ever bounded below its largest value with a margin; the run is integrated to
    its end, and still agrees with the closed form."""
    s = structure(zeta=0.0)
    u0 = 0.1 * s.g * math.tan(ALPHA) / s.omega_n**2
    r = R.simulate(s, None, t_end=10.0, initial=(u0, 0, 0, 0), options=IntegratorOptions(rtol=1e-10))
    assert r.stats["t_free_contact"] is None
    np.testing.assert_allclose(r.u, damped(r.t, u0, s.omega_n, 0.0), rtol=0, atol=1e-8 * u0)


def test_the_summary_reports_the_switch():
    s = structure()
    r = R.simulate(s, R.MPWavelet.from_groups(s, 2.0, 0.3), t_end=40.0)
    summary = r.summary()
    assert summary["t_free_contact"] == r.stats["t_free_contact"] and 0 < summary["t_free_contact"] < 40.0


def test_a_linear_oscillator_finishes_in_closed_form():
    """The linear oscillator has no guards: its free vibration is in closed form once its
    coordinate is bounded below its first peak, and is the damped oscillator's to 1e-9."""
    oscillator = R.LinearOscillator(omega_n=2 * math.pi, zeta=0.02)
    u0 = 0.01
    t = np.linspace(0.0, 20.0, 2001)
    r = R.simulate(
        oscillator, None, t_end=20.0, t_eval=t, initial=(u0, 0.0, 0.0, 0.0), options=IntegratorOptions(rtol=1e-11)
    )
    assert r.stats["t_free_contact"] is not None and r.stats["t_free_contact"] < 2.0
    np.testing.assert_allclose(r.u, damped(t, u0, oscillator.omega_n, oscillator.zeta), rtol=0, atol=1e-9 * u0)
    assert r.u_max == pytest.approx(u0, rel=1e-12)

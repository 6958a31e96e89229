"""The performance levers of issue 15, each pinned by what it must keep or give.

- The integrator is Dormand-Prince 8(5,3): on a smooth free vibration it takes the steps of an
  8th-order method (a 5th-order one needs several times more) and stays on the closed form.
- After a pulse has ended the step is no longer held at a fortieth of the pulse's period.
- A pulse is zero outside its support (the engine no longer calls its kernel there).
- simulate() builds its Event objects when Response.events is first read; they are the same
  objects as before, and a Response pickles before and after.
- A hidden dip of an uplift guard (a grazing uplift inside one step) is still found, at any
  tolerance, now that its search stops once the guard is bounded above 0.
- An extremum of a coordinate is located only where it can beat the largest value so far: the
  largest values still bound every point of a fine output grid.
- The step-size controller does not grow a step on an error estimate that passes near 0: few
  steps are rejected on the benchmark's cases.
"""

import math
import pickle

import numpy as np
import pytest

import rocking as R
from rocking import IntegratorOptions
from rocking._engine.encoder import H_MAX_CAP


def test_free_vibration_takes_the_steps_of_an_eighth_order_method_and_matches_the_closed_form():
    """Undamped free vibration u = u0 cos(omega t) over 50 periods at rtol 1e-10: DOP853 takes
    18 steps a period here; Dormand-Prince 5(4) took 153 (measured before the change)."""
    omega_n, u0, periods = 2 * math.pi, 0.01, 50
    oscillator = R.LinearOscillator(omega_n, 0.0)
    t = np.linspace(0, periods, 2001)
    r = R.simulate(
        oscillator,
        None,
        t_end=float(periods),
        t_eval=t,
        initial=(u0, 0.0, 0.0, 0.0),
        options=IntegratorOptions(rtol=1e-10),
    )
    np.testing.assert_allclose(r.u, u0 * np.cos(omega_n * t), rtol=0, atol=2e-8 * u0)
    assert r.stats["n_steps"] < 30 * periods


def test_the_step_is_not_held_at_the_pulse_limit_after_the_pulse():
    """A short sine pulse that does not lift the block, then a long free tail: the tail runs at the
    free-motion step limit (0.25 in tau), not at a fortieth of the pulse's period."""
    block = R.RigidBlock.from_dimensionless(1.0, 0.15, "point-mass")
    pulse = R.SinePulse(0.3 * block.g * math.tan(0.15), 8.0)  # omega/p = 8: the pulse limit is 0.02
    tail = 200.0
    r = R.simulate(block, pulse, t_end=2 * math.pi / 8 + tail, t_eval=np.array([0.0]))
    assert r.n_uplifts == 0
    assert r.stats["n_steps"] < 1.2 * tail / H_MAX_CAP + 200  # held at 0.02 it would be > 10,000


@pytest.mark.parametrize(
    "pulse",
    [
        R.MPWavelet(0.2, 3.0, 1.5, 0.4, 2.0),
        R.SinePulse(0.5, 3.0),
        R.CosinePulse(0.5, 3.0),
        R.RectangularPulse(0.5, 1.3),
    ],
)
def test_the_ground_acceleration_is_the_pulse_inside_its_support_and_zero_outside(pulse):
    oscillator = R.LinearOscillator(4.0, 0.05)
    t = np.linspace(0.0, 6.0, 1201)
    r = R.simulate(oscillator, pulse, t_end=6.0, t_eval=t)
    expected = pulse.acceleration(t)
    np.testing.assert_allclose(r.ground_acceleration, expected, rtol=1e-12, atol=1e-15)
    assert np.all(r.ground_acceleration[expected == 0.0] == 0.0)


def test_events_are_built_on_first_read_and_equal_to_an_eager_build():
    structure = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    wavelet = R.MPWavelet(0.9 * structure.g * math.tan(0.15), 4.0, 1.0, 0.0)
    r = R.simulate(structure, wavelet, t_end=40.0)
    assert "_deferred_events" in r.__dict__
    unread = pickle.loads(pickle.dumps(r))  # pickles before the events are built
    events = r.events
    assert events is r.events  # built once
    assert len(events) > 10 and [e.kind for e in events].count("impact") == r.n_impacts
    assert unread.events == events  # the same Event values either way
    assert pickle.loads(pickle.dumps(r)).events == events
    assert all(isinstance(e, R.Event) for e in events)


def test_an_excursion_that_starts_and_ends_inside_the_step_after_an_impact_is_found():
    """Found with the longer steps of DOP853: after an impact the next step (which starts on the
    impact guard's boundary) held a whole short rocking excursion and the start of the next one,
    so it ended with the guard positive and the impact between was missed (theta crossed 0 in
    phase -1 unseen, and the run went on to overturn without the return to contact). The SciPy
    reference at rtol 1e-10 has 24 impacts and 2 uplifts, overturning at t = 5.2095759 s."""
    p, alpha = 1.5, 0.15
    structure = R.FlexibleStructure.from_dimensionless(p, alpha, 2.0, 0.05)
    wavelet = R.MPWavelet(1.3 * 9.81 * math.tan(alpha) / p, 2.5 * p, 2.5, 1.2)
    r = R.simulate(structure, wavelet, impact="momentum")
    assert (r.n_impacts, r.n_uplifts, r.overturned) == (24, 2, True)
    assert r.t_overturn == pytest.approx(5.2095759, rel=2e-5)
    # theta keeps the sign of the phase while rocking (no crossing of 0 went unseen)
    rocking_phase = r.phase != 0
    assert np.all(r.theta[rocking_phase] * r.phase[rocking_phase] >= -1e-12)


def test_energy_and_ground_acceleration_are_computed_when_first_read():
    """simulate() leaves the energy and the ground acceleration on the output grid to the first
    read (one engine call for both); they are the energy kernels' values at the output states,
    and a Response pickles before they are computed."""
    from rocking import generated
    from rocking._engine.encoder import model_terms
    from rocking.generated import models as tables
    from rocking.simulate import _Deferred

    structure = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    wavelet = R.MPWavelet(0.9 * structure.g * math.tan(0.15), 4.0, 1.0, 0.0)
    r = R.simulate(structure, wavelet, t_end=40.0)
    assert isinstance(r.__dict__["_deferred_energy"], _Deferred)
    assert isinstance(r.__dict__["_deferred_ground_acceleration"], _Deferred)
    unread = pickle.loads(pickle.dumps(r))
    energy = r.energy
    assert energy is r.energy
    np.testing.assert_array_equal(unread.energy, energy)
    np.testing.assert_array_equal(unread.ground_acceleration, r.ground_acceleration)
    np.testing.assert_allclose(r.ground_acceleration, wavelet.acceleration(r.t), rtol=1e-12, atol=1e-15)

    terms = model_terms(structure)
    kernels = tables.MODELS["flexible"]["kernels"]
    rocking_energy, contact_energy, rest_energy = (
        generated.BUILDERS[kernels[role]]() for role in ("rocking_energy", "contact_energy", "rest_energy")
    )
    params = list(terms.params)
    scale, p = terms.length_scale, terms.p
    rest = float(rest_energy(params))
    expected = []
    for u, theta, u_dot, theta_dot, phase in zip(r.u, r.theta, r.u_dot, r.theta_dot, r.phase):
        x = [u / scale, theta, u_dot / (scale * p), theta_dot / p]
        terms_e = rocking_energy(x, float(phase), params) if phase else contact_energy(x, params)
        expected.append(float(np.sum(np.asarray(terms_e))) - rest)
    assert np.ptp(energy) > 0 and np.any(r.phase != 0)
    np.testing.assert_allclose(energy, np.array(expected) * structure.g * scale, rtol=1e-10, atol=1e-13)


@pytest.mark.parametrize("kind", ["point-mass", "rectangular"])
@pytest.mark.parametrize("rtol", [1e-3, 1e-6, 1e-9])
def test_a_grazing_uplift_inside_one_step_is_found_and_a_near_miss_is_not(kind, rtol):
    """A rigid block lifts iff |ug''| exceeds g tan(alpha). A sine pulse 1e-6 above that dips the
    uplift guards below 0 for about 1e-3 of its half period, inside one of the 40 steps a period:
    both corners lift; 1e-6 below, neither does (the dip search must then reach the minimum)."""
    alpha, omega = 0.15, 8.0
    block = R.RigidBlock.from_dimensionless(1.0, alpha, kind)
    options = IntegratorOptions(rtol=rtol)
    uplifts = [
        R.simulate(block, R.SinePulse(ratio * block.g * math.tan(alpha), omega), t_end=3.0, options=options).n_uplifts
        for ratio in (1 + 1e-6, 1 - 1e-6)
    ]
    assert uplifts == [2, 0]


def test_the_flexible_uplift_threshold_does_not_depend_on_the_tolerance():
    """The sine pulse amplitude at which the flexible structure first lifts, bisected at rtol
    1e-10, decides lift / no lift 1e-4 to either side at every tolerance (where the steps, and so
    where the guard's minimum falls inside them, differ)."""
    alpha = 0.15
    structure = R.FlexibleStructure.from_dimensionless(1.0, alpha, 10.0, 0.05)

    def lifts(ratio, rtol):
        pulse = R.SinePulse(ratio * structure.g * math.tan(alpha), 3.0)
        return R.simulate(structure, pulse, t_end=6.0, options=IntegratorOptions(rtol=rtol)).n_uplifts > 0

    low, high = 0.5, 1.0
    assert lifts(high, 1e-10) and not lifts(low, 1e-10)
    while high - low > 1e-7:
        middle = 0.5 * (low + high)
        low, high = (low, middle) if lifts(middle, 1e-10) else (middle, high)
    for rtol in (1e-3, 1e-4, 1e-6, 1e-8):
        assert lifts(high * (1 + 1e-4), rtol) and not lifts(low * (1 - 1e-4), rtol), rtol


@pytest.mark.parametrize("omega_n_over_p", [4.0, 24.0, None])
def test_the_largest_values_bound_a_fine_output_grid(omega_n_over_p):
    """theta_max and u_max are at least the largest |theta|, |u| on a grid of 1e-4/p and exceed
    it by less than its resolution allows (the peaks between its points)."""
    alpha = 0.15
    if omega_n_over_p is None:
        structure = R.RigidBlock.from_dimensionless(1.0, alpha)
    else:
        structure = R.FlexibleStructure.from_dimensionless(1.0, alpha, omega_n_over_p, 0.05)
    wavelet = R.MPWavelet.from_groups(structure, 4.0, 0.9)
    t = np.linspace(0.0, 40.0, 400_001)
    r = R.simulate(structure, wavelet, t_end=40.0, t_eval=t)
    grid_theta = np.max(np.abs(r.theta))
    assert r.n_impacts > 5 and grid_theta <= r.theta_max <= grid_theta * (1 + 1e-6)
    if omega_n_over_p is not None:
        grid_u = np.max(np.abs(r.u))
        assert grid_u <= r.u_max <= grid_u * (1 + 1e-5)


def test_few_steps_are_rejected():
    """bench_simulate.py's cases of omega_n/p = 10 and 24 under the strong wavelet: 14 % of the
    attempted steps were rejected when a step grew on an error estimate near 0; 6 % now."""
    attempted = rejected = 0
    for omega_n_over_p in (10.0, 24.0):
        structure = R.FlexibleStructure.from_dimensionless(1.0, 0.15, omega_n_over_p, 0.05)
        for omega_over_p in (4.0, 6.0):
            wavelet = R.MPWavelet.from_groups(structure, omega_over_p, 0.9)
            stats = R.simulate(structure, wavelet, t_end=40.0).stats
            attempted += stats["n_steps"] + stats["n_rejected_steps"]
            rejected += stats["n_rejected_steps"]
    assert rejected < 0.09 * attempted

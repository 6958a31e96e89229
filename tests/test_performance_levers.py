"""The performance levers of issue 15, each pinned by what it must keep or give.

- The integrator is Dormand-Prince 8(5,3): on a smooth free vibration it takes the steps of an
  8th-order method (a 5th-order one needs several times more) and stays on the closed form.
- After a pulse has ended the step is no longer held at a fortieth of the pulse's period.
- A pulse is zero outside its support (the engine no longer calls its kernel there).
- simulate() builds its Event objects when Response.events is first read; they are the same
  objects as before, and a Response pickles before and after.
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

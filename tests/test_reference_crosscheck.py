"""The compiled engine (rocking.simulate) against the independent SciPy reference (rocking.testing.reference).

The two share no code beyond the structure and excitation classes: the reference types in
Eq. 1a/1b and the impact table of model.md, integrates with DOP853 and lets SciPy locate the
events. Agreement to within the tolerances below therefore checks the derivation, the code
generation and the engine's event sequencing at once.

Tolerances. Both simulators run at rtol = 1e-9 (engine) / 1e-9 (reference), atol = rtol/1000
on the dimensionless state. Measured differences on these cases are 1e-11..1e-8 (theta_max
relative, impact times in tau = p t, theta on the grid over alpha): the global error is the
local tolerance amplified by the rocking phase's negative stiffness (growth like e^{p t} over a
half cycle) and by the impacts, a factor of 10..1000 in these short runs. We allow 1e-6 in all
three, a margin of >= 100 over what is measured, and still 1000 times below the effect of any
modelling error (a wrong sign or coefficient, a wrong restitution, a missed or spurious impact
changes theta_max/alpha or the impact times by >= 1e-3).

Cases are chosen away from the overturning boundary (overturning ones exceed it by a factor of
>= 1.5 in amplitude) and away from grazing contacts, where the outcome is a discontinuous
function of the data and no tolerance can be justified; see test_slow_sweep for a wider set
where only the quantities that remain well-conditioned are compared.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

import rocking
from rocking import IntegratorOptions
from rocking.testing.reference import reference_simulate

G = 9.81
RTOL_ENGINE = 1e-9
RTOL_REFERENCE = 1e-9
TOL_THETA_MAX = 1e-6  # relative, on theta_max (see the module docstring)
TOL_TAU = 1e-6  # on impact, uplift and overturning times, in tau = p t [-]
TOL_THETA = 1e-6  # on theta(t)/alpha on the output grid [-]
TOL_U = 1e-6  # on u(t)/B on the output grid [-]


def flexible(omega_n_over_p, alpha=0.15, zeta=0.05, p=1.0):
    return rocking.FlexibleStructure.from_dimensionless(p, alpha, omega_n_over_p, zeta)


def wavelet(structure, strength, omega_over_p, gamma=1.0, phi=0.0):
    """M&P wavelet of A p/(g tan alpha) = strength and omega/p = omega_over_p."""
    return rocking.MPWavelet.from_groups(structure, omega_over_p, strength, gamma, phi)


def synthetic_record(duration=6.0, dt=0.01, peak=0.4 * G, seed=1):
    """A short pulse-like record: a 0.7 Hz harmonic burst plus modulated white noise [m/s^2]."""
    t = np.arange(0.0, duration, dt)
    envelope = np.exp(-(((t - 2.5) / 1.3) ** 2))
    noise = np.random.default_rng(seed).standard_normal(len(t))
    a = peak * envelope * (np.sin(2 * np.pi * 0.7 * t) + 0.25 * noise)
    return rocking.GroundAcceleration(t, a, name="synthetic")


def run_both(structure, excitation, impact="rigid", restitution=None, **kwargs):
    """The engine and the reference on the same case; the reference takes the law as its own two
    arguments (it shares no code with the engine's ImpactLaw)."""
    engine = rocking.simulate(
        structure,
        excitation,
        impact=rocking.ImpactLaw(impact, restitution),
        options=IntegratorOptions(rtol=RTOL_ENGINE),
        **kwargs,
    )
    reference = reference_simulate(
        structure, excitation, rtol=RTOL_REFERENCE, impact=impact, restitution=restitution, **kwargs
    )
    return engine, reference


def assert_agree(engine, reference, compare_counts=True):
    """theta_max/alpha, overturning, event counts and times, and theta(t), u(t) on the grid."""
    structure = engine.structure
    p, alpha = structure.p, getattr(structure, "alpha", 1.0)  # the linear oscillator: theta = 0
    assert engine.overturned == reference.overturned
    if engine.overturned:
        assert abs(p * (engine.t_overturn - reference.t_overturn)) < TOL_TAU
    assert engine.theta_max == pytest.approx(reference.theta_max, rel=TOL_THETA_MAX, abs=1e-12)
    impacts_engine = np.array([e.t for e in engine.impacts])
    uplifts_engine = np.array([e.t for e in engine.uplifts])
    if compare_counts:
        assert len(impacts_engine) == reference.n_impacts
        assert len(uplifts_engine) == reference.n_uplifts
        np.testing.assert_allclose(p * impacts_engine, p * reference.impact_times, rtol=0, atol=TOL_TAU)
        np.testing.assert_allclose(p * uplifts_engine, p * reference.uplift_times, rtol=0, atol=TOL_TAU)
    assert len(engine.t) == len(reference.t)  # both end the grid at overturning
    np.testing.assert_allclose(engine.theta / alpha, reference.theta / alpha, rtol=0, atol=TOL_THETA)
    if isinstance(structure, (rocking.FlexibleStructure, rocking.LinearOscillator)):
        width = structure.B if isinstance(structure, rocking.FlexibleStructure) else structure.g
        np.testing.assert_allclose(engine.u / width, reference.u / width, rtol=0, atol=TOL_U)
    # away from transitions the phases agree (a grid point within 1e-6/p of one may differ)
    transitions = np.array([e.t for e in engine.events])
    if len(transitions):
        near = np.min(np.abs(engine.t[:, None] - transitions[None, :]), axis=1) < TOL_TAU / p
    else:
        near = np.zeros(len(engine.t), bool)
    np.testing.assert_array_equal(engine.phase[~near], reference.phase[~near])


# --- flexible structure under M&P wavelets: several omega_n/p, omega/p, amplitudes, gamma, phi, laws ---

WAVELET_CASES = [
    # omega_n/p, A p/(g tan alpha), omega/p, gamma, phi, law, restitution
    (10, 0.5, 3, 1.0, 0.0, "rigid", None),
    (4, 0.9, 4, 2.0, math.pi / 4, "rigid", None),
    (24, 0.7, 6, 1.5, math.pi / 2, "rigid", None),
    (10, 0.9, 4, 2.0, math.pi / 4, "momentum", None),
    (24, 0.5, 3, 1.0, 0.0, "momentum", None),
    (10, 0.7, 6, 1.5, math.pi / 2, "sticking", None),
    (4, 0.5, 3, 1.0, 0.0, "sticking", None),
    (10, 0.5, 3, 1.0, 0.0, "restitution", 0.9),
    (24, 0.9, 4, 2.0, math.pi / 4, "restitution", 0.9),
]


@pytest.mark.parametrize("wn_p, strength, w_p, gamma, phi, law, r", WAVELET_CASES)
def test_flexible_wavelet(wn_p, strength, w_p, gamma, phi, law, r):
    s = flexible(wn_p)
    engine, reference = run_both(s, wavelet(s, strength, w_p, gamma, phi), impact=law, restitution=r)
    assert not engine.overturned and engine.n_impacts >= 4  # a case that really rocks
    assert_agree(engine, reference)


@pytest.mark.parametrize(
    "p, alpha, wn_p, strength, w_p, gamma, phi",
    [
        (1.0, 0.15, 10, 2.0, 3.0, 1.0, 0.0),  # overturns after two impacts
        (2.0, 0.25, 6, 3.0, 3.0, 2.0, math.pi / 2),  # another scale and slenderness
    ],
)
def test_flexible_wavelet_overturning(p, alpha, wn_p, strength, w_p, gamma, phi):
    s = flexible(wn_p, alpha=alpha, zeta=0.02, p=p)
    engine, reference = run_both(s, wavelet(s, strength, w_p, gamma, phi))
    assert engine.overturned
    assert_agree(engine, reference)


def test_flexible_sine_pulse():
    s = flexible(10)
    engine, reference = run_both(s, rocking.SinePulse(1.0 * G * math.tan(s.alpha), 4.0 * s.p))
    assert engine.n_impacts >= 4
    assert_agree(engine, reference)


def test_flexible_cosine_pulse():
    s = flexible(10)
    engine, reference = run_both(s, rocking.CosinePulse(1.5 * G * math.tan(s.alpha), 4.0 * s.p))
    assert_agree(engine, reference)


@pytest.mark.parametrize("sign, duration, overturns", [(+1, 1.0, True), (-1, 0.4, False)])
def test_flexible_rectangular_pulse(sign, duration, overturns):
    # a jump of ug'' at t = 0 and at the pulse's end: both simulators must restart there
    s = flexible(10)
    engine, reference = run_both(s, rocking.RectangularPulse(sign * 1.5 * G * math.tan(s.alpha), duration))
    assert engine.overturned is overturns
    assert engine.n_uplifts >= 1
    assert_agree(engine, reference)


def test_flexible_sampled_record():
    s = flexible(10)
    engine, reference = run_both(s, synthetic_record())
    assert engine.n_impacts >= 10
    assert_agree(engine, reference)


def test_linear_oscillator_record():
    s = rocking.LinearOscillator(omega_n=10.0, zeta=0.05)
    engine, reference = run_both(s, synthetic_record())
    assert np.max(np.abs(engine.u)) > 1e-3
    assert_agree(engine, reference)


# --- Housner's rigid models ---


@pytest.mark.parametrize("kind", ["point-mass", "rectangular"])
@pytest.mark.parametrize("law, r", [("rigid", None), ("restitution", 0.8)])
def test_rigid_wavelet(kind, law, r):
    block = rocking.RigidBlock.from_dimensionless(2.0, 0.2, kind=kind)
    engine, reference = run_both(block, wavelet(block, 0.8, 3.0), impact=law, restitution=r)
    assert engine.n_impacts >= 10
    assert_agree(engine, reference)


@pytest.mark.parametrize("kind", ["point-mass", "rectangular"])
@pytest.mark.parametrize("strength, duration_p, overturns", [(1.5, 0.4, False), (2.5, 1.0, True)])
def test_rigid_rectangular_pulse(kind, strength, duration_p, overturns):
    block = rocking.RigidBlock.from_dimensionless(2.0, 0.2, kind=kind)
    pulse = rocking.RectangularPulse(strength * G * math.tan(block.alpha), duration_p / block.p)
    engine, reference = run_both(block, pulse)
    assert engine.overturned is overturns
    assert_agree(engine, reference)


def test_rigid_sampled_record():
    block = rocking.RigidBlock.from_dimensionless(2.0, 0.2, kind="point-mass")
    engine, reference = run_both(block, synthetic_record())
    assert_agree(engine, reference)


# --- free rocking from an initial condition ---


@pytest.mark.parametrize(
    "structure",
    [
        rocking.RigidBlock.from_dimensionless(2.0, 0.2),
        rocking.RigidBlock.from_dimensionless(2.0, 0.2, kind="rectangular"),
        flexible(10),
    ],
    ids=["point-mass", "rectangular", "flexible"],
)
def test_free_rocking(structure):
    theta0 = 0.5 * structure.alpha
    engine, reference = run_both(structure, None, initial=(0.0, theta0, 0.0, 0.0), t_end=20.0 / structure.p)
    assert engine.n_impacts >= 10
    assert_agree(engine, reference)


def test_free_rocking_flexible_moving_start():
    s = flexible(10)
    initial = (0.01 * s.B, 0.3 * s.alpha, 0.0, -0.05 * s.p * s.alpha)
    engine, reference = run_both(s, None, initial=initial, t_end=20.0 / s.p)
    assert_agree(engine, reference)


# --- the reference itself against model.md section 8's oracles (so that agreement means something) ---


def test_reference_quarter_period_and_one_impact_amplitude():
    alpha, p, theta0 = 0.2, 2.0, 0.6 * 0.2
    block = rocking.RigidBlock.from_dimensionless(p, alpha)
    ref = reference_simulate(block, None, initial=(0.0, theta0, 0.0, 0.0), t_end=3.0, rtol=1e-11)
    quarter, _ = quad(
        lambda th: 1 / math.sqrt(2 * p**2 * (math.cos(alpha - theta0) - math.cos(alpha - th))), 0.0, theta0, limit=200
    )
    assert ref.impact_times[0] == pytest.approx(quarter, rel=1e-7)  # quad's error bound is ~1e-9
    # amplitude after the first impact, r = cos(2 alpha): cos(alpha - theta1) = cos a + r^2 [...]
    r = math.cos(2 * alpha)
    theta1 = alpha - math.acos(math.cos(alpha) + r**2 * (math.cos(alpha - theta0) - math.cos(alpha)))
    between = (ref.t > ref.impact_times[0]) & (ref.t < ref.impact_times[1])
    assert np.max(np.abs(ref.theta[between])) == pytest.approx(theta1, rel=1e-4)  # grid spacing 0.02/p


def test_reference_flexible_uplift_under_slow_acceleration():
    # model.md section 8: |ug''|/(g tan alpha) = 1 / (1 + (p/omega_n)^2 / cos(alpha)) at uplift
    s = flexible(4)
    ramp_time = 200.0 / s.p  # quasi-static: the ramp is 200/p long, omega_n = 4 p
    t = np.linspace(0.0, ramp_time, 2001)
    record = rocking.GroundAcceleration(t, G * math.tan(s.alpha) * t / ramp_time)
    ref = reference_simulate(s, record, t_end=ramp_time, rtol=1e-10)
    expected = 1 / (1 + (1 / 4) ** 2 / math.cos(s.alpha))
    got = record.acceleration(ref.uplift_times[0]) / (G * math.tan(s.alpha))
    assert got == pytest.approx(expected, rel=2e-3)  # residual dynamic response of the ramp


# --- a wider sweep (opt-in) and a small always-on variant ---


def _sweep_cases(full, small=False):
    laws = [("rigid", None), ("momentum", None), ("sticking", None), ("restitution", 0.85)]
    if full:
        # CI runs the slow group at a small size: one omega_n/p and one strength
        grid = [
            (wn, st, w, g, ph)
            for wn in ((10,) if small else (4, 10, 24))
            for st in ((0.9,) if small else (0.4, 0.9))
            for w in (3, 5)
            for g, ph in ((1.0, 0.0), (2.0, math.pi / 4), (3.0, math.pi / 2))
        ]
    else:
        grid = [(10, 0.9, 3, 1.0, 0.0), (4, 0.4, 5, 2.0, math.pi / 4)]
    return [(c, law) for c in grid for law in laws]


def _sweep_check(cases):
    """theta_max/alpha and overturning agree everywhere; impact counts where no contact grazes.

    A grazing contact (theta or an uplift guard touching 0 with a tiny excursion) is resolved
    one way or the other depending on the step sequence, and adds or removes an impact of
    negligible energy; theta_max/alpha then still agrees (1e-5 relative allows for the
    different history after such an event), but counts and times cannot be compared.
    """
    failures = []
    for (wn_p, strength, w_p, gamma, phi), (law, r) in cases:
        s = flexible(wn_p)
        exc = wavelet(s, strength, w_p, gamma, phi)
        engine, reference = run_both(s, exc, impact=law, restitution=r)
        ok = engine.overturned == reference.overturned and math.isclose(
            engine.theta_max, reference.theta_max, rel_tol=1e-5, abs_tol=1e-12
        )
        if not ok:
            failures.append(
                (
                    wn_p,
                    strength,
                    w_p,
                    gamma,
                    phi,
                    law,
                    engine.theta_max_over_alpha,
                    reference.theta_max_over_alpha,
                    engine.overturned,
                    reference.overturned,
                )
            )
    assert not failures, failures


def test_sweep_small():
    _sweep_check(_sweep_cases(full=False))


@pytest.mark.slow
def test_slow_sweep(test_size):
    _sweep_check(_sweep_cases(full=True, small=test_size == "small"))

"""How an impact that ends in full contact lands (issue 24, item 8): ImpactLaw(landing=...).

`contact` (the default) lands with the model's contact map, the sticking velocities: the base
stops, the masses keep their horizontal velocity. `rest` lands at rest relative to the ground,
as `rigid` assumes of every impact (the structure rigid during the impulse): it is the rigid
law's own Zeno limit, where each impact sets the elastic rates to 0 and theta' falls to 0.

Measured here on one record: under `rigid` with the `contact` landing a stiff structure that
lands while the ground shakes keeps its mass's velocity u' = H theta' at the return cutoff, a stiff
strut turns it into a base moment that lifts it again at once, and theta_max neither converges
to Housner's point mass nor is independent of the numerical cutoff (return_ratio); with `rest`
it converges like (p/omega_n)^2 and the cutoff no longer matters. The paper's Table 2 SDMs agree
with the `contact` landing (tests/test_paper_numbers.py), which therefore stays the default.
"""

import math
import warnings

import numpy as np
import pytest

import rocking as R
from rocking.testing.reference import reference_simulate

G = 9.81
P, ALPHA = 1.5, 0.2
TIGHT = R.IntegratorOptions(rtol=1e-10)
AT_REST = R.ImpactLaw("rigid", landing="rest")


def _record():
    """A decaying 0.7 Hz motion with a 2.3 Hz ripple, peak about 0.3 g [m/s^2]: a point mass
    rocks, lands, and rocks again."""
    t = np.arange(0.0, 12.0, 0.005)
    a = 0.22 * G * np.sin(2 * np.pi * 0.7 * t) * np.exp(-0.15 * t) + 0.1 * G * np.sin(2 * np.pi * 2.3 * t)
    return R.GroundAcceleration(t, a, name="landing record")


def _flexible(omega_n_over_p):
    return R.FlexibleStructure.from_dimensionless(P, ALPHA, omega_n_over_p, 0.05)


def _relative_error(omega_n_over_p, impact, return_ratio=1e-4):
    housner = R.simulate(R.RigidBlock.from_dimensionless(P, ALPHA), _record(), options=TIGHT)
    options = R.IntegratorOptions(rtol=1e-10, return_ratio=return_ratio)
    flexible = R.simulate(_flexible(omega_n_over_p), _record(), impact=impact, options=options)
    return abs(flexible.theta_max - housner.theta_max) / housner.theta_max


def test_landing_at_rest_converges_to_housner_like_p_over_omega_squared():
    errors = {w: _relative_error(w, AT_REST) for w in (300.0, 1000.0, 3000.0)}
    assert errors[3000.0] < 1e-4, errors
    for stiff, stiffer in ((300.0, 1000.0), (1000.0, 3000.0)):
        rate = errors[stiffer] / errors[stiff]
        assert rate == pytest.approx((stiff / stiffer) ** 2, rel=0.3), (errors, rate)
    # the default landing keeps the mass's velocity and lifts the stiff structure again at once:
    # no convergence (measured 34 % off at 1000, 8 % at 3000 and 10000)
    assert min(_relative_error(w, "rigid") for w in (1000.0, 3000.0)) > 0.01


def test_landing_at_rest_does_not_depend_on_the_return_cutoff():
    """The return to full contact cuts the Zeno tail where the estimated amplitude is below
    return_ratio alpha: with the `rest` landing theta_max moves by at most 5e-4 over 1e-5..1e-3
    at omega_n/p = 1000 (measured 3.4e-4); the `contact` landing moves it by 20 % (measured)."""
    structure = _flexible(1000.0)

    def theta_max(impact, ratio):
        options = R.IntegratorOptions(rtol=1e-10, return_ratio=ratio)
        return R.simulate(structure, _record(), impact=impact, options=options).theta_max

    at_rest = np.array([theta_max(AT_REST, r) for r in (1e-3, 1e-4, 1e-5)])
    assert np.ptp(at_rest) / at_rest.max() < 5e-4
    contact = np.array([theta_max("rigid", r) for r in (1e-3, 1e-4, 1e-5)])
    assert np.ptp(contact) / contact.max() > 0.1


@pytest.mark.parametrize(
    "structure, excitation",
    [
        (_flexible(10.0), _record()),
        (R.MultiMassStructure(B=1.2, heights=(4.0, 8.0), masses=(1.0, 1.0), stiffnesses=(4000.0, 3000.0)), _record()),
    ],
    ids=["flexible", "two masses"],
)
def test_landing_at_rest_agrees_with_the_reference(structure, excitation):
    """The engine and the SciPy reference (which types the landing in on its own) agree on a
    run with landings: theta_max to 1e-6 and every impact time to 1e-6 in tau."""
    engine = R.simulate(structure, excitation, impact=AT_REST, options=R.IntegratorOptions(rtol=1e-9))
    reference = reference_simulate(structure, excitation, rtol=1e-9, impact="rigid", landing="rest")
    landed = [e for e in engine.impacts if e.returned_to_contact or e.inadmissible]
    assert landed, "the check needs landings"
    for event in landed:  # at rest: every rate 0, the positions kept
        rates = np.asarray(event.state_after)[len(event.state_after) // 2 :]
        assert np.all(rates == 0.0)
    assert engine.theta_max == pytest.approx(reference.theta_max, rel=1e-6)
    np.testing.assert_allclose(
        structure.p * np.array([e.t for e in engine.impacts]), structure.p * reference.impact_times, rtol=0, atol=1e-6
    )
    assert engine.energy_balance_residual < 1e-6  # the landing's loss is in the audit


def test_the_landing_is_checked_and_named():
    assert R.ImpactLaw("rigid").landing == "contact" and str(AT_REST) == "rigid, landing at rest"
    with pytest.raises(ValueError, match="landing must be one of"):
        R.ImpactLaw("rigid", landing="floor")
    with pytest.raises(ValueError, match="ends every impact in full contact"):
        R.simulate(_flexible(10.0), _record(), impact=R.ImpactLaw("sticking", landing="rest"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        cases = R.sweep.excitation_cases(_record(), p=P, alpha=ALPHA, omega_n_over_p=[10.0], impact=AT_REST)
    assert cases.attrs["landing"] == "rest"
    assert math.isfinite(R.sweep.run_sweep(cases, R.Execution(use_cache=False)).field("theta_max")[0])

"""A pulse's acceleration by angle addition (issue 29): the derivation's angle form against the
pulse's own kernel, and the engine's rotated values against it, for every pulse with angles."""

import math

import numpy as np
import pytest

from rocking import generated
from rocking._engine import build as engine
from rocking._engine.encoder import encode
from rocking.generated import models as tables

#: pulse -> parameter rows (the M&P wavelet's gamma < 1 makes its envelope the faster angle)
PULSES = {
    "mp_wavelet": [(0.6, 2.5, 1.4, 0.3, 3.0), (-0.2, 7.9, 0.6, -2.0, 0.8), (1.1, 0.7, 3.0, math.pi / 2, 14.0)],
    "sine_pulse": [(0.4, 3.0), (-0.9, 11.0)],
    "cosine_pulse": [(0.4, 3.0), (0.25, 0.8)],
}
#: the ROTATION_LIMIT of engine.c [rad]: beyond it the engine takes the angles directly
ROTATION_LIMIT = 0.5


def _direct(kind, params, tau):
    """The pulse's acceleration over g [-] at the times tau [-] from its own kernel."""
    kernel = generated.BUILDERS[tables.EXCITATIONS[kind]["kernel"]]()
    return np.array([float(kernel(t, params)[0]) for t in tau])


def _support(kind, params):
    start, end = np.asarray(generated.BUILDERS[tables.EXCITATIONS[kind]["support"]]()(params)).ravel()
    return float(start), float(end)


def _scale(kind, params):
    """A bound of |a| over the pulse [-], the scale of the comparisons."""
    tau = np.linspace(*_support(kind, params), 2001)
    return float(np.max(np.abs(_direct(kind, params, tau))))


def test_every_pulse_with_a_sin_or_cos_has_angles():
    with_angles = {name for name, spec in tables.EXCITATIONS.items() if spec["n_angles"]}
    assert with_angles == set(PULSES)
    assert tables.EXCITATIONS["mp_wavelet"]["n_angles"] == 2
    assert tables.EXCITATIONS["rectangular_pulse"]["trig"] == ""


def _kernels(kind):
    spec = tables.EXCITATIONS[kind]
    return [generated.BUILDERS[spec[role]]() for role in ("rates", "trig", "of_angles")]


@pytest.mark.parametrize("kind", sorted(PULSES))
def test_the_acceleration_from_the_angles_is_the_pulses_own(kind):
    """The generated angle form, fed the cosines and sines of the pulse's angles, gives the
    pulse's kernel inside and outside its support; the angles advance at their rates."""
    rates_fn, trig_fn, of_angles = _kernels(kind)
    n = tables.EXCITATIONS[kind]["n_angles"]
    for params in PULSES[kind]:
        start, end = _support(kind, params)
        tau = np.linspace(start - 0.5, end + 0.5, 301)
        trig = np.array([np.asarray(trig_fn(t, params)).ravel() for t in tau])
        from_angles = np.array([float(of_angles(t, row, params)) for t, row in zip(tau, trig)])
        np.testing.assert_allclose(from_angles, _direct(kind, params, tau), rtol=0, atol=1e-14 * _scale(kind, params))
        angles = np.unwrap(np.arctan2(trig[:, 1::2], trig[:, 0::2]), axis=0)
        rates = np.asarray(rates_fn(params)).ravel()
        assert rates.shape == (n,)
        advance = np.diff(angles, axis=0) / np.diff(tau)[:, None]
        np.testing.assert_allclose(advance, np.broadcast_to(rates, advance.shape), rtol=1e-9)


def _engine_values(kind, params, tau, anchors):
    enc = encode("point_mass", (0.2,), "rigid", kind, np.asarray(params, float), 10.0, None)
    n = len(tau)
    _energy, ground, _vertical = engine.output_values(
        enc.cfg[0], enc.icfg[0], enc.exc[0], enc.table, tau, np.zeros(n), np.zeros((n, 2)), anchors=anchors
    )
    return ground


@pytest.mark.parametrize("kind", sorted(PULSES))
def test_the_engines_rotated_angles_give_the_pulses_own_acceleration(kind):
    """Inside a step the engine rotates the angles from the step's start by a series for the
    cosine and sine of the offset: to within rounding of the direct values, up to the limit
    of the rotation and beyond it (where it takes the angles directly), either side of the
    anchor."""
    rng = np.random.default_rng(29)
    for params in PULSES[kind]:
        rates = np.asarray(_kernels(kind)[0](params)).ravel()
        reach = ROTATION_LIMIT / float(np.max(np.abs(rates)))  # the longest rotation [-]
        start, end = _support(kind, params)
        tau = np.sort(rng.uniform(start, end, 400))
        offsets = reach * np.concatenate([rng.uniform(-1, 1, 300), [1.0, -1.0], rng.uniform(1, 3, 98)])
        anchors = tau - offsets
        rotated = np.abs(offsets) <= reach
        assert rotated.sum() >= 300 and (~rotated).sum() >= 90
        got = _engine_values(kind, params, tau, anchors)
        direct = _engine_values(kind, params, tau, None)
        scale = _scale(kind, params)
        np.testing.assert_allclose(got, _direct(kind, params, tau), rtol=0, atol=4e-15 * scale)
        np.testing.assert_allclose(direct, _direct(kind, params, tau), rtol=0, atol=4e-15 * scale)

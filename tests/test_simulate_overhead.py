"""The Python around the engine in simulate() (issue 15, W1): what it caches and defers, pinned.

- model terms and the output plan are derived once per structure object, never reused for
  another structure (other parameters, a replaced copy, an id reused after collection);
- the cached one-case checks and pulse extents raise again for bad input;
- encode() gives a case the same row whether it is encoded alone or among many;
- the default output grid is np.linspace's, bit for bit;
- the deferred columns of a Response are exactly the eager formulas on the engine's rows, are
  built once, and a Response pickles before and after they are read.
"""

import dataclasses
import gc
import math
import pickle

import numpy as np
import pytest

import rocking as R
from rocking import ImpactLaw, IntegratorOptions
from rocking._engine import build as engine
from rocking._engine import layout as L
from rocking._engine import memo
from rocking._engine.encoder import encode, excitation_terms, model_terms
from rocking.simulate import _plan, _uniform_grid


def _fresh_terms(structure):
    return model_terms.__wrapped__(structure)


def test_model_terms_are_not_reused_for_another_structure():
    a = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    b = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 24.0, 0.05)
    assert model_terms(a) is model_terms(a)  # cached per object
    assert model_terms(a) == _fresh_terms(a) and model_terms(b) == _fresh_terms(b)
    assert model_terms(a).params != model_terms(b).params
    c = dataclasses.replace(a, zeta=0.1)
    assert model_terms(c).params == (a.alpha, a.omega_n_over_p, 0.1)
    assert model_terms(a).params[2] == 0.05
    # the sign of a zero damping ratio is kept (an equality-keyed cache would mix 0.0 and -0.0)
    for zeta in (0.0, -0.0):
        s = R.FlexibleStructure(2.0, 0.3, 12.0, zeta)
        assert math.copysign(1.0, model_terms(s).params[2]) == math.copysign(1.0, zeta)
    block = R.RigidBlock.from_dimensionless(2.0, 0.2, "rectangular")
    assert model_terms(block) == _fresh_terms(block)
    assert _plan(block).terms is model_terms(block)


def test_an_id_reused_after_collection_never_hits_an_old_entry():
    """Structures made and dropped in turn mostly reuse one id: each must get its own terms."""
    ids = set()
    for k in range(200):
        s = R.FlexibleStructure(1.0 + k, 0.2, 5.0 + k, 0.01 * (k % 50))
        ids.add(id(s))
        assert model_terms(s).params == (s.alpha, s.omega_n_over_p, s.zeta)
        plan = _plan(s)
        assert plan.terms.params == model_terms(s).params and plan.alpha == s.alpha
        assert plan.columns.scale == s.R0 and plan.columns.p == s.p
        del s, plan
    assert len(ids) < 200  # the test exercised reuse


def test_entries_are_dropped_with_their_structure():
    gc.collect()
    before = _plan.cache_size()
    structures = [R.RigidBlock(1.0 + k, 0.3) for k in range(5)]
    for s in structures:
        _plan(s)
    assert _plan.cache_size() == before + 5
    del structures, s
    gc.collect()
    assert _plan.cache_size() == before


def test_per_object_derives_again_what_takes_no_weak_reference():
    calls = []

    @memo.per_object
    def derive(obj):
        calls.append(obj)
        return len(calls)

    class Slotted:
        __slots__ = ("x",)

    class Plain:
        pass

    plain, slotted = Plain(), Slotted()
    assert derive(plain) == derive(plain) == 1
    assert derive(slotted) == 2 and derive(slotted) == 3  # not cached, still correct


def test_impact_laws_by_name_are_checked_values():
    assert ImpactLaw.of("momentum") == ImpactLaw("momentum")
    assert ImpactLaw.of("momentum") is ImpactLaw.of("momentum")
    for _ in range(2):  # a bad name is refused every time, not remembered
        with pytest.raises(ValueError, match="impact law must be one of"):
            ImpactLaw.of("elastic")


def test_default_options_are_the_defaults():
    assert IntegratorOptions.of(None) == IntegratorOptions()
    assert IntegratorOptions.of(None) is IntegratorOptions.of(None)
    custom = IntegratorOptions(rtol=1e-8)
    assert IntegratorOptions.of(custom) is custom


def test_cached_checks_raise_again():
    structure = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05)
    terms = model_terms(structure)
    options = IntegratorOptions()
    for _ in range(2):
        with pytest.raises(ValueError, match="damping ratio zeta must be in"):
            encode("flexible", (0.15, 10.0, 1.5), "rigid", "none", (), 10.0, options)
        with pytest.raises(ValueError, match="starts before t = 0"):
            # the wavelet's centre at tau = 0.1 puts its start before 0
            encode(terms.model, terms.params, "rigid", "mp_wavelet", (0.3, 2.0, 1.0, 0.0, 0.1), 10.0, options)
        with pytest.raises(ValueError, match="omega/p must be in"):
            encode(terms.model, terms.params, "rigid", "sine_pulse", (0.3, -2.0), 10.0, options)


def test_a_case_encodes_the_same_alone_and_among_many():
    options = IntegratorOptions(rtol=1e-7)
    params = np.array([[0.15, 4.0, 0.05], [0.2, 10.0, 0.0], [0.1, 24.0, 0.02]])
    pulses = np.array([[0.3, 2.0, 1.0, 0.0, 1.6], [0.9, 4.0, 1.5, 0.3, 2.0], [0.5, 6.0, 1.0, 0.1, 0.6]])
    for tau_end in (None, 30.0):
        many = encode("flexible", params, "momentum", "mp_wavelet", pulses, tau_end, options)
        for k in range(3):
            one = encode("flexible", tuple(params[k]), "momentum", "mp_wavelet", tuple(pulses[k]), tau_end, options)
            for field in ("cfg", "icfg", "exc", "excitation_end"):
                np.testing.assert_array_equal(getattr(one, field)[0], getattr(many, field)[k], err_msg=field)


@pytest.mark.parametrize("end", [40.0, 1.0 / 3.0, 123.456789, 1e-300, 5e-324, 7.77e3])
def test_the_default_grid_is_linspace_bit_for_bit(end):
    num = math.ceil(end / 0.02) + 1
    expected = np.linspace(0.0, end, num)
    grid = _uniform_grid(end, num)
    assert grid.dtype == expected.dtype and grid.shape == expected.shape
    assert grid.tobytes() == expected.tobytes()


def _engine_rows(structure, wavelet, t_end):
    """The engine's rows for simulate(structure, wavelet, t_end=t_end), run directly, the run's
    arrays and its output grid in tau."""
    terms = model_terms(structure)
    exc = excitation_terms(wavelet, terms.p, structure.g)
    encoded = encode(terms.model, terms.params, "rigid", exc.kind, exc.params, t_end * terms.p, IntegratorOptions())
    tau_end = float(encoded.cfg[0][L.CFG["TAU_END"]])
    tau_out = np.linspace(0.0, tau_end, math.ceil(tau_end / 0.02) + 1)
    run = (encoded.cfg[0], encoded.icfg[0], encoded.exc[0], encoded.table)
    return terms, engine.run(*run, tau_out), run, tau_out


def test_deferred_columns_are_the_eager_formulas_built_once_and_pickle():
    structure = R.FlexibleStructure.from_dimensionless(1.3, 0.15, 10.0, 0.05)
    wavelet = R.MPWavelet(0.9 * structure.g * math.tan(0.15) / structure.p, 4.0 * structure.p, 1.0, 0.0)
    r = R.simulate(structure, wavelet, t_end=30.0)
    unread = pickle.loads(pickle.dumps(r))  # before any deferred column is built
    terms, raw, run, tau_out = _engine_rows(structure, wavelet, 30.0)
    energy, ground, vertical = engine.output_values(*run, tau_out[: len(raw.y)], raw.aux[:, L.AUX["PHASE"]], raw.y)
    scale, p, g = terms.length_scale, terms.p, structure.g
    energy_scale = g * scale
    A = L.AUX
    expected = {
        "u": raw.y[:, 0] * scale,
        "theta": raw.y[:, 1] * 1.0,
        "u_dot": raw.y[:, 2] * (scale * p),
        "theta_dot": raw.y[:, 3] * p,
        "phase": raw.aux[:, A["PHASE"]].astype(int),
        "ground_acceleration": ground * g,
        "vertical_ground_acceleration": vertical * g,
        "energy": energy * energy_scale,
        "ground_work": raw.aux[:, A["GROUND_WORK"]] * energy_scale,
        "damping_work": raw.aux[:, A["DAMPING_WORK"]] * energy_scale,
        "impact_loss": raw.aux[:, A["IMPACT_LOSS"]] * energy_scale,
    }
    assert r.n_impacts > 3  # a run that rocks
    for name, value in expected.items():
        for response in (r, unread):
            got = getattr(response, name)
            assert isinstance(got, np.ndarray) and got.dtype == value.dtype and got.shape == value.shape, name
            assert got.tobytes() == value.tobytes(), name
        assert getattr(r, name) is getattr(r, name), name  # built once
    again = pickle.loads(pickle.dumps(r))  # after they are built
    for name, value in expected.items():
        assert getattr(again, name).tobytes() == value.tobytes(), name
    grid = np.linspace(0.0, 30.0 * p, math.ceil(30.0 * p / 0.02) + 1)
    assert r.t.tobytes() == (grid[: len(r.t)] / p).tobytes()

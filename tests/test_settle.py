"""The settled-demand early stop (IntegratorOptions.stop_when_settled; derive/settle.py).

A run that stops when settled must report the full run's theta_max, its time and the
overturning flag exactly (the certificate is rigorous, not a heuristic); it must never settle
where the certificate does not hold (the `momentum` and `restitution` laws, an output grid);
and the derived least potential and uplift margins must be what a brute-force minimisation
finds.
"""

import math

import numpy as np
import pytest
import scipy.optimize
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rocking
from rocking import maps, sweep
from rocking._engine import build as engine
from rocking._engine import layout as L
from rocking._engine.encoder import encode, model_terms
from rocking.generated import BUILDERS
from rocking.generated import models as tables

from strategies import scaled

S = L.SUM
FINAL = ("THETA_MAX", "TAU_THETA_MAX", "OVERTURNED")
PULSES = ("mp_wavelet", "sine_pulse", "cosine_pulse", "rectangular_pulse")
TOWER = rocking.MultiMassStructure(B=2.0, heights=(8.0, 14.0), masses=(2.0e5, 1.0e5), stiffnesses=(4e7, 2e7), zeta=0.05)


def _pulse_params(kind, amplitude, w, gamma, phi):
    """A pulse of each kind (dimensionless: amplitude over g, frequency over p) that starts at 0."""
    if kind == "mp_wavelet":
        params = np.array([[amplitude, w, gamma, phi, 0.0]])
        params[0, 4] = -sweep.pulse_support("mp_wavelet", params)[0, 0]
        return params[0]
    if kind == "rectangular_pulse":
        return np.array([amplitude, math.pi / w])
    return np.array([amplitude, w])


def _record(amplitude, w, n=120, dtau=0.05):
    """A short record: a decaying oscillation sampled every dtau, its last sample not zero."""
    tau = np.arange(n) * dtau
    return amplitude * np.exp(-0.3 * tau) * np.sin(w * tau) + 0.02 * amplitude


def _model(kind, omega_n_over_p, alpha):
    if kind == "flexible":
        return "flexible", (alpha, omega_n_over_p, 0.05)
    if kind == "tower":
        terms = model_terms(TOWER)
        return terms.model, terms.params
    return kind, (alpha,)


def _pair(model, params, law, excitation, exc_params=None, table=None, options=None):
    """The summaries of one case run to its end and stopped when settled."""
    law = rocking.ImpactLaw("restitution", restitution=0.9) if law == "restitution" else law
    out = {}
    for settle in (False, True):
        opts = rocking.IntegratorOptions(stop_when_settled=settle, **(options or {}))
        kw = dict(table=table, table_dtau=0.05) if table is not None else {}
        enc = encode(model, params, law, excitation, exc_params, None, opts, **kw)
        out[settle] = engine.run_batch(enc.cfg, enc.icfg, enc.exc, enc.table)[0]
    return out[False], out[True]


def _assert_same_demand(full, early):
    assert full[S["STATUS"]] == 0 and early[S["STATUS"]] == 0
    for k in FINAL:
        np.testing.assert_allclose(early[S[k]], full[S[k]], rtol=1e-12, atol=0, err_msg=k)
    if early[S["SETTLED"]]:
        assert early[S["TAU_SETTLED"]] == early[S["TAU_FINAL"]] < full[S["TAU_FINAL"]]
        # the full run may finish in closed form from the same step (docs: the free vibration
        # in full contact), so it takes at least as many steps, not always more
        assert early[S["N_STEPS"]] <= full[S["N_STEPS"]]
    else:  # not settled: the same run, step for step
        np.testing.assert_array_equal(early, full)


cases = st.tuples(
    st.sampled_from(["flexible", "point_mass", "rectangular_block", "tower"]),
    st.sampled_from([2.0, 4.0, 10.0, 24.0]) | st.floats(2.0, 30.0),  # omega_n/p [-]
    st.sampled_from([0.15, 0.25]),  # alpha [rad] (the tower has its own)
    st.sampled_from(["rigid", "sticking", "rigid", "sticking", "momentum", "restitution"]),
    st.sampled_from([*PULSES, "table"]),
    st.floats(0.05, 1.6),  # amplitude over g tan(alpha) [-]
    st.floats(1.0, 8.0),  # omega/p [-]
    st.floats(0.8, 3.5),  # gamma [-]
    st.floats(-0.4, 2.7),  # phi [rad]
)


@settings(max_examples=scaled(30), deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
@given(cases)
def test_settled_run_reports_the_full_runs_demand(case):
    """Flexible, rigid, the rectangular block and a 2-mass tower; every law (momentum and
    restitution settle the rigid models only); pulses and a short record: the stopped run's
    theta_max, t_theta_max and overturned are the full run's."""
    kind, ratio, alpha, law, excitation, intensity, w, gamma, phi = case
    model, params = _model(kind, ratio, alpha)
    alpha = params[0]
    amplitude = intensity * math.tan(alpha)
    if excitation == "table":
        full, early = _pair(model, params, law, "table", table=_record(amplitude, w))
    else:
        full, early = _pair(model, params, law, excitation, _pulse_params(excitation, amplitude, w, gamma, phi))
    _assert_same_demand(full, early)


def _sample(n=48, seed=7):
    rng = np.random.default_rng(seed)
    for k in range(n):
        kind = ("flexible", "point_mass", "rectangular_block", "tower")[k % 4]
        model, params = _model(kind, rng.choice([4.0, 10.0, 24.0]), 0.15)
        law = ("rigid", "sticking")[(k // 4) % 2]
        amplitude = rng.uniform(0.1, 1.5) * math.tan(params[0])
        excitation = PULSES[k % len(PULSES)] if k % 6 else "table"
        yield model, params, law, excitation, amplitude, rng.uniform(1, 8)


def test_most_runs_settle_and_save_steps():
    """On a fixed sample of the cases above most runs settle, with far fewer steps, and none
    changes its demand."""
    settled, steps_full, steps_early = 0, 0, 0
    n = 0
    for model, params, law, excitation, amplitude, w in _sample():
        if excitation == "table":
            full, early = _pair(model, params, law, "table", table=_record(amplitude, w))
        else:
            full, early = _pair(model, params, law, excitation, _pulse_params(excitation, amplitude, w, 1.5, 0.3))
        _assert_same_demand(full, early)
        n += 1
        settled += int(early[S["SETTLED"]])
        steps_full += full[S["N_STEPS"]]
        steps_early += early[S["N_STEPS"]]
    assert settled >= 0.6 * n, f"only {settled} of {n} runs settled"
    assert steps_early < 0.7 * steps_full


@pytest.mark.parametrize("model", ["flexible", "multi_mass_2"])
@pytest.mark.parametrize("law", ["momentum", "restitution"])
def test_certificate_is_refused_for_laws_that_may_add_energy(model, law):
    """`momentum` can add energy at an impact, and so can `restitution` on a flexible model (it
    keeps u' while it scales theta'): the flexible models never settle under them, and the run
    is the full run, bit for bit."""
    assert law not in tables.MODELS[model]["settle_laws"]
    params = (0.15, 4.0, 0.05) if model == "flexible" else model_terms(TOWER).params
    for intensity in (0.3, 0.8, 1.4):
        amplitude = intensity * math.tan(params[0])
        full, early = _pair(model, params, law, "mp_wavelet", _pulse_params("mp_wavelet", amplitude, 3.0, 1.5, 0.3))
        assert early[S["SETTLED"]] == 0
        np.testing.assert_array_equal(early, full)


def test_settle_laws_of_the_tables():
    """The flags derive/ writes: the laws whose every map provably never adds energy."""
    assert tables.MODELS["flexible"]["settle_laws"] == ("rigid", "sticking")
    # Housner's models: the `momentum` rate is the `rigid` one and `restitution` scales it by
    # r in [0, 1] (ImpactLaw checks it): each changes the energy by (rho^2 - 1) x kinetic, |rho| <= 1
    for model in ("point_mass", "rectangular_block"):
        assert tables.MODELS[model]["settle_laws"] == ("rigid", "momentum", "sticking", "restitution")
    assert tables.MODELS["linear"]["settle_laws"] == ()
    assert tables.MODELS["linear"]["kernels"].get("settle_potential") is None


def test_rigid_block_at_rest_settles_once_the_pulse_ends():
    """A pulse too weak to lift the block: full contact at rest, settled at the pulse's end."""
    amplitude = 0.5 * math.tan(0.15)
    params = _pulse_params("sine_pulse", amplitude, 2.0, 1.0, 0.0)
    full, early = _pair("point_mass", (0.15,), "rigid", "sine_pulse", params)
    assert full[S["N_UPLIFTS"]] == 0 and early[S["SETTLED"]] == 1
    # the first step after the pulse's end (tau = 2 pi / 2) at the latest, at most 0.25 long
    assert math.pi < early[S["TAU_SETTLED"]] <= math.pi + 0.25 + 1e-12
    _assert_same_demand(full, early)


# --- the derived pieces against brute force -----------------------------------------


def _potential(model, params, theta, q, s):
    """V(theta, q) on corner s from the generated energy kernel at zero rates."""
    spec = tables.MODELS[model]
    nq = len(spec["state"]) // 2
    x = np.zeros(2 * nq)
    i = spec["theta_index"]
    flexible = [j for j in range(nq) if j != i]
    x[i] = theta
    x[flexible] = q
    energy = BUILDERS[spec["kernels"]["rocking_energy"]]()
    return float(np.sum(np.asarray(energy(x, s, params))))


@pytest.mark.parametrize(
    "model, params",
    [
        ("flexible", (0.15, 4.0, 0.05)),
        ("flexible", (0.3, 1.2, 0.0)),
        ("multi_mass_2", None),
        pytest.param("multi_mass_3", None, marks=pytest.mark.slow),  # 30 s of minimisation: the slow group
        ("point_mass", (0.2,)),
    ],
)
def test_least_potential_equals_a_brute_force_minimisation(model, params):
    if params is None:
        n = int(model[-1])
        tower = rocking.MultiMassStructure(
            B=2.0,
            heights=tuple(6.0 * (k + 1) for k in range(n)),
            masses=(1e5,) * n,
            stiffnesses=tuple(3e7 / (k + 1) for k in range(n)),
            zeta=0.05,
        )
        params = model_terms(tower).params
    spec = tables.MODELS[model]
    kernel = BUILDERS[spec["kernels"]["settle_potential"]]()
    nq = len(spec["state"]) // 2 - 1
    for theta_m in (0.01, 0.08, 0.2):
        derived = np.asarray(kernel(theta_m, params)).ravel()
        for corner, value in zip((1, -1), derived):
            theta = corner * theta_m
            if nq == 0:
                assert value == pytest.approx(_potential(model, params, theta, [], corner), rel=1e-13)
                continue
            found = scipy.optimize.minimize(
                lambda q, theta=theta, corner=corner: _potential(model, params, theta, q, corner),
                np.zeros(nq),
                method="BFGS",
                tol=1e-14,
            )
            # the minimum itself, and nothing lower anywhere near it
            assert value == pytest.approx(found.fun, rel=1e-10, abs=1e-13)
            rng = np.random.default_rng(3)
            for q in found.x + 0.05 * rng.standard_normal((20, nq)):
                assert _potential(model, params, theta, q, corner) >= value - 1e-13


@pytest.mark.parametrize("model", ["flexible", "multi_mass_2"])
def test_uplift_margin_equals_the_least_guard_over_the_energy_ellipsoid(model):
    """The margin at x is min over the contact states of the same energy above rest of the
    uplift guard, over its value at rest: found here by constrained minimisation."""
    params = (0.2, 3.0, 0.05) if model == "flexible" else model_terms(TOWER).params
    spec = tables.MODELS[model]
    nq = len(spec["state"]) // 2
    i = spec["theta_index"]
    moving = [j for j in range(2 * nq) if j not in (i, i + nq)]
    energy = BUILDERS[spec["kernels"]["contact_energy"]]()
    rest = float(np.asarray(BUILDERS[spec["kernels"]["rest_energy"]]()(params)).ravel()[0])
    guards = BUILDERS[spec["kernels"]["contact_guards"]]()
    margin = BUILDERS[spec["kernels"]["uplift_margin"]]()

    def state(v):
        x = np.zeros(2 * nq)
        x[moving] = v
        return x

    def above_rest(v):
        return float(np.sum(np.asarray(energy(state(v), params)))) - rest

    def guard(v, k):
        return float(np.asarray(guards(state(v), params, 0.0)).ravel()[k])

    rng = np.random.default_rng(11)
    for _ in range(3):
        v0 = 0.01 * rng.standard_normal(len(moving))
        level = above_rest(v0)
        got = np.asarray(margin(state(v0), params)).ravel()
        for k in range(2):
            c0 = guard(np.zeros(len(moving)), k)
            best = min(
                scipy.optimize.minimize(
                    lambda v, k=k: guard(v, k),
                    start,
                    constraints=[{"type": "eq", "fun": lambda v, level=level: above_rest(v) - level}],
                    method="SLSQP",
                    options={"ftol": 1e-14, "maxiter": 500},
                ).fun
                for start in (v0, -v0)
            )
            assert got[k] == pytest.approx(best / c0, rel=1e-6, abs=1e-9)


# --- where it is not allowed, and what sweeps report ----------------------------------


def test_simulate_refuses_stop_when_settled():
    structure = rocking.FlexibleStructure.from_dimensionless(p=1.0, alpha=0.15, omega_n_over_p=4.0, zeta=0.05)
    pulse = rocking.SinePulse(amplitude=2.0, omega=3.0)
    with pytest.raises(ValueError, match="stop_when_settled"):
        rocking.simulate(structure, pulse, options=rocking.IntegratorOptions(stop_when_settled=True))
    # None and False run the full history
    r = rocking.simulate(structure, pulse, options=rocking.IntegratorOptions(stop_when_settled=False))
    assert r.t[-1] > 0


def test_engine_never_settles_a_run_with_an_output_grid():
    """The engine's own guard: the flag is ignored where output points are asked for."""
    opts = rocking.IntegratorOptions(stop_when_settled=True)
    enc = encode("flexible", (0.15, 4.0, 0.05), "rigid", "sine_pulse", (0.5 * math.tan(0.15), 2.0), None, opts)
    tau = np.linspace(0.0, float(enc.cfg[0, L.CFG["TAU_END"]]), 50)
    raw = engine.run(enc.cfg[0], enc.icfg[0], enc.exc[0], enc.table, tau)
    assert raw.summary[S["SETTLED"]] == 0 and len(raw.y) == 50
    batch = engine.run_batch(enc.cfg, enc.icfg, enc.exc)[0]
    assert batch[S["SETTLED"]] == 1  # the same case, summary only, does settle


def test_options_validate_and_resolve_the_flag():
    with pytest.raises(ValueError, match="stop_when_settled"):
        rocking.IntegratorOptions(stop_when_settled="yes")
    assert rocking.IntegratorOptions().settling(True).stop_when_settled is True
    assert rocking.IntegratorOptions(stop_when_settled=False).settling(True).stop_when_settled is False
    assert sweep.summary_options(None).stop_when_settled is True


def test_sweep_masks_counts_of_settled_runs_and_keys_the_cache_by_the_flag(tmp_path):
    coords = dict(omega_n_over_p=4.0, omega_over_p=[2.0, 5.0], amplitude=[0.1, 0.3, 1.2], gamma=1.5, phi=0.3)
    results = {}
    for settle in (False, True):
        cases = sweep.wavelet_cases(coords, alpha=0.15, options=rocking.IntegratorOptions(stop_when_settled=settle))
        results[settle] = sweep.run_sweep(cases, rocking.Execution(cache_dir=tmp_path))
    full, early = (results[k].to_dataset() for k in (False, True))
    assert results[True].n_cached_chunks == 0  # another flag, another cache entry
    np.testing.assert_array_equal(early.theta_max_over_alpha, full.theta_max_over_alpha)
    np.testing.assert_array_equal(early.overturned, full.overturned)
    settled = early.settled.values == 1
    rocked = early.theta_max_over_alpha.values > 0
    assert (settled & rocked).any() and (settled & ~rocked).any() and not full.settled.values.any()
    for count in ("n_impacts", "n_uplifts"):
        assert np.all(np.isnan(early[count].values[settled & rocked]))
        # settled without lifting: certified never to lift, the counts (0) are final
        np.testing.assert_array_equal(early[count].values[~(settled & rocked)], full[count].values[~(settled & rocked)])
    assert np.all(np.isfinite(full.n_impacts.values))
    assert "settled" in early.n_impacts.attrs["note"] and early.attrs["stop_when_settled"] == 1


def test_demand_maps_stop_when_settled_by_default(tmp_path):
    grid = dict(omega_over_p=[2.0, 5.0], amplitude=[0.3, 1.2])
    execution = rocking.Execution(cache_dir=tmp_path)
    on = maps.demand_map("1B", 4.0, **grid, execution=execution)
    off = maps.demand_map(
        "1B", 4.0, **grid, options=rocking.IntegratorOptions(stop_when_settled=False), execution=execution
    )
    assert on.attrs["stop_when_settled"] == 1 and on.attrs["n_settled"] > 0
    assert off.attrs["stop_when_settled"] == 0 and off.attrs["n_settled"] == 0
    np.testing.assert_array_equal(on.demand, off.demand)

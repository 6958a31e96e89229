"""Multi-mass flexible rocking structures: the derivation (derive/multimass.py) against the
paper's single-mass model and against first principles, and the engine running its tables."""

import math

import numpy as np
import pytest
import sympy as sp

import rocking
from rocking.derive import multimass
from rocking.derive import symbols as S
from rocking.derive.mechanics import reduce_pivot_sign
from rocking.derive.model import build
from rocking.generated import BUILDERS
from rocking.generated import models as tables

LAWS = ("rigid", "momentum", "sticking", "restitution")


def _same(a, b):
    return sp.simplify(reduce_pivot_sign(sp.together(sp.expand(a - b)))) == 0


# --- One mass is the paper's model, symbolically --------------------------------------


@pytest.fixture(scope="module")
def one_mass():
    mm, dl = multimass.derive(1), build().dimensionless
    sym = mm.sym
    to_paper = {
        sym.mu[0]: 1,
        sym.eta[0]: 1,
        sym.kappa[0]: S.Omega**2,
        sym.c[0]: 2 * S.zeta * S.Omega,
        sym.uh[0]: S.uh,
        sym.uh_d[0]: S.uh_d,
    }
    return mm, dl, lambda e: sp.sympify(e).subs(to_paper, simultaneous=True)


def test_one_mass_equations_of_motion_are_the_papers(one_mass):
    mm, dl, paper = one_mass
    assert _same(paper(mm.gravity), 1)
    for mine, theirs in zip(mm.rhs, dl.rhs):
        assert _same(paper(mine), theirs)
    assert _same(paper(mm.contact_rhs[2]), dl.contact_rhs[1])
    for mine, theirs in zip(mm.uplift_guards, dl.uplift_guards):
        assert _same(paper(mine), theirs)


def test_one_mass_energies_powers_momenta_are_the_papers(one_mass):
    mm, dl, paper = one_mass
    for mine, theirs in [
        *zip(mm.energy, dl.energy),
        *zip(mm.contact_energy, dl.contact_energy),
        *zip(mm.power, dl.power),
        *zip(mm.contact_power, dl.contact_power),
        *zip(mm.angular_momentum, dl.angular_momentum),
    ]:
        assert _same(paper(mine), theirs)


@pytest.mark.parametrize("law", LAWS)
def test_one_mass_impact_laws_are_the_papers(one_mass, law):
    mm, dl, paper = one_mass
    (ud_plus,), td_plus = mm.impact[law]
    assert _same(paper(ud_plus), dl.impact[law][0])
    assert _same(paper(td_plus), dl.impact[law][1])
    assert mm.impact_full_contact[law] == dl.impact_full_contact[law]


# --- Structures used below -------------------------------------------------------------


def _tower(n, stiffness=4e7):
    heights = tuple(4.0 * (i + 1) for i in range(n))
    masses = tuple(1e5 * (1.0 - 0.2 * i) for i in range(n))
    return rocking.MultiMassStructure(1.0, heights, masses, (stiffness,) * n, 0.05)


def _shear_building(masses, stiffnesses):
    """K and M of a shear building, written here from the definition (not the project's code)."""
    n = len(masses)
    K = np.zeros((n, n))
    for i, k in enumerate(stiffnesses):
        K[i, i] += k
        if i > 0:
            K[i - 1, i - 1] += k
            K[i - 1, i] -= k
            K[i, i - 1] -= k
    return K, np.diag(masses)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_full_contact_frequencies_are_the_eigenvalues_of_K_and_M(n):
    from scipy.linalg import eigh

    s = _tower(n)
    K, M = _shear_building(s.masses, s.stiffnesses)
    expected = np.sqrt(eigh(K, M, eigvals_only=True))
    np.testing.assert_allclose(s.modal_frequencies, expected, rtol=1e-12)
    # and the generated full-contact kernel's linearisation has the same eigenvalues
    spec = tables.MODELS[s.model_name]
    fn = BUILDERS[spec["kernels"]["contact_rhs"]]()
    params = np.array(s.model_params())
    nx = len(spec["state"])
    jac = np.zeros((nx, nx))
    for j in range(nx):
        e = np.zeros(nx)
        e[j] = 1.0  # the kernel is linear in x: one evaluation per column
        jac[:, j] = np.asarray(fn(e, params, 0.0)[0]).ravel() - np.asarray(fn(np.zeros(nx), params, 0.0)[0]).ravel()
    stiffness_block = -jac[n + 1 : 2 * n + 1, :n]  # d(u'')/du = -M^-1 K over p^2
    w2 = np.sort(np.linalg.eigvals(stiffness_block).real) * s.p**2
    np.testing.assert_allclose(np.sqrt(w2), expected, rtol=1e-10)
    # classical damping: the mode shapes diagonalise C with 2 zeta_j omega_j
    phi = s.mode_shapes
    np.testing.assert_allclose(phi.T @ M @ phi, np.eye(n), atol=1e-12)
    np.testing.assert_allclose(phi.T @ s.damping_matrix @ phi, np.diag(2 * 0.05 * expected), atol=1e-9)


def test_one_mass_structure_runs_the_papers_model():
    f = rocking.FlexibleStructure(H=10.0, B=1.0, omega_n=8.0, zeta=0.05)
    m = rocking.MultiMassStructure(1.0, (10.0,), (3.0,), (3.0 * 64.0,), 0.05)
    assert m.alpha == pytest.approx(f.alpha) and m.p == pytest.approx(f.p)
    pulse = rocking.excitations.SinePulse(amplitude=0.15 * 9.81, omega=2.0)
    for law in ("rigid", "momentum"):
        a, b = rocking.simulate(f, pulse, impact=law), rocking.simulate(m, pulse, impact=law)
        assert a.theta_max > 0 and b.theta_max == pytest.approx(a.theta_max, rel=1e-12, abs=1e-14)


# --- The engine on the tables: energy audit and the rigid limit -------------------------


@pytest.mark.parametrize("law, n", [(law, n) for n in (2, 3) for law in LAWS] + [("rigid", 4), ("momentum", 4)])
def test_energy_audit_closes(law, n):
    s = _tower(n)
    law_r = rocking.ImpactLaw(law, 0.9 if law == "restitution" else None)
    x0 = (0.0,) * n + (0.6 * s.alpha,) + (0.0,) * (n + 1)
    r = rocking.simulate(
        s,
        None,
        t_end=40 / s.p,
        impact=law_r,
        initial=x0,
        t_eval=np.linspace(0, 40 / s.p, 20001),
        options=IntegratorOptions(rtol=1e-8),
    )
    impacts = [e for e in r.events if e.kind == "impact"]
    assert impacts, "free rocking from 0.6 alpha must impact"
    assert r.energy_balance_residual < 1e-5
    # accumulated work: energy = initial + ground - damping - impact losses, at every output point
    e0 = r.energy[0]
    np.testing.assert_allclose(r.energy, e0 + r.ground_work - r.damping_work - r.impact_loss, atol=1e-5 * abs(e0))
    if law in ("rigid", "sticking"):
        assert all(e.energy_after <= e.energy_before + 1e-12 * abs(e.energy_before) for e in impacts)
    assert r.u.shape == (n, len(r.t)) and np.shape(r.u_max) == (n,)
    np.testing.assert_allclose(r.u_max, np.abs(r.u).max(axis=1), rtol=2e-3, atol=1e-12)
    assert np.all(r.u_max >= np.abs(r.u).max(axis=1) * (1 - 1e-9))


def _rigid_body(B, heights, masses, g=9.81):
    """p, alpha and Housner's restitution of one rigid body of point masses, from first principles."""
    M = sum(masses)
    h_c = sum(m * h for m, h in zip(masses, heights)) / M
    I_O = sum(m * (h * h + B * B) for m, h in zip(masses, heights))  # about a base corner
    R = math.hypot(B, h_c)
    # I_O theta'' = -M g R sin(alpha - theta): small rocking frequency sqrt(M g R / I_O)
    p = math.sqrt(M * g * R / I_O)
    # angular momentum about the new corner before = after: each mass's velocity is
    # omega x (r - old corner); its moment about the new corner is m omega (h^2 - B^2)
    r = sum(m * (h * h - B * B) for m, h in zip(masses, heights)) / I_O
    return p, math.atan2(B, h_c), r


@pytest.mark.parametrize("law", ["rigid", "momentum"])
def test_stiff_strut_rocks_as_one_rigid_body(law):
    B, heights, masses = 1.0, (4.0, 8.0), (2e5, 1e5)
    p, alpha, r = _rigid_body(B, heights, masses)
    s = rocking.MultiMassStructure(B, heights, masses, (2e10, 1e10), 0.05)
    assert s.p == pytest.approx(p, rel=1e-12) and s.alpha == pytest.approx(alpha, rel=1e-12)
    assert min(s.modal_frequencies) / p > 100
    theta0 = 0.5 * alpha
    res = rocking.simulate(
        s,
        None,
        t_end=12 / p,
        impact=law,
        initial=(0, 0, theta0, 0, 0, 0),
        t_eval=np.linspace(0, 12 / p, 6001),
        options=IntegratorOptions(rtol=1e-9),
    )
    first = next(e for e in res.events if e.kind == "impact")
    # rigid body: E = theta'^2/2 + cos(alpha - |theta|) (tau = p t) is conserved between impacts
    rate_before = math.sqrt(2 * (math.cos(alpha - theta0) - math.cos(alpha)))
    assert abs(first.state_before[-1]) / p == pytest.approx(rate_before, rel=1e-3)
    assert first.state_after[-1] / first.state_before[-1] == pytest.approx(r, rel=1e-3)
    theta1 = alpha - math.acos(math.cos(alpha) + (r * rate_before) ** 2 / 2)
    after = res.t > first.t
    second = [e for e in res.events if e.kind == "impact"][1]
    window = after & (res.t < second.t)
    assert np.abs(res.theta[window]).max() == pytest.approx(theta1, rel=2e-3)


def test_rigid_restitution_of_the_derivation():
    mm = multimass.derive(3)
    sym = mm.sym
    values = {
        S.alpha: 0.2,
        sym.mu[0]: 0.5,
        sym.mu[1]: 0.3,
        sym.mu[2]: 0.2,
        sym.eta[0]: 0.6,
        sym.eta[1]: 1.2,
        sym.eta[2]: 0.0,
    }
    values[sym.eta[2]] = (1 - 0.5 * 0.6 - 0.3 * 1.2) / 0.2
    h_c = 10.0
    heights = [float(values[e]) * h_c for e in sym.eta]
    B = h_c * math.tan(0.2)
    _, _, r = _rigid_body(B, heights, [0.5, 0.3, 0.2])
    assert float(mm.rigid_restitution.subs(values)) == pytest.approx(r, rel=1e-12)


# --- Input checks ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(heights=(5.0, 4.0)), "increase"),
        (dict(masses=(1.0, -1.0)), "masses"),
        (dict(stiffnesses=(1.0,)), "one entry per mass"),
        (dict(zeta=(0.05,)), "one ratio per mode"),
        (
            dict(heights=tuple(float(h) for h in range(1, 9)), masses=(1.0,) * 8, stiffnesses=(1.0,) * 8),
            "at most 7 masses",
        ),
    ],
)
def test_bad_structures_are_refused(kwargs, message):
    base = dict(B=1.0, heights=(4.0, 8.0), masses=(1.0, 1.0), stiffnesses=(1e3, 1e3), zeta=0.05)
    with pytest.raises(ValueError, match=message):
        rocking.MultiMassStructure(**{**base, **kwargs})


def test_from_dimensionless_round_trips():
    s = _tower(3)
    g = s.dimensionless_groups
    t = rocking.MultiMassStructure.from_dimensionless(
        s.p, s.alpha, g["mass_ratios"], g["height_ratios"], g["stiffness_ratios"], s.zeta, total_mass=s.total_mass
    )
    np.testing.assert_allclose(t.model_params(), s.model_params(), rtol=1e-10)
    assert t.p == pytest.approx(s.p, rel=1e-12) and t.B == pytest.approx(s.B, rel=1e-12)
    with pytest.raises(ValueError, match="sum to 1"):
        rocking.MultiMassStructure.from_dimensionless(1.0, 0.2, (0.5, 0.6), (1.0, 1.0), (1.0, 1.0), 0.05)


def test_response_of_three_masses_summary_dataset_and_plot(tmp_path):
    import json

    s = _tower(3)
    pulse = rocking.excitations.SinePulse(amplitude=0.2 * 9.81, omega=2.0)
    r = rocking.simulate(s, pulse)
    assert r.model == "multi-mass" and r.u.shape == (3, len(r.t)) and r.u_dot.shape == (3, len(r.t))
    assert r.n_uplifts > 0 and r.energy_balance_residual < 1e-4
    summary = json.loads(json.dumps(r.summary()))
    assert len(summary["u_max"]) == 3 and summary["u_max"] == pytest.approx(list(r.u_max))
    ds = r.to_dataset()
    assert ds["u"].dims == ("mass", "t") and list(ds["mass"].values) == [1, 2, 3]
    r.plot(tmp_path / "three.png")
    assert (tmp_path / "three.png").stat().st_size > 0
    event = r.events[0]
    assert len(event.state_before) == 8


def test_bad_initial_state_of_a_multi_mass_structure():
    with pytest.raises(ValueError, match="8 numbers"):
        rocking.simulate(_tower(3), None, t_end=1.0, initial=(0.0, 0.1, 0.0, 0.0))


@pytest.mark.parametrize("law", LAWS)
def test_two_masses_agree_with_the_scipy_reference(law):
    """The independent SciPy reference (rocking/testing/reference.py, typed from Eq. 1a per mass and the
    sum of Eq. 1b) and the engine (the derived tables) under a sine pulse with impacts."""
    from rocking.testing.reference import reference_simulate

    s = rocking.MultiMassStructure(1.0, (4.0, 8.0), (1.2e5, 0.8e5), (3e7, 2e7), (0.05, 0.03))
    pulse = rocking.excitations.SinePulse(amplitude=1.6 * math.tan(s.alpha) * 9.81, omega=4 * s.p)
    law_r = rocking.ImpactLaw(law, 0.9 if law == "restitution" else None)
    t_end = 25 / s.p
    t_eval = np.linspace(0, t_end, 501)
    a = rocking.simulate(s, pulse, t_end=t_end, impact=law_r, t_eval=t_eval, options=IntegratorOptions(rtol=1e-10))
    b = reference_simulate(s, pulse, t_end=t_end, impact=law, restitution=law_r.restitution, t_eval=t_eval, rtol=1e-10)
    assert not a.overturned and a.n_impacts >= 1
    assert [e.kind for e in a.events] == [e["kind"] for e in b.events]
    assert a.theta_max == pytest.approx(b.theta_max, rel=1e-6)
    np.testing.assert_allclose(a.theta, b.theta, atol=1e-6 * s.alpha)
    np.testing.assert_allclose(a.u, b.u, atol=1e-6 * float(np.abs(b.u).max()))


# --- The command line -------------------------------------------------------------------


def test_cli_simulates_a_multi_mass_structure(capsys):
    import json

    from cli_helper import run

    argv = [
        "simulate",
        "--model",
        "multi-mass",
        "--B",
        "1",
        "--heights",
        "4,8",
        "--masses",
        "1e5,1e5",
        "--stiffnesses",
        "4e7,4e7",
        "--zeta",
        "0.05",
        "--json",
    ]
    status, out, err = run(argv, capsys)
    assert status == 0, err
    payload = json.loads(out)
    s = rocking.MultiMassStructure(1.0, (4.0, 8.0), (1e5, 1e5), (4e7, 4e7), 0.05)
    pulse = rocking.MPWavelet.from_groups(s, 4.0, 0.9)
    expected = rocking.simulate(s, pulse)
    assert payload["model"] == "multi-mass"
    assert payload["theta_max"] == pytest.approx(expected.theta_max, rel=1e-12)
    assert payload["u_max"] == pytest.approx(list(expected.u_max), rel=1e-12)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--heights", "8,4", "--masses", "1,1", "--stiffnesses", "1e3,1e3", "--B", "1"], "increase"),
        (["--heights", "4,8", "--masses", "1,1", "--B", "1"], "needs --stiffnesses"),
        (["--heights", "4,8", "--masses", "1,1", "--stiffnesses", "1e3,1e3", "--B", "1", "--H", "3"], "does not apply"),
        (["--heights", "4,x", "--masses", "1,1", "--stiffnesses", "1e3,1e3", "--B", "1"], "comma-separated"),
    ],
)
def test_cli_refuses_bad_multi_mass_input(capsys, argv, message):
    from cli_helper import run

    status, _out, err = run(["simulate", "--model", "multi-mass", *argv], capsys)
    assert status == 2 and message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_cli_multi_mass_options_need_the_model(capsys):
    from cli_helper import run

    status, _, err = run(["simulate", "--heights", "4,8"], capsys)
    assert status == 2 and "--model multi-mass" in err


# --- Properties of the generated impact maps over drawn structures ------------------------

from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from rocking import IntegratorOptions  # noqa: E402

import strategies  # noqa: E402


@st.composite
def _multi_mass_impact(draw):
    """(model table, params, s, x) just before an impact of a drawn structure of 2 to 4 masses."""
    n = draw(st.sampled_from([2, 3, 4]))
    alpha = draw(strategies.alpha)
    masses = np.array(draw(st.lists(st.floats(0.1, 1.0), min_size=n, max_size=n)))
    heights = np.cumsum(draw(st.lists(st.floats(0.2, 1.0), min_size=n, max_size=n)))
    mu = masses / masses.sum()
    eta = heights / (mu @ heights)
    kappa = draw(st.lists(st.floats(1.0, 1e3), min_size=n, max_size=n))
    c = [0.0] * (n * (n + 1) // 2)
    s = draw(strategies.pivot)
    u = [draw(st.floats(-0.5, 0.5)) * math.sin(alpha) for _ in range(n)]
    u_d = [draw(strategies.rate) for _ in range(n)]
    th_d = -s * draw(st.floats(1e-3, 3.0))
    x = np.array([*u, 0.0, *u_d, th_d])
    return f"multi_mass_{n}", np.array([alpha, *mu, *eta, *kappa, *c]), s, x


def _kernel(name):
    return BUILDERS[name]()


@given(_multi_mass_impact(), st.sampled_from(LAWS))
def test_impact_maps_keep_their_properties(case, law):
    model, params, s, x = case
    spec = tables.MODELS[model]
    impact = _kernel(spec["impact"][law])
    x_plus, d_energy = (np.asarray(v).ravel() for v in impact(x, s, params, 0.9))
    d_energy = float(d_energy[0])
    energy = _kernel(spec["kernels"]["rocking_energy"])
    before = float(np.asarray(energy(x, s, params)).sum())
    full = law in spec["full_contact_laws"]
    after = float(
        np.asarray(
            _kernel(spec["kernels"]["contact_energy"])(x_plus, params) if full else energy(x_plus, -s, params)
        ).sum()
    )
    scale = max(1.0, abs(before))
    assert d_energy == pytest.approx(after - before, abs=1e-10 * scale)
    if law in ("rigid", "sticking"):
        assert d_energy <= 1e-12 * scale
    if law in ("rigid", "momentum"):  # about the new corner -s: entry 0 is the right corner
        momentum = _kernel(spec["kernels"]["angular_momentum"])
        k = 0 if -s > 0 else 1
        l_before = float(np.asarray(momentum(x, s, params)).ravel()[k])
        l_after = float(np.asarray(momentum(x_plus, -s, params)).ravel()[k])
        assert l_after == pytest.approx(l_before, abs=1e-10 * max(1.0, abs(l_before)))
    n = (len(x) - 2) // 2
    np.testing.assert_array_equal(x_plus[:n], x[:n])  # the positions do not jump
    if law == "rigid":
        np.testing.assert_allclose(x_plus[n + 1 : 2 * n + 1], 0.0, atol=0)


# --- Similitude over the multi-mass groups (Eq. 7 generalised) ------------------------------

from hypothesis import example, settings  # noqa: E402


@given(
    strategies.multi_mass_groups(),
    st.floats(0.8, 3.0),
    st.floats(1.0, 8.0),
    st.floats(0.3, 4.0),
    st.floats(0.5, 2e4),
    st.sampled_from(["sine", "wavelet"]),
    st.sampled_from(LAWS),
)
@settings(max_examples=strategies.scaled(20), deadline=None)
@example(
    groups=(0.1, (0.5, 0.5), (2 / 3, 4 / 3), (983.2935059634518, 491.6467529817259), (0.0, 0.0)),
    level=1.4140625,
    frequency_ratio=1.0,
    scale=0.75,
    mass_scale=1.0,
    kind="sine",
    law="restitution",
)  # a chatter of 160 impacts
@example(
    groups=(
        0.15,
        (1 / 3,) * 3,
        (0.573134328358209, 0.9268656716417911, 1.5000000000000002),
        (814.5586641095983,) * 3,
        (0.0,) * 3,
    ),
    level=2.0,
    frequency_ratio=5.0,
    scale=0.375,
    mass_scale=1.0,
    kind="sine",
    law="rigid",
)  # undamped: the 13th event time moves by 6e-7 between rtol 1e-9 and 1e-11
def test_similitude_holds_for_the_multi_mass_groups(groups, level, frequency_ratio, scale, mass_scale, kind, law):
    """Two structures of the same groups (alpha, m_i/M, h_i/h_c, k_i/(M p^2), zeta_j) but
    different size (p) and mass, under pulses of the same a/g (or A p/g) and omega/p: the same
    theta_max/alpha, the same theta/alpha and u_i/R against p t and the same p t of every event
    (docs: similitude)."""
    alpha, mu, eta, kappa, zetas = groups
    law = rocking.ImpactLaw(law, 0.85 if law == "restitution" else None)
    results = []
    for p, total_mass in ((1.0, 1e5), (scale, 1e5 * mass_scale)):
        s = rocking.MultiMassStructure.from_dimensionless(p, alpha, mu, eta, kappa, zetas, total_mass=total_mass)
        if kind == "sine":
            pulse = rocking.excitations.SinePulse(amplitude=level * math.tan(alpha) * s.g, omega=frequency_ratio * p)
        else:
            pulse = rocking.MPWavelet(level * math.tan(alpha) * s.g / p, frequency_ratio * p, 1.5, 0.0)
        tau = np.linspace(0, 30, 301)
        r = rocking.simulate(
            s, pulse, t_end=30 / p, t_eval=tau / p, impact=law, options=rocking.IntegratorOptions(rtol=1e-9)
        )
        results.append((s, r, pulse))
    (s1, a, pulse1), (s2, b, _) = results
    np.testing.assert_allclose(
        s1.dimensionless_groups["frequency_ratios"], s2.dimensionless_groups["frequency_ratios"], rtol=1e-10
    )
    # A chatter of impacts (events closer than 0.05 in p t) amplifies the round-off of the two
    # sets of parameters, and the return-to-contact decision is discontinuous in the state: the
    # histories may part there. Compare up to the first such pair, or the 20th event.
    tau_events = [e.t * s1.p for e in a.events]
    k = min(20, len(a.events), len(b.events))
    k = next((i for i in range(1, k) if tau_events[i] - tau_events[i - 1] < 0.05), k)
    # Impacts amplify every difference: an undamped tower may lose 1e-6 of its event times to
    # a hundredfold tighter tolerance within ten impacts. Similitude is checked over the events
    # the integration itself resolves: those on which a run at rtol 1e-11 agrees to 1e-8.
    tight = rocking.simulate(s1, pulse1, t_end=30 / s1.p, impact=law, options=rocking.IntegratorOptions(rtol=1e-11))
    k = next(
        (
            i
            for i, (e, f) in enumerate(zip(a.events[:k], tight.events))
            if e.kind != f.kind or abs(e.t - f.t) > 1e-8 * max(1.0, abs(f.t))
        ),
        min(k, len(tight.events)),
    )
    assert [e.kind for e in b.events[:k]] == [e.kind for e in a.events[:k]]
    np.testing.assert_allclose(
        [e.t * s2.p for e in b.events[:k]], [e.t * s1.p for e in a.events[:k]], rtol=1e-7, atol=1e-9
    )
    few = k == len(a.events) == len(b.events)
    tau_window = 30.0 if few else (a.events[k - 1].t * s1.p if k else 0.0)
    if few:
        assert a.overturned == b.overturned and a.n_impacts == b.n_impacts
        np.testing.assert_allclose(np.asarray(b.u_max) / s2.R, np.asarray(a.u_max) / s1.R, rtol=1e-6, atol=1e-12)
    if few or a.t_theta_max * s1.p < tau_window:
        assert b.theta_max_over_alpha == pytest.approx(a.theta_max_over_alpha, rel=1e-6, abs=1e-9)
    n = min(len(a.t), len(b.t), int(np.searchsorted(a.t * s1.p, tau_window)))
    np.testing.assert_allclose(b.theta[:n] / s2.alpha, a.theta[:n] / s1.alpha, atol=1e-5)
    np.testing.assert_allclose(
        b.u[:, :n] / s2.R, a.u[:, :n] / s1.R, atol=1e-5 * max(float(np.abs(a.u).max()) / s1.R, 1e-12)
    )


@pytest.mark.parametrize("n", [2, pytest.param(3, marks=pytest.mark.slow)])  # n = 3 expands for 20 s
def test_compact_kernel_forms_equal_the_expanded_equations(n):
    """The kernels are generated from the compact forms (gravity one symbol, substituted
    unexpanded); they are the expanded normal forms that the tests above compare, at random points."""
    mm = multimass.derive(n)
    rng = np.random.default_rng(n)
    pairs = [
        ("rhs", mm.rhs),
        ("contact_rhs", mm.contact_rhs),
        ("power", mm.power),
        ("contact_power", mm.contact_power),
        ("uplift_guards", mm.uplift_guards),
    ]
    for name, expanded in pairs:
        compact = mm.kernel_form(name)
        symbols = sorted(set().union(*(e.free_symbols for e in (*expanded, *compact))), key=str)
        for _ in range(3):
            values = {s: (1.0 if rng.random() < 0.5 else -1.0) if s == S.s else rng.uniform(0.1, 0.9) for s in symbols}
            a = np.array([float(e.subs(values)) for e in compact])
            b = np.array([float(e.subs(values)) for e in expanded])
            np.testing.assert_allclose(a, b, rtol=1e-11, atol=1e-12, err_msg=name)


def test_the_closed_form_check_proves_and_refutes():
    """derive.multimass.vanishes_at: the exact check that a law's energy change is its closed form."""
    x, m = sp.Symbol("x"), sp.Symbol("m", positive=True)
    sa, ca = sp.sin(S.alpha), sp.cos(S.alpha)
    assert multimass.vanishes_at(x * (sa**2 + ca**2) - 1, x, sp.Integer(1), sp.Integer(1))
    assert multimass.vanishes_at(m * x**2 * S.s**2 - m * x, x, sp.Integer(1), sp.Integer(1))
    assert multimass.vanishes_at((m + 1) * x - m, x, m, m + 1)
    assert not multimass.vanishes_at(x - 2, x, sp.Integer(1), sp.Integer(1))
    assert not multimass.vanishes_at(x * sa**2 - 1, x, sp.Integer(1), sp.Integer(1))
    assert not multimass.vanishes_at((m + 1) * x - m, x, m + 1, m)


@pytest.mark.parametrize("n", [2, 3, 5])
def test_a_storey_without_stiffness_is_refused_for_any_number_of_masses(n):
    # regression: k_1 = 1e-300 ran for 2 masses and was refused for 5 with an unrelated message
    with pytest.raises(ValueError, match=r"first natural frequency of .* no stable full contact"):
        rocking.MultiMassStructure(
            1.0, tuple(4.0 * (i + 1) for i in range(n)), (1e5,) * n, (1e-300,) + (4e7,) * (n - 1)
        )

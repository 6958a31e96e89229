"""User-defined rocking models (rocking.usermodel, derive/user.py): the paper's model written
through the API equals FlexibleStructure symbolically and numerically; a model the toolkit does
not ship (a rocking block carrying a tuned mass damper) derives, compiles, simulates and closes
its energy audit under every law; the compiled engine is never reused after the model changes;
bad definitions and values give a clear ValueError."""

import dataclasses
import math

import numpy as np
import pytest
import sympy as sp

import rocking as R
from rocking import model_folders
from rocking import usermodel as um
from rocking._engine import build, layout
from rocking.derive import flexible
from rocking.derive import symbols as S
from rocking.derive import user as U
from rocking.derive.model import build as build_model

theta, theta_d = sp.symbols("theta theta_d", real=True)
u, u_d, v, v_d = sp.symbols("u u_d v v_d", real=True)
H, B, m, omega_n, zeta = sp.symbols("H B m omega_n zeta", positive=True)
h, m_b, m_d, h_d, k_d, c_d = sp.symbols("h m_b m_d h_d k_d c_d", positive=True)
LAWS = [("rigid", None), ("momentum", None), ("sticking", None), ("restitution", 0.85)]


def paper_model(name="paper"):
    """The single-mass Lagrangian of the paper (model.md section 1), through the user API."""
    return um.RockingModel(
        name,
        coordinates=(um.Coordinate(theta, "rocking", theta_d), um.Coordinate(u, "length", u_d)),
        bodies=(um.Body(m, u, H),),
        half_width=B,
        parameters=(
            um.Parameter(H, "length"),
            um.Parameter(B, "length"),
            um.Parameter(m, "mass"),
            um.Parameter(omega_n, "frequency"),
            um.Parameter(zeta, "dimensionless"),
        ),
        potential=m * omega_n**2 * u**2 / 2,
        dissipation=m * 2 * zeta * omega_n * u_d**2 / 2,
    )


def tmd_model(name="tmd_block", dissipation=None):
    """A uniform rectangular block (2h high, 2B wide) carrying a tuned mass damper at height h_d."""
    return um.RockingModel(
        name,
        coordinates=(um.Coordinate(theta, "rocking", theta_d), um.Coordinate(v, "length", v_d, "TMD travel")),
        bodies=(um.Body(m_b, 0, h, inertia=m_b * (B**2 + h**2) / 3, name="block"), um.Body(m_d, v, h_d)),
        half_width=B,
        parameters=(
            um.Parameter(B, "length"),
            um.Parameter(h, "length"),
            um.Parameter(m_b, "mass"),
            um.Parameter(m_d, "mass"),
            um.Parameter(h_d, "length"),
            um.Parameter(k_d, "stiffness"),
            um.Parameter(c_d, "damping"),
        ),
        potential=k_d * v**2 / 2,
        dissipation=c_d * v_d**2 / 2 if dissipation is None else dissipation,
        title="a rocking block carrying a tuned mass damper",
    )


@pytest.fixture(scope="module")
def paper(tmp_path_factory):
    return um.load(um.generate(paper_model(), tmp_path_factory.mktemp("paper")))


@pytest.fixture(scope="module")
def tmd(tmp_path_factory):
    return um.load(um.generate(tmd_model(), tmp_path_factory.mktemp("tmd")))


def tmd_structure(model, mass_ratio=0.05, frequency_ratio=1.0, damping_ratio=0.1, scale=1.0, mass=2e4):
    """The TMD block of half-width 1 m x scale, the damper tuned to frequency_ratio x p."""
    base = dict(B=1.0 * scale, h=4.0 * scale, m_b=mass, m_d=mass_ratio * mass, h_d=7.0 * scale)
    p = model.structure(**base, k_d=1.0, c_d=1.0).p  # p does not depend on the spring
    w = frequency_ratio * p
    return model.structure(**base, k_d=base["m_d"] * w**2, c_d=2 * damping_ratio * base["m_d"] * w)


# --- The paper's model through the API -------------------------------------------------


def _per_unit_mass(expr):
    return sp.sympify(expr).subs(
        {
            H: S.H,
            B: S.B,
            omega_n: S.omega_n,
            zeta: S.zeta,
            u: S.u,
            u_d: S.u_d,
            S.th_d: S.theta_d,
            U.GRAVITY: S.g,
            S.a: S.ug_dd / S.g,
            m: 1,
        }
    )


def _same(a, b):
    """a (a user-model expression) equals b (the flexible derivation's), as rational functions
    (sin(theta)^2 = 1 - cos(theta)^2, s^2 = 1)."""
    numerator = sp.fraction(sp.together(_per_unit_mass(a) - b))[0]
    return U._expand(numerator) == 0


def test_the_paper_lagrangian_derives_the_paper_equations():
    dm = um.derive(paper_model())
    # the shipped derivation: the session's if test_derive built it, else only its flexible part
    if build_model.cache_info().currsize:
        dim, impact_maps = build_model().dimensional, build_model().impact_maps
    else:
        dim, impact_maps = flexible.derive_dimensional(), flexible.derive_impact_maps()
    for i in range(2):
        assert _same(dm.forcing[i] / m, dim.forcing[i])
        for j in range(2):
            assert _same(dm.mass_matrix[i, j] / m, dim.mass_matrix[i, j])
    # the reactions over g of the corner that lifts, and full contact
    assert _same(dm.uplift_guards[0], dim.reactions[-1] / S.g)
    assert _same(dm.uplift_guards[1], dim.reactions[1] / S.g)
    assert _same(dm.contact_rhs[2], dim.contact_forcing) and dm.contact_rhs[3] == 0
    # every impact law, and the energy change of each
    for law in impact_maps:
        (u_plus,), theta_plus = dm.impact[law.name]
        assert _same(u_plus, law.u_d) and _same(theta_plus, law.theta_d), law.name
        assert _same(dm.impact_energy_change[law.name] / m, flexible.impact_energy_change(law, dim)), law.name
    assert _same(dm.energy[0] / m, dim.kinetic) and _same(dm.energy[1] / m, dim.gravitational)
    for k, index in ((1, 0), (-1, 1)):
        assert _same(dm.angular_momentum[index] / m, dim.angular_momentum[k])
    assert _same(dm.scales["p"], sp.sqrt(S.g / sp.sqrt(S.H**2 + S.B**2)))


def _events(response):
    return [(e.kind, e.phase_before, e.phase_after) for e in response.events], np.array([e.t for e in response.events])


EXCITATIONS = {
    "wavelet": lambda p: R.MPWavelet(A=0.6, omega=3 * p, gamma=2.0, phi=0.5, t0=4.0),
    "sine": lambda p: R.SinePulse(amplitude=0.2 * 9.81, omega=4 * p),
    "record": lambda p: R.GroundAcceleration(
        np.arange(0, 12, 0.01), 1.8 * np.sin(2.1 * np.arange(0, 12, 0.01)) * np.exp(-0.2 * np.arange(0, 12, 0.01))
    ),
}


@pytest.mark.parametrize("law, restitution", LAWS)
@pytest.mark.parametrize("kind", sorted(EXCITATIONS))
def test_the_paper_lagrangian_reproduces_flexible_structure(paper, law, restitution, kind):
    flexible_structure = R.FlexibleStructure(H=10.0, B=1.5, omega_n=8.0, zeta=0.05)
    user = paper.structure(H=10.0, B=1.5, m=1000.0, omega_n=8.0, zeta=0.05)
    assert user.p == pytest.approx(flexible_structure.p, rel=1e-15)
    assert user.alpha == pytest.approx(flexible_structure.alpha, rel=1e-15)
    excitation = EXCITATIONS[kind](flexible_structure.p)
    a = R.simulate(flexible_structure, excitation, impact=R.ImpactLaw(law, restitution))
    b = R.simulate(user, excitation, impact=R.ImpactLaw(law, restitution))
    assert a.n_impacts > 0 and not a.overturned
    assert (a.n_impacts, a.n_uplifts, a.overturned) == (b.n_impacts, b.n_uplifts, b.overturned)
    kinds_a, times_a = _events(a)
    kinds_b, times_b = _events(b)
    assert kinds_a == kinds_b
    # the two differ only in how the same equations are written (rounding, ~1e-16 per
    # evaluation); measured: event times within 1.5e-12 (relative, from t = 1 s), theta_max
    # within 2.3e-13, theta within 2.5e-13 rad, u within 7e-11 of u_max (where it is steep)
    np.testing.assert_array_less(np.abs(times_b - times_a) / np.maximum(times_a, 1.0), 5e-12)
    assert b.theta_max == pytest.approx(a.theta_max, rel=1e-12)
    assert b.t_theta_max == pytest.approx(a.t_theta_max, abs=1e-12)
    assert b.u_max[0] == pytest.approx(a.u_max, rel=5e-12)
    np.testing.assert_allclose(b.theta, a.theta, rtol=0, atol=1e-12)
    # both finish in closed form once settled in full contact (docs: *Phases and transitions*),
    # from the same step
    t_free = a.stats["t_free_contact"]
    assert b.stats["t_free_contact"] == (None if t_free is None else pytest.approx(t_free, rel=1e-10))
    np.testing.assert_allclose(b.u[0], a.u, rtol=0, atol=5e-10 * a.u_max)
    np.testing.assert_allclose(b.energy, a.energy, rtol=0, atol=1e-9 * np.max(np.abs(a.energy)))
    assert b.model == "paper"


def test_free_rocking_from_an_initial_state_equals_flexible_structure(paper):
    flexible_structure = R.FlexibleStructure(H=10.0, B=1.5, omega_n=8.0, zeta=0.05)
    user = paper.structure(H=10.0, B=1.5, m=1000.0, omega_n=8.0, zeta=0.05)
    initial = (0.01, 0.05, 0.0, 0.0)  # u [m], theta [rad], u' [m/s], theta' [rad/s]
    a = R.simulate(flexible_structure, None, t_end=15.0, initial=initial)
    b = R.simulate(user, None, t_end=15.0, initial=initial)
    assert a.n_impacts == b.n_impacts > 2
    np.testing.assert_allclose(_events(b)[1], _events(a)[1], rtol=0, atol=5e-12)
    assert b.events[0].state_before == pytest.approx(a.events[0].state_before, abs=1e-12)


# --- A model the toolkit does not ship: a rocking block with a tuned mass damper ---------


@pytest.mark.parametrize("law, restitution", LAWS)
def test_tmd_block_simulates_and_closes_its_energy_audit(tmd, law, restitution):
    structure = tmd_structure(tmd)
    excitation = R.MPWavelet(A=1.2, omega=4 * structure.p, gamma=2.0, phi=0.5, t0=3.0)
    response = R.simulate(structure, excitation, impact=R.ImpactLaw(law, restitution))
    assert response.n_impacts >= 3 and not response.overturned
    assert response.u.shape == (1, len(response.t))
    assert response.energy_balance_residual < 1e-5
    # the balance itself: E(t) - E(0) = W_ground - D_damping - impact losses, at every output point
    balance = (
        response.energy - response.energy[0] - (response.ground_work - response.damping_work - response.impact_loss)
    )
    assert np.max(np.abs(balance)) < 1e-5 * np.max(np.abs(response.energy))
    assert response.damping_work[-1] > 0
    for event in response.impacts:
        if law in ("rigid", "sticking"):
            assert event.energy_after <= event.energy_before + 1e-12 * abs(event.energy_before)
        if law in ("rigid", "momentum") and event.phase_after != 0:  # about the new corner, conserved
            assert event.angular_momentum_after == pytest.approx(event.angular_momentum_before, rel=1e-10)


def test_tmd_block_impact_maps_hold_their_energy_changes(tmd):
    """Each map's closed-form energy change equals the energies' difference, at random states."""
    structure = tmd_structure(tmd)
    params = structure.model_params()
    energy, contact = tmd.function("energy"), tmd.function("contact_energy")
    rng = np.random.default_rng(7)
    for _ in range(20):
        x = np.array([rng.uniform(-0.2, 0.2), 0.0, rng.uniform(-1, 1), rng.uniform(-1, 1)])
        s = float(rng.choice([-1.0, 1.0]))
        before = float(energy(x, s, params).full().sum())
        for law, full in (("rigid", False), ("momentum", False), ("sticking", True), ("restitution", False)):
            x_plus, change = tmd.function(f"impact_{law}")(x, s, params, 0.7)
            x_plus = x_plus.full().ravel()
            after = float((contact(x_plus, params) if full else energy(x_plus, -s, params)).full().sum())
            assert float(change) == pytest.approx(after - before, abs=1e-13), law
            if law in ("rigid", "sticking"):
                assert float(change) <= 1e-15


def test_tmd_block_uplifts_where_the_statics_says(tmd):
    """At rest (v = v' = 0) the damper's spring is slack and it follows the ground, so the base
    lifts when the block's inertia force about the corner beats the weight of both masses:
    ug''/g = B (m_b + m_d) / (m_b h)."""
    structure = tmd_structure(tmd, mass_ratio=0.1)
    B_, h_, mb, md = (structure.values[k] for k in ("B", "h", "m_b", "m_d"))
    threshold = B_ * (mb + md) / (mb * h_)
    guards = tmd.function("uplift_guards")
    for a in (threshold, -threshold):
        reactions = guards(np.zeros(4), structure.model_params(), a).full().ravel()
        assert min(abs(reactions)) == pytest.approx(0.0, abs=1e-14)
    assert guards(np.zeros(4), structure.model_params(), 0.0).full().ravel() == pytest.approx([0.5, 0.5])


def test_tmd_block_with_a_vanishing_damper_is_housners_block(tmd):
    """The rigid limit, checked against the shipped RigidBlock (p^2 = 3g/(4R), Housner's
    coefficient 1 - 1.5 sin^2(alpha) from the same angular momentum): a damper of 1e-9 of the
    block's mass changes the response by about that much."""
    structure = tmd.structure(B=1.0, h=4.0, m_b=2e4, m_d=2e-5, h_d=7.0, k_d=1e-3, c_d=1e-5)
    block = R.RigidBlock(H=4.0, B=1.0, kind="rectangular")
    assert structure.p == pytest.approx(block.p, rel=1e-9)
    excitation = R.MPWavelet(A=0.8, omega=3 * block.p, gamma=2.0, phi=0.5, t0=2.0)
    a, b = R.simulate(block, excitation), R.simulate(structure, excitation)
    assert a.n_impacts == b.n_impacts > 2
    assert b.theta_max == pytest.approx(a.theta_max, rel=1e-6)
    np.testing.assert_allclose(_events(b)[1], _events(a)[1], atol=1e-5)


def test_similitude_holds_for_a_user_model(tmd):
    """Equal dimensionless groups, different sizes and masses: the same theta(tau)."""
    small, large = tmd_structure(tmd), tmd_structure(tmd, scale=3.0, mass=5e5)
    for name, value in small.dimensionless_groups.items():
        assert large.dimensionless_groups[name] == pytest.approx(value, rel=1e-12)
    runs = []
    for structure in (small, large):
        excitation = R.MPWavelet(
            A=1.2 * math.sqrt(3.0) if structure is large else 1.2,
            omega=4 * structure.p,
            gamma=2.0,
            phi=0.5,
            t0=3.0 * small.p / structure.p,
        )
        runs.append(
            R.simulate(structure, excitation, t_end=40 / structure.p, t_eval=np.linspace(0, 40, 401) / structure.p)
        )
    np.testing.assert_allclose(runs[1].theta, runs[0].theta, atol=1e-9)
    assert runs[1].u_max[0] / large.R == pytest.approx(runs[0].u_max[0] / small.R, rel=1e-8)


# --- Generation, compilation and the cache ------------------------------------------------


def test_the_compiled_model_is_cached_and_never_reused_after_a_change(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path / "cache"))  # an empty cache: every build shows
    folder = tmp_path / "model"
    first = um.load(um.generate(tmd_model("tmd_cache"), folder))
    version = first.compile()
    path = first.library.path
    assert "tmd_cache" in path and str(build.cache_root()) in path
    # the same folder, read again by a new process (the in-memory caches emptied): reused from disk
    model_folders._LOADED.clear()
    build._LIBRARIES.clear()
    capsys.readouterr()
    again = um.load(folder)
    assert again.compile() == version and again.library.path == path
    assert "compiling" not in capsys.readouterr().err
    structure = tmd_structure(again)
    excitation = R.MPWavelet(A=1.2, omega=4 * structure.p, gamma=2.0, phi=0.5, t0=3.0)
    before = R.simulate(structure, excitation)
    # the model changes (twice the damping, written into the dissipation): a new build, new numbers
    um.generate(tmd_model("tmd_cache", dissipation=c_d * v_d**2), folder)
    changed = um.load(folder)
    assert changed.digest != again.digest
    assert changed.compile() != version and changed.library.path != path
    assert "compiling" in capsys.readouterr().err
    after = R.simulate(tmd_structure(changed), excitation)
    assert after.damping_work[-1] != pytest.approx(before.damping_work[-1], rel=0.1)
    # a generated file edited by hand is refused, never compiled (the manifest is the check)
    kernels = folder / um.KERNELS_FILE
    kernels.write_text(kernels.read_text() + "\n# edited\n")
    with pytest.raises(ValueError, match="does not match the manifest"):
        um.load(folder)


def test_a_user_folder_is_verified_before_it_runs_and_any_title_is_safe(tmp_path):
    title = 'C:\\models\\tmd """ raise SystemExit(3) """ "quoted"'
    folder = tmp_path / "tmd"
    model = dataclasses.replace(tmd_model("tmd_title"), title=title)
    loaded = um.load(um.generate(model, folder))
    assert loaded.title == title and (folder / model_folders.MANIFEST_FILE).is_file()
    kernels = folder / model_folders.KERNELS_FILE
    good = kernels.read_bytes()
    for damaged in (good.replace(b"ca.", b"cb.", 1), good + b"\nraise SystemExit(0)\n"):
        kernels.write_bytes(damaged)
        model_folders._LOADED.clear()
        with pytest.raises(ValueError, match=r"does not match the manifest.*nothing of it was run"):
            um.load(folder)
    with pytest.raises(ValueError, match="at most 64 characters"):
        um.generate(tmd_model("m" * 250), tmp_path / "long")
    assert not (tmp_path / "long").exists()


def test_generation_is_deterministic(tmp_path):
    a = um.render(tmd_model())
    b = um.render(tmd_model())
    assert a == b and set(a) == {um.KERNELS_FILE, um.TABLE_FILE}
    assert "do not edit" in a[um.KERNELS_FILE]


# --- Bad input ---------------------------------------------------------------------------


def _replace(model, **changes):
    import dataclasses

    return dataclasses.replace(model, **changes)


def test_a_model_without_theta_is_refused():
    model = _replace(tmd_model(), coordinates=(um.Coordinate(v, "length", v_d),))
    with pytest.raises(ValueError, match="rocking angle theta"):
        um.derive(model)


def test_an_undeclared_symbol_is_an_unknown_parameter():
    model = _replace(tmd_model(), potential=k_d * v**2 / 2 + sp.Symbol("k_3") * v**4)
    with pytest.raises(ValueError, match=r"unknown parameters \['k_3'\]"):
        um.derive(model)


def test_positions_must_be_in_the_base_frame():
    model = _replace(tmd_model(), bodies=(um.Body(m_b, 0, h), um.Body(m_d, v + h_d * theta, h_d)))
    with pytest.raises(ValueError, match="base's frame"):
        um.derive(model)


def test_a_coordinate_without_inertia_is_refused():
    w = sp.Symbol("w", real=True)
    model = _replace(
        tmd_model(),
        coordinates=(*tmd_model().coordinates, um.Coordinate(w, "length", sp.Symbol("w_d"))),
        potential=k_d * v**2 / 2 + k_d * w**2 / 2,
    )
    with pytest.raises(ValueError, match="singular"):
        um.derive(model)


def test_reserved_and_repeated_names_are_refused():
    with pytest.raises(ValueError, match="derivation's own"):
        um.derive(_replace(tmd_model(), parameters=(*tmd_model().parameters, um.Parameter(sp.Symbol("_c1"), "mass"))))
    with pytest.raises(ValueError, match="Python identifier"):
        um.derive(_replace(tmd_model(), name="my model"))
    with pytest.raises(ValueError, match="unknown dimension"):
        um.derive(_replace(tmd_model(), parameters=(um.Parameter(B, "furlong"), *tmd_model().parameters[1:])))


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(k_d=-1744.0), r"not a stable equilibrium.*k_d = -1744"),
        (dict(c_d=-264.0), r"adds energy.*negative dashpot; check c_d = -264"),
        (dict(k_d=-1e-3 * 1744.0), r"not a stable equilibrium"),
    ],
)
def test_a_structure_that_cannot_stand_is_refused_naming_its_parameters(tmd, change, message):
    good = tmd_structure(tmd)
    with pytest.raises(ValueError, match=message):
        tmd.structure(**{**good.values, **change})
    tmd.structure(**{**good.values, "c_d": 0.0})  # no damping stands (and rocks for ever)


def test_bad_values_of_a_structure_are_refused(tmd):
    good = dict(B=1.0, h=4.0, m_b=2e4, m_d=1e3, h_d=7.0, k_d=1e3, c_d=1e2)
    with pytest.raises(ValueError, match=r"unknown parameters \['k'\]"):
        tmd.structure(**good, k=1.0)
    with pytest.raises(ValueError, match=r"missing parameters \['c_d'\]"):
        tmd.structure(**{k: val for k, val in good.items() if k != "c_d"})
    with pytest.raises(ValueError, match="finite"):
        tmd.structure(**{**good, "h": math.nan})
    with pytest.raises(ValueError, match=r"not positive definite.*check m_d = -10$"):
        tmd.structure(**{**good, "m_d": -10.0})
    with pytest.raises(ValueError, match="not a folder; write a generated model"):
        um.load(tmd.folder / "nowhere")
    structure = tmd.structure(**good)
    with pytest.raises(ValueError, match="initial must be the state"):
        R.simulate(structure, None, t_end=1.0, initial=(0.0, 0.1))


def test_a_sweep_over_a_user_model_equals_its_simulations(tmd, tmp_path):
    from rocking.sweep import run_sweep

    ratios = np.array([0.02, 0.05, 0.1])
    structures = [tmd_structure(tmd, mass_ratio=r) for r in ratios]
    excitation = R.MPWavelet(A=1.0, omega=5.0, gamma=2.0, phi=0.5, t0=3.0)
    cases = um.sweep_cases(structures, excitation, impact="momentum", dim="mass_ratio", coords=ratios)
    result = run_sweep(cases, R.Execution(cache_dir=tmp_path, workers=2))
    again = run_sweep(cases, R.Execution(cache_dir=tmp_path))
    assert again.n_cached_chunks >= 1 and again.code_version == tmd.compile()
    singles = [R.simulate(s, excitation, impact="momentum") for s in structures]
    np.testing.assert_allclose(result.field("theta_max"), [r.theta_max for r in singles], rtol=1e-12)
    np.testing.assert_array_equal(result.field("n_impacts"), [r.n_impacts for r in singles])
    assert np.all(result.field("energy_residual") < 1e-5)
    ds = result.to_dataset()
    np.testing.assert_allclose(ds["theta_max_over_alpha"], [r.theta_max / s.alpha for r, s in zip(singles, structures)])
    with pytest.raises(ValueError, match="UserStructure"):
        um.sweep_cases([R.RigidBlock(H=4.0, B=1.0)], excitation)


def two_mass_model():
    """The shipped two-mass shear structure (model.md section 10), written through the API."""
    u1, u2, u1_d, u2_d = sp.symbols("u1 u2 u1_d u2_d", real=True)
    h1, h2, m1, m2, k1, k2, c11, c12, c22 = sp.symbols("h1 h2 m1 m2 k1 k2 c11 c12 c22", real=True)
    return um.RockingModel(
        "two_mass",
        coordinates=(
            um.Coordinate(theta, "rocking", theta_d),
            um.Coordinate(u1, "length", u1_d),
            um.Coordinate(u2, "length", u2_d),
        ),
        bodies=(um.Body(m1, u1, h1), um.Body(m2, u2, h2)),
        half_width=B,
        parameters=(
            um.Parameter(B, "length"),
            *(um.Parameter(x, "length") for x in (h1, h2)),
            *(um.Parameter(x, "mass") for x in (m1, m2)),
            *(um.Parameter(x, "stiffness") for x in (k1, k2)),
            *(um.Parameter(x, "damping") for x in (c11, c12, c22)),
        ),
        potential=k1 * u1**2 / 2 + k2 * (u2 - u1) ** 2 / 2,
        dissipation=(c11 * u1_d**2 + 2 * c12 * u1_d * u2_d + c22 * u2_d**2) / 2,
    )


@pytest.fixture(scope="module")
def two_mass(tmp_path_factory):
    return um.load(um.generate(two_mass_model(), tmp_path_factory.mktemp("two_mass")))


@pytest.mark.parametrize("law, restitution", LAWS)
def test_the_two_mass_lagrangian_reproduces_multi_mass_structure(two_mass, law, restitution):
    """The API expresses the shipped multi-mass model too: the same numbers as MultiMassStructure."""
    model = two_mass
    shipped = R.MultiMassStructure(B=1.5, heights=(6.0, 12.0), masses=(2e4, 1e4), stiffnesses=(4e6, 2e6), zeta=0.05)
    C = shipped.damping_matrix
    user = model.structure(
        B=1.5, h1=6.0, h2=12.0, m1=2e4, m2=1e4, k1=4e6, k2=2e6, c11=C[0, 0], c12=C[0, 1], c22=C[1, 1]
    )
    assert user.p == pytest.approx(shipped.p, rel=1e-14) and user.R == pytest.approx(shipped.R, rel=1e-14)
    excitation = R.MPWavelet(A=0.8, omega=3 * shipped.p, gamma=2.0, phi=0.5, t0=4.0)
    a = R.simulate(shipped, excitation, impact=R.ImpactLaw(law, restitution))
    b = R.simulate(user, excitation, impact=R.ImpactLaw(law, restitution))
    assert a.n_impacts == b.n_impacts > 0 and a.n_uplifts == b.n_uplifts
    assert b.theta_max == pytest.approx(a.theta_max, rel=1e-10)
    np.testing.assert_allclose(b.u_max, a.u_max, rtol=1e-9)
    np.testing.assert_allclose(_events(b)[1], _events(a)[1], rtol=1e-11)


def test_the_build_key_follows_the_generated_interface():
    """A change of the layouts (the header generated from layout.py, compiled with engine.c)
    is a new build: the key covers the header as well as the kernels and the engine."""
    base = build.build_key("engine", "kernels", "header")
    assert build.build_key("engine", "kernels", "header ") != base
    assert build.build_key("engine", "kernels ", "header") != base
    assert build.build_key("engine", "kernels", "header", "digest") != base
    assert build.build_key("engine", "kernels", "header") == base


def test_masses_are_constants_and_dimensions_are_checked():
    with pytest.raises(ValueError, match="masses and inertias are constants"):
        um.derive(_replace(tmd_model(), bodies=(um.Body(m_b * (1 + v), 0, h), um.Body(m_d, v, h_d))))
    with pytest.raises(ValueError, match="three integer exponents"):
        um.derive(_replace(tmd_model(), parameters=(um.Parameter(B, 5), *tmd_model().parameters[1:])))
    with pytest.raises(ValueError, match="not a SymPy expression"):
        um.derive(_replace(tmd_model(), potential="k_d * (v"))


def test_a_demand_map_of_a_user_model_is_its_simulations(tmd):
    """maps.demand_map over a user model's dimensionless groups: each point is simulate() of the
    structure under the wavelet of those groups; the map runs on the model's own engine build."""
    structure = tmd_structure(tmd)
    b = R.bins.get_bin("1B")
    ds = R.maps.demand_map("1B", structure, [2.0, 4.0], [0.5, 1.0], execution=R.Execution(use_cache=False))
    assert ds.attrs["model"] == tmd.name and ds.attrs["alpha"] == structure.alpha
    for w, a in [(2.0, 1.0), (4.0, 1.0), (4.0, 0.5)]:
        r = R.simulate(structure, R.MPWavelet.from_groups(structure, w, a, b.gamma, b.phi))
        point = float(ds["theta_max_over_alpha"].sel(omega_over_p=w, amplitude=a))
        assert point == pytest.approx(r.theta_max_over_alpha, rel=1e-9, abs=1e-12)
    assert float(ds["theta_max_over_alpha"].max()) > 0.05
    with pytest.raises(ValueError, match="its own slenderness"):
        R.maps.demand_map("1B", structure, [2.0], [0.5], alpha=0.3)


def test_structure_cases_of_a_user_model_family(tmd):
    """sweep.structure_cases takes user structures of one model and one p (here the damper's mass
    ratio varied, which keeps p only when the total mass is kept: so vary its damping instead)."""
    family = [tmd_structure(tmd, damping_ratio=z) for z in (0.05, 0.1, 0.2)]
    pulse = R.MPWavelet.from_groups(family[0], 3.0, 1.0)
    result = R.sweep.run_sweep(
        R.sweep.structure_cases(family, pulse, dim="zeta_d", coords=[0.05, 0.1, 0.2]), R.Execution(use_cache=False)
    )
    singles = [R.simulate(s, pulse).theta_max for s in family]
    np.testing.assert_allclose(result.field("theta_max"), singles, rtol=1e-12)


def test_user_model_cases_without_their_library_are_refused(tmd):
    """Run on the shipped engine, a user model's cases would integrate another model's equations."""
    import dataclasses

    structure = tmd_structure(tmd)
    cases = R.sweep.structure_cases([structure], R.MPWavelet.from_groups(structure, 3.0, 1.0))
    with pytest.raises(ValueError, match="need its engine build"):
        R.sweep.run_sweep(dataclasses.replace(cases, source=None), R.Execution(use_cache=False))


# --- Spectra over a user model: its first natural frequency and how it is scaled ----------


def test_first_frequency_and_damping_of_the_tmd_block_from_its_linearisation(tmd):
    s = tmd_structure(tmd, frequency_ratio=3.0, damping_ratio=0.2)
    # in full contact the block stands still: the damper alone, on its spring and dashpot
    w = math.sqrt(s.values["k_d"] / s.values["m_d"])
    np.testing.assert_allclose(s.natural_frequencies(), [w], rtol=1e-12)
    assert s.first_mode_damping_ratio() == pytest.approx(0.2, rel=1e-12)
    t = R.spectra.with_first_frequency(s, 2 * w)
    assert t.natural_frequencies()[0] == pytest.approx(2 * w, rel=1e-12)
    assert t.values["k_d"] == pytest.approx(4 * s.values["k_d"], rel=1e-12)
    assert t.values["c_d"] == pytest.approx(2 * s.values["c_d"], rel=1e-12)  # the damping ratio kept
    assert t.first_mode_damping_ratio() == pytest.approx(0.2, rel=1e-12)
    assert (t.p, t.alpha, t.values["m_d"], t.values["h_d"]) == (s.p, s.alpha, s.values["m_d"], s.values["h_d"])
    kept = s.with_first_frequency(2 * w, damping=())
    assert kept.values["c_d"] == s.values["c_d"] and kept.first_mode_damping_ratio() == pytest.approx(0.1)


def test_a_spectrum_of_the_paper_lagrangian_is_flexible_structures(paper):
    """The paper's model through the user API, scaled through its omega_n parameter (found by root
    finding: it is not a stiffness), gives FlexibleStructure's spectrum."""
    user = paper.structure(H=10.0, B=1.5, m=1000.0, omega_n=8.0, zeta=0.05)
    flexible = R.FlexibleStructure(H=10.0, B=1.5, omega_n=8.0, zeta=0.05)
    with pytest.raises(ValueError, match="declares no parameter of dimension 'stiffness'"):
        R.spectra.with_first_frequency(user, 12.0)
    pulse = R.MPWavelet(A=0.6, omega=2.5, gamma=2.0, phi=0.0, t0=3.0)
    grid = np.array([3.0, 8.0, 20.0])
    mine = R.spectra.structure_spectrum(pulse, user, omega_n=grid, stiffness="omega_n", damping=())
    theirs = R.spectra.structure_spectrum(pulse, flexible, omega_n=grid)
    assert mine.zeta == pytest.approx(0.05, rel=1e-10) and mine.p == pytest.approx(theirs.p, rel=1e-12)
    np.testing.assert_allclose(
        [s.values["omega_n"] for s in (user.with_first_frequency(w, stiffness="omega_n") for w in grid)],
        grid,
        rtol=1e-11,
    )
    assert np.any(theirs.theta_max_over_alpha > 0)
    np.testing.assert_allclose(mine.theta_max_over_alpha, theirs.theta_max_over_alpha, rtol=1e-8, atol=1e-12)


def test_a_spectrum_of_the_tmd_block_is_its_simulations(tmd):
    s = tmd_structure(tmd, frequency_ratio=3.0, damping_ratio=0.2)
    pulse = R.MPWavelet(A=1.0, omega=4 * s.p, gamma=2.0, phi=0.5, t0=3.0)
    grid = np.array([2.0, 6.0, 15.0])
    spectrum = R.spectra.structure_spectrum(pulse, s, omega_n=grid)
    assert spectrum.result.cases.library is tmd.library and spectrum.zeta == pytest.approx(0.2, rel=1e-12)
    direct = [R.simulate(R.spectra.with_first_frequency(s, w), pulse).theta_max / s.alpha for w in grid]
    np.testing.assert_allclose(spectrum.theta_max_over_alpha, direct, rtol=1e-9, atol=1e-12)
    assert len(set(np.round(direct, 9))) > 1  # the damper's frequency matters


def test_bad_frequency_scalings_are_refused(tmd):
    s = tmd_structure(tmd)
    for kwargs, message in [
        (dict(stiffness="k_3"), "not parameters"),
        (dict(stiffness="k_d", damping="k_d"), "both stiffness and damping"),
        (dict(stiffness="h"), "does not bring"),
    ]:
        with pytest.raises(ValueError, match=message):
            s.with_first_frequency(5.0, **kwargs)
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="omega_n"):
            s.with_first_frequency(bad)
    with pytest.raises(ValueError, match="user model"):
        R.spectra.with_first_frequency(R.FlexibleStructure(H=10.0, B=1.0, omega_n=8.0, zeta=0.05), 5.0, stiffness="k")


def test_a_user_model_sweep_on_processes_and_on_a_cluster_equals_the_threaded_run(tmd):
    """Each worker builds the model's engine from the verified source the cases carry (a spawned
    process has nothing of this one in memory): the summaries equal the threaded run bit for bit."""
    import concurrent.futures as cf
    import multiprocessing
    import pickle

    structures = [tmd_structure(tmd, mass_ratio=r) for r in (0.02, 0.05, 0.1, 0.2)]
    cases = um.sweep_cases(structures, R.MPWavelet(A=1.0, omega=5.0, gamma=2.0, phi=0.5, t0=3.0))
    sent = pickle.loads(pickle.dumps(cases.source))
    assert sent == tmd.source and sent.digest == tmd.digest and b"BUILDERS" in sent.kernels
    threads = R.sweep.run_sweep(cases, R.Execution(workers=2, use_cache=False, chunk_size=1)).summaries
    assert np.all(threads[:, layout.SUM["STATUS"]] >= 0)
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        procs = R.sweep.run_sweep(cases, R.Execution(workers=pool, use_cache=False, chunk_size=1)).summaries
    np.testing.assert_array_equal(procs, threads)
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as cl,
        distributed.Client(cl) as client,
    ):
        remote = R.sweep.run_sweep(cases, R.Execution(workers=client, use_cache=False, chunk_size=1)).summaries
    np.testing.assert_array_equal(remote, threads)


def test_a_model_source_that_does_not_match_its_digest_is_never_run(tmd):
    """What a worker receives is checked before any of it runs: changed bytes are refused."""
    changed = dataclasses.replace(tmd.source, digest="0" * 64)
    with pytest.raises(model_folders.DamagedModelFolder, match="does not match its digest"):
        _ = changed.library
    planted = dataclasses.replace(tmd.source, digest="1" * 64, kernels=b"raise SystemExit('ran')\n")
    with pytest.raises(model_folders.DamagedModelFolder, match="nothing of it was run"):
        _ = planted.library


@pytest.mark.parametrize(
    "model, closed_form",
    [(paper_model, True), (tmd_model, True), (two_mass_model, False)],
    ids=lambda v: getattr(v, "__name__", v),
)
def test_a_user_model_finishes_in_closed_form_where_derive_proves_it(model, closed_form):
    """derive.settle.free_contact proves the full contact of the paper's Lagrangian and of the TMD
    block a linear free vibration with bounded guards (they get the contact_matrix and
    coordinate_reach kernels, docs: *Phases and transitions*); of the two-mass example it does not
    (its kernels are absent, and it is integrated to its end)."""
    from rocking.derive import user

    _, spec = user.function_specs(user.derive(model()))
    assert ("contact_matrix" in spec.kernels) is closed_form
    assert ("coordinate_reach" in spec.kernels) is closed_form
    # the settled-demand certificate needs that proof and the least potential at an angle
    assert ("settle_potential" in spec.kernels) is closed_form
    assert spec.settle_laws == (("rigid", "sticking") if closed_form else ())


def test_a_model_whose_masses_are_not_provably_positive_gets_no_certificate():
    """The `rigid` and `sticking` laws never add energy because their change is minus a kinetic
    energy: a sum of squares weighted by the masses and inertias. With a mass symbol of no
    sign, that proves nothing, and the model never stops early."""
    from rocking.derive import user

    m_any = sp.Symbol("m", real=True)
    model = dataclasses.replace(
        paper_model("unsigned"),
        bodies=(um.Body(m_any, u, H),),
        parameters=(*paper_model().parameters[:2], um.Parameter(m_any, "mass"), *paper_model().parameters[3:]),
        potential=m_any * omega_n**2 * u**2 / 2,
        dissipation=m_any * 2 * zeta * omega_n * u_d**2 / 2,
    )
    _, spec = user.function_specs(user.derive(model))
    assert "settle_potential" not in spec.kernels and spec.settle_laws == ()


@pytest.mark.parametrize("law", ["rigid", "sticking", "momentum"])
def test_the_paper_lagrangian_stops_early_where_flexible_structure_does(paper, law):
    """A user model gets the settled-demand certificate from the same derivation as the shipped
    models: its sweeps stop where FlexibleStructure's do, under the laws proved never to gain
    energy only, and the theta_max of a run that stopped early is that of the whole run."""
    grid = (2.0, 5.0, 8.0, 12.0, 20.0)
    users = [paper.structure(H=10.0, B=1.5, m=1000.0, omega_n=w, zeta=0.05) for w in grid]
    flexible = [R.FlexibleStructure(H=10.0, B=1.5, omega_n=w, zeta=0.05) for w in grid]
    early = R.IntegratorOptions(stop_when_settled=True)
    execution = R.Execution(use_cache=False)
    for A in (1.0, 1.5):
        pulse = R.MPWavelet(A=A, omega=3.0, gamma=2.0, phi=0.0, t0=5.0)
        mine, theirs, whole = (
            R.sweep.run_sweep(R.sweep.structure_cases(family, pulse, impact=law, t_end=200.0, options=o), execution)
            for family, o in ((users, early), (flexible, early), (users, None))
        )
        np.testing.assert_array_equal(mine.field("settled"), theirs.field("settled"))
        assert bool(mine.field("settled").any()) is (law != "momentum")
        assert not whole.field("settled").any()
        np.testing.assert_allclose(mine.field("theta_max"), theirs.field("theta_max"), rtol=1e-10)
        np.testing.assert_array_equal(mine.field("theta_max"), whole.field("theta_max"))
        np.testing.assert_array_equal(mine.field("overturned"), whole.field("overturned"))


def test_a_tmd_block_sweep_stops_early_with_its_whole_runs_demand(tmd):
    family = [tmd_structure(tmd, damping_ratio=z) for z in (0.02, 0.05, 0.1)]
    pulse = R.MPWavelet(A=1.0, omega=5.0, gamma=2.0, phi=0.5, t0=3.0)
    early = R.IntegratorOptions(stop_when_settled=True)
    result = R.sweep.run_sweep(
        R.sweep.structure_cases(family, pulse, t_end=200.0, options=early), R.Execution(use_cache=False)
    )
    assert np.all(result.field("settled") == 1)
    whole = [R.simulate(s, pulse, t_end=200.0) for s in family]
    assert all(r.n_impacts > 0 for r in whole)
    np.testing.assert_array_equal(result.field("theta_max"), [r.theta_max for r in whole])


def test_the_tmd_block_finishes_in_closed_form_with_its_energy_balance(tmd):
    structure = tmd_structure(tmd)
    pulse = R.SinePulse(0.5 * 9.81 * structure.alpha, 2 * structure.p)
    r = R.simulate(structure, pulse, t_end=60.0 / structure.p)
    assert r.n_uplifts == 0 and r.stats["t_free_contact"] is not None
    assert r.energy_balance_residual < 1e-6


def flywheel_model():
    """A block carrying a flywheel on a torsional spring: a coordinate that is an angle."""
    phi, phi_d = sp.symbols("phi phi_d", real=True)
    m_f, h_f, I_f, k_f, c_f = sp.symbols("m_f h_f I_f k_f c_f", positive=True)
    return um.RockingModel(
        "flywheel_block",
        coordinates=(
            um.Coordinate(theta, "rocking", theta_d),
            um.Coordinate(phi, "angle", phi_d, "rotation of the flywheel relative to the block"),
        ),
        bodies=(
            um.Body(m_b, 0, h, inertia=m_b * (B**2 + h**2) / 3, name="block"),
            um.Body(m_f, 0, h_f, inertia=I_f, angle=phi, name="flywheel"),
        ),
        half_width=B,
        parameters=(
            um.Parameter(B, "length"),
            um.Parameter(h, "length"),
            um.Parameter(m_b, "mass"),
            um.Parameter(m_f, "mass"),
            um.Parameter(h_f, "length"),
            um.Parameter(I_f, (1, 2, 0)),
            um.Parameter(k_f, (1, 2, -2)),
            um.Parameter(c_f, (1, 2, -1)),
        ),
        potential=k_f * phi**2 / 2,
        dissipation=c_f * phi_d**2 / 2,
    )


def test_exports_name_each_coordinate_by_its_symbol_and_unit(tmp_path):
    """An angle beside theta is exported as itself in rad, not as u [m]; a length as itself in m."""
    from rocking.history import _own_coordinates, write_history

    model = um.load(um.generate(flywheel_model(), tmp_path / "flywheel"))
    s = model.structure(B=1.0, h=4.0, m_b=2e4, m_f=500.0, h_f=6.0, I_f=300.0, k_f=3e4, c_f=600.0)
    r = R.simulate(s, R.MPWavelet(A=1.0, omega=5.0, gamma=2.0, phi=0.5, t0=3.0), t_end=12.0)
    assert r.n_uplifts > 0 and np.abs(r.u[0]).max() > 0
    ds = r.to_dataset()
    assert "u" not in ds and "u_dot" not in ds and "mass" not in ds.coords
    assert ds["phi"].attrs == {"units": "rad", "long_name": "rotation of the flywheel relative to the block"}
    assert ds["phi_dot"].attrs["units"] == "rad/s"
    np.testing.assert_array_equal(ds["phi"].values, r.u[0])
    header = write_history(ds, tmp_path / "h.csv").read_text().splitlines()
    columns = next(line for line in header if not line.startswith("#")).split(",")
    assert "phi [rad]" in columns and "phi_dot [rad/s]" in columns and not any(c.startswith("u ") for c in columns)
    # the history's figure draws it by name, in mrad, under its doc
    from rocking.plots.base import house_style_findings

    fig = r.plot()
    panel = fig.axes[-1]
    assert panel.get_ylabel() == r"$\phi$ [mrad]" and panel.get_title(loc="left").endswith("relative to the block")
    assert not house_style_findings(fig)
    np.testing.assert_allclose(panel.get_lines()[0].get_ydata(), 1000 * r.u[0])
    # a coordinate named like one of the history's own variables keeps both
    terms = dataclasses.replace(s.model_terms(), coordinates=(("energy", "m", "a length"),))
    stand_in = type("Stand", (), {"model_terms": lambda self: terms})()
    assert _own_coordinates(type("R", (), {"structure": stand_in})()) == (("q_energy", "m", "a length"),)


# --- Rigid models: theta the only coordinate (issue 27) -----------------------------------


def rigid_model(kind):
    """Housner's point mass or uniform block (2h high, 2B wide), written through the API with
    theta as the only coordinate."""
    inertia = {"point-mass": 0, "rectangular": m * (B**2 + h**2) / 3}[kind]
    return um.RockingModel(
        f"housner_{kind.replace('-', '_')}",
        coordinates=(um.Coordinate(theta, "rocking", theta_d),),
        bodies=(um.Body(m, 0, h, inertia=inertia),),
        half_width=B,
        parameters=(um.Parameter(m, "mass"), um.Parameter(h, "length"), um.Parameter(B, "length")),
        title=f"Housner's {kind} through the user API",
    )


@pytest.fixture(scope="module", params=["point-mass", "rectangular"])
def rigid_user(request, tmp_path_factory):
    model = um.load(um.generate(rigid_model(request.param), tmp_path_factory.mktemp("rigid")))
    return request.param, model


@pytest.mark.parametrize("law, restitution", [("rigid", None), ("sticking", None), ("restitution", 0.85)])
@pytest.mark.parametrize("excitation", ["wavelet", "record"])
def test_a_rigid_user_model_rocks_as_housners_model_over_whole_histories(rigid_user, law, restitution, excitation):
    """theta alone: the user API's Housner models equal RigidBlock's tables over whole histories
    (the derivation's own forms against the tidied ones: rounding apart), events equal."""
    kind, model = rigid_user
    structure = model.structure(m=3e4, h=2.0, B=0.4)
    block = R.RigidBlock(H=2.0, B=0.4, kind=kind)
    assert structure.p == pytest.approx(block.p, rel=1e-14) and structure.alpha == pytest.approx(block.alpha, rel=1e-14)
    t = np.arange(0, 12, 0.01)
    pulse = {
        "wavelet": EXCITATIONS["wavelet"](block.p),
        "record": R.GroundAcceleration(t, 2.6 * np.sin(6.0 * t) * np.exp(-0.2 * t)),
    }[excitation]
    t_eval = np.linspace(0.0, 12.0, 1201)
    impact = R.ImpactLaw(law, restitution)
    mine, theirs = (R.simulate(s, pulse, impact=impact, t_end=12.0, t_eval=t_eval) for s in (structure, block))
    assert theirs.n_uplifts >= 1 and not theirs.overturned
    assert _events(mine)[0] == _events(theirs)[0]
    np.testing.assert_allclose(_events(mine)[1], _events(theirs)[1], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(mine.theta, theirs.theta, rtol=1e-9, atol=1e-9 * block.alpha)
    assert mine.theta_max == pytest.approx(theirs.theta_max, rel=1e-9)


def test_a_rigid_user_model_sweeps_and_maps_as_housners_model(rigid_user):
    """A rigid user model stands for its own groups in a demand map, and its sweeps stop early
    (derive.settle proves its certificate) with the whole run's theta_max."""
    kind, model = rigid_user
    structure = model.structure(m=3e4, h=2.0, B=0.4)
    block = R.RigidBlock(H=2.0, B=0.4, kind=kind)
    grid = dict(omega_over_p=[2.0, 4.0], amplitude=[0.5, 1.0])
    mine, theirs = (R.maps.demand_map("1B", structure=s, **grid) for s in (structure, block))
    np.testing.assert_allclose(mine["demand"].values, theirs["demand"].values, rtol=1e-9)
    assert set(model.table["settle_laws"]) >= {"rigid", "sticking"}
    pulse = EXCITATIONS["wavelet"](structure.p)

    def sweep(stop):
        options = R.IntegratorOptions(stop_when_settled=stop)
        cases = R.sweep.structure_cases([structure], pulse, t_end=60.0, options=options)
        return R.sweep.run_sweep(cases, R.Execution(workers=1, use_cache=False)).summaries

    settled, whole = sweep(True), sweep(False)
    assert settled[0, layout.SUM["SETTLED"]] == 1 and whole[0, layout.SUM["SETTLED"]] == 0
    assert settled[0, layout.SUM["THETA_MAX"]] == whole[0, layout.SUM["THETA_MAX"]]


def test_a_rigid_user_model_starts_from_its_own_state(rigid_user):
    """initial is the model's own state (theta, theta'), as for RigidBlock's free rocking."""
    kind, model = rigid_user
    structure, block = model.structure(m=3e4, h=2.0, B=0.4), R.RigidBlock(H=2.0, B=0.4, kind=kind)
    start = (0.5 * block.alpha, 0.0)
    mine = R.simulate(structure, None, initial=start, t_end=6.0)
    theirs = R.simulate(block, None, initial=(0.0, *start[:1], 0.0, *start[1:]), t_end=6.0)
    assert mine.n_impacts == theirs.n_impacts > 2
    assert mine.theta_max == pytest.approx(theirs.theta_max, rel=1e-12)
    with pytest.raises(ValueError, match="initial must be the state"):
        R.simulate(structure, None, initial=(0.0, 0.1, 0.0, 0.0), t_end=6.0)


def test_a_rigid_model_with_springs_is_refused():
    for extra in (dict(potential=h), dict(dissipation=m)):
        with pytest.raises(ValueError, match=r"rigid model .* has no springs or dashpots"):
            U.validate(dataclasses.replace(rigid_model("rectangular"), **extra))


def test_a_rigid_user_model_has_no_natural_frequency(rigid_user):
    _, model = rigid_user
    structure = model.structure(m=3e4, h=2.0, B=0.4)
    assert structure.natural_frequencies().shape == (0,)
    for call in (lambda: structure.with_first_frequency(5.0), structure.first_mode_damping_ratio):
        with pytest.raises(ValueError, match=r"rigid \(theta is its only coordinate\)"):
            call()
    with pytest.raises(ValueError, match="no natural frequency"):
        R.spectra.structure_spectrum(EXCITATIONS["wavelet"](structure.p), structure, omega_n=[5.0, 10.0])


def test_float_coefficients_derive_as_the_rationals_they_print_as():
    """A body's float coefficients (an inertia m 0.05, an angle 0.3) once failed the exact symmetry
    check of the mass matrix by 1e-17 relative; they are taken as the rationals they print as."""
    theta, theta_d, u, u_d = sp.symbols("theta theta_d u u_d", real=True)
    b1, h1, m1, m5, k = sp.symbols("b1 h1 m1 m5 k", positive=True)
    bodies = (
        um.Body(m1, 0.2 * b1, h1, inertia=m1 * 0.1 * h1**2, angle=0.3),
        um.Body(m5, 0.1 * b1 + u / 3, h1 + u / 5, inertia=m5 * 0.05 * h1**2, angle=u / (2 * h1)),
    )
    params = (um.Parameter(b1, "length"), um.Parameter(h1, "length"), um.Parameter(m1, "mass"))
    params += (um.Parameter(m5, "mass"), um.Parameter(k, "stiffness"))
    coordinates = (um.Coordinate(theta, "rocking", theta_d), um.Coordinate(u, "length", u_d))
    floats = um.RockingModel("floats", coordinates, bodies, b1, params, potential=k * u**2 / 2)
    exact = dataclasses.replace(
        floats,
        bodies=(
            um.Body(m1, b1 / 5, h1, inertia=m1 * h1**2 / 10, angle=sp.Rational(3, 10)),
            um.Body(m5, b1 / 10 + u / 3, h1 + u / 5, inertia=m5 * h1**2 / 20, angle=u / (2 * h1)),
        ),
    )
    a, b = U.derive(floats), U.derive(exact)
    assert (a.mass_matrix - b.mass_matrix).applyfunc(sp.expand) == sp.zeros(2, 2)
    assert U.definition_digest(floats) == U.definition_digest(exact)

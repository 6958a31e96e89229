"""Multi-mass models generated on demand (rocking.ondemand): towers of more masses than generated/
holds are derived from their Lagrangian on first use, written into the cache and run on an engine
build of their own by simulate, sweeps, spectra and demand maps."""

import inspect
import math
from pathlib import Path

import numpy as np
import pytest
from test_multimass import _rigid_body, _shear_building

import rocking
from rocking import ondemand
from rocking._engine import layout as L
from rocking._engine.encoder import model_terms
from rocking.generated import models as tables
from rocking.options import IntegratorOptions
from rocking.usermodel import KERNELS_FILE, TABLE_FILE

from cli_helper import run


def _tower(n, stiffness=4e7):
    heights = tuple(4.0 * (i + 1) for i in range(n))
    masses = tuple(1e5 * (1.0 - 0.05 * i) for i in range(n))
    return rocking.MultiMassStructure(1.0, heights, masses, (stiffness,) * n, 0.05)


# --- Fast: which path, and what is refused ---------------------------------------------


def test_the_engine_limits_give_the_most_masses():
    n = ondemand.MAX_MASSES
    assert 2 * (n + 1) <= L.MAX_NX and ondemand.n_parameters(n) <= L.MAX_PARAMS
    assert 2 * (n + 2) > L.MAX_NX or ondemand.n_parameters(n + 1) > L.MAX_PARAMS
    assert n >= 5  # the point of generating on demand
    assert ondemand.n_parameters(4) == len(tables.MODELS["multi_mass_4"]["params"])


def test_more_masses_than_generated_take_the_on_demand_model(monkeypatch):
    asked = []

    class Stop(Exception):
        pass

    def fake(n):
        asked.append(n)
        raise Stop

    monkeypatch.setattr(ondemand, "model", fake)
    four, five = _tower(4), _tower(5)
    assert not four.generated_on_demand and five.generated_on_demand
    assert model_terms(four).table is None  # the shipped table, the shipped engine
    with pytest.raises(Stop):
        model_terms(five)
    with pytest.raises(Stop):
        rocking.simulate(five, rocking.SinePulse(amplitude=1.0, omega=2.0))
    assert asked == [5, 5]


@pytest.mark.parametrize("n", [ondemand.MAX_MASSES + 1, 12])
def test_too_many_masses_are_refused_saying_what_limits_them(n):
    with pytest.raises(ValueError, match=r"at most \d+ masses.*MAX_NX.*MAX_PARAMS"):
        _tower(n)


@pytest.mark.parametrize("n", [0, -1, 2.0, True, ondemand.MAX_MASSES + 1])
def test_bad_counts_are_refused(n):
    with pytest.raises(ValueError, match="masses"):
        ondemand.check_count(n)
    with pytest.raises(ValueError):
        ondemand.model(n)


def test_one_mass_is_not_generated_on_demand():
    with pytest.raises(ValueError, match="flexible"):
        ondemand.model(1)
    with pytest.raises(ValueError, match="flexible"):
        ondemand.render(1)


def test_the_cache_folder_is_keyed_by_the_code_version(monkeypatch, tmp_path):
    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path))
    folder = ondemand.model_folder(5)
    assert folder.parent == tmp_path / ondemand.CACHE_FOLDER
    assert folder.name == f"multi_mass_5-{ondemand.code_version()}"
    assert ondemand.model_folder(6) != folder


def test_the_command_line_refuses_too_many_masses_in_one_line(capsys):
    eight = ",".join(["1"] * 8)
    argv = ["simulate", "--model", "multi-mass", "--B", "1", "--heights", "1,2,3,4,5,6,7,8"]
    status, out, err = run([*argv, "--masses", eight, "--stiffnesses", eight], capsys)
    assert status == 2 and not out and len(err.strip().splitlines()) == 1 and "at most 7 masses" in err


def test_an_unwritable_cache_keeps_the_model_in_a_private_folder(monkeypatch, tmp_path, capsys):
    files = {KERNELS_FILE: "kernels", TABLE_FILE: "table"}
    monkeypatch.setattr(ondemand, "render", lambda n: files)
    cached = tmp_path / "models" / "multi_mass_5-x"
    real = ondemand.atomic_write

    def refuse_the_cache(path, data, make_parents=True):
        if cached in Path(path).parents:
            raise PermissionError("read-only")
        real(path, data, make_parents)

    monkeypatch.setattr(ondemand, "atomic_write", refuse_the_cache)
    written = ondemand._generate(5, cached)
    assert written != cached and written.name == cached.name and not cached.exists()
    assert {p.name: p.read_text() for p in written.iterdir()} == files
    assert "cannot write the model cache" in capsys.readouterr().err


# --- Slow: derive n = 5 and run it -----------------------------------------------------


def _contact_frequencies(built, structure):
    """sqrt of the eigenvalues of -d(u'')/du of the generated full-contact kernel [rad/s]."""
    n = structure.n_masses
    fn = built.function("contact_rhs")
    params = np.array(structure.model_params())
    nx = 2 * (n + 1)
    zero = np.asarray(fn(np.zeros(nx), params, 0.0)[0]).ravel()
    jac = np.zeros((nx, nx))
    for j in range(nx):
        e = np.zeros(nx)
        e[j] = 1.0  # the kernel is linear in x: one evaluation per column
        jac[:, j] = np.asarray(fn(e, params, 0.0)[0]).ravel() - zero
    w2 = np.sort(np.linalg.eigvals(-jac[n + 1 : 2 * n + 1, :n]).real) * structure.p**2
    return np.sqrt(w2)


@pytest.mark.slow
def test_five_masses_are_derived_once_cached_and_run(monkeypatch, tmp_path, capfd):
    from scipy.linalg import eigh

    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path))
    monkeypatch.setattr(ondemand, "_MODELS", {})
    built = ondemand.model(5)
    notice = capfd.readouterr().err
    assert "deriving the 5-mass model" in notice and "derived (" in notice
    assert built.folder.parent == tmp_path / ondemand.CACHE_FOLDER
    assert built.table["name"] == "multi_mass_5" and built.n_masses == 5
    assert len(built.table["params"]) == ondemand.n_parameters(5)

    # full-contact modal frequencies: the eigenvalues of (K, M), from the generated kernel too
    s = _tower(5)
    K, M = _shear_building(s.masses, s.stiffnesses)
    expected = np.sqrt(eigh(K, M, eigvals_only=True))
    np.testing.assert_allclose(s.modal_frequencies, expected, rtol=1e-12)
    np.testing.assert_allclose(_contact_frequencies(built, s), expected, rtol=1e-10)

    # a second process (no models in memory) finds the folder: no derivation
    monkeypatch.setattr(ondemand, "_MODELS", {})

    def no_derivation(n):
        raise AssertionError("derived again")

    monkeypatch.setattr(ondemand, "render", no_derivation)
    again = ondemand.model(5)
    assert again.digest == built.digest and again.folder == built.folder
    assert "deriving" not in capfd.readouterr().err
    assert model_terms(s).library is again.library


@pytest.mark.slow
@pytest.mark.parametrize("law", ["rigid", "momentum"])
def test_a_stiff_five_mass_tower_rocks_as_one_rigid_body(law):
    B, heights, masses = 1.0, (3.0, 5.0, 7.0, 9.0, 11.0), (3e5, 2.5e5, 2e5, 1.5e5, 1e5)
    p, alpha, r = _rigid_body(B, heights, masses)
    s = rocking.MultiMassStructure(B, heights, masses, (4e10, 3e10, 2e10, 1.5e10, 1e10), 0.05)
    assert s.generated_on_demand
    assert s.p == pytest.approx(p, rel=1e-12) and s.alpha == pytest.approx(alpha, rel=1e-12)
    assert min(s.modal_frequencies) / p > 100
    theta0 = 0.5 * alpha
    res = rocking.simulate(
        s,
        None,
        t_end=12 / p,
        impact=law,
        initial=(0,) * 5 + (theta0,) + (0,) * 6,
        t_eval=np.linspace(0, 12 / p, 6001),
        options=IntegratorOptions(rtol=1e-9),
    )
    assert res.model == "multi-mass" and res.u.shape == (5, len(res.t))
    impacts = [e for e in res.events if e.kind == "impact"]
    first, second = impacts[0], impacts[1]
    # rigid body: E = theta'^2/2 + cos(alpha - |theta|) (tau = p t) is conserved between impacts
    rate_before = math.sqrt(2 * (math.cos(alpha - theta0) - math.cos(alpha)))
    assert abs(first.state_before[-1]) / p == pytest.approx(rate_before, rel=1e-3)
    assert first.state_after[-1] / first.state_before[-1] == pytest.approx(r, rel=1e-3)
    theta1 = alpha - math.acos(math.cos(alpha) + (r * rate_before) ** 2 / 2)
    window = (res.t > first.t) & (res.t < second.t)
    assert np.abs(res.theta[window]).max() == pytest.approx(theta1, rel=2e-3)
    # the resultants come from the on-demand kernels: base shear balances the masses' inertia
    assert np.all(np.isfinite(res.base_shear)) and res.absolute_acceleration.shape == (5, len(res.t))


@pytest.mark.slow
def test_sweeps_spectra_and_maps_of_five_masses_run_on_its_build(test_size):
    s = _tower(5)
    built = ondemand.model(5)
    pulse = rocking.MPWavelet(A=0.5, omega=2 * s.p, gamma=2.0, phi=0.0, t0=8.0)
    grid = np.array([5.0, 12.0]) if test_size == "small" else np.linspace(5.0, 20.0, 4)
    spectrum = rocking.spectra.structure_spectrum(pulse, s, omega_n=grid)
    assert spectrum.result.cases.library is built.library
    assert np.all(np.isfinite(spectrum.theta_max_over_alpha)) and not spectrum.failed.any()
    # each point is the tower of that first frequency, simulated on its own
    tower = rocking.spectra.with_first_frequency(s, float(grid[-1]))
    direct = rocking.simulate(tower, pulse)
    assert spectrum.theta_max_over_alpha[-1] == pytest.approx(direct.theta_max / s.alpha, rel=1e-9, abs=1e-12)
    # the base shear from the generated kernels: in full contact the first storey's k_1 u_1 + sum(C u')
    contact = direct.phase == 0
    assert contact.sum() > 10
    expected = tower.stiffnesses[0] * direct.u[0] + (tower.damping_matrix @ direct.u_dot).sum(axis=0)
    scale = np.abs(expected[contact]).max()
    np.testing.assert_allclose(direct.base_shear[contact], expected[contact], atol=1e-8 * scale)
    ds = rocking.maps.demand_map((2.0, 0.0), s, omega_over_p=[2.0, 4.0], amplitude=[0.5, 1.0])
    assert ds.attrs["n_masses"] == 5 and np.all(np.isfinite(ds["demand"].values))


@pytest.mark.slow
def test_the_on_demand_four_mass_model_is_the_generated_one():
    """Derived again on demand, n = 4 gives generated/'s kernels byte for byte and its table."""
    from rocking.generated import multimass as generated_multimass

    files = ondemand.render(4)
    names = [f for f in generated_multimass.__all__ if f.startswith("multi_mass_4_")]
    assert names
    for name in names:
        assert inspect.getsource(getattr(generated_multimass, name)) in files[KERNELS_FILE], name
    namespace: dict = {}
    exec(compile(files[TABLE_FILE], "table.py", "exec"), namespace)
    assert namespace["MODEL"] == tables.MODELS["multi_mass_4"]

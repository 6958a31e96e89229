"""Base shear, overturning moment and absolute accelerations (rocking/resultants.py) against
computations that do not use them: the storey shear of the full-contact equations, the corner
reactions of the derived uplift guards, and finite differences of the masses' velocities."""

import math

import numpy as np
import pytest

import rocking
from rocking.generated import BUILDERS
from rocking.generated import models as tables


def _tower(n=3):
    heights = tuple(4.0 * (i + 1) for i in range(n))
    masses = tuple(1e5 * (1.0 - 0.2 * i) for i in range(n))
    return rocking.MultiMassStructure(1.0, heights, masses, (4e7,) * n, (0.05, 0.03, 0.02, 0.02)[:n])


def _rocking_run(structure, t_eval_points=40001):
    pulse = rocking.excitations.SinePulse(
        amplitude=1.6 * math.tan(structure.alpha) * structure.g, omega=4 * structure.p
    )
    t_end = 12 / structure.p
    r = rocking.simulate(
        structure,
        pulse,
        t_end=t_end,
        t_eval=np.linspace(0, t_end, t_eval_points),
        options=rocking.IntegratorOptions(rtol=1e-10),
    )
    assert r.n_uplifts >= 1 and r.n_impacts >= 1 and not r.overturned
    return r


@pytest.fixture(scope="module")
def tower_run():
    return _rocking_run(_tower(3))


def test_base_shear_in_full_contact_is_the_first_storey_shear(tower_run):
    r, s = tower_run, tower_run.structure
    contact = r.phase == 0
    assert contact.sum() > 100
    # 1^T (C u' + K u) = k_1 u_1 + sum_j (C u')_j: the first storey carries all of it
    storey = s.stiffnesses[0] * r.u[0] + (s.damping_matrix @ r.u_dot).sum(axis=0)
    scale = np.abs(storey).max()
    np.testing.assert_allclose(r.base_shear[contact], storey[contact], atol=1e-9 * scale)
    # and it is minus the sum of the masses' absolute accelerations (the ground's included)
    np.testing.assert_allclose(r.base_shear, -(np.array(s.masses) @ r.absolute_acceleration), rtol=1e-12)


def test_overturning_moment_in_full_contact_is_the_corner_reactions(tower_run):
    r, s = tower_run, tower_run.structure
    spec = tables.MODELS[s.model_name]
    contact = np.flatnonzero(r.phase == 0)
    guards = BUILDERS[spec["kernels"]["contact_guards"]]().map(len(contact))
    n, scale, p = s.n_masses, s.R, s.p
    x = np.vstack(
        [r.u[:, contact] / scale, r.theta[contact], r.u_dot[:, contact] / (scale * p), r.theta_dot[contact] / p]
    )
    reactions = np.asarray(
        guards(x, np.array(s.model_params())[:, None], r.ground_acceleration[contact][None, :] / s.g)
    )  # (left, right) / (M g)
    expected = s.B * s.total_mass * s.g * (reactions[1] - reactions[0])
    np.testing.assert_allclose(r.overturning_moment[contact], expected, atol=1e-9 * np.abs(expected).max())
    assert n == 3


def _smooth(r, margin=3):
    """Points whose neighbours within ``margin`` samples share their phase and see no event
    and no end of the pulse (where finite differences are not second-order accurate)."""
    ok = np.ones(len(r.t), bool)
    change = np.flatnonzero(np.diff(r.phase) != 0)
    for i in change:
        ok[max(i - margin, 0) : i + margin + 2] = False
    for e in r.events:
        i = np.searchsorted(r.t, e.t)
        ok[max(i - margin, 0) : i + margin + 1] = False
    pulse_end = np.searchsorted(r.t, 2 * math.pi / r.excitation.omega)  # a kink of the ground's jerk
    ok[max(pulse_end - margin, 0) : pulse_end + margin + 1] = False
    ok[:margin] = ok[-margin:] = False
    return ok


@pytest.mark.parametrize(
    "structure",
    [
        _tower(3),
        _tower(2),
        rocking.FlexibleStructure(H=10.0, B=1.0, omega_n=8.0, zeta=0.05),
        rocking.RigidBlock(H=4.0, B=1.0),
    ],
    ids=["three masses", "two masses", "one mass", "rigid point mass"],
)
def test_accelerations_and_moment_against_finite_differences(structure):
    """The masses' velocities in the ground's frame, written here from the kinematics and
    differenced numerically, against the exact accelerations; and, while rocking, the
    moment about the base centre is s B times the vertical reaction sum m_i (g + Y_i'')."""
    r = _rocking_run(structure)
    u, u_dot = np.atleast_2d(r.u), np.atleast_2d(r.u_dot)
    heights = np.atleast_1d(getattr(structure, "heights", getattr(structure, "H", None)))[:, None]
    masses = np.atleast_1d(getattr(structure, "masses", 1.0))[:, None]
    s, th, th_d = r.phase.astype(float), r.theta, r.theta_dot
    d = u - s * structure.B
    vx = u_dot * np.cos(th) - d * np.sin(th) * th_d + heights * np.cos(th) * th_d
    vy = -u_dot * np.sin(th) - d * np.cos(th) * th_d - heights * np.sin(th) * th_d
    ax = np.gradient(vx, r.t, axis=1) + r.ground_acceleration
    ay = np.gradient(vy, r.t, axis=1)
    ok = _smooth(r)
    rocking_points = ok & (r.phase != 0)
    assert rocking_points.sum() > 100
    exact = np.atleast_2d(r.absolute_acceleration)
    scale = np.abs(exact).max()
    np.testing.assert_allclose(exact[:, ok], ax[:, ok], atol=2e-4 * scale)
    np.testing.assert_allclose(r.top_acceleration, exact[-1], rtol=0)
    reaction = (masses * (structure.g + ay)).sum(axis=0)
    moment = r.overturning_moment
    np.testing.assert_allclose(
        moment[rocking_points], (s * structure.B * reaction)[rocking_points], atol=2e-4 * np.abs(moment).max()
    )
    assert np.abs(moment[rocking_points]).min() > 0


def test_single_mass_resultants_are_per_unit_mass():
    f = rocking.FlexibleStructure(H=10.0, B=1.0, omega_n=8.0, zeta=0.05)
    m = rocking.MultiMassStructure(1.0, (10.0,), (3.0,), (3.0 * 64.0,), 0.05)
    pulse = rocking.excitations.SinePulse(amplitude=0.15 * 9.81, omega=2.0)
    a, b = rocking.simulate(f, pulse), rocking.simulate(m, pulse)
    assert a.resultants.per_unit_mass and not b.resultants.per_unit_mass
    scale = np.abs(a.base_shear).max()
    np.testing.assert_allclose(3.0 * a.base_shear, b.base_shear, atol=1e-9 * 3.0 * scale)
    np.testing.assert_allclose(
        3.0 * a.overturning_moment, b.overturning_moment, atol=1e-9 * 3.0 * np.abs(a.overturning_moment).max()
    )
    contact = a.phase == 0
    storey = f.omega_n**2 * a.u + 2 * f.zeta * f.omega_n * a.u_dot
    np.testing.assert_allclose(a.base_shear[contact], storey[contact], atol=1e-9 * scale)


def test_linear_oscillator_and_the_rectangular_block():
    pulse = rocking.excitations.SinePulse(amplitude=0.3 * 9.81, omega=2.0)
    lo = rocking.LinearOscillator(omega_n=8.0, zeta=0.05)
    r = rocking.simulate(lo, pulse)
    np.testing.assert_allclose(
        r.base_shear, lo.omega_n**2 * r.u + 2 * lo.zeta * lo.omega_n * r.u_dot, atol=1e-9 * np.abs(r.base_shear).max()
    )
    with pytest.raises(ValueError, match="no overturning moment"):
        _ = r.overturning_moment
    with pytest.raises(ValueError, match="distributed mass"):
        _ = rocking.simulate(rocking.RigidBlock(H=4.0, B=1.0, kind="rectangular"), pulse).base_shear


def test_history_dataset_carries_the_resultants(tower_run, tmp_path):
    ds = tower_run.to_dataset()
    assert ds["absolute_acceleration"].dims == ("mass", "t")
    assert ds["base_shear"].attrs["units"] == "N" and ds["overturning_moment"].attrs["units"] == "N m"
    np.testing.assert_array_equal(ds["base_shear"].values, tower_run.base_shear)
    f = rocking.simulate(
        rocking.FlexibleStructure(H=10.0, B=1.0, omega_n=8.0, zeta=0.05), None, t_end=1.0, initial=(0.01, 0.0, 0.0, 0.0)
    )
    ds = f.to_dataset()
    assert ds["base_shear"].attrs["units"] == "N/kg" and ds["absolute_acceleration"].dims == ("t",)


def test_multi_mass_history_writes_a_csv_column_per_mass(tmp_path):
    """Regression: a (mass, t) variable could not be written as CSV."""
    from rocking.history import write_history

    s = _tower(2)
    r = rocking.simulate(s, None, t_end=1.0, initial=(0.01, 0.02, 0.0, 0.0, 0.0, 0.0))
    path = write_history(r.to_dataset(), tmp_path / "h.csv")
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    header = lines[0].split(",")
    assert "u_1 [m]" in header and "u_2 [m]" in header and "base_shear [N]" in header
    assert "absolute_acceleration_2 [m/s^2]" in header
    rows = np.loadtxt(lines[1:], delimiter=",")
    np.testing.assert_allclose(rows[:, header.index("u_2 [m]")], r.u[1], rtol=1e-9)

"""The public API: model objects, excitations, validation of bad input, the command line."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import rocking as R
from rocking._engine.encoder import excitation_terms

G = 9.81


def test_flexible_structure_dimensionless_round_trip():
    s = R.FlexibleStructure.from_dimensionless(p=1.0, alpha=0.15, omega_n_over_p=10.0, zeta=0.05)
    assert s.p == pytest.approx(1.0) and s.alpha == pytest.approx(0.15)
    assert s.omega_n_over_p == pytest.approx(10.0) and s.R0 == pytest.approx(G)
    # the paper's structure: base width 2.94 m and height 9.7 m (Sect. 3.1.1)
    assert 2 * s.B == pytest.approx(2.94, abs=0.01) and s.H == pytest.approx(9.7, abs=0.01)


def test_rigid_block_frequency_parameter():
    b = R.RigidBlock(H=2.0, B=0.5, kind="rectangular")
    assert b.p == pytest.approx(math.sqrt(3 * G / (4 * math.hypot(2.0, 0.5))))
    assert R.RigidBlock.from_dimensionless(2.0, 0.2, "rectangular").p == pytest.approx(2.0)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: R.FlexibleStructure(-1, 1, 3, 0.05), "H must be"),
        (lambda: R.FlexibleStructure(1, 1, 3, 1.5), "zeta"),
        (lambda: R.FlexibleStructure.from_dimensionless(1, 2.0, 10, 0.05), "alpha"),
        (lambda: R.RigidBlock(1, 1, kind="cube"), "kind"),
        (lambda: R.MPWavelet(0.5, -1.0, 1.0, 0.0), "omega"),
        (lambda: R.MPWavelet(0.5, 1.0, 0.0, 0.0), "gamma"),
        (lambda: R.MPWavelet(float("nan"), 1.0, 1.0, 0.0), "finite"),
        (lambda: R.RectangularPulse(1.0, 0.0), "duration"),
        (lambda: R.SinePulse(1.0, float("inf")), "finite"),
        (lambda: R.GroundAcceleration([0, 1, 1], [0, 1, 2]), "increase"),
        (lambda: R.GroundAcceleration([0, 1, 3], [0, 1, 2]), "uniformly"),
        (lambda: R.GroundAcceleration([0, 1, 2], [0, np.nan, 2]), "non-finite"),
    ],
)
def test_bad_model_input_is_a_clear_value_error(make, message):
    with pytest.raises(ValueError, match=message):
        make()


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (lambda: dict(impact="elastic"), "impact law"),
        (lambda: dict(impact="restitution"), "restitution=r"),
        (lambda: dict(impact=R.ImpactLaw("rigid", 0.5)), "law only"),
        (lambda: dict(impact=R.ImpactLaw("restitution", 1.5)), "0 <= r <= 1"),
        (lambda: dict(impact=0.5), "ImpactLaw"),
        (lambda: dict(t_end=-1.0), "t_end"),
        (lambda: dict(options=R.IntegratorOptions(rtol=0.5)), "rtol"),
        (lambda: dict(options={"rtol": 1e-6}), "IntegratorOptions"),
        (lambda: dict(t_eval=[0.0, 2.0, 1.0]), "t_eval"),
        (lambda: dict(initial=(0, 0, 0)), "initial"),
    ],
)
def test_bad_simulate_input_is_a_clear_value_error(kwargs, message):
    """The bundles (the law, the options) are checked where they are made or where they are used."""
    s = R.FlexibleStructure.from_dimensionless(1, 0.15, 10, 0.05)
    with pytest.raises(ValueError, match=message):
        R.simulate(s, R.MPWavelet(0.3, 4, 1, 0), **kwargs())


def test_mass_over_the_pivot_is_a_simulation_error_not_numbers():
    """Rocking with the mass (within clearance_ratio * B of) over the pivot corner, |u| -> B, where
    the mass matrix is singular, stops with an error that says so."""
    s = R.FlexibleStructure.from_dimensionless(1.0, 0.3, 1.0, 0.0)
    with pytest.raises(R.SimulationError, match=r"\|u\| -> B"):
        R.simulate(s, None, t_end=1.0, initial=(0.9999 * s.B, 0.01, 0.0, 0.0))


def test_wavelet_acceleration_and_displacement_are_exact():
    w = R.MPWavelet(0.7, 3.0, 1.7, 0.4, t0=2.0)
    t = np.linspace(0, 5, 50001)
    from scipy.integrate import cumulative_trapezoid

    # trapezoidal integration at dt = 1e-4 s: error ~ dt^2 * max|a''| / 12 ~ 1e-9
    np.testing.assert_allclose(cumulative_trapezoid(w.acceleration(t), t, initial=0), w.velocity(t), atol=1e-8)
    np.testing.assert_allclose(cumulative_trapezoid(w.velocity(t), t, initial=0), w.displacement(t), atol=1e-8)


def test_excitation_formulas_match_the_generated_pulses():
    """NumPy excitations and the derived pulses the engine uses agree (derive twice, cross-check)."""
    import rocking.generated as generated

    p, g = 1.3, G
    cases = [
        (R.MPWavelet(0.6, 2.5, 1.4, 0.3), "excitation_mp_wavelet"),
        (R.SinePulse(2.0, 3.0), "excitation_sine_pulse"),
        (R.CosinePulse(2.0, 3.0), "excitation_cosine_pulse"),
        (R.RectangularPulse(2.0, 1.1), "excitation_rectangular_pulse"),
    ]
    t = np.linspace(-0.5, 4.0, 301)
    for exc, name in cases:
        fn = generated.BUILDERS[name]()
        params = excitation_terms(exc, p, g).params
        a = np.array([float(fn(p * ti, params)[0]) for ti in t]) * g
        np.testing.assert_allclose(a, exc.acceleration(t), atol=1e-12, err_msg=name)


def test_response_summary_and_plot(tmp_path):
    s = R.FlexibleStructure.from_dimensionless(1, 0.15, 10, 0.05)
    r = R.simulate(s, R.MPWavelet(0.9 * G * math.tan(0.15), 4, 1, 0))
    summary = r.summary()
    json.dumps(summary)
    assert summary["n_impacts"] == r.n_impacts > 0 and summary["n_uplifts"] == r.n_uplifts > 0
    assert 0 < summary["theta_max_over_alpha"] < 1 and not summary["overturned"]
    assert set(np.unique(r.phase)) <= {-1, 0, 1}
    assert np.all(np.diff(r.t) > 0) and r.t[0] == 0
    path = tmp_path / "fig.png"
    r.plot(path)
    assert path.stat().st_size > 10_000


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "rocking.cli", *args], capture_output=True, text=True)


def test_cli_simulate_json_for_each_model():
    for args in (
        ["--model", "flexible", "--p", "1", "--alpha", "0.15", "--omega-n-over-p", "10"],
        ["--model", "rigid", "--H", "3", "--B", "0.6", "--pulse", "sine", "--amplitude", "3", "--omega", "4"],
        [
            "--model",
            "rigid-block",
            "--p",
            "2",
            "--alpha",
            "0.2",
            "--pulse",
            "rect",
            "--amplitude",
            "3",
            "--duration",
            "0.5",
        ],
        ["--model", "linear", "--omega-n", "10", "--wavelet", "0.3,4,1,0"],
    ):
        out = _cli("simulate", *args, "--json")
        assert out.returncode == 0, out.stderr
        data = json.loads(out.stdout)
        for key in (
            "theta_max",
            "theta_max_over_alpha",
            "overturned",
            "n_impacts",
            "n_uplifts",
            "energy_balance_residual",
        ):
            assert key in data


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "--wavelet", "1,2"],
        ["simulate", "--impact", "restitution"],
        ["simulate", "--H", "-1", "--B", "1", "--omega-n", "3"],
        ["simulate", "--pulse", "sine", "--amplitude", "2"],
        ["simulate", "--p", "1", "--H", "2"],
        ["simulate", "--model", "cube"],
        ["simulate", "--t-end", "abc"],
    ],
)
def test_cli_bad_input_is_one_line_and_exit_2(args):
    out = _cli(*args)
    assert out.returncode == 2
    assert out.stdout == "" and len(out.stderr.strip().splitlines()) == 1 and "error" in out.stderr


def test_one_vocabulary_of_model_names():
    """The API's outputs, the command line's --model and the sweeps name models alike."""
    import math

    from rocking import sweep
    from rocking.cli import build_parser

    structures = {
        "flexible": R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05),
        "rigid": R.RigidBlock.from_dimensionless(1.0, 0.15, "point-mass"),
        "rigid-block": R.RigidBlock.from_dimensionless(1.0, 0.15, "rectangular"),
        "linear": R.LinearOscillator(6.0, 0.05),
        "multi-mass": R.MultiMassStructure(
            B=1.0, heights=[3.0, 6.0], masses=[1.0, 1.0], stiffnesses=[400.0, 400.0], zeta=0.05
        ),
    }
    pulse = R.MPWavelet(0.3 * G * math.tan(0.15), 4.0, 1.0, 0.0)
    for name, structure in structures.items():
        response = R.simulate(structure, pulse)
        assert response.model == name and response.summary()["model"] == name
    simulate_parser = build_parser()._subparsers._group_actions[0].choices["simulate"]
    model_option = next(a for a in simulate_parser._actions if "--model" in a.option_strings)
    assert set(model_option.choices) == set(structures)
    for name in ("rigid", "rigid-block"):
        coords = dict(omega_n_over_p=name, omega_over_p=[2.0], amplitude=0.5, gamma=1.0, phi=0.0)
        assert sweep.wavelet_cases(coords, alpha=0.15).attrs["model"] == name


def test_a_wavelet_from_the_groups_has_the_groups():
    """MPWavelet.from_groups: A p/(g tan alpha) and omega/p of the structure, as the maps define them."""
    s = R.FlexibleStructure.from_dimensionless(1.3, 0.2, 8.0, 0.05)
    w = R.MPWavelet.from_groups(s, 2.5, -0.7, gamma=2.0, phi=0.4)
    assert w.A * s.p / (s.g * math.tan(s.alpha)) == pytest.approx(-0.7, rel=1e-14)
    assert w.omega / s.p == pytest.approx(2.5, rel=1e-14) and (w.gamma, w.phi) == (2.0, 0.4)
    with pytest.raises(ValueError, match="rocking structure"):
        R.MPWavelet.from_groups(R.LinearOscillator(5.0, 0.05), 2.0, 0.5)

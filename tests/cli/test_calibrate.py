"""`rocking calibrate` and `rocking simulate --sensitivities` (issue 23)."""

import json

import numpy as np
import pytest

import rocking as R
from rocking.calibration import Measurement, calibrate
from rocking.plots.base import house_style_findings
from rocking.plots.response import plot_calibration

from cli_helper import run

BLOCK = ["--model", "rigid-block", "--H", "1", "--B", "0.18"]
LAW = ["--impact", "restitution", "--restitution", "0.85", "--initial", "0,0.15,0,0"]


@pytest.fixture(scope="module")
def decay(tmp_path_factory):
    """A synthetic free-rocking test of a block 2 m x 0.4 m (B = 0.2 m, r = 0.92): its first twelve
    peaks with noise, as a CSV."""
    block = R.RigidBlock(H=1.0, B=0.2, kind="rectangular")
    truth = R.simulate(
        block, None, t_end=8.0, impact=R.ImpactLaw("restitution", 0.92), initial=(0, 0.15, 0, 0), sensitivities=["B"]
    )
    t, peaks = truth.peaks
    rng = np.random.default_rng(0)
    path = tmp_path_factory.mktemp("decay") / "decay.csv"
    rows = np.column_stack([t[:12] + rng.normal(0, 0.005, 12), np.abs(peaks[:12]) + rng.normal(0, 1e-3, 12)])
    np.savetxt(path, rows, delimiter=",", header="t [s],theta [rad]", comments="")
    return path


def test_calibrate_fits_a_decay_with_intervals_and_draws_it(decay, tmp_path, capsys):
    figure = tmp_path / "fit.png"
    status, out, err = run(
        ["calibrate", str(decay), "--kind", "peaks", *BLOCK, "--fit", "restitution,B", *LAW, "--plot", str(figure)],
        capsys,
    )
    assert status == 0, err
    assert "restitution" in out and "95 % interval" in out and figure.stat().st_size > 20_000
    status, out, err = run(
        ["calibrate", str(decay), "--kind", "peaks", *BLOCK, "--fit", "restitution,B", *LAW, "--json"], capsys
    )
    data = json.loads(out)
    for name, truth in (("restitution", 0.92), ("B", 0.2)):
        low, high = data["fitted"][name]["interval_95"]
        assert low <= truth <= high
    assert data["units"]["fitted.B.value"] == "m" and data["units"]["residual_scatter_time"] == "s"


def test_calibrate_refuses_bad_input_in_one_line(decay, tmp_path, capsys):
    for argv, fragment in (
        (["calibrate", str(tmp_path / "none.csv"), *BLOCK, "--fit", "B"], "not a regular file"),
        (["calibrate", str(decay), *BLOCK, "--fit", "Q"], "no numeric parameter 'Q'"),
        (["calibrate", str(decay), *BLOCK, "--fit", "B", "--scale", "2"], "go with --record"),
        (["calibrate", str(decay), *BLOCK], "--fit"),
    ):
        status, _, err = run(argv, capsys)
        assert status == 2 and fragment in err and len(err.strip().splitlines()) == 1, err


def test_the_calibration_figure_keeps_the_house_style(decay):
    measured = Measurement.from_csv(decay, kind="peaks")
    fit = calibrate(
        R.RigidBlock(H=1.0, B=0.18, kind="rectangular"),
        measured,
        ["restitution", "B"],
        impact=R.ImpactLaw("restitution", 0.85),
        initial=(0, 0.15, 0, 0),
    )
    assert house_style_findings(plot_calibration(fit)) == []


def test_simulate_prints_the_sensitivities_with_units_and_reasons(capsys):
    argv = ["simulate", "--model", "rigid-block", "--H", "1", "--B", "0.2", "--pulse", "sine", "--amplitude", "2"]
    argv += ["--omega", "3", "--t-end", "5", "--sensitivities", "B,excitation.amplitude"]
    status, out, err = run(argv, capsys)
    assert status == 0, err
    assert "d_theta_max_d_B: " in out and "[rad/m]" in out and "none: the run did not overturn" in out
    status, out, err = run([*argv, "--json"], capsys)
    data = json.loads(out)
    assert data["units"]["d_theta_max_d_excitation.amplitude"] == "rad/(m/s^2)"
    assert (
        data["d_t_overturn_d_B"] is None
        and data["sensitivity_reasons"]["d_t_overturn_d_B"] == "the run did not overturn"
    )

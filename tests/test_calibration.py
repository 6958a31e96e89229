"""Calibration on exact sensitivities (rocking.calibration): recovery, interval coverage, input."""

import os

import numpy as np
import pytest

import rocking as R
from rocking.calibration import Measurement, calibrate
from rocking.options import IntegratorOptions

TRUE = {"restitution": 0.92, "B": 0.2}
RELEASE = (0.0, 0.15, 0.0, 0.0)  # u [m], theta [rad], u' [m/s], theta' [rad/s]
FAST = IntegratorOptions(rtol=1e-8)


def _block(B):
    return R.RigidBlock(H=1.0, B=B, kind="rectangular")


def _free(t_end, **kw):
    return R.simulate(
        _block(TRUE["B"]),
        None,
        t_end=t_end,
        impact=R.ImpactLaw("restitution", TRUE["restitution"]),
        initial=RELEASE,
        options=IntegratorOptions(rtol=1e-11),
        **kw,
    )


def _fit(measured, **kw):
    return calibrate(
        _block(0.18), measured, ["restitution", "B"], impact=R.ImpactLaw("restitution", 0.85), initial=RELEASE, **kw
    )


def test_a_free_rocking_decay_is_recovered_exactly_without_noise():
    t_peaks, peaks = _free(8.0, sensitivities=["B"]).peaks
    fit = _fit(Measurement(t_peaks[:12], peaks[:12], kind="peaks"))
    assert fit.values == pytest.approx([TRUE["restitution"], TRUE["B"]], rel=1e-6)
    assert fit.names == ("restitution", "B") and fit.n_runs < 100
    history = _free(5.0, t_eval=np.linspace(0.0, 5.0, 200))
    fit = _fit(Measurement(history.t, history.theta))
    assert fit.values == pytest.approx([TRUE["restitution"], TRUE["B"]], rel=1e-6)
    assert "restitution" in fit.summary() and fit.interval().shape == (2, 2)


def test_a_shake_table_test_calibrates_the_damping_and_the_frequency():
    structure = R.FlexibleStructure.from_dimensionless(2.0, 0.2, 8.0, 0.05)
    table = R.MPWavelet(A=0.4, omega=5.0, gamma=2.0, phi=0.3, t0=2.0)
    grid = np.linspace(0.0, 8.0, 400)
    measured = R.simulate(structure, table, t_end=8.0, t_eval=grid, options=IntegratorOptions(rtol=1e-11))
    start = R.FlexibleStructure(structure.H, structure.B, 0.9 * structure.omega_n, 0.08)
    fit = calibrate(start, Measurement(grid, measured.theta), "omega_n, zeta", excitation=table)
    assert fit.values == pytest.approx([structure.omega_n, structure.zeta], rel=1e-6)


def test_the_95_percent_intervals_cover_the_truth_in_noisy_replicates(test_size):
    grid = np.linspace(0.0, 5.0, 200)
    clean = _free(5.0, t_eval=grid).theta
    rng = np.random.default_rng(20261224)
    n = 200
    inside = np.zeros(2)
    for _ in range(n):
        fit = _fit(Measurement(grid, clean + rng.normal(0.0, 0.002, len(grid))), options=FAST)
        low, high = fit.interval(0.95).T
        truth = np.array([TRUE["restitution"], TRUE["B"]])
        inside += (low <= truth) & (truth <= high)
    assert np.all(inside / n >= 0.90), inside / n


@pytest.mark.slow
def test_the_intervals_of_a_peak_fit_cover_the_truth(test_size):
    t_peaks, peaks = _free(8.0, sensitivities=["B"]).peaks
    rng = np.random.default_rng(7)
    n = 50 if test_size == "small" else 200
    inside = np.zeros(2)
    for _ in range(n):
        measured = Measurement(
            t_peaks[:12] + rng.normal(0, 0.005, 12), np.abs(peaks[:12]) + rng.normal(0, 0.001, 12), "peaks"
        )
        low, high = _fit(measured, options=FAST).interval(0.95).T
        truth = np.array([TRUE["restitution"], TRUE["B"]])
        inside += (low <= truth) & (truth <= high)
    assert np.all(inside / n >= (0.84 if test_size == "small" else 0.90)), inside / n


@pytest.mark.parametrize(
    "t, theta, kind, message",
    [
        ([0.0, 1.0], [0.1], "history", "one length"),
        ([1.0, 0.5], [0.1, 0.1], "history", "must increase"),
        ([0.0, 1.0], [0.1, np.nan], "history", "finite"),
        ([0.0, 1.0], [0.1, 0.1], "decay", "kind must be one of"),
    ],
)
def test_a_bad_measurement_is_refused(t, theta, kind, message):
    with pytest.raises(ValueError, match=message):
        Measurement(np.array(t), np.array(theta), kind)


def test_bad_fits_are_refused_with_a_clear_message(tmp_path):
    measured = Measurement(np.linspace(0, 2, 20), np.zeros(20))
    with pytest.raises(ValueError, match="takes no coefficient"):
        calibrate(_block(0.2), measured, ["restitution"], initial=RELEASE)
    with pytest.raises(ValueError, match="no numeric parameter 'Q'"):
        calibrate(_block(0.2), measured, ["Q"], initial=RELEASE)
    with pytest.raises(ValueError, match="at least one"):
        calibrate(_block(0.2), measured, "", initial=RELEASE)
    with pytest.raises(ValueError, match=r"must be a rocking\.calibration\.Measurement"):
        calibrate(_block(0.2), (measured.t, measured.theta), ["B"])
    (tmp_path / "three.csv").write_text("t,theta,x\n0,0,0\n1,0,0\n")
    with pytest.raises(ValueError, match="3 columns"):
        Measurement.from_csv(tmp_path / "three.csv")
    (tmp_path / "ok.csv").write_text("t [s],theta [rad]\n0,0.1\n1,0.05\n")
    assert Measurement.from_csv(tmp_path / "ok.csv").theta.tolist() == [0.1, 0.05]


def test_what_the_measurement_cannot_decide_is_refused(tmp_path):
    t_peaks, peaks = _free(8.0, sensitivities=["B"]).peaks
    measured = Measurement(t_peaks[:12], peaks[:12], kind="peaks")
    # H, B and g together leave a free block's motion unchanged (p and alpha are all it sees)
    with pytest.raises(ValueError, match="cannot tell the parameters"):
        _fit_names(measured, ["H", "B", "g"])
    with pytest.raises(ValueError, match="overturns at t ="):
        calibrate(_block(0.1), measured, ["B"], impact=R.ImpactLaw("restitution", 0.85), initial=RELEASE)
    with pytest.raises(ValueError, match="does not rock"):
        calibrate(_block(0.18), measured, ["B"], impact=R.ImpactLaw("restitution", 0.85))
    with pytest.raises(ValueError, match="must be after the last measured time"):
        _fit(measured, t_end=3.0)
    with pytest.raises(ValueError, match="2 peaks cannot fit 2 parameters"):
        _fit(Measurement(t_peaks[:2], peaks[:2], kind="peaks"))
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="not a regular file"):
        Measurement.from_csv(fifo)  # refused at once, never waited on
    (tmp_path / "header.csv").write_text("t [s],theta [rad]\n")
    with pytest.raises(ValueError, match="no data rows"):
        Measurement.from_csv(tmp_path / "header.csv")


def test_intervals_stay_within_the_parameters_ranges():
    t_peaks, peaks = _free(8.0, sensitivities=["B"]).peaks
    rng = np.random.default_rng(3)
    noisy = Measurement(t_peaks[:4] + rng.normal(0, 0.05, 4), np.abs(peaks[:4]) + rng.normal(0, 0.01, 4), "peaks")
    low, high = _fit(noisy, options=FAST).interval(0.999).T
    assert 0.0 <= low[0] and high[0] <= 1.0 and low[1] >= 0.0


def _fit_names(measured, names):
    return calibrate(_block(0.18), measured, names, impact=R.ImpactLaw("restitution", 0.85), initial=RELEASE)

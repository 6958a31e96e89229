"""Vertical ground motion (issue 27, item 2): gravity g + a_v(t) in every rocking model.

The oracle is similitude: under a constant vertical acceleration a_v a structure is exactly the
same structure under gravity g + a_v (its p^2 from g + a_v, uplift at |u_g''| = (g + a_v) tan
alpha), which the engine runs through its ordinary kernels. The vertical kernels are formed
from the derivation by derive.user._under_total_gravity, so this checks them independently.
Where the ground falls faster than g the run ends and says so.
"""

import dataclasses
import math
import warnings

import numpy as np
import pytest

import rocking as R
from rocking.equivalent import compare_equivalent
from rocking.generated import BUILDERS
from rocking.generated import models as tables
from rocking.options import IntegratorOptions

from cli_helper import run

G = 9.81
TIGHT = IntegratorOptions(rtol=1e-10)


def _flexible(g=G):
    return R.FlexibleStructure(H=9.0, B=1.5, omega_n=10.0, zeta=0.05, g=g)


def _block(g=G):
    return R.RigidBlock(H=2.0, B=0.4, g=g)


def _two_masses(g=G):
    return R.MultiMassStructure(B=1.2, heights=(4.0, 8.0), masses=(1.0, 1.0), stiffnesses=(4000.0, 3000.0), g=g)


def _frame(g=G):
    return R.RockingFrame(H=1.5, B=0.25, column_mass=100.0, beam_mass=150.0, g=g)


STRUCTURES = {"flexible": _flexible, "rigid block": _block, "two masses": _two_masses, "frame": _frame}


def _wavelet(structure):
    return R.MPWavelet.from_groups(structure, omega_over_p=3.0, strength=1.2, gamma=1.5, phi=0.0)


@pytest.mark.parametrize("a_v_over_g", [0.35, -0.4])
@pytest.mark.parametrize("name", list(STRUCTURES))
def test_a_constant_vertical_acceleration_is_gravity_g_plus_a_v(name, a_v_over_g):
    """theta(t) and the events under g with a constant a_v equal those under gravity g + a_v."""
    a_v = a_v_over_g * G
    under_g = STRUCTURES[name]()
    heavier = STRUCTURES[name](G + a_v)
    pulse = _wavelet(under_g)  # one ground motion [m/s^2], whatever the gravity
    t_end = 6.0 / under_g.p
    t = np.linspace(0.0, t_end, 301)
    vertical = R.RectangularPulse(a_v, 2 * t_end)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a falling structure at t_end is not the point
        a = R.simulate(under_g, pulse, vertical=vertical, t_end=t_end, t_eval=t, options=TIGHT)
        b = R.simulate(heavier, pulse, t_end=t_end, t_eval=t, options=TIGHT)
    assert a.n_uplifts > 0 and a.n_impacts > 0, "the check needs rocking and impacts"
    assert [e.kind for e in a.events] == [e.kind for e in b.events]
    np.testing.assert_allclose([e.t for e in a.events], [e.t for e in b.events], rtol=0, atol=1e-7 * t_end)
    scale = np.max(np.abs(b.theta))
    np.testing.assert_allclose(a.theta, b.theta, rtol=0, atol=1e-6 * scale)
    assert math.isnan(a.t_free_flight) and a.vertical is vertical
    # the energy balance closes with the vertical ground's work in it
    assert a.energy_balance_residual < 1e-6


@pytest.mark.parametrize("a_v_over_g", [0.5, -0.5])
@pytest.mark.parametrize("factor, uplifts", [(1.001, True), (0.999, False)])
def test_a_rigid_block_lifts_off_at_g_plus_a_v_times_tan_alpha(a_v_over_g, factor, uplifts):
    block = _block()
    a_v = a_v_over_g * G
    threshold = (G + a_v) * math.tan(block.alpha)
    pulse = R.RectangularPulse(factor * threshold, 0.5)
    response = R.simulate(block, pulse, vertical=R.RectangularPulse(a_v, 5.0), t_end=1.0)
    assert (response.n_uplifts > 0) is uplifts


def test_the_run_ends_where_a_record_falls_faster_than_g_and_says_so():
    t = np.arange(0.0, 6.0, 0.01)
    horizontal = R.GroundAcceleration(t, 0.3 * G * np.sin(2 * np.pi * t), name="h")
    up = np.full_like(t, 0.2 * G)
    up[300:] = -1.25 * G  # between t = 2.99 s (0.2 g) and 3.00 s (-1.25 g) the total gravity reaches 0
    vertical = R.GroundAcceleration(t, up, name="up")
    with pytest.warns(RuntimeWarning, match=r"ends at t = 2\.99.*fall faster than g.*free flight is not modelled"):
        response = R.simulate(_flexible(), horizontal, vertical=vertical)
    crossing = 2.99 + 0.01 * (1.2 / 1.45)
    assert response.t_free_flight == pytest.approx(crossing, abs=1e-9)
    assert response.t[-1] == pytest.approx(crossing, abs=1e-9)
    assert response.summary()["t_free_flight"] == response.t_free_flight


def test_a_free_flight_is_reported_only_where_the_run_reaches_it():
    """Overturning first: no free flight. Output times past it: the grid is filled up to it."""
    t = np.arange(0.0, 8.0, 0.01)
    late_fall = R.GroundAcceleration(t, np.where(t >= 4.0, -1.5 * G, 0.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        response = R.simulate(_block(), R.SinePulse(0.6 * G, 5.0), vertical=late_fall)
    assert response.overturned and response.t_overturn < 4.0 and math.isnan(response.t_free_flight)
    grid = np.linspace(0.0, 6.0, 61)
    with pytest.warns(RuntimeWarning, match="free flight"):
        response = R.simulate(_block(), R.SinePulse(0.1 * G, 5.0), vertical=late_fall, t_eval=grid)
    assert response.t_free_flight == pytest.approx(3.99 + 0.01 / 1.5, abs=1e-9)
    np.testing.assert_allclose(response.t, grid[grid <= response.t_free_flight], rtol=1e-15, atol=0)


def test_the_run_ends_where_a_pulse_falls_faster_than_g():
    omega = 8.0
    vertical = R.SinePulse(-1.5 * G, omega)  # 1 + a_v = 0 where sin(omega t) = 2/3
    with pytest.warns(RuntimeWarning, match="free flight"):
        response = R.simulate(_block(), R.SinePulse(0.1 * G, 3.0), vertical=vertical)
    assert response.t_free_flight == pytest.approx(math.asin(2 / 3) / omega, rel=1e-9)


def test_a_vertical_motion_of_zero_changes_nothing():
    structure = _flexible()
    pulse = _wavelet(structure)
    plain = R.simulate(structure, pulse, t_end=20.0, options=TIGHT)
    # (a record's samples are kinks, where steps end: the two runs step differently)
    t = np.arange(0.0, 30.0, 0.01)
    zero = R.simulate(structure, pulse, vertical=R.GroundAcceleration(t, np.zeros_like(t)), t_end=20.0, options=TIGHT)
    np.testing.assert_allclose(zero.theta, plain.theta, rtol=0, atol=1e-8 * plain.theta_max)
    assert zero.n_impacts == plain.n_impacts


def test_bad_vertical_input_is_refused_with_a_clear_error():
    with pytest.raises(ValueError, match="does not rock"):
        R.simulate(R.LinearOscillator(omega_n=5.0, zeta=0.05), R.SinePulse(1.0, 3.0), vertical=R.SinePulse(1.0, 3.0))
    with pytest.raises(ValueError, match="at or below -g at the start"):
        R.simulate(_block(), R.SinePulse(1.0, 3.0), vertical=R.RectangularPulse(-1.2 * G, 1.0))
    t = np.arange(0.0, 2.0, 0.01)
    early = R.GroundAcceleration(t - 1.0, np.zeros_like(t))
    late = R.GroundAcceleration(t, np.zeros_like(t))
    with pytest.raises(ValueError, match="before the run"):
        R.simulate(_block(), late, vertical=early)
    with pytest.raises(ValueError, match="vertical pulse with a horizontal record that starts before"):
        R.simulate(_block(), early, vertical=R.SinePulse(1.0, 3.0))
    with pytest.raises(ValueError, match="excitation must be"):
        R.simulate(_block(), late, vertical="up.txt")


def test_the_command_line_runs_a_record_with_its_up_channel(tmp_path, capsys):
    t = np.arange(0.0, 5.0, 0.01)
    (tmp_path / "h.txt").write_text("\n".join(f"{a:.2f} {0.25 * math.sin(2 * math.pi * a):.6f}" for a in t))
    (tmp_path / "up.txt").write_text("\n".join(f"{a:.2f} {0.3 * math.sin(6 * math.pi * a):.6f}" for a in t))
    falling = [f"{a:.2f} {(-1.2 if a >= 2 else 0.0):.6f}" for a in t]
    (tmp_path / "falling.txt").write_text("\n".join(falling))
    h, up = str(tmp_path / "h.txt"), str(tmp_path / "up.txt")
    status, out, err = run(["simulate", "--record", h, "--vertical", up], capsys)
    assert status == 0 and not err, err
    assert "vertical: GroundAcceleration('up'" in out
    status, out, err = run(["simulate", "--record", h, "--vertical", str(tmp_path / "falling.txt"), "--json"], capsys)
    assert status == 0 and "warning:" in err and "free flight is not modelled" in err
    assert '"t_free_flight": 1.99' in out and '"vertical": ' in out
    status, _, err = run(["simulate", "--model", "linear", "--omega-n", "5", "--vertical", up], capsys)
    assert status == 2 and len(err.strip().splitlines()) == 1 and "--vertical does not apply" in err


def test_the_vertical_record_has_its_own_unit_on_the_command_line(tmp_path, capsys):
    """A text horizontal record in m/s^2 goes with a PEER vertical (in g: --units is for text
    files), and a wavelet with a text vertical record in m/s^2 (--vertical-units)."""
    import json

    t = np.arange(0.0, 5.0, 0.01)
    (tmp_path / "h.txt").write_text("\n".join(f"{a:.2f} {0.25 * G * math.sin(2 * math.pi * a):.6f}" for a in t))
    up_g = 0.4 * np.sin(3 * math.pi * t)
    rows = [" ".join(f"{v:.7E}" for v in up_g[i : i + 5]) for i in range(0, len(t), 5)]
    header = ["PEER NGA STRONG MOTION DATABASE RECORD", "A TEST, UP", "ACCELERATION TIME HISTORY IN UNITS OF G"]
    (tmp_path / "up.AT2").write_text("\n".join([*header, f"NPTS= {len(t)}, DT= .0100 SEC", *rows]) + "\n")
    (tmp_path / "up.txt").write_text("\n".join(f"{a:.2f} {v * G:.6f}" for a, v in zip(t, up_g)))
    h, peer, text = (str(tmp_path / name) for name in ("h.txt", "up.AT2", "up.txt"))
    structure = R.FlexibleStructure(H=9.0, B=1.5, omega_n=10.0, zeta=0.05)
    base = ["simulate", "--H", "9", "--B", "1.5", "--omega-n", "10", "--zeta", "0.05", "--json"]
    expected = R.simulate(
        structure,
        R.records.load(h, units="m/s^2").as_ground_acceleration(),
        vertical=R.records.load(peer).as_ground_acceleration(),
    ).theta_max
    assert expected > 0.1 * structure.alpha, "the check needs a run that rocks"
    status, out, err = run([*base, "--record", h, "--units", "m/s^2", "--vertical", peer], capsys)
    assert status == 0, err
    assert json.loads(out)["theta_max"] == pytest.approx(expected, rel=1e-12)
    wavelet = R.MPWavelet(0.5, 4.0, 1.0, 0.0)
    expected = R.simulate(structure, wavelet, vertical=R.records.load(text, units="m/s^2").as_ground_acceleration())
    status, out, err = run([*base, "--wavelet", "0.5,4,1,0", "--vertical", text, "--vertical-units", "m/s^2"], capsys)
    assert status == 0, err
    assert json.loads(out)["theta_max"] == pytest.approx(expected.theta_max, rel=1e-12)
    status, _, err = run([*base, "--wavelet", "0.5,4,1,0", "--vertical", text, "--units", "m/s^2"], capsys)
    assert status == 2 and "--vertical-units UNIT" in err
    status, _, err = run([*base, "--record", h, "--vertical", peer, "--vertical-units", "g"], capsys)
    assert status == 2 and "gives its own units" in err


def test_shifted_records_print_apart():
    t = np.arange(0.0, 1.0, 0.01)
    a = np.sin(t)
    assert repr(R.GroundAcceleration(t, a, name="up")) != repr(R.GroundAcceleration(t - 0.5, a, name="up"))
    assert "from t = -0.5 s" in repr(R.GroundAcceleration(t - 0.5, a, name="up"))
    record = R.records.Record(a, 0.01, name="up")
    shifted = R.records.Record(a, 0.01, name="up", t_start=2.0)
    assert repr(record) != repr(shifted) and "t_start=2 s" in repr(shifted)


# --- sweeps, spectra and their command line (issue 27, item 3) ------------------------------------


def _record_pair(seconds=6.0, fall_at=None, peak=0.3):
    """A horizontal record (``peak`` [g] at most) and a vertical one [m/s^2] on one axis; the
    vertical falls at -1.3 g from ``fall_at`` [s] if given."""
    t = np.arange(0.0, seconds, 0.01)
    horizontal = R.GroundAcceleration(t, peak * G * np.sin(2 * np.pi * 0.9 * t) * np.exp(-0.3 * t), name="h")
    up = 0.45 * G * np.sin(2 * np.pi * 2.3 * t)
    if fall_at is not None:
        up = np.where(t >= fall_at, -1.3 * G, up)
    return horizontal, R.GroundAcceleration(t, up, name="up")


def test_every_case_of_a_sweep_under_vertical_motion_equals_its_single_run():
    """excitation_cases and structure_cases (the flexible structure, the rigid block, a frame)
    under a vertical record give the theta_max of simulate(vertical=) case by case."""
    horizontal, vertical = _record_pair()
    p, alpha, zeta = 1.4, 0.22, 0.05
    ratios = np.array([3.0, 8.0, 20.0])
    cases = R.sweep.excitation_cases(horizontal, p=p, alpha=alpha, omega_n_over_p=ratios, zeta=zeta, vertical=vertical)
    swept = R.sweep.run_sweep(cases, R.Execution(use_cache=False)).field("theta_max")
    alone = [
        R.simulate(R.FlexibleStructure.from_dimensionless(p, alpha, w, zeta), horizontal, vertical=vertical).theta_max
        for w in ratios
    ]
    np.testing.assert_allclose(swept, alone, rtol=1e-12)
    without = R.sweep.run_sweep(
        R.sweep.excitation_cases(horizontal, p=p, alpha=alpha, omega_n_over_p=ratios, zeta=zeta),
        R.Execution(use_cache=False),
    ).field("theta_max")
    assert np.all(np.abs(swept - without) > 1e-3 * without), "the vertical motion must change the demand"
    assert cases.attrs["vertical"] == repr(vertical) and cases.attrs["t_free_flight"] == "never"
    for structures in ([_block()], [_frame()]):
        cases = R.sweep.structure_cases(structures, horizontal, vertical=vertical)
        swept = R.sweep.run_sweep(cases, R.Execution(use_cache=False)).field("theta_max")
        alone = [R.simulate(s, horizontal, vertical=vertical).theta_max for s in structures]
        np.testing.assert_allclose(swept, alone, rtol=1e-12)


def test_a_rocking_spectrum_under_a_constant_vertical_acceleration_is_the_spectrum_under_g_plus_a_v():
    horizontal, _ = _record_pair(peak=0.6)
    k = 0.3  # a_v = k g: gravity g (1 + k), so p^2 = (g + a_v)/R0 grows by the same factor
    p, alpha = 1.4, 0.2
    omega_n = np.linspace(3.0, 30.0, 5)
    options = IntegratorOptions(rtol=1e-10)
    constant = R.RectangularPulse(k * G, 40.0)
    mine = R.spectra.rocking_spectrum(
        horizontal, p=p, alpha=alpha, omega_n=omega_n, vertical=constant, t_end=12.0, options=options
    )
    theirs = R.spectra.rocking_spectrum(
        horizontal, p=p * math.sqrt(1 + k), g=G * (1 + k), alpha=alpha, omega_n=omega_n, t_end=12.0, options=options
    )
    assert np.all(theirs.theta_max_over_alpha > 0.05), "the check needs rocking"
    np.testing.assert_allclose(mine.theta_max_over_alpha, theirs.theta_max_over_alpha, rtol=1e-6)
    assert not mine.free_flight.any() and math.isnan(mine.t_free_flight)
    assert mine.as_dict()["vertical"] == "rectangular pulse" and mine.vertical is constant


def test_a_spectrum_says_where_its_runs_end_at_a_free_flight(tmp_path):
    horizontal, vertical = _record_pair(fall_at=3.0)
    with pytest.warns(RuntimeWarning, match=r"7 of 7 runs end at t = 2\.99.*free flight is not modelled.*lower bound"):
        spectrum = R.spectra.rocking_spectrum(
            horizontal, p=1.4, alpha=0.2, omega_n=np.linspace(3.0, 30.0, 7), vertical=vertical
        )
    assert spectrum.free_flight.all() and 2.99 < spectrum.t_free_flight < 3.0
    summary = spectrum.as_dict()
    assert summary["t_free_flight"] == spectrum.t_free_flight and all(summary["free_flight"])
    ds = spectrum.to_dataset()
    assert ds["free_flight"].attrs["units"] == "1" and "lower bound" in ds["free_flight"].attrs["note"]
    assert ds.attrs["t_free_flight"] == spectrum.t_free_flight and ds.attrs["vertical"] == repr(vertical)
    ds.to_netcdf(tmp_path / "spectrum.nc", engine="scipy")  # the attributes are NetCDF's kinds
    # a sweep without vertical motion keeps its fields: no free_flight column
    plain = R.spectra.rocking_spectrum(horizontal, p=1.4, alpha=0.2, omega_n=[3.0, 6.0])
    assert "free_flight" not in plain.to_dataset() and "vertical" not in plain.as_dict()


def test_a_user_model_sweep_under_vertical_motion_runs_on_processes():
    import concurrent.futures as cf
    import multiprocessing

    from rocking import usermodel as U

    horizontal, vertical = _record_pair()
    frames = [R.RockingFrame(H=1.5, B=0.25, column_mass=100.0, beam_mass=mb) for mb in (0.0, 150.0, 600.0)]
    cases = U.sweep_cases(frames, horizontal, vertical=vertical)
    threads = R.sweep.run_sweep(cases, R.Execution(workers=2, use_cache=False, chunk_size=1))
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        procs = R.sweep.run_sweep(cases, R.Execution(workers=pool, use_cache=False, chunk_size=1))
    np.testing.assert_array_equal(procs.summaries, threads.summaries)
    alone = [R.simulate(f, horizontal, vertical=vertical).theta_max for f in frames]
    np.testing.assert_allclose(threads.field("theta_max"), alone, rtol=1e-12)
    # structures of several p under a vertical motion that falls at g: one time [s] for all cases
    _, falling = _record_pair(fall_at=2.0)
    cases = U.sweep_cases(frames, horizontal, vertical=falling)
    assert 1.99 < cases.attrs["t_free_flight"] < 2.0
    assert R.sweep.run_sweep(cases, R.Execution(use_cache=False)).field("free_flight").tolist() == [1.0, 1.0, 1.0]


def test_the_spectrum_command_takes_a_vertical_record(tmp_path, capsys):
    t = np.arange(0.0, 5.0, 0.01)
    (tmp_path / "h.txt").write_text("\n".join(f"{a:.2f} {0.25 * math.sin(2 * math.pi * a):.6f}" for a in t))
    falling = [f"{a:.2f} {(-1.2 if a >= 2 else 0.1):.6f}" for a in t]
    (tmp_path / "falling.txt").write_text("\n".join(falling))
    h, down = str(tmp_path / "h.txt"), str(tmp_path / "falling.txt")
    args = ["spectrum", h, "--omega-n", "2:10:3", "--no-cache"]
    status, out, err = run([*args, "--vertical", down, "--json"], capsys)
    assert status == 0 and "warning:" in err and "free flight is not modelled" in err
    assert '"vertical": ' in out and '"t_free_flight": 1.99' in out and '"free_flight": [true, true, true]' in out
    # a negative factor mirrors the horizontal record; the vertical one keeps its sense
    status, out, err = run([*args, "--vertical", down, "--scale", "-0.5"], capsys)
    assert status == 0 and "vertical: falling x 0.5" in out
    # half the fall (-0.6 g) never reaches -g: no free flight
    assert "runs end at" not in out and "warning" not in err
    status, _, err = run([*args, "--vertical", str(tmp_path / "missing.txt")], capsys)
    assert status == 2 and len(err.strip().splitlines()) == 1


# --- demand maps under a vertical ratio a_v = k a_h -----------------------------------------------


def _vertical_copy(wavelet, ratio):
    return dataclasses.replace(wavelet, A=ratio * wavelet.A)


def test_a_demand_map_under_a_vertical_ratio_equals_its_single_runs():
    """Each case of demand_map(vertical_ratio=k) is simulate(structure, wavelet, vertical=k times the
    wavelet), its theta_max and its free flight; the map says where runs ended so, and warns."""
    structure = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 8.0, 0.05)
    omega_over_p, strengths, ratio = [2.5, 6.0], [0.4, 1.0], 2.0
    with pytest.warns(RuntimeWarning, match="a lower bound"):
        ds = R.maps.demand_map(
            "1B",
            structure=structure,
            omega_over_p=omega_over_p,
            amplitude=strengths,
            vertical_ratio=ratio,
            execution=R.Execution(use_cache=False),
        )
    assert ds.attrs["vertical_ratio"] == ratio and "note" in ds["free_flight"].attrs
    flights = []
    for i, w in enumerate(omega_over_p):
        for j, strength in enumerate(strengths):
            wavelet = R.MPWavelet.from_groups(structure, w, strength, float(ds.gamma), float(ds.phi))
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # the free-flight warning, checked below
                alone = R.simulate(structure, wavelet, vertical=_vertical_copy(wavelet, ratio))
            assert ds.theta_max_over_alpha.values[i, j] == pytest.approx(alone.theta_max / structure.alpha, rel=1e-12)
            flights.append(math.isfinite(alone.t_free_flight))
            assert bool(ds.free_flight.values[i, j]) == flights[-1]
    assert any(flights) and not all(flights), "the grid must hold runs that end at a free flight and runs that do not"


def test_a_vertical_ratio_of_zero_is_the_map_without_vertical_motion():
    kwargs = dict(omega_over_p=[2.0, 5.0], amplitude=[0.5, 0.9], execution=R.Execution(use_cache=False))
    plain = R.maps.demand_map("3C", 10.0, **kwargs)
    zero = R.maps.demand_map("3C", 10.0, vertical_ratio=0.0, **kwargs)
    np.testing.assert_allclose(zero.theta_max_over_alpha, plain.theta_max_over_alpha, rtol=1e-12, atol=0)
    assert not zero.free_flight.any() and "free_flight" not in plain


def test_the_sense_of_the_vertical_motion_matters():
    """a_v = +k a_h and -k a_h give different demands: the vertical pulse is not a mere magnitude."""
    kwargs = dict(omega_over_p=[3.0], amplitude=[0.6], execution=R.Execution(use_cache=False))
    up = R.maps.demand_map("2B", "rigid", vertical_ratio=0.5, **kwargs).theta_max_over_alpha.item()
    down = R.maps.demand_map("2B", "rigid", vertical_ratio=-0.5, **kwargs).theta_max_over_alpha.item()
    plain = R.maps.demand_map("2B", "rigid", **kwargs).theta_max_over_alpha.item()
    assert len({round(up, 6), round(down, 6), round(plain, 6)}) == 3


@pytest.mark.parametrize("bad", [math.nan, math.inf, "1", True, [1.0]])
def test_a_bad_vertical_ratio_is_refused(bad):
    with pytest.raises(ValueError, match="vertical_ratio must be a finite number"):
        R.maps.demand_map("1A", 4.0, omega_over_p=[2.0], amplitude=[0.5], vertical_ratio=bad)


def test_the_map_command_takes_a_vertical_ratio(tmp_path, capsys):
    import xarray as xr

    out = tmp_path / "m.nc"
    grid = ["--omega-over-p", "2:6:2", "--amplitude", "0.4:1:2", "--no-cache"]
    status, _, err = run(
        ["map", "--bin", "1B", "--omega-n-over-p", "8", *grid, "--vertical-ratio", "2", "--out", str(out)], capsys
    )
    assert status == 0 and "free flight is not modelled" in err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["vertical_ratio"] == 2.0 and ds["free_flight"].values.any()
    status, _, err = run(
        [
            "map",
            "--bin",
            "1B",
            "--omega-n-over-p",
            "8",
            *grid,
            "--vertical-ratio",
            "nan",
            "--out",
            str(tmp_path / "n.nc"),
        ],
        capsys,
    )
    assert status == 2 and "--vertical-ratio takes a finite number" in err


# --- where a pulse falls at g: one search for every pulse of a shape --------------------------------


def _level_crossing_by_brute_force(kind, params, n=200_001):
    from rocking._engine import encoder

    kernel = BUILDERS[tables.EXCITATIONS[kind]["kernel"]]()
    start, end = encoder.pulse_support(kind, [params])[0]
    taus = np.linspace(start, end, n)
    a = np.asarray(kernel.map(n)(taus[None, :], np.tile(np.asarray(params)[:, None], n))[0]).ravel()
    below = np.flatnonzero(a <= -1.0)
    return (taus[below[0]] if len(below) else math.inf), taus[1] - taus[0], kernel


def test_the_batched_free_flight_search_finds_every_first_crossing():
    """pulse_free_flights over many wavelets of a few shapes: the first tau where 1 + a_v <= 0 of
    each, as a dense sampling finds it, refined to rounding (1 + a_v <= 0 there, > 0 just before),
    and the same number as the one-pulse search that simulate() uses."""
    from rocking._engine import encoder

    rng = np.random.default_rng(7)
    n = 400
    rows = np.column_stack(
        [
            rng.uniform(-0.6, 0.6, n),
            rng.uniform(1, 8, n),
            rng.choice([1.5, 3.5], n),
            rng.choice([0.0, 2.0], n),
            np.zeros(n),
        ]
    )
    rows[:, 4] = -encoder.pulse_support("mp_wavelet", rows)[:, 0]
    flights = encoder.pulse_free_flights("mp_wavelet", rows)
    assert 0.2 * n < np.isfinite(flights).sum() < 0.8 * n
    for i in rng.choice(n, 25, replace=False):
        dense, spacing, kernel = _level_crossing_by_brute_force("mp_wavelet", rows[i])
        if math.isinf(dense):
            assert math.isinf(flights[i])
            continue
        assert abs(flights[i] - dense) <= spacing
        t = flights[i]
        assert 1 + float(kernel(t, rows[i])[0]) <= 0 < 1 + float(kernel(t - 1e-12 * max(1.0, t), rows[i])[0])
        assert encoder._pulse_free_flight("mp_wavelet", tuple(rows[i].tolist())) == flights[i]
    # the other pulses, through the same normal form: closed forms
    sine = encoder.pulse_free_flights("sine_pulse", np.array([[-1.25, 2.0], [1.5, 1.0], [-0.9, 1.0]]))
    np.testing.assert_allclose(sine[:2], [math.asin(0.8) / 2, math.pi + math.asin(2 / 3)], rtol=1e-13)
    assert math.isinf(sine[2])
    rectangular = encoder.pulse_free_flights("rectangular_pulse", np.array([[-1.2, 2.0], [0.5, 1.0], [-0.9, 1.0]]))
    assert rectangular[0] == 0.0 and np.all(np.isinf(rectangular[1:]))


@pytest.mark.parametrize("kind", list(tables.EXCITATIONS))
def test_every_pulse_has_its_normal_form(kind):
    """The generated table's normal form holds on the kernel: a(shift + s/rate)/scale is the same
    function of s for pulses of one shape whose other parameters differ."""
    from rocking._engine import encoder

    spec = tables.EXCITATIONS[kind]
    form, names = spec["normal_form"], spec["params"]
    rng = np.random.default_rng(3)
    base = {"A": 0.4, "w": 3.0, "gamma": 2.5, "phi": 0.7, "tau0": 5.0, "amp": 0.6, "duration": 1.5}
    kernel = BUILDERS[spec["kernel"]]()
    shapes = []
    for _ in range(3):
        params = np.array([base[name] * (1 if name in form["shape"] else rng.uniform(0.5, 2.0)) for name in names])
        column = {name: params[j] for j, name in enumerate(names)}
        scale = math.prod(column[p] ** e for p, e in form["scale"])
        rate = math.prod(column[p] ** e for p, e in form["rate"])
        shift = column[form["shift"]] if form["shift"] else 0.0
        start, end = encoder.pulse_support(kind, [params])[0]
        s = np.linspace(rate * (start - shift), rate * (end - shift), 101)[1:-1]
        a = np.asarray(kernel.map(len(s))((shift + s / rate)[None, :], np.tile(params[:, None], len(s)))[0]).ravel()
        shapes.append(a / scale)
    np.testing.assert_allclose(shapes[1], shapes[0], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(shapes[2], shapes[0], rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("name", ["flexible", "two masses"])
def test_the_resultants_under_a_constant_vertical_acceleration_are_those_under_g_plus_a_v(name):
    """Base shear, moment and the accelerations relative to the ground, under g with a constant
    a_v, equal those of the same structure under gravity g + a_v; the vertical acceleration of
    each mass is absolute (a_v in it)."""
    a_v = 0.35 * G
    under_g, heavier = STRUCTURES[name](), STRUCTURES[name](G + a_v)
    pulse = _wavelet(under_g)
    t_end = 6.0 / under_g.p
    t = np.linspace(0.0, t_end, 301)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        a = R.simulate(
            under_g, pulse, vertical=R.RectangularPulse(a_v, 2 * t_end), t_end=t_end, t_eval=t, options=TIGHT
        )
        b = R.simulate(heavier, pulse, t_end=t_end, t_eval=t, options=TIGHT)
    assert a.n_impacts > 0 and set(np.unique(a.phase)) == {-1, 0, 1}, "the check needs every phase"
    np.testing.assert_array_equal(a.vertical_ground_acceleration, np.full(len(t), a_v))
    np.testing.assert_array_equal(b.vertical_ground_acceleration, np.zeros(len(t)))
    ra, rb = a.resultants, b.resultants
    for field in ("base_shear", "overturning_moment", "absolute_acceleration", "u_ddot", "theta_ddot"):
        expected = np.asarray(getattr(rb, field))
        np.testing.assert_allclose(
            getattr(ra, field), expected, rtol=0, atol=1e-5 * np.max(np.abs(expected)), err_msg=field
        )
    scale = np.max(np.abs(rb.vertical_acceleration)) + a_v
    np.testing.assert_allclose(ra.vertical_acceleration, rb.vertical_acceleration + a_v, rtol=0, atol=1e-5 * scale)
    history = a.to_dataset()
    assert history["vertical_ground_acceleration"].attrs["units"] == "m/s^2"
    np.testing.assert_array_equal(history["vertical_ground_acceleration"].values, a.vertical_ground_acceleration)
    assert "vertical_ground_acceleration" not in b.to_dataset()


def test_the_resultants_follow_a_varying_vertical_motion_through_newton_s_law():
    """Under a vertical pulse the moment about the base centre is s B N while rocking on corner s,
    N = sum m (g + y_g'' + Y'') the vertical reaction: the moment balance of the massless base
    holds with the vertical ground acceleration in the reaction."""
    structure = _two_masses()
    pulse = _wavelet(structure)
    vertical = R.SinePulse(0.4 * G, 2.5 * structure.p)
    t_end = 6.0 / structure.p
    response = R.simulate(structure, pulse, vertical=vertical, t_end=t_end, options=TIGHT)
    assert response.n_uplifts > 0 and np.ptp(response.vertical_ground_acceleration) > 0.5 * G
    res = response.resultants
    m = np.asarray(structure.masses)[:, None]
    reaction = (m * (G + res.vertical_acceleration)).sum(axis=0)
    rocking_ = response.phase != 0
    expected = response.phase[rocking_] * structure.B * reaction[rocking_]
    np.testing.assert_allclose(
        res.overturning_moment[rocking_], expected, rtol=1e-8, atol=1e-8 * np.max(np.abs(expected))
    )


def test_the_equivalent_model_under_a_constant_vertical_acceleration_is_that_under_g_plus_a_v():
    a_v = -0.3 * G
    masses = (1000.0, 1000.0, 1000.0)
    towers = [
        R.MultiMassStructure(B=1.5, heights=(4.0, 8.0, 12.0), masses=masses, stiffnesses=(6e6, 5e6, 4e6), g=g)
        for g in (G, G + a_v)
    ]
    pulse = _wavelet(towers[0])
    t_end = 5.0 / towers[0].p
    t = np.linspace(0.0, t_end, 251)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        a = compare_equivalent(
            towers[0], pulse, t_end=t_end, options=TIGHT, vertical=R.RectangularPulse(a_v, 2 * t_end)
        )
        b = compare_equivalent(towers[1], pulse, t_end=t_end, t_eval=t, options=TIGHT)
    assert a.full.n_impacts > 0 and a.rocking.n_impacts > 0
    for name in ("theta", "base_shear", "top_acceleration", "top_displacement"):
        for which in ("full", "equivalent"):
            expected = getattr(b, f"{name}_{which}")
            np.testing.assert_allclose(
                getattr(a, f"{name}_{which}"), expected, rtol=0, atol=1e-5 * np.max(np.abs(expected)), err_msg=name
            )
    attrs = a.to_dataset().attrs
    assert attrs["vertical"] == repr(a.full.vertical) and math.isnan(attrs["t_free_flight"])
    assert "vertical" not in b.to_dataset().attrs


def test_the_exceedance_under_a_vertical_ratio_marks_where_it_is_a_lower_bound(tmp_path, capsys):
    """Eq. 12 over the bin maps under a_v = k a_h: the maps' own runs (a ratio of 0 is no
    vertical motion), with free_flight where a bin's run ended there."""
    import xarray as xr

    from rocking import maps, probability

    grid = dict(omega_over_p=[2.5, 6.0], amplitude=[0.5, 1.0], execution=R.Execution(use_cache=False))
    x = [0.1, 0.5]
    with pytest.warns(RuntimeWarning, match="free flight is not modelled"):
        shaken = maps.bin_maps(8.0, vertical_ratio=2.0, **grid)
    lam = probability.exceedance(shaken, x)
    ended = shaken["free_flight"].any("bin")
    assert ended.any() and not ended.all(), "the check needs cases with and without free flight"
    np.testing.assert_array_equal(lam["free_flight"].values, ended.values)
    assert lam.attrs["vertical_ratio"] == 2.0
    with pytest.warns(RuntimeWarning, match="free flight"):
        through = probability.exceedance_maps(8.0, x, vertical_ratio=2.0, **grid)
    np.testing.assert_array_equal(through["exceedance"].sel(structure="8.0").values, lam.values)
    assert through.attrs["vertical_ratio"] == 2.0
    plain = probability.exceedance(maps.bin_maps(8.0, **grid), x)
    zero = probability.exceedance(maps.bin_maps(8.0, vertical_ratio=0.0, **grid), x)
    np.testing.assert_array_equal(zero.values, plain.values)
    assert "free_flight" not in plain.coords and not zero["free_flight"].any()
    out = tmp_path / "e.nc"
    argv = ["exceedance", "--omega-n-over-p", "8", "--x", "0.1,0.5", "--omega-over-p", "2.5:6:2"]
    status, _, err = run(
        [*argv, "--amplitude", "0.5:1:2", "--no-cache", "--vertical-ratio", "2", "--out", str(out)], capsys
    )
    assert status == 0 and "free flight is not modelled" in err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["vertical_ratio"] == 2.0
        np.testing.assert_array_equal(ds["free_flight"].sel(structure="8.0").values.astype(bool), ended.values)


KERNEL_STRUCTURES = {
    **STRUCTURES,
    "rectangular block": lambda g=G: R.RigidBlock(H=2.0, B=0.4, kind="rectangular", g=g),
}


@pytest.mark.parametrize("a_v_over_g", [0.45, -0.6])
@pytest.mark.parametrize("name", list(KERNEL_STRUCTURES))
def test_the_vertical_kernels_are_the_kernels_under_g_plus_a_v_to_rounding(name, a_v_over_g):
    """The derived equations themselves, at random states: rocking on either corner and in full
    contact, d(x)/dtau under g with a_v is the rate under gravity k g (k = 1 + a_v/g), its own
    dimensionless groups and a/k, on the time scale sqrt(k) faster: positions' rates sqrt(k)
    times, velocities' k times."""
    k = 1.0 + a_v_over_g
    terms, heavier = KERNEL_STRUCTURES[name]().model_terms(), KERNEL_STRUCTURES[name](G * k).model_terms()
    builders = BUILDERS if terms.source is None else terms.source.model().builders
    kernels = terms.spec["kernels"]
    names = terms.spec["state"]
    is_rate = np.array([n.endswith("_d") or "_d_" in n for n in names])
    rng = np.random.default_rng(7)
    checked = 0
    for phase in (1.0, -1.0, 0.0):
        for _ in range(20):
            x = rng.uniform(-0.3, 0.3, len(names))
            if phase == 0.0:
                x[names.index("theta")] = 0.0
                x[names.index("th_d")] = 0.0
            a = rng.uniform(-1.0, 1.0)
            x_heavy = np.where(is_rate, x / math.sqrt(k), x)
            if phase:
                got = builders[kernels["rocking_rhs_vertical"]]()(x, phase, terms.params, a, a_v_over_g)[0]
                ref = builders[kernels["rocking_rhs"]]()(x_heavy, phase, heavier.params, a / k)[0]
            else:
                got = builders[kernels["contact_rhs_vertical"]]()(x, terms.params, a, a_v_over_g)[0]
                ref = builders[kernels["contact_rhs"]]()(x_heavy, heavier.params, a / k)[0]
            got, ref = np.asarray(got).ravel(), np.asarray(ref).ravel()
            expected = np.where(is_rate, k * ref, math.sqrt(k) * ref)
            np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12 * np.max(np.abs(expected)))
            checked += 1
    assert checked == 60


@pytest.mark.parametrize("a_v_over_g", [0.5, -0.4])
def test_the_return_to_full_contact_is_decided_under_the_total_gravity(a_v_over_g):
    """Free rocking that ends by the return test (a large return_ratio): under a constant a_v it
    returns to full contact at the same impact as the block under gravity g + a_v (with the
    nominal g in the estimate it returned three impacts early or late)."""
    k = 1.0 + a_v_over_g

    def block(g):
        return R.RigidBlock(H=2.0, B=0.4, kind="point-mass", g=g)

    options = IntegratorOptions(rtol=1e-10, return_ratio=0.05)
    initial = (0.0, 0.6 * block(G).alpha, 0.0, 0.0)
    vertical = R.RectangularPulse(a_v_over_g * G, 100.0)
    a = R.simulate(block(G), None, initial=initial, vertical=vertical, t_end=20.0, options=options)
    b = R.simulate(block(G * k), None, initial=initial, t_end=20.0, options=options)
    returned = [i for i, e in enumerate(b.events) if e.returned_to_contact]
    assert len(returned) == 1 and returned[0] > 5, "the check needs a return after several impacts"
    assert [e.returned_to_contact for e in a.events] == [e.returned_to_contact for e in b.events]
    np.testing.assert_allclose([e.t for e in a.events], [e.t for e in b.events], rtol=0, atol=1e-8)

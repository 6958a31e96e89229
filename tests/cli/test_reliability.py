"""Regression tests of the command line's reliability (issue 10): each bad input found by hand or
by the fuzz test (tests/test_cli_fuzz.py) is refused before the work with one line and status 2,
and a reported numerical failure is one line with status 1."""

import math

import numpy as np
import pytest

import rocking as R
from rocking._engine import layout as L

from cli_helper import run

GRID = ["--omega-over-p", "1:2:2", "--amplitude", "0.5:1:2"]


@pytest.mark.parametrize(
    "argv, message",
    [
        # sizes that would exhaust memory, refused naming the limit
        (["simulate", "--t-end", "1e12"], "limit of 2e+06"),
        (["simulate", "--wavelet", "0.5,4,1,0,1e9"], "limit of 2e+06"),
        (
            [
                "map",
                "--bin",
                "1A",
                "--omega-n-over-p",
                "4",
                "--out",
                "{tmp}/m.nc",
                "--omega-over-p",
                "1:2:100000000",
                "--amplitude",
                "0.5:1:2",
            ],
            "limit of 1000000",
        ),
        (
            [
                "map",
                "--all-bins",
                "--omega-n-over-p",
                "4",
                "--out",
                "{tmp}/m.nc",
                "--omega-over-p",
                "1:2:1000",
                "--amplitude",
                "0.5:1:1000",
            ],
            "limit of 1e+06",
        ),
        # overflowing input
        (["simulate", "--p", "1e200", "--alpha", "0.1", "--omega-n-over-p", "5"], "cannot be represented"),
        (["simulate", "--model", "rigid", "--p", "1e200", "--alpha", "0.1"], "cannot be represented"),
        (["simulate", "--model", "rigid", "--H", "1e300", "--B", "1"], "out of the range"),  # was an OverflowError
        (["simulate", "--H", "1e200", "--B", "1e200", "--omega-n", "1"], "out of the range"),
        (["simulate", "--H", "1e-170", "--B", "1e-170", "--omega-n", "1"], "out of the range"),
        (
            [
                "map",
                "--bin",
                "1A",
                "--omega-n-over-p",
                "4",
                "--out",
                "{tmp}/m.nc",
                "--omega-over-p",
                "-1e308:1e308:3",
                "--amplitude",
                "0.5:1:2",
            ],
            "finite",
        ),
        # counts
        (["map", "--bin", "1A", "--omega-n-over-p", "4", "--out", "{tmp}/m.nc", "--workers", "0", *GRID], "--workers"),
        (["spectrum", "wavelet:0.5,4,1,0", "--workers", "0"], "--workers"),
        (["paper", "2", "--workers", "0"], "--workers"),
        # output paths, checked before any work
        (["map", "--bin", "1A", "--omega-n-over-p", "4", "--out", "{tmp}/missing/m.nc", *GRID], "does not exist"),
        (["map", "--bin", "1A", "--omega-n-over-p", "4", "--out", "{tmp}", *GRID], "is a folder"),
        (["exceedance", "--omega-n-over-p", "4", "--x", "0.5", "--out", "{tmp}", *GRID], "is a folder"),
        (["simulate", "--plot", "{tmp}"], "is a folder"),
        (["simulate", "--plot", "{tmp}/missing/f.png"], "does not exist"),
        (["simulate", "--plot", "{tmp}/figure"], "extensions"),
        (["spectrum", "wavelet:0.5,4,1,0", "--plot", "{tmp}"], "is a folder"),
        (["paper", "2", "--out", "{tmp}/file.txt"], "is a file"),
        (["demo", "--out", "{tmp}/file.txt"], "is a file"),
        (["derive", "--latex", "{tmp}/file.txt"], "is a file"),
        (
            ["map", "--bin", "1A", "--omega-n-over-p", "4", "--out", "{tmp}/m.nc", "--cache", "{tmp}/file.txt", *GRID],
            "is a file",
        ),
        (
            [
                "map",
                "--bin",
                "1A",
                "--omega-n-over-p",
                "4",
                "--out",
                "{tmp}/m.nc",
                "--plot",
                "{tmp}/f.png",
                "--omega-over-p",
                "1:2:2",
                "--amplitude",
                "1:1:1",
            ],
            "contours",
        ),
        # --g 0 names g, not H
        (["simulate", "--g", "0"], "--g"),
        (["simulate", "--model", "rigid", "--H", "2", "--B", "0.3", "--g", "-1"], "--g"),
        (["spectrum", "wavelet:0.5,4,1,0", "--g", "-1"], "--g"),  # ran and reported every case overturned
        # options that do not apply are refused, not ignored
        (["simulate", "--amplitude", "3"], "--pulse"),
        (["simulate", "--omega", "3"], "--pulse"),
        (["simulate", "--model", "rigid", "--zeta", "0.1", "--p", "1", "--alpha", "0.2"], "--zeta does not apply"),
        (["simulate", "--model", "rigid", "--omega-n", "3", "--H", "2", "--B", "0.3"], "does not apply"),
        (["simulate", "--model", "linear", "--omega-n", "3", "--H", "2"], "does not apply"),
        (
            ["map", "--bin", "1A", "--omega-n-over-p", "rigid", "--zeta", "0.1", "--out", "{tmp}/m.nc", *GRID],
            "does not apply",
        ),
        (["map", "--bin", "1A", "--omega-n-over-p", "4", "--omega-n", "1:3:3", "--out", "{tmp}/m.nc", *GRID], "--sdm"),
        (
            ["map", "--bin", "1A", "--omega-n-over-p", "4", "--restitution", "0.5", "--out", "{tmp}/m.nc", *GRID],
            "--impact restitution",
        ),
        (
            [
                "map",
                "--bin",
                "1A",
                "--omega-n-over-p",
                "4",
                "--out",
                "{tmp}/m.nc",
                "--cache",
                "{tmp}/c",
                "--no-cache",
                *GRID,
            ],
            "exclude each other",
        ),
        (["spectrum", "wavelet:0.5,4,1,0", "--cache", "{tmp}/c", "--no-cache"], "exclude each other"),
        # a negative grid start is a value (and then refused for what it is)
        (["map", "--sdm", "--bin", "1A", "--omega-n", "-5:50:10", "--out", "{tmp}/m.nc", *GRID], "0 < START < STOP"),
        (["spectrum", "wavelet:0.5,4,1,0", "--omega-n", "-5:50:10"], "0 < START < STOP"),
        (["simulate", "--t-end", "-inf"], "--t-end"),
        (["simulate", "--wavelet", "0.5,4,1,inf"], "finite"),
        # degenerate densities
        (
            [
                "exceedance",
                "--omega-n-over-p",
                "4",
                "--x",
                "0.5",
                "--phi-normal",
                "0,inf",
                "--out",
                "{tmp}/e.nc",
                *GRID,
            ],
            "finite SD",
        ),
        (
            [
                "exceedance",
                "--omega-n-over-p",
                "4",
                "--x",
                "0.5",
                "--phi-normal",
                "100,0.1",
                "--out",
                "{tmp}/e.nc",
                *GRID,
            ],
            "inside the bins",
        ),
        (
            [
                "exceedance",
                "--omega-n-over-p",
                "4",
                "--x",
                "0.5",
                "--gamma-normal",
                "1,1e-320",
                "--out",
                "{tmp}/e.nc",
                *GRID,
            ],
            "--gamma-normal",
        ),
        # the cache
        (["cache", "clear"], "--yes"),
    ],
)
def test_bad_input_is_one_line_and_status_2_before_any_work(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path / "cache-root"))
    (tmp_path / "file.txt").write_text("a file")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    status, _out, err = run(argv, capsys)
    assert status == 2, err
    assert len(err.splitlines()) == 1 and message in err and "Traceback" not in err
    # before any work: no result, no sweep cache, no figure
    assert not list(tmp_path.glob("*.nc")) and not list(tmp_path.glob("*.png"))
    assert not (tmp_path / "cache-root" / "sweeps").exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--wavelet", "1e300,4,1,0"],  # step size underflow
    ],
)
def test_a_numerical_failure_is_one_line_and_status_1(argv, capsys):
    status, _out, err = run(argv, capsys)
    assert status == 1 and len(err.splitlines()) == 1 and "failed:" in err and "integration failed" in err


def test_a_negative_grid_start_parses_as_a_value(tmp_path, capsys):
    """Regression: argparse read `--omega-over-p -1:2:2` as an unknown option."""
    from rocking.cli.main import _join_negative_values

    assert _join_negative_values(["map", "--omega-n", "-5:50:10", "--x", "-1,2", "--", "-3"]) == [
        "map",
        "--omega-n=-5:50:10",
        "--x=-1,2",
        "--",
        "-3",
    ]
    status, _out, err = run(["simulate", "--wavelet", "-0.3,4,1,0", "--json"], capsys)  # a negative A: a value
    assert status == 0, err


def test_plot_writes_the_file_it_names(tmp_path, capsys):
    """Regression: `--plot DIR` wrote DIR.png and printed DIR; a name without an extension too."""
    path = tmp_path / "history.png"
    status, out, _err = run(["simulate", "--plot", str(path)], capsys)
    assert status == 0 and path.is_file() and f"figure: {path}" in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["history.png"]


def test_sweep_warnings_are_one_line(tmp_path, capsys, monkeypatch):
    from rocking import sweep

    real = sweep._run_chunk

    def one_fails(cfg, icfg, exc, table):
        sums = real(cfg, icfg, exc, table)
        sums[0, L.SUM["STATUS"]] = -1
        return sums

    monkeypatch.setattr(sweep, "_run_chunk", one_fails)
    status, _out, err = run(
        ["map", "--bin", "1A", "--omega-n-over-p", "4", "--out", str(tmp_path / "m.nc"), "--no-cache", *GRID], capsys
    )
    assert status == 0 and len(err.splitlines()) == 1 and "warning: " in err and "cases failed" in err


def test_a_sweep_in_which_every_case_failed_exits_1_saying_why(tmp_path, capsys, monkeypatch):
    from rocking import sweep

    real = sweep._run_chunk

    def all_fail(cfg, icfg, exc, table):
        sums = real(cfg, icfg, exc, table)
        sums[:, L.SUM["STATUS"]] = L.STATUS_CODES["MAX_STEPS"]
        return sums

    monkeypatch.setattr(sweep, "_run_chunk", all_fail)
    out = tmp_path / "m.nc"
    status, _out, err = run(
        ["map", "--bin", "1A", "--omega-n-over-p", "4", "--out", str(out), "--no-cache", *GRID], capsys
    )
    assert status == 1 and len(err.splitlines()) == 1, err
    assert "every one of the 4 cases failed" in err and "maximum number of steps reached (4)" in err
    assert not out.exists()


def test_a_full_disk_is_a_failure_of_the_run_not_bad_input(tmp_path, capsys, monkeypatch):
    import errno

    from rocking import caches

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(caches.os, "replace", full)
    for option, name in (("--out", "h.nc"), ("--plot", "f.png")):
        status, _out, err = run(["simulate", "--t-end", "0.5", option, str(tmp_path / name)], capsys)
        assert status == 1 and "failed" in err and "No space left" in err and len(err.splitlines()) == 1, err


# ---- the Python API's small validation helpers --------------------------------------------------


def test_numpy_scalars_are_numbers_and_become_floats():
    """Regression: numpy scalars were refused (np.int64, np.float32) while True was accepted."""
    s = R.FlexibleStructure.from_dimensionless(np.float32(1.0), np.float64(0.15), np.int64(10), np.float32(0.05))
    ref = R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10, 0.05)
    assert all(type(getattr(s, n)) is float for n in ("H", "B", "omega_n", "zeta", "g"))
    assert s.omega_n == ref.omega_n and s.H == pytest.approx(ref.H, rel=1e-7)
    block = R.RigidBlock(np.float32(2.0), np.int32(1), "point-mass", np.float64(9.81))
    assert type(block.H) is float and type(block.B) is float
    w = R.MPWavelet(np.float32(0.5), np.int64(4), np.float64(1), np.float32(0))
    assert all(type(getattr(w, n)) is float for n in ("A", "omega", "gamma", "phi", "t0"))
    assert type(R.SinePulse(np.float32(1), np.int64(3)).omega) is float
    assert type(R.LinearOscillator(np.int64(3), np.float32(0.05)).zeta) is float


@pytest.mark.parametrize(
    "make",
    [
        lambda: R.FlexibleStructure(True, 1.0, 10.0, 0.05),
        lambda: R.FlexibleStructure(10.0, 1.0, 10.0, False),
        lambda: R.FlexibleStructure.from_dimensionless(1.0, True, 10, 0.05),
        lambda: R.RigidBlock.from_dimensionless(np.bool_(True), 0.15),
        lambda: R.FlexibleStructure(10.0, 1.0, 10.0, 1j),
        lambda: R.FlexibleStructure(np.array([10.0]), 1.0, 10.0, 0.05),
        lambda: R.SinePulse(True, 3.0),
        lambda: R.RectangularPulse(1.0, True),
        lambda: R.MPWavelet(0.5, True, 1.0, 0.0),
        lambda: R.MPWavelet("0.5", 4.0, 1.0, 0.0),
    ],
)
def test_booleans_and_non_numbers_are_refused(make):
    with pytest.raises(ValueError, match="must be"):
        make()


def test_g_zero_names_g_and_a_huge_p_does_not_overflow():
    with pytest.raises(ValueError, match="g must be"):
        R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.05, g=0.0)
    with pytest.raises(ValueError, match="g must be"):
        R.RigidBlock.from_dimensionless(1.0, 0.15, g=math.nan)
    for p in (1e200, 1e160):
        with pytest.raises(ValueError, match="cannot be represented"):
            R.FlexibleStructure.from_dimensionless(p, 0.15, 10.0, 0.05)


def test_a_tolerance_below_round_off_is_bad_input(capsys):
    """rtol 1e-20 used to run into the step limit; it is refused before the work."""
    status, _, err = run(["simulate", "--rtol", "1e-20"], capsys)
    assert status == 2 and "rtol" in err and len(err.splitlines()) == 1

"""`rocking simulate --structure FILE.toml`: the structure of a file, and clear refusals."""

import json

import numpy as np
import pytest

import rocking as R

from cli_helper import run

TOWER = """model = "multi-mass"
B = 2.0
heights = [5.0, 10.0, 15.0]
masses = [1e5, 1e5, 1e5]
stiffnesses = [4e7, 3e7, 2e7]
"""


def test_a_structure_file_simulates_as_the_api_does(tmp_path, capsys):
    path = tmp_path / "tower.toml"
    path.write_text(TOWER)
    status, out, _ = run(["simulate", "--structure", str(path), "--wavelet", "0.4,2.0,1,0", "--json"], capsys)
    assert status == 0
    payload = json.loads(out)
    tower = R.MultiMassStructure(2.0, (5.0, 10.0, 15.0), (1e5,) * 3, (4e7, 3e7, 2e7), 0.05)
    expected = R.simulate(tower, R.MPWavelet(0.4, 2.0, 1.0, 0.0))
    assert payload["inputs"]["model"] == "multi-mass" and payload["inputs"]["structure_file"] == str(path)
    assert payload["theta_max"] == pytest.approx(expected.theta_max, rel=1e-12)
    assert payload["u_max"] == pytest.approx(list(expected.u_max), rel=1e-12)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--H", "10"], "--H does not go with it"),
        (["--model", "flexible"], "--model does not go with it"),
        (["--g", "9.8"], "--g does not go with it"),
    ],
)
def test_a_structure_file_is_the_whole_structure(tmp_path, capsys, extra, message):
    path = tmp_path / "tower.toml"
    path.write_text(TOWER)
    status, _, err = run(["simulate", "--structure", str(path), *extra], capsys)
    assert status == 2 and message in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "text, message",
    [
        ("model = tower\n", "not valid TOML"),
        ('model = "tower"\n', "model must be one of"),
        (TOWER + "colour = 3\n", "colour is not a key"),
    ],
)
def test_a_bad_structure_file_is_one_line_and_status_2(tmp_path, capsys, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    status, _, err = run(["simulate", "--structure", str(path)], capsys)
    assert status == 2 and message in err and len(err.strip().splitlines()) == 1


def test_a_missing_structure_file_is_status_2(tmp_path, capsys):
    status, _, err = run(["simulate", "--structure", str(tmp_path / "none.toml")], capsys)
    assert status == 2 and "cannot read the structure file" in err


def test_huge_integers_deep_nesting_and_devices_are_refused_in_one_line(tmp_path, capsys):
    import os

    big = tmp_path / "big.toml"
    big.write_text('model = "flexible"\nH = 1' + "0" * 400 + "\nB = 2.0\nomega_n = 10.0\nzeta = 0.05\n")
    deep = tmp_path / "deep.toml"
    deep.write_text('model = "flexible"\nx = ' + "[" * 5000 + "]" * 5000 + "\n")
    cases = [(big, "H must be a finite number"), (deep, "nested too deeply")]
    if hasattr(os, "mkfifo"):  # a device or a pipe is never read until memory runs out
        os.mkfifo(tmp_path / "pipe.toml")
        cases.append((tmp_path / "pipe.toml", "not a regular file"))
    huge = tmp_path / "huge.toml"
    huge.write_bytes(b"# " + b"x" * (2**20 + 10) + b"\n")
    cases.append((huge, "more than the 1048576 accepted"))
    for path, message in cases:
        status, _, err = run(["simulate", "--structure", str(path), "--t-end", "0.1"], capsys)
        assert status == 2 and len(err.splitlines()) == 1 and message in err, err


def test_an_integer_beyond_the_float_range_is_a_value_error():
    import rocking as R

    with pytest.raises(ValueError, match="H must be a finite number"):
        R.FlexibleStructure(H=10**400, B=2.0, omega_n=10.0, zeta=0.05)


# --- spectrum and map of a structure file: a tower, a user model ------------------------


@pytest.fixture(scope="module")
def tmd_file(tmp_path_factory):
    """A structure file of the TMD block (tests/test_usermodel.py), its folder beside it."""
    from test_usermodel import tmd_model

    from rocking import usermodel as um

    root = tmp_path_factory.mktemp("tmd")
    um.generate(tmd_model(), root / "tmd_block")
    values = dict(B=1.0, h=4.0, m_b=2e4, m_d=1e3, h_d=7.0, k_d=2.0e3, c_d=150.0)
    path = root / "tmd.toml"
    path.write_text(
        'model = "user"\nfolder = "tmd_block"\n[values]\n' + "".join(f"{k} = {v!r}\n" for k, v in values.items())
    )
    return path, um.load(root / "tmd_block").structure(**values)


def test_a_user_model_file_simulates_as_the_api_does(tmd_file, capsys):
    path, structure = tmd_file
    status, out, _ = run(["simulate", "--structure", str(path), "--wavelet", "1.0,5.0,2,0.5", "--json"], capsys)
    assert status == 0
    payload = json.loads(out)
    expected = R.simulate(structure, R.MPWavelet(1.0, 5.0, 2.0, 0.5))
    assert payload["inputs"]["model"] == "tmd_block" and expected.n_impacts > 0
    assert payload["theta_max"] == pytest.approx(expected.theta_max, rel=1e-12)


def test_spectrum_of_a_structure_file_is_its_family_spectrum(tmp_path, tmd_file, capsys):
    tower_file = tmp_path / "tower.toml"
    tower_file.write_text(TOWER)
    tower = R.MultiMassStructure(2.0, (5.0, 10.0, 15.0), (1e5,) * 3, (4e7, 3e7, 2e7), 0.05)
    pulse = R.MPWavelet(0.6, 3.0, 2.0, 0.0)
    for path, structure in ((tower_file, tower), tmd_file):
        argv = ["spectrum", "wavelet:0.6,3,2,0", "--structure", str(path), "--omega-n", "4:20:3", "--no-cache"]
        status, out, _ = run([*argv, "--json"], capsys)
        assert status == 0
        payload = json.loads(out)
        expected = R.spectra.structure_spectrum(pulse, structure, omega_n=[4.0, 12.0, 20.0])
        assert payload["inputs"]["structure_file"] == str(path)
        assert payload["p"] == pytest.approx(structure.p) and payload["alpha"] == pytest.approx(structure.alpha)
        assert payload["zeta"] == pytest.approx(expected.zeta)
        np.testing.assert_allclose(payload["theta_max_over_alpha"], expected.theta_max_over_alpha, rtol=1e-12)
        status, out, _ = run(argv, capsys)
        assert status == 0 and f"structure: {structure!r}" in out


def test_map_of_a_structure_file_is_the_map_of_its_groups(tmp_path, tmd_file, capsys):
    import xarray as xr

    path, structure = tmd_file
    out = tmp_path / "m.nc"
    grid = ["--omega-over-p", "2:4:2", "--amplitude", "0.5:1:2", "--no-cache"]
    status, _, _ = run(["map", "--bin", "2B", "--structure", str(path), "--out", str(out), *grid], capsys)
    assert status == 0
    written = xr.load_dataset(out, engine="scipy")
    expected = R.maps.demand_map("2B", structure, [2.0, 4.0], [0.5, 1.0], alpha=structure.alpha)
    np.testing.assert_array_equal(written["theta_max_over_alpha"].values, expected["theta_max_over_alpha"].values)
    assert written.attrs["alpha"] == pytest.approx(structure.alpha) and "tmd_block" in written.attrs["structure_label"]


@pytest.mark.parametrize(
    "text, command, message",
    [
        ('model = "rigid"\nH = 4.0\nB = 1.0\n', "spectrum", "natural frequency"),
        ('model = "linear"\nomega_n = 5.0\n', "map", "does not rock"),
        ('model = "user"\nfolder = "nowhere"\n[values]\nB = 1.0\n', "spectrum", "nowhere"),
        ('model = "user"\nfolder = "nowhere"\nvalues = 3\n', "map", "values must be a table"),
        ('model = "user"\nfolder = "x"\ncolour = 1\n', "map", "colour is not a key"),
    ],
)
def test_a_structure_file_that_cannot_make_the_family_is_refused(tmp_path, capsys, text, command, message):
    path = tmp_path / "s.toml"
    path.write_text(text)
    grid = ["--omega-over-p", "2:4:2", "--amplitude", "0.5:1:2"] if command == "map" else ["--omega-n", "4:8:2"]
    argv = ["spectrum", "wavelet:0.6,3,2,0"] if command == "spectrum" else ["map", "--bin", "2B"]
    extra = ["--out", str(tmp_path / "m.nc")] if command == "map" else []
    status, _, err = run([*argv, "--structure", str(path), *grid, *extra, "--no-cache"], capsys)
    assert status == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "m.nc").exists()

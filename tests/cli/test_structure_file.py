"""`rocking simulate --structure FILE.toml`: the structure of a file, and clear refusals."""

import json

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

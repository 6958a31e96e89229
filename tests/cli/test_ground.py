"""The ground-motion subcommands of the `rocking` command line."""

import json

import pytest

from rocking.records import list_records

from cli_helper import run


def test_records_list(capsys):
    status, out, _ = run(["records", "list", "--set", "nearfield_pulse", "--json"], capsys)
    d = json.loads(out)
    rows = d["records"]
    assert d["units"]["records.pga_g"] == "g" and d["rocking_version"]
    assert status == 0 and len(rows) == 28
    assert rows[0]["address"] == "p695:nearfield_pulse:1:a" and rows[0]["station"] == "El Centro Array #6"
    status, out, _ = run(["records", "list"], capsys)
    assert status == 0 and len(out.strip().splitlines()) == 101  # header + 100 components
    assert run(["records", "list", "--set", "nowhere"], capsys)[0] == 2  # argparse choices


def test_ims_json(capsys):
    status, out, _ = run(["ims", "p695:nearfield_pulse:9:a", "--json"], capsys)
    d = json.loads(out)
    assert status == 0
    assert {"pga_g", "a_rms_g", "miv", "pgv", "tm", "tvs", "tp", "arias", "d5_95"} <= set(d)
    assert d["pga_g"] == pytest.approx(0.87, abs=0.005)  # Rinaldi FN, package metadata 0.87 g


def test_ims_tp_rule_is_a_choice(capsys):
    """Lucerne FN: the robust T_p (default) near the published 5.1 s, the literal half cycle 15.9 s."""
    tp = {}
    for method in ("robust", "half-cycle"):
        status, out, _ = run(["ims", "p695:nearfield_pulse:8:a", "--json", "--tp-method", method], capsys)
        assert status == 0
        tp[method] = json.loads(out)["tp"]
    assert tp["robust"] == pytest.approx(5.1, rel=0.1) and tp["half-cycle"] > 15
    assert run(["ims", "p695:nearfield_pulse:8:a", "--tp-method", "nope"], capsys)[0] == 2


def test_fit_json_and_plot(capsys, tmp_path):
    png = tmp_path / "fig4.png"
    status, out, _ = run(["fit", "p695:nearfield_pulse:8:a", "--json", "--plot", str(png)], capsys)
    d = json.loads(out)
    assert status == 0
    assert {"A", "omega", "gamma", "phi", "t0", "Ep", "Eth", "bin", "good_fit"} <= set(d)
    assert d["bin"] == "1B" and d["good_fit"] is True
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"


def test_fit_two_pulses_text(capsys):
    status, out, _ = run(["fit", "p695:nearfield_pulse:9:a", "--pulses", "2"], capsys)
    assert status == 0 and "second pulse: A =" in out and "bin" in out


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["ims", "p695:farfield:99:a"],
            "rocking ims: error: p695:farfield: unknown record id '99'; valid ids are 1-22",
        ),
        (["fit", "p695:bogus:1:a"], "rocking fit: error: p695: unknown record set 'bogus'"),
        (["ims", "missing.AT2"], "neither a file nor a FEMA P695 address"),
    ],
)
def test_bad_input_exits_2(capsys, argv, message):
    status, _, err = run(argv, capsys)
    assert status == 2 and message in err


def test_malformed_files_exit_2(capsys, tmp_path):
    at2 = tmp_path / "bad.AT2"
    at2.write_text("title\nevent, station, 0\nACCELERATION IN UNITS OF G\nNPTS= 5, DT= 0.01\n1 2 3\n")
    status, _, err = run(["ims", str(at2)], capsys)
    assert status == 2 and f"{at2}: the header (line 4) says NPTS = 5, but only 3 values" in err
    txt = tmp_path / "bad.txt"
    txt.write_text("0 0\n0.01 1\n0.01 2\n")
    status, _, err = run(["fit", str(txt)], capsys)
    assert status == 2 and f"{txt}, line 3: time 0.01 s does not increase" in err


@pytest.mark.slow
def test_every_p695_record_answers(capsys, test_size):
    # The "done when": ims and fit answer for every P695 record (every 10th in CI's small run).
    rows = list_records()
    for row in rows[::10] if test_size == "small" else rows:
        for cmd in ("ims", "fit"):
            status, out, _ = run([cmd, row["address"], "--json"], capsys)
            assert status == 0 and json.loads(out), (cmd, row["address"])


def test_p695_pulse_records_answer(capsys):
    # The small, unmarked variant: fit and ims for one component of each set.
    for address in ("p695:farfield:1:a", "p695:nearfield_pulse:13:b", "p695:nearfield_no_pulse:28:a"):
        for cmd in ("ims", "fit"):
            status, out, _ = run([cmd, address, "--json"], capsys)
            assert status == 0 and json.loads(out)

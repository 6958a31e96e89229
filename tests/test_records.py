"""Records: the AT2 and text parsers (header variants, broken files), arrays, P695 sets, transformations."""

from pathlib import Path

import numpy as np
import pytest

from rocking.records import P695_SETS, G, Record, list_records, load

DATA = Path(__file__).parent / "data"
# The values written in every tests/data/*.AT2 fixture [g].
FIXTURE_G = np.array([0.0, 0.001, -0.0025, 0.004, 0.0031, -0.002, 0.0, 0.0012, -0.0007, 0.0003, 0.0001])

HEADER = (
    "PEER NGA STRONG MOTION DATABASE RECORD\n"
    "IMPERIAL VALLEY 10/15/79 2316, EL CENTRO ARRAY #6, 233\n"
    "ACCELERATION TIME HISTORY IN UNITS OF G\n"
)


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


# ---- AT2 -------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["npts_first.AT2", "dt_first.AT2", "old_format.AT2", "lowercase.at2"])
def test_at2_header_variants_read_the_same_record(name):
    # NPTS/DT in either order, the old 'npts dt' line, lower case, 4, 5 or 8 values a line with a
    # partial last line: all give the same samples (exact: the values are printed to 8 digits).
    r = Record.from_at2(DATA / name)
    assert r.dt == 0.005
    np.testing.assert_array_equal(r.acceleration, FIXTURE_G * G)
    assert r.metadata["station"].upper() == "EL CENTRO ARRAY #6"
    assert r.metadata["component"] == "233"
    assert r.metadata["year"] == 1979


def test_load_dispatches_on_suffix():
    assert np.array_equal(load(str(DATA / "lowercase.at2")).acceleration, FIXTURE_G * G)


def test_at2_dt_glued_to_its_unit(tmp_path):
    path = _write(tmp_path, "glued.AT2", HEADER + "NPTS=3,DT=.0100SEC\n 1.0 2.0 3.0\n")
    r = Record.from_at2(path)
    assert r.dt == 0.01 and r.acceleration.size == 3


@pytest.mark.parametrize(
    "sampling, body, message",
    [
        ("DT= 0.005 SEC\n", "1 2 3\n", "line 4.*has no NPTS"),
        ("NPTS= 3\n", "1 2 3\n", "line 4.*has no DT"),
        ("NPTS= 3.5, DT= 0.005\n", "1 2 3\n", "line 4.*NPTS must be an integer"),
        ("NPTS= 3, DT= abc\n", "1 2 3\n", "line 4.*DT must be a number > 0.*'abc'"),
        ("NPTS= 3, DT= -0.01\n", "1 2 3\n", "line 4.*DT must be a number > 0"),
        ("NPTS= 4, DT= 0.01\n", "1 2\n3\n", r"NPTS = 4, but only 3 values follow \(file ends at line 6\)"),
        ("NPTS= 2, DT= 0.01\n", "1 2\n3\n", "NPTS = 2, but 3 values follow; extra values begin on line 6"),
        ("NPTS= 3, DT= 0.01\n", "1 2\n x3\n", "line 6: 'x3' is not a number"),
        ("NPTS= 3, DT= 0.01\n", "1 2\n nan\n", "line 6: value nan"),
        ("NPTS= 3, DT= 0.01\n", "1 inf\n 3\n", "line 5: value inf"),
        ("no sampling line here\n", "1 2 3\n", "no NPTS/DT sampling line"),
    ],
)
def test_broken_at2_names_file_and_line(tmp_path, sampling, body, message):
    path = _write(tmp_path, "broken.AT2", HEADER + sampling + body)
    with pytest.raises(ValueError, match=message) as err:
        Record.from_at2(path)
    assert str(path) in str(err.value)


def test_at2_in_other_units_is_refused(tmp_path):
    path = _write(tmp_path, "acc.AT2", HEADER.replace("OF G", "OF IN/SEC2") + "NPTS= 2, DT= 0.01\n1 2\n")
    with pytest.raises(ValueError, match="units are 'IN/SEC2'"):
        Record.from_at2(path)


@pytest.mark.parametrize(
    "suffix, kind", [(".VT2", "velocity"), (".DT2", "displacement"), (".AT2", "velocity"), (".txt", "velocity")]
)
def test_velocity_and_displacement_files_are_refused_not_misread(tmp_path, suffix, kind):
    """A .VT2/.DT2 file (or one whose PEER header says so) is refused, naming the .AT2 file to load."""
    header = HEADER.replace("ACCELERATION", kind.upper()).replace("OF G", "OF CM/S" if kind == "velocity" else "OF CM")
    path = _write(tmp_path, "rec" + suffix, header + "NPTS= 4, DT= 0.01\n1 2 3 4\n")
    with pytest.raises(ValueError, match=rf"PEER {kind} time series .*rec\.AT2"):
        load(path)


def test_text_in_cm_s2_and_m_s2_reads_as_si(tmp_path):
    text = "0.00 10\n0.01 -20\n0.02 5\n"
    path = _write(tmp_path, "r.txt", text)
    np.testing.assert_allclose(load(path, units="cm/s^2").acceleration, [0.1, -0.2, 0.05])
    np.testing.assert_allclose(load(path, units="m/s^2").acceleration, [10, -20, 5])
    np.testing.assert_allclose(load(path, units="gal").acceleration, [0.1, -0.2, 0.05])
    np.testing.assert_allclose(load(path).acceleration, np.array([10, -20, 5]) * G)
    with pytest.raises(ValueError, match="unknown acceleration unit 'ft/s'"):
        load(path, units="ft/s")


CSMIP_V2 = """Corrected accelerogram   12345-X1234-20001.01    Chan  1: 360 Deg
Test earthquake of 01/01/2000, 00:00 PST
Station No. 12345  34.000N, 118.000W
Test Station, CSMIP
Chan  1:  360 Deg        Location: Ground Floor
Peak acceleration =   -12.3400 cm/sec/sec at   0.020 sec
      10 points of accel data equally spaced at  .020 sec, in cm/sec2.  (0.2 sec)
    .000    1.000   -2.000    3.500-4.000    -12.340    6.000    0.000
   0.500   -0.250
       10 points of veloc data equally spaced at  .020 sec, in cm/sec.  (0.2 sec)
    .000    1.000   -2.000    3.500   -4.000   -5.000    6.000    0.000
   0.500   -0.250
"""


def test_csmip_v2_acceleration_block(tmp_path):
    path = _write(tmp_path, "chan1.V2", CSMIP_V2)
    r = load(path)
    assert r.dt == pytest.approx(0.02)
    np.testing.assert_allclose(r.acceleration, np.array([0, 1, -2, 3.5, -4, -12.34, 6, 0, 0.5, -0.25]) * 0.01)
    assert r.pga == pytest.approx(0.1234)
    short = _write(tmp_path, "short.V2", CSMIP_V2.replace("      10 points of accel", "      11 points of accel"))
    with pytest.raises(ValueError, match="says 11 acceleration values, but 10 follow"):
        load(short)
    two = _write(tmp_path, "two.V2", CSMIP_V2 + CSMIP_V2)
    with pytest.raises(ValueError, match="holds 2 channels"):
        load(two)


def test_csmip_v2_fortran_d_exponents_and_bad_numbers_name_the_line(tmp_path):
    fortran = CSMIP_V2.replace("    .000    1.000   -2.000", "  .0D+00 1.000D+00-2.000d0")
    r = load(_write(tmp_path, "fortran.V2", fortran))
    np.testing.assert_allclose(r.acceleration[:3], np.array([0, 1, -2]) * 0.01)  # never 10x too small
    assert r.pga == pytest.approx(0.1234)
    for bad in ("1.0Q+00", "12", "-.", "1.5e"):
        text = CSMIP_V2.replace(
            "   0.500   -0.250\n       10 points of veloc", f"   0.500 {bad}\n       10 points of veloc"
        )
        with pytest.raises(ValueError, match=r"chan1\.V2, line 9: .* is not a number"):
            load(_write(tmp_path, "chan1.V2", text))


def test_scaled_to_pga_and_pgv():
    r = Record.from_arrays(0.01, [0.0, 0.1, -0.3, 0.2, 0.0])
    assert r.scaled_to(pga=0.5 * G).pga == pytest.approx(0.5 * G, rel=1e-12)
    assert r.scaled_to(pgv=0.2).pgv == pytest.approx(0.2, rel=1e-12)
    with pytest.raises(ValueError, match="one target"):
        r.scaled_to(pga=1.0, pgv=1.0)
    with pytest.raises(ValueError, match="> 0"):
        r.scaled_to(pga=-1.0)


# ---- text ------------------------------------------------------------------------------------


def test_text_with_header_comments_and_commas(tmp_path):
    path = _write(tmp_path, "r.csv", "# a comment\ntime, accel\n0.00, 0.1\n0.01, -0.2  # inline\n\n0.02,0.3\n")
    r = Record.from_text(path)
    assert r.dt == pytest.approx(0.01, rel=1e-12)
    np.testing.assert_allclose(r.acceleration, np.array([0.1, -0.2, 0.3]) * G, rtol=1e-15)


def test_text_time_offset_is_kept(tmp_path):
    r = Record.from_text(_write(tmp_path, "r.txt", "1.0 0\n1.5 1\n2.0 0\n"))
    np.testing.assert_allclose(r.time, [1.0, 1.5, 2.0])


def test_text_rounded_times_pass(tmp_path):
    # dt = 1/300 s printed with 4 decimals: steps of 0.0033 and 0.0034 are still one uniform grid.
    t = np.round(np.arange(50) / 300, 4)
    path = _write(tmp_path, "r.txt", "\n".join(f"{x:.4f} 0.0" for x in t))
    assert Record.from_text(path).dt == pytest.approx(1 / 300, rel=1e-3)


@pytest.mark.parametrize(
    "text, message",
    [
        ("0 1\n0.01 2\n0.01 3\n", "line 3: time 0.01 s does not increase"),
        ("0 1\n0.01 2\n0.005 3\n", "line 3: time 0.005 s does not increase"),
        ("0 1\n0.01 2\n0.03 3\n0.04 4\n", "line 3: time 0.03 s is 0.02 s after the previous one, not 0.01 s"),
        # steps drifting from 0.010 to 0.012 s: each close to its neighbours, the whole off any grid
        (
            "\n".join(f"{t:.6f} 0" for t in np.cumsum(np.r_[0, np.linspace(0.010, 0.012, 40)])),
            "line [0-9]+: time [0-9.]+ s is off the uniform grid of step 0.011 s",
        ),
        ("0 1\n0.01 2 5\n", "line 2: expected 2 columns"),
        ("t a\n0 1\n0.01 x\n", "line 3: 'x' is not a number"),
        ("0 1\n0.01 nan\n", "line 2: value nan"),
        ("0 1\n0.01 -inf\n", "line 2: value -inf"),
        ("# nothing\n", "no data"),
        ("0 1\n", "at least two samples"),
    ],
)
def test_broken_text_names_file_and_line(tmp_path, text, message):
    path = _write(tmp_path, "bad.txt", text)
    with pytest.raises(ValueError, match=message) as err:
        Record.from_text(path)
    assert str(path) in str(err.value)


# ---- arrays, addresses -------------------------------------------------------------------


def test_from_arrays_units_and_time():
    r = Record.from_arrays(0.01, [0.0, 1.0, 0.0])
    np.testing.assert_allclose(r.acceleration, [0.0, G, 0.0])
    r = Record.from_arrays([2.0, 2.1, 2.2], [0.0, 1.0, 0.0], units="m/s^2")
    np.testing.assert_allclose(r.acceleration, [0.0, 1.0, 0.0])
    assert r.t_start == 2.0 and r.dt == pytest.approx(0.1)
    with pytest.raises(ValueError, match=r"sample 2: time 2\.05 s does not increase"):
        Record.from_arrays([2.0, 2.1, 2.05], [0, 1, 0])
    np.testing.assert_allclose(Record.from_arrays(0.01, [0, 100], units="cm/s2").acceleration, [0, 1])
    with pytest.raises(ValueError, match="unknown acceleration unit 'in/s2'"):
        Record.from_arrays(0.01, [0, 1], units="in/s2")
    with pytest.raises(ValueError, match="sample 1 is nan"):
        Record.from_arrays(0.01, [0, np.nan])
    with pytest.raises(ValueError, match="dt must be"):
        Record.from_arrays(0.0, [0, 1])


@pytest.mark.parametrize(
    "spec, message",
    [
        (
            "p695:nowhere:1:a",
            "unknown record set 'nowhere'; valid sets are farfield, nearfield_pulse, nearfield_no_pulse",
        ),
        ("p695:farfield:23:a", "unknown record id '23'; valid ids are 1-22"),
        ("p695:nearfield_no_pulse:1:a", "valid ids are 15-28"),
        ("p695:farfield:x:a", "unknown record id 'x'"),
        ("p695:nearfield_pulse:1:c", "unknown component 'c'; use 'a' or 'b' .a fault normal"),
        ("p695:farfield:1", "reads p695:<set>:<id>:<component>"),
        ("no/such/file.AT2", "neither a file nor a FEMA P695 address"),
    ],
)
def test_bad_addresses(spec, message):
    with pytest.raises(ValueError, match=message):
        load(spec)


def test_el_centro_6_fault_normal():
    # The example: nearfield_pulse 1 a is Imperial Valley 1979, El Centro Array #6, FN.
    r = load("p695:nearfield_pulse:1:a")
    m = r.metadata
    assert (m["event"], m["year"], m["station"], m["orientation"]) == (
        "Imperial Valley-06",
        1979,
        "El Centro Array #6",
        "fault normal",
    )
    assert m["component_name"] == "IMPVALL/H-E06_233"  # 233 deg: the fault-normal azimuth
    assert m["distance_km"] == 1.4 and r.dt == 0.005 and r.acceleration.size == 7807


def test_catalogue_has_the_100_components():
    rows = list_records()
    assert len(rows) == 100
    assert [len(list_records(s)) for s in P695_SETS] == [44, 28, 28]
    assert {"address", "event", "station", "component", "pga_g", "pgv"} <= set(rows[0])
    assert len({r["address"] for r in rows}) == 100


# The one record whose tabulated PGV is further off: FEMA P695 (and the package) list 54 cm/s for
# Manjil 1990, Abbar; the trapezoidal integral of the package's own samples (dt = 0.02 s) peaks at
# 52.1 cm/s (-3.5 %). The source table, not the integration, differs (other dt = 0.02 s records agree
# to 1 %), so it gets its own, stated tolerance.
_PGV_EXCEPTIONS = {("farfield", 15): 0.04}


def test_every_p695_record_matches_the_package_metadata():
    """Each record's PGA and PGV against the package's PGAmax [g] and PGVmax [cm/s].

    The package tabulates one value per record, the larger of its two components, rounded to
    0.01 g and to 1 cm/s (far field) or 0.1 cm/s (near field). Tolerances: PGA within half the
    rounding step (+1e-9); PGV within half a rounding step plus 1.5 %: the tabulated PGV is not
    exactly our trapezoidal integral from rest (largest difference elsewhere 1.1 %, farfield 11).
    """
    worst = 0.0
    for s in P695_SETS:
        rows = {r["address"]: r for r in list_records(s)}
        for rid in sorted({int(a.split(":")[2]) for a in rows}):
            a, b = (load(f"p695:{s}:{rid}:{c}") for c in "ab")
            pga = max(a.pga, b.pga) / G
            pgv = max(a.pgv, b.pgv) * 100
            tabulated = a.metadata["pgv_max_cm_s"]
            step_v = 1.0 if s == "farfield" else 0.1
            assert abs(pga - a.metadata["pga_max_g"]) <= 0.005 + 1e-9, (s, rid, pga)
            tolerance = _PGV_EXCEPTIONS.get((s, rid), 0.015)
            assert abs(pgv - tabulated) <= step_v / 2 + tolerance * pgv, (s, rid, pgv, tabulated)
            worst = max(worst, abs(pgv - tabulated) / tabulated)
            for r in (a, b):  # the catalogue row is this record's own PGA and PGV
                row = rows[r.metadata["address"]]
                assert (row["pga_g"], row["pgv"]) == (r.pga / G, r.pgv)
    assert worst > 0.005  # not vacuous: the tabulated values do differ from ours somewhere


# ---- transformations ---------------------------------------------------------------------


def test_integration_is_exact_for_piecewise_linear_acceleration():
    # a = 1 m/s^2 constant: v = t, d = t^2/2 (trapezoid exact for v, O(dt^2) for d: 1e-12 abs).
    r = Record.from_arrays(0.01, np.ones(101), units="m/s^2")
    np.testing.assert_allclose(r.velocity(), r.time, atol=1e-12)
    np.testing.assert_allclose(r.displacement(), r.time**2 / 2, atol=0.01**2)
    assert r.pgv == pytest.approx(1.0, rel=1e-12) and r.pga == 1.0


def test_scaled_and_trimmed():
    r = load("p695:nearfield_pulse:9:a")
    assert r.scaled(2.5).pga == pytest.approx(2.5 * r.pga, rel=1e-15)
    assert r.scaled(2.0).scaled(1.5).metadata["scale"] == 3.0
    part = r.trimmed(2.0, 5.0)
    assert part.time[0] == pytest.approx(2.0) and part.time[-1] == pytest.approx(5.0)
    k = round(2.0 / r.dt)
    np.testing.assert_array_equal(part.acceleration, r.acceleration[k : k + part.acceleration.size])
    with pytest.raises(ValueError, match="fewer than two samples"):
        r.trimmed(100.0, 200.0)
    with pytest.raises(ValueError, match="factor must be finite"):
        r.scaled(np.nan)


def test_as_ground_acceleration():
    pytest.importorskip("rocking.excitations")
    r = load("p695:nearfield_pulse:9:a").trimmed(1.0, 3.0)
    g = r.as_ground_acceleration()
    np.testing.assert_array_equal(g.t, r.time)
    np.testing.assert_array_equal(g.a, r.acceleration)
    assert g.name == r.name
    np.testing.assert_allclose(g.acceleration(r.time[:5]), r.acceleration[:5], rtol=1e-12)


def test_a_unit_for_a_file_that_gives_its_own_is_refused(tmp_path):
    """P695, PEER and CSMIP records say their units; a --units for them is an error, not ignored."""
    with pytest.raises(ValueError, match="gives its own units"):
        load("p695:nearfield_pulse:1:a", units="cm/s^2")
    with pytest.raises(ValueError, match="gives its own units"):
        load(DATA / "lowercase.at2", units="m/s^2")
    path = _write(tmp_path, "chan1.V2", CSMIP_V2)
    with pytest.raises(ValueError, match="gives its own units"):
        load(path, units="g")
    with pytest.raises(ValueError, match=r"CSMIP \.V1 file"):
        load(_write(tmp_path, "chan1.V1", CSMIP_V2))


def test_a_record_that_is_a_pipe_or_too_large_is_refused_before_it_is_read(tmp_path, monkeypatch):
    import os

    from rocking import records

    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "pipe.AT2")
        with pytest.raises(ValueError, match="is neither a file"):
            load(tmp_path / "pipe.AT2")  # refused unread (reading would wait for a writer)
        with pytest.raises(ValueError, match="not a regular file"):
            records.read_input_text(tmp_path / "pipe.AT2", 100, "the record file")
    monkeypatch.setattr(records, "MAX_RECORD_BYTES", 100)
    with pytest.raises(ValueError, match="more than the 100 accepted"):
        load(_write(tmp_path, "chan1.V2", CSMIP_V2))


def _knet_file(path, direction="N-S", stated=None, scale="7845(gal)/8223790"):
    """A K-NET ASCII file in NIED's layout: a 50 gal, 1 Hz sine on a 3 gal offset, in counts."""
    factor = 7845 / 8223790
    t = np.arange(0, 4.0, 0.01)
    counts = np.round((50.0 * np.sin(2 * np.pi * t) + 3.0) / factor).astype(int)
    gal = counts * factor
    peak = np.max(np.abs(gal - gal.mean()))
    header = [
        ("Origin Time", "2011/03/11 14:46:00"),
        ("Lat.", "38.103"),
        ("Long.", "142.860"),
        ("Depth. (km)", "24"),
        ("Mag.", "9.0"),
        ("Station Code", "MYG004"),
        ("Station Lat.", "38.7292"),
        ("Station Long.", "141.0217"),
        ("Station Height(m)", "230"),
        ("Record Time", "2011/03/11 14:46:59"),
        ("Sampling Freq(Hz)", "100Hz"),
        ("Duration Time(s)", "4"),
        ("Dir.", direction),
        ("Scale Factor", scale),
        ("Max. Acc. (gal)", f"{peak:.3f}" if stated is None else stated),
        ("Last Correction", "2011/03/11 14:46:44"),
        ("Memo.", ""),
    ]
    lines = [f"{name:18s}{value}" for name, value in header]
    lines += [" ".join(f"{c:8d}" for c in counts[k : k + 8]) for k in range(0, len(counts), 8)]
    path.write_text("\n".join(lines) + "\n")
    return gal - gal.mean()


def test_a_knet_file_is_read_as_nied_writes_it(tmp_path):
    """Issue 28, item 4: K-NET/KiK-net ASCII counts scaled by the header's factor with their
    offset removed, in m/s^2; the header's own peak reproduced to its printed digits (a
    warning where it is not); the component, the vertical channel and the event's metadata."""
    import warnings

    expected = _knet_file(tmp_path / "MYG0041103111446.NS")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the stated peak is the record's: no warning
        record = load(tmp_path / "MYG0041103111446.NS")
    np.testing.assert_allclose(record.acceleration, expected * 0.01, rtol=0, atol=1e-12)
    assert record.dt == 0.01 and abs(record.acceleration.mean()) < 1e-12
    m = record.metadata
    assert m["component"] == "N-S" and m["vertical"] is False and m["station"] == "MYG004"
    assert m["magnitude"] == 9.0 and m["event"] == "2011/03/11 14:46:00" and m["units"] == "gal"
    _knet_file(tmp_path / "up.UD2", direction="U-D")
    assert load(tmp_path / "up.UD2").metadata["vertical"] is True
    _knet_file(tmp_path / "wrong.EW", stated="2699.921")
    with pytest.warns(RuntimeWarning, match="not the header.s Max. Acc. 2699.921 gal"):
        load(tmp_path / "wrong.EW")
    with pytest.raises(ValueError, match="gives its own units"):
        load(tmp_path / "MYG0041103111446.NS", units="g")
    _knet_file(tmp_path / "bad.NS", scale="7845/8223790")
    with pytest.raises(ValueError, match="does not read <gal>\\(gal\\)/<counts>"):
        load(tmp_path / "bad.NS")


def test_a_csmip_file_of_a_whole_station_gives_each_channel(tmp_path):
    """Issue 28, item 4: a CESMD .V2 file holds every channel of a station: channels() lists
    them with their orientation and whether vertical; load(channel=) picks one by orientation
    or position; without channel= the message names them; the stated peak is checked."""
    import warnings

    up = CSMIP_V2.replace("Chan  1:  360 Deg", "Chan  3:  Up").replace("Chan  1: 360 Deg", "Chan  3: Up")
    up = up.replace("    .000    1.000   -2.000    3.500-4.000", "    .000    2.000   -4.000    7.000-8.000")
    up = up.replace("-12.340    6.000", "-24.680   12.000").replace("-12.3400 cm/sec/sec", "-24.6800 cm/sec/sec")
    path = _write(tmp_path, "station.V2", CSMIP_V2 + up)
    from rocking.records import channels

    listed = channels(path)
    assert [(c["channel"], c["number"], c["orientation"], c["vertical"]) for c in listed] == [
        (1, 1, "360", False),
        (2, 3, "Up", True),
    ]
    assert listed[0]["stated_peak"] == "-12.3400" and listed[1]["points"] == 10
    with pytest.raises(ValueError, match=r"holds 2 channels \(1: 360, 2: Up \(vertical\)\); choose one with channel="):
        load(path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # both stated peaks are their samples'
        first, vertical = load(path, channel="360"), load(path, channel="Up")
    assert vertical.pga == pytest.approx(2 * first.pga) and vertical.metadata["vertical"] is True
    np.testing.assert_array_equal(load(path, channel=2).acceleration, vertical.acceleration)
    assert first.metadata["component"] == "360" and first.metadata["channel"] == 1
    with pytest.raises(ValueError, match="no channel '90'"):
        load(path, channel="90")
    wrong = _write(tmp_path, "wrong.V2", CSMIP_V2.replace("-12.3400 cm/sec/sec", "-13.0000 cm/sec/sec"))
    with pytest.warns(RuntimeWarning, match="is not the header's Peak acceleration -13.0000"):
        load(wrong)
    with pytest.raises(ValueError, match="a file of one channel"):
        load(_write(tmp_path, "two.txt", "0 0\n0.01 0.1\n0.02 0\n"), channel=2)


def test_the_command_line_reads_one_channel_of_a_station_file(tmp_path, capsys):
    from cli_helper import run

    up = CSMIP_V2.replace("Chan  1:  360 Deg", "Chan  3:  Up").replace("Chan  1: 360 Deg", "Chan  3: Up")
    path = _write(tmp_path, "station.V2", CSMIP_V2 + up)
    status, _, err = run(["ims", str(path)], capsys)
    assert status == 2 and "--channel" in err and "2: Up (vertical)" in err
    status, out, _ = run(["ims", str(path), "--channel", "Up", "--json"], capsys)
    assert status == 0 and '"channel": "Up"' in out

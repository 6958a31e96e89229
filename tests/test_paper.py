"""`rocking paper`: each figure type is drawn from the toolkit and reports what it found."""

import concurrent.futures
import json

import numpy as np
import pytest
import xarray as xr

import rocking as R
from rocking import Execution, maps, paper

from cli_helper import run


@pytest.mark.parametrize("figure", ["5", "10", "12", "17"])
def test_quick_figures_are_drawn_with_findings(tmp_path, figure):
    result = paper.run(figure, out=tmp_path, quick=True, execution=Execution(use_cache=False))[figure]
    for name in result["files"]:
        assert (tmp_path / name).stat().st_size > 5_000, name
    assert result["paper"] == paper.PAPER_STATEMENTS[figure] and result["found"]
    assert result["verdict"] in paper.VERDICTS and result["found"]["checks"]
    for c in result["found"]["checks"]:
        assert set(c) == {"claim", "value", "holds", "criterion", "kind", "printed", "unit"}
        assert isinstance(c["holds"], bool)
        assert c["kind"] in paper.CHECK_KINDS
    saved = json.loads((tmp_path / "findings.json").read_text())["figures"]
    assert saved[figure]["files"] == result["files"]


def test_every_figure_has_the_papers_statement():
    assert set(paper.FIGURES) == set(paper.PAPER_STATEMENTS)


def test_all_shares_every_figure_between_processes_once():
    """paper.FIGURE_GROUPS covers ``all`` (each figure in one group), and only several figures on
    two or more threads go to processes."""
    groups = paper._groups_of(paper.ALL)
    flat = [name for group in groups for name in group]
    assert sorted(flat) == sorted(paper.ALL) and len(flat) == len(set(flat))
    assert paper._groups_of(["13", "6", "12"]) == [("12", "13"), ("6",)]
    assert paper._figure_processes(paper.ALL, Execution(workers=2)) == 2
    assert paper._figure_processes(["13", "12"], Execution(workers=2)) == 1  # one group
    assert paper._figure_processes(["6"], Execution(workers=2)) == 1
    assert paper._figure_processes(paper.ALL, Execution(workers=1)) == 1
    pool = concurrent.futures.ThreadPoolExecutor(1)  # an executor runs the sweeps, not the figures
    assert paper._figure_processes(paper.ALL, Execution(workers=pool)) == 1
    pool.shutdown()


def test_figures_on_processes_find_what_they_find_here(tmp_path):
    """Two figures drawn on two processes: their findings and the names of their files equal
    those drawn one by one in this process; findings.json lists figures in the figures' order."""
    names, options = ["10", "6"], {"beyond_permissible": False, "impact": R.ImpactLaw.of("rigid"), "zeta": paper.ZETA}
    (tmp_path / "here").mkdir()
    here = {}
    for done in paper._figures_done(names, tmp_path / "here", True, options, Execution(use_cache=False)):
        here.update(done)
    (tmp_path / "there").mkdir()
    there = {}
    on_processes = paper._figures_done(names, tmp_path / "there", True, options, Execution(workers=2, use_cache=False))
    for done in on_processes:
        there.update(done)
    assert set(here) == set(there) == set(names)
    for name in names:
        assert there[name]["found"] == here[name]["found"] and there[name]["files"] == here[name]["files"]
        for file in there[name]["files"]:
            assert (tmp_path / "there" / file).stat().st_size > 5_000
    saved = paper._ordered_findings({"6": 1, "table2": 2, "10": 3})
    assert list(saved) == ["6", "10", "table2"]


def test_a_figure_that_fails_on_a_process_stops_the_run_after_the_figures_before_it(tmp_path):
    """A figure refused its output file on its process: the figures drawn before it in its group
    are given, then its error is raised here. Under replacing_allowed (--force) the processes may
    replace that file, as this process may."""
    from rocking.outputs import OutputRefused, replacing_allowed, written_by_rocking

    options = {"beyond_permissible": False, "impact": R.ImpactLaw.of("rigid"), "zeta": paper.ZETA}
    names = ["6", "7", "10"]  # two groups: (6, 7) and (10,)
    assert paper._groups_of(names) == [("6", "7"), ("10",)]
    foreign = tmp_path / "fig7_amplitude.png"
    foreign.write_text("not rocking's\n")
    done = {}
    with pytest.raises(OutputRefused, match=r"fig7_amplitude\.png"):
        for figures in paper._figures_done(names, tmp_path, True, options, Execution(workers=2, use_cache=False)):
            done.update(figures)
    assert "6" in done and "7" not in done
    assert foreign.read_text() == "not rocking's\n"
    with replacing_allowed():
        for figures in paper._figures_done(names, tmp_path, True, options, Execution(workers=2, use_cache=False)):
            done.update(figures)
    assert set(done) == set(names) and written_by_rocking(foreign)


def test_cli_paper_rejects_an_unknown_figure(tmp_path, capsys):
    status, _, err = run(["paper", "99", "--out", str(tmp_path)], capsys)
    assert status == 2 and "unknown figure" in err


@pytest.mark.slow
def test_all_quick_figures(tmp_path, test_size):
    """`rocking paper all --quick` draws every figure (CI's small run: a sample of them)."""
    figures = ["2", "6", "15"] if test_size == "small" else ["all"]
    for figure in figures:
        results = paper.run(figure, out=tmp_path, quick=True, execution=Execution(use_cache=False))
        for result in results.values():
            for name in result["files"]:
                assert (tmp_path / name).exists(), name


def test_verdict_is_computed_from_the_checks():
    yes, no = paper.check("a", 1.0, True, "c"), paper.check("b", 0.0, False, "c", "data")
    assert paper.verdict([yes, yes]) == "agrees"
    assert paper.verdict([yes, no]) == "partly"
    assert paper.verdict([no, no]) == "differs" and paper.verdict([]) == "describes"
    described = paper.check("c", 1.0, True, "c", kind="description")
    assert paper.verdict([no, described]) == "differs" and paper.verdict([described]) == "describes"
    assert paper.verdict([yes, described], not_reproducible="no data") == "not reproducible"
    with pytest.raises(ValueError, match="kind"):
        paper.check("d", 1.0, True, "c", kind="opinion")


def test_the_paper_runs_under_another_model_and_says_so(tmp_path, capsys):
    """paper.run(impact=, zeta=) and `rocking paper --impact --restitution --zeta`: the model is
    recorded and printed; bad values are refused before any work."""
    wrong = paper.run(
        "10", out=tmp_path, quick=True, execution=Execution(use_cache=False), impact=R.ImpactLaw("restitution", 0.7)
    )["10"]
    assert wrong["model"] == {"impact": "restitution", "restitution": 0.7, "zeta": 0.05, "paper's": False}
    right = paper.run("10", out=tmp_path / "right", quick=True, execution=Execution(use_cache=False))["10"]
    assert right["model"]["paper's"] and right["found"] != wrong["found"]
    assert "NOT the paper's model: restitution r = 0.7" in paper.format_table({"10": wrong})
    for bad in (dict(zeta=1.0), dict(zeta=-0.1), dict(zeta="0.05"), dict(impact="bouncy")):
        with pytest.raises(ValueError):
            paper.run("10", out=tmp_path / "bad", quick=True, **bad)
    assert not (tmp_path / "bad").exists()
    status, out, _ = run(
        [
            "paper",
            "17",
            "--quick",
            "--out",
            str(tmp_path / "cli"),
            "--impact",
            "restitution",
            "--restitution",
            "0.7",
            "--zeta",
            "0.1",
            "--json",
        ],
        capsys,
    )
    assert status == 0
    figure = json.loads(out)["figures"][0]
    assert figure["model"]["zeta"] == 0.1 and figure["verdict"] == "not reproducible"
    for bad in (["--zeta", "2"], ["--restitution", "0.5"]):
        status, _, err = run(["paper", "17", "--quick", "--out", str(tmp_path / "cli2"), *bad], capsys)
        assert status == 2 and err.count("\n") == 1


def test_cli_paper_prints_a_verdict_table_and_json(tmp_path, capsys):
    status, out, _ = run(["paper", "17", "--quick", "--out", str(tmp_path)], capsys)
    assert status == 0 and "Fig. 17" in out and "verdict" in out and "[x]" in out
    status, out, _ = run(["paper", "17", "--quick", "--json", "--out", str(tmp_path)], capsys)
    assert status == 0
    doc = json.loads(out)
    assert {"rocking_version", "inputs", "units", "figures"} <= set(doc)
    (entry,) = doc["figures"]
    assert (
        set(entry) == {"figure", "paper", "found", "units", "verdict", "not_reproducible", "model"}
        and entry["figure"] == "17"
    )
    assert entry["verdict"] in paper.VERDICTS
    # issue 26: every number under found has its unit, by its dotted name
    numbers = {}

    def walk(value, path):
        if isinstance(value, dict):
            for key, item in value.items():
                walk(item, f"{path}.{key}" if path else key)
        elif isinstance(value, list) and value and all(isinstance(v, (int, float)) for v in value):
            numbers[path] = value
        elif isinstance(value, list):
            for index, item in enumerate(value):
                walk(item, f"{path}.{index}")
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            numbers[path] = value

    walk(entry["found"], "")
    assert numbers and set(numbers) == set(entry["units"])
    assert entry["units"]["n"] == "1" and entry["units"][
        "fitted (gamma, phi [rad]) by record.Landers 1992, Lucerne (fault normal)"
    ] == ["1", "rad"]
    assert not any(key.startswith("figures.") for key in doc["units"] if key != "figures.")


def test_every_finding_gets_its_unit_from_its_check_or_its_name():
    """rocking.paper_units: a check's stated unit wins over the names of its entries (Kendall's
    tau keyed by IM names is dimensionless, not in g); names, bracketed units and labelled
    parents give the rest; a number no rule names is refused, not given a default."""
    from rocking.paper_units import finding_units

    taus = paper.check("IMs correlate", {"pga_g": 0.3, "pgv": 0.5}, True, "tau", unit="1")
    printed_ims = paper.check("the IMs are the printed ones", {"pga_g": 0.4, "tp": 3.1, "bin": "1A"}, True, "10 %")
    found = {
        "pulse": {"pga_g": 0.3, "pgv": 0.7, "u_max_rocking_mm": 20.0},
        "sdm": {"p695:nearfield_pulse:1:a": 0.4},
        "fitted (gamma, phi [rad]) by record": {"a record": [2.0, 1.5]},
        "checks": [
            taus,
            printed_ims,
            paper.check("a ratio", {"PGA pulse [g]": 0.3, "theta_max/alpha pulse": 0.5}, True, "c"),
            paper.check("a range", [0.8, 5.1], True, "c", unit="rad/s"),
            paper.check("per entry", {"x": 1.0, "y": 2.0}, True, "c", unit={"x": "s", "y": "m"}),
        ],
    }
    assert finding_units(found) == {
        "pulse.pga_g": "g",
        "pulse.pgv": "m/s",
        "pulse.u_max_rocking_mm": "mm",
        "sdm.p695:nearfield_pulse:1:a": "1",
        "fitted (gamma, phi [rad]) by record.a record": ["1", "rad"],
        "checks.0.value.pga_g": "1",
        "checks.0.value.pgv": "1",
        "checks.1.value.pga_g": "g",
        "checks.1.value.tp": "s",
        "checks.2.value.PGA pulse [g]": "g",
        "checks.2.value.theta_max/alpha pulse": "1",
        "checks.3.value": "rad/s",
        "checks.4.value.x": "s",
        "checks.4.value.y": "m",
    }
    for unnamed in ({"a new number": 1.0}, {"checks": [paper.check("bare", 0.5, True, "c")]}):
        with pytest.raises(ValueError, match="no unit for the finding"):
            finding_units(unnamed, "99")
    with pytest.raises(ValueError, match="2 units for 3 numbers"):
        finding_units({"checks": [paper.check("r", [1.0, 2.0, 3.0], True, "c", unit=("1", "rad"))]})


def test_paper_grids_stop_at_the_permissible_range():
    """Issue 11: `rocking paper` maps run to A p/(g tan alpha) = 1.01 (A = 1.5 m/s), not 1.5."""
    for quick in (True, False):
        amplitude = paper._grids(quick)[1]
        assert amplitude.max() == pytest.approx(maps.permissible_amplitude(paper.P, paper.ALPHA))
        assert paper._grids(quick, beyond=True)[1].max() == maps.EXTENDED_AMPLITUDE_MAX


def test_fig2_stand_in_does_not_overturn(tmp_path):
    """Regression (issue 11): El Centro #6 unscaled overturned the paper's structure in Fig. 2; the
    stand-in (El Centro #7 scaled to the EC Diff Array's PGV, 0.71 m/s) rocks more than the
    non-pulse record for a smaller PGA, as the paper's figure shows."""
    result = paper.run("2", out=tmp_path, quick=True, execution=Execution(use_cache=False))["2"]
    pulse = result["found"]["pulse"]
    assert not pulse["overturned"] and pulse["pgv"] == pytest.approx(paper.EC_DIFF_ARRAY_PGV, rel=1e-9)
    assert result["verdict"] == "agrees"


def _map(values, omega_over_p, amplitude):
    return xr.DataArray(
        np.asarray(values, dtype=float),
        dims=("omega_over_p", "amplitude"),
        coords={"omega_over_p": omega_over_p, "amplitude": amplitude},
    )


def test_fig14_is_judged_over_the_whole_permissible_map_and_in_the_sensitive_region_apart():
    """A map where phi = 0 wins only at omega/p < 4: the paper's "generally" (the whole
    permissible map) fails, the toolkit's reading (the sensitive region) holds and says it is
    the toolkit's; the verdict is partly. Beyond the permissible bound nothing counts."""
    w, a = np.array([1.0, 2.0, 3.0, 5.0, 7.0]), np.array([0.5, 1.0, 1.4])
    asym = np.full((5, 3), 0.3)
    sym = np.full((5, 3), 0.3)
    asym[:3, :2] = 0.8  # in the sensitive region: 1A much higher
    sym[:3, :2] = 0.4
    sym[0, 0] = 0.9  # ... but not uniformly
    sym[2, 1] = 0.75
    sym[3:, :2] = 0.9  # at omega/p >= 4 1C is higher
    asym[:, 2] = 0.01  # beyond the permissible bound: must not count
    whole_a, whole_c = paper._permissible(_map(asym, w, a)), paper._permissible(_map(sym, w, a))
    assert whole_a.shape == (5, 2)
    checks = paper.fig14_checks(whole_a, whole_c)
    assert [c["holds"] for c in checks] == [False, False, True, True, True]
    assert all("toolkit's reading" in c["claim"] for c in checks[2:4])
    assert not any("toolkit" in c["claim"] for c in checks[:2] + checks[4:])
    assert paper.verdict(checks) == "partly"
    everywhere = asym.copy()
    everywhere[3:, :2] = 0.95  # 1A higher at omega/p >= 4 too
    assert paper.verdict(paper.fig14_checks(paper._permissible(_map(everywhere, w, a)), whole_c)) == "agrees"
    assert paper.verdict(paper.fig14_checks(whole_c, whole_a)) != "agrees"


def test_fig14_claim_holds_in_the_sensitive_region_and_not_over_the_whole_map():
    """Bins 1A (phi = 0) against 1C (phi = pi/2) on small grids: in the sensitive region 1A's
    mean SDM is much higher and its area of high demand larger (0.23 against 0.19, 10 % against
    3.1 % at the paper's resolution); over the whole permissible map the ratio falls below the
    bar (1.09 there)."""
    # the region from the maps' left edge (omega/p = 1), 6 x 6 points: the ratio is 1.22 here,
    # 1.29 on the quick grid, 1.23 at full resolution (against MUCH_HIGHER = 1.2)
    w, a = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 5.0, 7.0, 9.0, 11.0], maps.amplitude_grid(6)
    sdm = {
        name: paper._permissible(maps.sdm_map(name, w, a, n_omega_n=9, execution=Execution(workers=2)).sdm)
        for name in ("1A", "1C")
    }
    whole_mean, _, sensitive_mean, sensitive_area, _ = paper.fig14_checks(sdm["1A"], sdm["1C"])
    assert sensitive_mean["holds"], sensitive_mean
    assert sensitive_area["holds"], sensitive_area
    assert not whole_mean["holds"] and whole_mean["value"]["ratio"] > 1.0, whole_mean


def test_fig15_reports_mean_and_percentile_not_only_the_maximum():
    a = np.zeros((10, 10))
    b = np.zeros((10, 10))
    b[3, 4] = 0.6  # one grid point where a median of capped values jumps
    d = paper.fig15_difference(a, b)
    assert d["max"] == pytest.approx(0.6) and d["mean"] == pytest.approx(0.006) and d["p95"] == 0.0


def test_fig15_stiff_and_rigid_medians_are_nearly_identical():
    """Fig. 15's last rows, omega_n/p = 24 and rigid, on a small grid: mean and 95th percentile of
    |median(24) - median(rigid)| within the stated bounds."""
    w, a = [1.5, 3.0, 5.0, 7.0], np.linspace(0.2, maps.permissible_amplitude(1.0, 0.15), 4)
    medians = [
        maps.bin_statistics(maps.bin_maps(s, w, a, execution=Execution(workers=2)))["median"] for s in (24.0, "rigid")
    ]
    d = paper.fig15_difference(*medians)
    assert d["mean"] <= paper.NEARLY_IDENTICAL_MEAN and d["p95"] <= paper.NEARLY_IDENTICAL_P95, d


def test_impact_energy_ratios_are_measured():
    kept = paper.impact_energy_ratios(("rigid", "sticking"))
    assert 0 < kept["rigid"] < 1 and 0 < kept["sticking"] <= 1 and kept["rigid"] != kept["sticking"]


@pytest.mark.slow
def test_impact_law_comparison_command(tmp_path, capsys):
    """`rocking paper impact-laws --quick`: every record under every law, in the page's table."""
    status, out, _ = run(["paper", "impact-laws", "--quick", "--out", str(tmp_path), "--workers", "2"], capsys)
    assert status == 0 and "Impact laws" in out
    table = (tmp_path / "impact_laws.md").read_text()
    assert (
        table.startswith("<!-- generated by rocking")
        and table.count("\n") == 1 + 2 + 18 + 1
        and all(f"SDM `{law}`" in table for law in paper.COMPARED_LAWS)
    )


def test_fig11_claim_holds_in_the_permissible_range_only():
    """Issue 11: at omega/p = 1 a stiff structure (omega_n/p = 20) does not uplift up to the
    permissible bound A p/(g tan alpha) = 1.01 (the paper's "no uplift even for the highest
    amplitude cases"), but rocks at 1.3, past it: the default range decides the finding."""
    bound = maps.permissible_amplitude(paper.P, paper.ALPHA)
    demand = maps.demand_map("1A", 20.0, [1.0], [bound, 1.3], execution=Execution(use_cache=False))[
        "demand"
    ].values.ravel()
    assert demand[0] == 0 and demand[1] > 0.01


def _fig9_entry(direction, low, high, low_stiff=None):
    return {
        "record": direction,
        "direction": direction,
        "mean (wavelet - record) at 0.3": low,
        "mean (wavelet - record) at 0.9": high,
        "mean (wavelet - record) at 0.3, omega_n/p > 6": low if low_stiff is None else low_stiff,
    }


def test_fig9_tests_the_direction_the_paper_states_with_a_bar_a_good_prediction_passes():
    """Issue 24 item 3: each Fig. 9 statement in its direction (the 3B wavelet low at 0.3 for
    stiff structures and high at 0.9; Parachute over- or under- depending on the intensity; Cape
    Mendocino below its wavelet at both; Sturno poorly predicted); the wrong sign fails; a record
    predicted as well as Fig. 7's passes none of them."""
    bar = paper.FIG9_BAR
    good = {"record": "good", **{k: v for k, v in _fig9_entry("x", 0.05, -0.06).items() if "mean" in k}}
    right = {
        "3B": _fig9_entry("sensitive", -0.05, 0.2, low_stiff=-0.3),
        "P": _fig9_entry("either", 0.15, -0.2),
        "C": _fig9_entry("below", 0.15, 0.12),
        "S": _fig9_entry("poor", -0.15, 0.0),
        "Fig. 7's good record": good,
        "missing": paper.FIG9_MISSING,
    }
    checks = paper.fig9_checks(right)
    assert [c["holds"] for c in checks] == [True] * 6 and checks[-1]["kind"] == "description"
    assert paper.verdict(checks) == "agrees"
    wrong_sign = {
        "3B": _fig9_entry("sensitive", -0.05, -0.2, low_stiff=0.3),
        "P": _fig9_entry("either", 0.15, 0.2),
        "C": _fig9_entry("below", -0.15, -0.12),
        "S": _fig9_entry("poor", 0.0, 0.0),
    }
    assert [c["holds"] for c in paper.fig9_checks(wrong_sign)] == [False] * 5
    # a prediction as good as Fig. 7's fails every statement: the bar separates
    as_good = {key: _fig9_entry(e["direction"], 0.05, -0.06, low_stiff=-0.07) for key, e in wrong_sign.items()}
    assert not any(c["holds"] for c in paper.fig9_checks(as_good))
    assert max(abs(v) for k, v in good.items() if k != "record") <= bar
    assert "Pacoima Dam" in paper.FIG9_MISSING
    assert [r[3] for r in paper.FIG9_RECORDS] == ["sensitive", "either", "below", "poor"]


def test_fig15s_rigid_row_is_housners_whatever_law_the_flexible_rows_use():
    """Issue 24 item 5: under another law the flexible rows change and the rigid row, the
    paper's reference, stays Housner's block under the rigid law."""
    wrong = {"impact": R.ImpactLaw("restitution", 0.7), "execution": Execution(workers=2, use_cache=False)}
    right = {"execution": Execution(workers=2, use_cache=False)}
    rigid_wrong, flexible_wrong = paper._statistics(True, wrong, ["rigid", 24.0])
    rigid_right, flexible_right = paper._statistics(True, right, ["rigid", 24.0])
    assert rigid_wrong.equals(rigid_right)
    assert not flexible_wrong["median"].equals(flexible_right["median"])


def test_the_stand_in_set_of_fig_3_and_table_2_is_named_with_its_overlap():
    """Issue 24 item 4: the findings of Fig. 3 and Table 2 name the P695 sets that stand in for
    the paper's eighteen records and which of them are the paper's own (3: the same station and
    component)."""
    text = paper.stand_in_sets()
    assert "3 of the 18 are records of the paper's" in text
    for station in ("Parachute Test Site (FN)", "Bonds Corner (FN)", "Site 1 (FN)"):
        assert station in text
    assert "Site 2" not in text  # the paper's Site 2 is its fault-parallel component, not in the sets


def test_a_check_says_whether_it_compares_with_a_printed_number():
    """Issue 24: every check carries `printed`; those against Table 3's cells say so, and the
    console table and the gallery show it."""
    plain = paper.check("a claim", 1.0, True, "a criterion")
    assert plain["printed"] is False
    from types import SimpleNamespace

    from rocking import paper_numbers

    def printed_fit(station):  # a fit that is the printed row
        row = next(r for r in paper_numbers.TABLE3 if r["station"] == station)
        values = {**{k: row[k] for k in ("A", "omega", "gamma", "phi", "Ep", "Eth")}, "bin": row["bin"]}
        return SimpleNamespace(as_dict=lambda: values)

    fits = {address: printed_fit(station) for station, address in paper_numbers.TABLE3_COUNTERPARTS}
    checks, _ = paper._table3_printed_checks(fits)
    assert checks and all(c["printed"] and c["holds"] for c in checks)
    result = {"paper": "p", "verdict": "agrees", "found": {"checks": [*checks, plain]}}
    assert "against a printed number" in paper.gallery_table(result)
    assert paper.format_table({"5": result}).count("against a printed number") == len(checks)

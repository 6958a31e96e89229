"""The paper's printed Tables 2 and 3 (rocking.paper_numbers) and the checks against them.

The transcription is checked against what the paper prints about its own rows (averages, the
Kendall coefficients); the checks of ``rocking paper table2`` and ``5`` hold for the toolkit's
model and fail for a wrong one (a check that cannot fail is no verdict)."""

import math

import numpy as np
import pytest

from rocking import Execution, ImpactLaw, paper, paper_numbers
from rocking.comparisons import kendall_table
from rocking.fitting import fit_wavelet
from rocking.records import load

#: The row averages Table 2 prints, by set: PGA [g], PGV [m/s], T_p [s], SDM [-].
PRINTED_AVERAGES = {
    "pulse": {"pga_g": 0.52, "pgv": 0.87, "tp": 2.88, "sdm": 0.429},
    "non-pulse": {"pga_g": 0.59, "pgv": 0.41, "tp": 1.28, "sdm": 0.125},
}


@pytest.mark.parametrize("set_name", ["pulse", "non-pulse"])
def test_the_transcribed_rows_give_the_printed_averages(set_name):
    rows = paper_numbers.TABLE2[set_name]
    assert len(rows) == 9
    for key, printed in PRINTED_AVERAGES[set_name].items():
        mean = float(np.mean([row[key] for row in rows]))
        digits = 3 if key == "sdm" else 2
        assert abs(mean - printed) <= 0.5 * 10**-digits + 1e-12, (key, mean, printed)


@pytest.mark.parametrize("set_name", ["pulse", "non-pulse"])
def test_the_kendall_code_on_the_papers_numbers_gives_the_printed_taus(set_name):
    """Kendall's tau-b (scipy, the toolkit's kendall_table) of the printed IMs against the
    printed SDMs is the printed tau to its two digits, but for the pulse set's T_vs: tau-b of the
    printed (rounded) values is 0.535, printed 0.53; TCU052 and New Hall tie at 2.20 s as
    printed, and tau-a of that tie, 0.528, is the printed value (the paper's unrounded periods
    may not tie)."""
    rows = paper_numbers.TABLE2[set_name]
    taus = kendall_table(rows, [row["sdm"] for row in rows])
    for im, printed in paper_numbers.TABLE2_KENDALL[set_name].items():
        tolerance = 0.0054 if (set_name, im) == ("pulse", "tvs") else 0.005 + 1e-9
        assert abs(taus[im].tau - printed) <= tolerance, (im, taus[im].tau, printed)


def _checks(impact):
    checks, found = paper._table2_printed_checks({"impact": impact, "execution": Execution(use_cache=False)})
    return {c["claim"]: c for c in checks}, found


def test_table_2_sdm_checks_hold_for_the_model_and_fail_for_a_wrong_one():
    """Under the paper's model the SDM of every comparable record is within 10 % of the printed
    one; with restitution r = 0.7 (about half the energy lost per impact) every one fails."""
    right, found = _checks("rigid")
    wrong, _ = _checks(ImpactLaw("restitution", 0.7))
    sdm_claims = [claim for claim in right if "SDM" in claim]
    judged = [c for c in paper_numbers.TABLE2_COUNTERPARTS if c[3]]
    assert len(sdm_claims) == len(judged) == 3
    assert all(right[claim]["holds"] for claim in sdm_claims)
    assert not any(wrong[claim]["holds"] for claim in sdm_claims)
    # the IMs do not depend on the model: the same verdicts under both
    for claim in right:
        if "IMs" in claim:
            assert right[claim]["holds"] == wrong[claim]["holds"]
    # Site 1's P695 copy is another component: reported, never judged
    assert "Site 1 (FN)" in found and not any("Site 1" in claim for claim in right)
    assert found["Site 1 (FN)"]["toolkit"]["pga_g"] == pytest.approx(0.854, abs=0.005)


class _Fit:
    def __init__(self, **values):
        self.values = values

    def as_dict(self):
        return dict(self.values)


def test_table_3_checks_hold_for_the_printed_fit_and_fail_for_a_moved_one():
    ec6 = next(row for row in paper_numbers.TABLE3 if row["station"] == "EC Array #6")
    tcu = next(row for row in paper_numbers.TABLE3 if row["station"] == "TCU102")
    printed = {k: ec6[k] for k in ("A", "omega", "gamma", "phi", "Ep", "Eth", "bin")}
    fits = {
        "p695:nearfield_pulse:1:a": _Fit(**printed),
        "p695:nearfield_pulse:13:a": _Fit(**{k: tcu[k] for k in printed}),
    }
    checks, _ = paper._table3_printed_checks(fits)
    assert all(c["holds"] for c in checks)
    for key, moved in [("omega", ec6["omega"] * 1.08), ("phi", ec6["phi"] + 0.1), ("bin", "3D"), ("Ep", 0.1)]:
        fits["p695:nearfield_pulse:1:a"] = _Fit(**{**printed, key: moved})
        checks, found = paper._table3_printed_checks(fits)
        assert not checks[0]["holds"] and key in checks[0]["criterion"], key
    # the sign of A is the record's polarity: compared in magnitude, reported
    fits["p695:nearfield_pulse:1:a"] = _Fit(**{**printed, "A": -printed["A"]})
    checks, found = paper._table3_printed_checks(fits)
    assert checks[0]["holds"] and found["EC Array #6"]["polarity"].startswith("the opposite")


def test_the_toolkits_fit_of_el_centro_6_is_table_3s():
    """The fit itself, on the P695 copy of EC Array #6 (fault normal): Table 3's row."""
    fit = fit_wavelet(load("p695:nearfield_pulse:1:a"))
    checks, found = paper._table3_printed_checks({"p695:nearfield_pulse:1:a": fit, "p695:nearfield_pulse:13:a": fit})
    assert checks[0]["holds"], checks[0]
    assert math.isclose(found["EC Array #6"]["toolkit"]["omega"], 1.68, rel_tol=0.05)

"""Verdicts that can fail (issue 24): every figure of `rocking paper` runs under the paper's model
and under deliberately wrong ones; a check that counts as a verdict on the model must fail under
the paper's model or flip under a wrong one, a check on the data must not depend on the model,
and what holds under every wrong model is labelled a description (rocking.paper.CHECK_KINDS)."""

import pytest

import rocking as R
from rocking import Execution, paper

#: The wrong models: far more dissipative impacts (about 49 % of the energy kept per impact
#: against Housner's 91 %), impacts that stop the rocking, four times the paper's damping.
WRONG_MODELS = {
    "restitution r = 0.7": dict(impact=R.ImpactLaw("restitution", 0.7)),
    "sticking": dict(impact="sticking"),
    "zeta = 0.2": dict(zeta=0.2),
}


def _run(figure, out, **model):
    return paper.run(figure, out=out, quick=True, execution=Execution(workers=2, use_cache=False), **model)


@pytest.mark.slow
def test_every_verdict_can_fail(tmp_path, test_size):
    """At the quick grids, figure by figure (CI's small run: a sample)."""
    figures = ["2", "5", "14", "table2"] if test_size == "small" else paper.ALL
    for figure in figures:
        right = _run(figure, tmp_path / "paper")[figure]["found"]["checks"]
        wrong = {
            name: _run(figure, tmp_path / name.split()[0], **m)[figure]["found"]["checks"]
            for name, m in WRONG_MODELS.items()
        }
        for i, c in enumerate(right):
            flipped = [name for name, checks in wrong.items() if checks[i]["holds"] != c["holds"]]
            assert all(checks[i]["claim"] == c["claim"] for checks in wrong.values())
            if c["kind"] == "model":
                assert flipped or not c["holds"], f"Fig. {figure}: {c['claim']!r} holds under every wrong model"
            elif c["kind"] == "data":
                assert not flipped, f"Fig. {figure}: {c['claim']!r} is about the data but changes with {flipped}"


@pytest.mark.slow
def test_a_wrong_model_changes_the_printed_number_checks(tmp_path):
    """Under r = 0.7 the SDMs of Table 2 leave the printed ones; its IM checks (data) stay."""
    right = {c["claim"]: c for c in _run("table2", tmp_path / "right")["table2"]["found"]["checks"]}
    wrong = _run("table2", tmp_path / "wrong", **WRONG_MODELS["restitution r = 0.7"])["table2"]
    assert wrong["verdict"] in ("partly", "differs")
    sdm = [claim for claim in right if "SDM =" in claim]
    assert (
        sdm
        and all(right[c]["holds"] for c in sdm)
        and not any(c["holds"] for c in wrong["found"]["checks"] if c["claim"] in sdm and "Parachute" in c["claim"])
    )
    for c in wrong["found"]["checks"]:
        if c["kind"] == "data":
            assert c["holds"] == right[c["claim"]]["holds"], c["claim"]

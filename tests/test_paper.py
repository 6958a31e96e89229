"""`rocking paper`: each figure type is drawn from the toolkit and reports what it found."""

import json

import pytest

from rocking import paper

from cli_helper import run


@pytest.mark.parametrize("figure", ["10", "12", "17"])
def test_quick_figures_are_drawn_with_findings(tmp_path, figure):
    result = paper.run(figure, out=tmp_path, quick=True, use_cache=False)[figure]
    for name in result["files"]:
        assert (tmp_path / name).stat().st_size > 5_000, name
    assert result["paper"] == paper.PAPER_STATEMENTS[figure] and result["found"]
    saved = json.loads((tmp_path / "findings.json").read_text())
    assert saved[figure]["files"] == result["files"]


def test_every_figure_has_the_papers_statement():
    assert set(paper.FIGURES) == set(paper.PAPER_STATEMENTS)


def test_cli_paper_rejects_an_unknown_figure(tmp_path, capsys):
    status, _, err = run(["paper", "5", "--out", str(tmp_path)], capsys)
    assert status == 2 and "unknown figure" in err


@pytest.mark.slow
def test_all_quick_figures(tmp_path, test_size):
    """`rocking paper all --quick` draws every figure (CI's small run: a sample of them)."""
    figures = ["2", "6", "15"] if test_size == "small" else ["all"]
    for figure in figures:
        results = paper.run(figure, out=tmp_path, quick=True, use_cache=False)
        for result in results.values():
            for name in result["files"]:
                assert (tmp_path / name).exists(), name

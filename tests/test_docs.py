"""The documentation: the nav points at pages that exist, the tests it names exist, and
`mkdocs build --strict` succeeds with the tutorials' figures drawn at build time."""

import ast
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

#: Figures the tutorials (and the index) draw while the site is built, relative to the site.
FIGURES = [
    "demo_history.png",
    "tutorials/simulate/history.png",
    "tutorials/fit-wavelet/wavelet_fit.png",
    "tutorials/spectrum/rocking_spectra.png",
    "tutorials/dask-sweep/sweep.png",
    "tutorials/demand-maps/map_1B.png",
    "tutorials/demand-maps/sdm_map.png",
    "tutorials/exceedance/exceedance.png",
    "tutorials/user-model/tmd_history.png",
    "tutorials/user-model/tmd_energy.png",
    "tutorials/mechanisms/frame_history.png",
    "tutorials/multi-mass/tower_history.png",
    "tutorials/multi-mass/tower_spectrum.png",
    "tutorials/multi-mass/tower_map.png",
    "tutorials/multi-mass/tower_equivalent.png",
    "equivalent-models/comparison.png",
    "equivalent-models/third_mode.png",
    "gallery/fig15.png",
    "gallery/fig2.png",
    "gallery/fig5.png",
    "gallery/fig9.png",
]


def nav_pages():
    """The .md files named in mkdocs.yml's nav (read as text: PyYAML is not a test dependency)."""
    text = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    nav = text.split("\nnav:", 1)[1]
    nav = re.split(r"\n\S", nav, maxsplit=1)[0]  # up to the next top-level key
    return re.findall(r":\s*([\w./-]+\.md)\s*$", nav, flags=re.M)


def test_the_readme_links_every_page_but_the_api_reference():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    linked = set(re.findall(r"\]\(docs/([\w./-]+\.md)\)", readme))
    missing = [p for p in nav_pages() if not p.startswith("api/") and p not in linked]
    assert not missing, f"README.md's list of pages misses {missing}"


def test_the_docs_sources_hold_no_control_characters():
    """A tab in a page turns a formula's \\theta into a tab and "heta" (it happened)."""
    bad = []
    for page in sorted(DOCS.rglob("*.md")):
        for number, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
            if re.search(r"[\x00-\x08\x0b-\x1f\x7f]|\t", line):
                bad.append(f"{page.relative_to(ROOT)}:{number}")
    assert not bad, f"control characters in {bad}"


def test_nav_pages_exist():
    pages = nav_pages()
    assert len(pages) >= 10
    missing = [p for p in pages if not (DOCS / p).is_file()]
    assert not missing, f"mkdocs.yml's nav names pages that do not exist: {missing}"


def test_docs_name_existing_tests():
    """Every `tests/test_x.py::name` quoted in docs/ is a test function of that file."""
    named = set()
    for page in DOCS.rglob("*.md"):
        named |= set(re.findall(r"(tests/test_\w+\.py)::(\w+)", page.read_text(encoding="utf-8")))
    assert len(named) > 50
    missing = []
    for path, name in sorted(named):
        source = ROOT / path
        functions = set()
        if source.is_file():
            functions = {
                n.name
                for n in ast.walk(ast.parse(source.read_text(encoding="utf-8")))
                if isinstance(n, ast.FunctionDef)
            }
        if name not in functions:
            missing.append(f"{path}::{name}")
    assert not missing, f"docs name tests that do not exist: {missing}"


_DOCS_MISSING = [
    m
    for m in ("mkdocs", "material", "mkdocstrings_handlers", "markdown_exec", "distributed")
    if importlib.util.find_spec(m) is None
]


# Skipped only outside CI: CI installs the docs extra (README's test command) and must build them.
@pytest.mark.skipif(
    bool(_DOCS_MISSING) and not os.environ.get("CI"), reason="needs the docs extra (pip install -e '.[docs,test]')"
)
@pytest.mark.slow  # executes every tutorial (minutes); CI runs the slow group
def test_docs_build_strict(tmp_path):
    site = tmp_path / "site"
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1", MPLBACKEND="Agg")
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-4000:]
    # a block's output belongs on its page: whatever reached the build's own stdout was lost
    stray = [line for line in run.stdout.splitlines() if line.strip() and not re.match(r"(INFO|WARNING|DEBUG)\b", line)]
    assert not stray, f"printed to the build's terminal instead of a page: {stray[:5]}"
    for page in nav_pages():
        html = site / (page[:-3] + "/index.html" if page != "index.md" else "index.html")
        assert html.is_file(), html
    for figure in FIGURES:
        path = site / figure
        assert path.is_file() and path.stat().st_size > 10_000, f"tutorial figure missing: {figure}"
    model = (site / "model" / "index.html").read_text(encoding="utf-8")
    assert 'class="arithmatex"' in model and "Where the <code>momentum</code> law adds energy" in model
    _check_offline(site)
    _check_cli_page(site)
    _check_rendered(site)


def _check_rendered(site):
    """What a reader sees: no HTML a block printed as text (escaped, as the multi-mass tutorial's
    figures once were), and every figure written beside a page shown on it."""
    shown = set()
    for page in site.rglob("*.html"):
        html = page.read_text(encoding="utf-8")
        # (a docstring may name "<table name>": only the tags a block prints count)
        escaped = re.findall(r"&lt;(?:figure|img|details)\b|&lt;/(?:table|figure|details)&gt;", html)
        assert not escaped, (page, escaped[:3])
        for src in re.findall(r"<img[^>]+src=\"([^\"]+)\"", html):
            shown.add((page.parent / src).resolve())
    written = [p.resolve() for p in site.rglob("*.png") if "assets" not in p.parts and "javascripts" not in p.parts]
    unseen = [str(p.relative_to(site.resolve())) for p in written if p not in shown]
    assert not unseen, f"figures no page shows: {unseen}"


def _check_offline(site):
    """The site loads nothing from the network: MathJax, its fonts and extensions ship with it."""
    mathjax = site / "javascripts" / "mathjax"
    assert (mathjax / "tex-mml-chtml.js").stat().st_size > 500_000
    assert list((mathjax / "output" / "chtml" / "fonts" / "woff-v2").glob("MathJax_Main-Regular.woff"))
    assert (mathjax / "input" / "tex" / "extensions" / "ams.js").is_file()
    for page in site.rglob("*.html"):
        html = page.read_text(encoding="utf-8")
        remote = re.findall(r"<(?:script|link)[^>]+(?:src|href)=\"(https?:)?//[^\"]+\"", html)
        assert not remote, (page, remote)
    model = (site / "model" / "index.html").read_text(encoding="utf-8")
    assert "javascripts/mathjax/tex-mml-chtml.js" in model


def _check_cli_page(site):
    """The command-line page lists every command and option of the parser."""
    from rocking.cli.docs import commands

    page = (site / "cli" / "index.html").read_text(encoding="utf-8")
    for name, parser, _ in commands():
        assert f"{name}</h2>" in page or f">{name}<" in page, name
        for action in parser._actions:
            for flag in action.option_strings:
                if flag not in ("-h", "--help"):
                    assert flag in page, (name, flag)


def test_the_verification_map_names_tests_that_exist():
    """Every `tests/...py::test_name` of docs/verification.md is a test function in that file, so
    that the map follows the layout of the tests."""
    root = Path(__file__).resolve().parents[1]
    text = (root / "docs" / "verification.md").read_text()
    cited = set(re.findall(r"(tests/[\w/]+\.py)::(\w+)", text))
    assert len(cited) > 50
    missing = []
    for path, name in sorted(cited):
        file = root / path
        names = (
            {n.name for n in ast.walk(ast.parse(file.read_text())) if isinstance(n, ast.FunctionDef)}
            if file.exists()
            else set()
        )
        if name not in names:
            missing.append(f"{path}::{name}")
    assert not missing, f"docs/verification.md cites tests that do not exist: {missing}"

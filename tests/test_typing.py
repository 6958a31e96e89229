"""Type hints and numpydoc docstrings on the public API of the typed modules (issue 14).

mypy checks that the hints are consistent, but not that they are there: it skips an unannotated
function. These tests make the hints and the docstring form a rule for the modules listed.
"""

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: The modules whose public functions carry full type hints and numpydoc docstrings.
TYPED = [
    *(
        ROOT / "rocking" / f"{name}.py"
        for name in (
            "structures",
            "excitations",
            "wavelet",
            "intensity",
            "records",
            "fitting",
            "probability",
            "scaling",
            "history",
            "caches",
            "paper",
            "demo",
            "bins",
            "comparisons",
            "constants",
            "impact",
            "maps",
            "options",
            "simulate",
            "spectra",
            "structure_files",
            "sweep",
            "usermodel",
            "multimass",
            "ondemand",
            "equivalent",
            "resultants",
        )
    ),
    ROOT / "rocking" / "testing" / "reference.py",
    *sorted((ROOT / "rocking" / "cli").glob("*.py")),
    *sorted((ROOT / "rocking" / "plots").glob("*.py")),
    *sorted((ROOT / "derive").glob("*.py")),
]

_SECTION = re.compile(r"^(Parameters|Attributes|Other Parameters)\n-+\n(.*?)(?:\n\n(?=\S+\n-+\n)|\Z)", re.S | re.M)


def _public_functions(tree):
    """(qualified name, FunctionDef) of the public module-level functions and the public methods
    (and __init__) of public classes."""
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            yield node.name, node
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and (not item.name.startswith("_") or item.name == "__init__"):
                    yield f"{node.name}.{item.name}", item


def _missing_hints(fn):
    args = fn.args
    params = [*args.posonlyargs, *args.args, *args.kwonlyargs]
    if params and params[0].arg in ("self", "cls"):
        params = params[1:]
    missing = [p.arg for p in params if p.annotation is None]
    missing += [f"*{a.arg}" for a in (args.vararg, args.kwarg) if a is not None and a.annotation is None]
    if fn.returns is None:
        missing.append("return")
    return missing


def _old_style_items(docstring):
    """Lines of a Parameters/Attributes section written as ``name : description`` on one line
    (the project's previous style) rather than ``name : type`` and an indented description."""
    bad = []
    for match in _SECTION.finditer(docstring):
        lines = match.group(2).split("\n")
        for k, line in enumerate(lines):
            is_item = line and not line.startswith(" ")
            if is_item and not (k + 1 < len(lines) and lines[k + 1].startswith("    ")):
                bad.append(line)
    return bad


@pytest.mark.parametrize("path", TYPED, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_public_functions_have_type_hints(path):
    tree = ast.parse(path.read_text())
    missing = {name: m for name, fn in _public_functions(tree) if (m := _missing_hints(fn))}
    assert missing == {}


@pytest.mark.parametrize("path", TYPED, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_docstring_parameters_are_numpydoc(path):
    tree = ast.parse(path.read_text())
    nodes = [tree, *(n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.ClassDef)))]
    bad = {
        getattr(n, "name", "module"): items
        for n in nodes
        if (doc := ast.get_docstring(n)) and (items := _old_style_items(doc))
    }
    assert bad == {}


def test_the_checks_catch_a_missing_hint_and_an_old_style_item():
    """Both checks fail on what they guard against."""
    tree = ast.parse("def f(x, y: int) -> int:\n    return 1\n\ndef g(x: int):\n    pass\n")
    assert {name: _missing_hints(fn) for name, fn in _public_functions(tree)} == {"f": ["x"], "g": ["return"]}
    old = "Summary.\n\nParameters\n----------\nA : velocity amplitude [m/s]\nomega : frequency [rad/s]\n"
    assert _old_style_items(old) == ["A : velocity amplitude [m/s]", "omega : frequency [rad/s]"]
    new = "Summary.\n\nParameters\n----------\nA : float\n    Velocity amplitude [m/s].\n"
    assert _old_style_items(new) == []

"""`rocking demo`: it says what it does, remembers a passed derivation check by its inputs, and
names its output folder."""

from pathlib import Path

import pytest

from rocking import demo
from rocking.derive import codegen


@pytest.fixture
def checks(monkeypatch, tmp_path):
    """Count the (expensive) regenerations; the cache in a fresh folder."""
    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path / "cache"))
    calls = []
    monkeypatch.setattr(codegen, "stale_files", lambda directory, model=None: calls.append(directory) or [])
    return calls


def test_a_passed_check_is_not_redone_until_its_inputs_change(checks, capsys, tmp_path, monkeypatch):
    # derive/ edited (or another SymPy, CasADi): the recorded provenance no longer applies
    monkeypatch.setattr(codegen, "derivation_inputs_digest", lambda: "0" * 64)
    out = tmp_path / "demo-out"
    assert demo.run(out) == 0
    first = capsys.readouterr().out
    assert len(checks) == 1 and "regenerating generated/" in first
    assert f"output folder: {out.resolve()}" in first and (out / "demo_history.png").is_file()
    assert demo.run(out) == 0
    assert len(checks) == 1 and "not redone" in capsys.readouterr().out
    # another SymPy (or any source change) makes another key, so the check runs again
    import sympy

    monkeypatch.setattr(sympy, "__version__", sympy.__version__ + ".other")
    assert demo.run(out) == 0
    assert len(checks) == 2


def test_the_first_check_reads_the_recorded_provenance_without_deriving(checks, capsys, tmp_path):
    """generated/ as `rocking derive` wrote it from the installed derive/ and versions: the first
    demo passes its check without regenerating (the full regeneration is `rocking derive --check`)."""
    from rocking import generated

    assert generated.DERIVED_FROM == codegen.derivation_inputs_digest()
    assert demo.run(tmp_path / "demo-out") == 0
    assert checks == [] and "its recorded digest" in capsys.readouterr().out


def test_the_recorded_provenance_follows_every_input(monkeypatch, tmp_path):
    """The digest changes with any byte of derive/ and with the SymPy version (never reused after)."""
    before = codegen.derivation_inputs_digest()
    import sympy

    monkeypatch.setattr(sympy, "__version__", sympy.__version__ + ".other")
    assert codegen.derivation_inputs_digest() != before
    monkeypatch.undo()
    source = Path(codegen.__file__).parent / "symbols.py"
    copy = tmp_path / "derive"
    copy.mkdir()
    for path in Path(codegen.__file__).parent.glob("*.py"):
        (copy / path.name).write_bytes(path.read_bytes())
    monkeypatch.setattr(codegen, "__file__", str(copy / "codegen.py"))
    assert codegen.derivation_inputs_digest() == before
    (copy / source.name).write_bytes(source.read_bytes() + b"\n# an edit\n")
    assert codegen.derivation_inputs_digest() != before


def test_a_failed_check_is_not_remembered(monkeypatch, tmp_path, capsys):
    monkeypatch.setenv("ROCKING_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(codegen, "stale_files", lambda directory, model=None: ["model.py"])
    monkeypatch.setattr(codegen, "derivation_inputs_digest", lambda: "0" * 64)  # derive/ edited
    assert demo.run(tmp_path / "o") == 1
    assert "stale: model.py" in capsys.readouterr().out
    assert not list((tmp_path / "cache").rglob("*.passed"))


def test_the_key_follows_the_sources():
    key = demo.derivation_check_key()
    assert key == demo.derivation_check_key() and len(key) == 32


def test_demo_folder_is_ignored_by_git():
    ignore = (Path(__file__).parent.parent / ".gitignore").read_text().splitlines()
    assert "/rocking-demo/" in ignore

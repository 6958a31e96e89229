"""README.md: its Python example runs as printed, and it gives exactly the two set-up commands."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_runs(tmp_path, monkeypatch):
    code = re.search(r"```python\n(.*?)```", README.read_text(), re.S).group(1)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "history.png").exists()


def test_readme_gives_the_two_fresh_machine_commands():
    text = README.read_text()
    section = text.split("## On a fresh machine", 1)[1].split("\n## ", 1)[0]
    commands = re.findall(r"```bash\n(.*?)\n```", section, re.S)
    assert len(commands) == 2
    assert commands[0].endswith("rocking demo") and commands[1].endswith("pytest -n 2")


def test_readme_and_the_docs_index_give_one_test_command():
    """docs/index.md repeats README's set-up commands word for word (they differed once)."""

    def commands(text):
        section = text.split("## On a fresh machine", 1)[1].split("\n## ", 1)[0]
        return re.findall(r"```bash\n(.*?)\n```", section, re.S)

    index = README.parent / "docs" / "index.md"
    assert commands(README.read_text()) == commands(index.read_text())

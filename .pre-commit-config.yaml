# pre-commit hooks: `pip install -e '.[dev]' && pre-commit install` (CONTRIBUTING.md).
# All three run the tools of the project's own environment (`language: system`), so that the
# versions are those of the `dev` extra, the same as `.ci/run` uses, and mypy sees the installed
# dependencies (numpy, casadi, ...) rather than an isolated environment without them.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check (lint)
        entry: ruff check --fix --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: ruff-format
        name: ruff format (the files being committed)
        entry: ruff format --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: mypy
        name: mypy (type check)
        # The whole configured tree (pyproject.toml's [tool.mypy] files), not only the staged
        # files: a change in one module can break the types of its callers.
        entry: mypy
        language: system
        types_or: [python, pyi]
        pass_filenames: false
        require_serial: true

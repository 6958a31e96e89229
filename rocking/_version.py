"""The package's version, in a module of its own so that any module can import it without
importing the package's ``__init__`` (and so without an import circle). pyproject.toml carries the
same number (a test checks that they agree)."""

__version__ = "0.1.0"

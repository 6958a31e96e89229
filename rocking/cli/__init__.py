"""The ``rocking`` command line: one module per command family.

- :mod:`~rocking.cli.main`: the parser and how failures are reported (exit status 2 for bad
  input, 1 for a numerical failure);
- :mod:`~rocking.cli.options`: the checks and the options the commands share;
- :mod:`~rocking.cli.output`: the JSON envelope and the units of its keys;
- the families: :mod:`~rocking.cli.derive`, :mod:`~rocking.cli.simulate`,
  :mod:`~rocking.cli.ground` (records, ims, fit), :mod:`~rocking.cli.spectra`,
  :mod:`~rocking.cli.maps` (map, exceedance), :mod:`~rocking.cli.cache`,
  :mod:`~rocking.cli.paper` (paper, demo); :mod:`~rocking.cli.docs` writes the reference page.
"""

from .main import build_parser as build_parser
from .main import main as main

__all__ = ["build_parser", "main"]

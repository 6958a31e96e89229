"""rocking: the seismic rocking response of large flexible structures.

Implements, verifies and extends Acikgoz & DeJong (2014), "The rocking response
of large flexible structures to earthquakes", Bull. Earthquake Eng. 12:875-908.
The equations of motion are derived in :mod:`rocking.derive` (SymPy) and
code-generated into :mod:`rocking.generated` (CasADi).
"""

__version__ = "0.1.0"

__all__ = ["__version__"]

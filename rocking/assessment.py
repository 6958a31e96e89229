"""Seismic assessment of rocking structures (issue 28): incremental dynamic analysis and
fragility curves, in one namespace.

* :func:`ida` (:mod:`rocking.ida`): a structure under a record suite, every overturning and
  damage-state boundary along the intensity traced by hunt and fill;
* :func:`fit_fragility` (:mod:`rocking.fragility`): lognormal and shifted lognormal fragility
  curves by maximum likelihood, with their confidence intervals.
"""

from .fragility import FRAGILITY_KINDS, Fragility, fit_fragility
from .ida import (
    IM_NAMES,
    OVERTURNING,
    IDACurve,
    IDAResult,
    IntensityMeasure,
    Trace,
    hunt_and_fill,
    ida,
    intensity_measure,
)

__all__ = [
    "FRAGILITY_KINDS",
    "Fragility",
    "fit_fragility",
    "IM_NAMES",
    "OVERTURNING",
    "IDACurve",
    "IDAResult",
    "IntensityMeasure",
    "Trace",
    "hunt_and_fill",
    "ida",
    "intensity_measure",
]

"""rocking: the seismic rocking response of large flexible structures.

Implements, verifies and extends Acikgoz & DeJong (2014), "The rocking response of large
flexible structures to earthquakes", Bull. Earthquake Eng. 12:875-908. The equations of motion
are derived in :mod:`rocking.derive` (SymPy), code-generated into :mod:`rocking.generated`
(CasADi), and integrated with event handling in compiled code (the private
:mod:`rocking._engine`) by :func:`simulate`.

Where things live: the science modules sit flat in this package (structures, excitations,
simulate, records, intensity, fitting, bins, spectra, comparisons, scaling, sweep, maps,
probability, paper); the command line is :mod:`rocking.cli`, the figures :mod:`rocking.plots`,
the independent SciPy oracle :mod:`rocking.testing.reference`.
"""

from . import bins as bins
from . import comparisons as comparisons
from . import constants as constants
from . import fitting as fitting
from . import intensity as intensity
from . import maps as maps
from . import probability as probability
from . import records as records
from . import scaling as scaling
from . import spectra as spectra
from . import sweep as sweep
from ._version import __version__ as __version__
from .constants import G as G
from .excitations import CosinePulse as CosinePulse
from .excitations import GroundAcceleration as GroundAcceleration
from .excitations import MPWavelet as MPWavelet
from .excitations import RectangularPulse as RectangularPulse
from .excitations import SinePulse as SinePulse
from .impact import IMPACT_LAWS as IMPACT_LAWS
from .impact import ImpactLaw as ImpactLaw
from .multimass import MultiMassStructure as MultiMassStructure
from .options import Execution as Execution
from .options import IntegratorOptions as IntegratorOptions
from .simulate import Event as Event
from .simulate import Response as Response
from .simulate import SimulationError as SimulationError
from .simulate import simulate as simulate
from .structures import FlexibleStructure as FlexibleStructure
from .structures import LinearOscillator as LinearOscillator
from .structures import RigidBlock as RigidBlock

__all__ = [
    "FlexibleStructure",
    "RigidBlock",
    "LinearOscillator",
    "MultiMassStructure",
    "RockingFrame",
    "G",
    "GroundAcceleration",
    "MPWavelet",
    "SinePulse",
    "CosinePulse",
    "RectangularPulse",
    "simulate",
    "Response",
    "Event",
    "SimulationError",
    "IMPACT_LAWS",
    "ImpactLaw",
    "IntegratorOptions",
    "Execution",
    "records",
    "intensity",
    "fitting",
    "bins",
    "spectra",
    "comparisons",
    "scaling",
    "sweep",
    "maps",
    "probability",
    "constants",
    "__version__",
]


def __getattr__(name: str) -> object:
    """RockingFrame on first use: it brings the user-model machinery (rocking.usermodel), which a
    plain ``import rocking`` does not need."""
    if name == "RockingFrame":
        from .frames import RockingFrame

        return RockingFrame
    raise AttributeError(f"module 'rocking' has no attribute {name!r}")

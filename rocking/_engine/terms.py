"""What the engine takes from a structure and from an excitation: their terms.

Every structure gives its own :class:`ModelTerms` (its ``model_terms()`` method) and every
excitation its own :class:`ExcitationTerms` (``engine_terms(p, g)``): the engine and its encoder
read these and nothing else of the science objects, so they need no knowledge of the structure
or excitation classes (and import none of them).

This module is at the bottom of the engine: it imports only the generated model tables.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..generated import models as tables

__all__ = ["ExcitationTerms", "MODEL_NAMES", "MODEL_TABLES", "ModelTerms", "StructureLike"]

#: The one vocabulary of model names (the API's outputs, the command line's --model, the rigid
#: models a sweep names in place of omega_n/p), and the model table each runs on. A RigidBlock
#: of kind "point-mass" is the model "rigid", of kind "rectangular" the model "rigid-block"; a
#: MultiMassStructure is the model "multi-mass" (one table per number of masses).
MODEL_TABLES = {"flexible": "flexible", "rigid": "point_mass", "rigid-block": "rectangular_block", "linear": "linear"}
MODEL_NAMES = {table: name for name, table in MODEL_TABLES.items()}
# a MultiMassStructure of n masses runs on the table multi_mass_<n>; all are the model "multi-mass"
MODEL_NAMES.update({table: "multi-mass" for table in tables.MODELS if table.startswith("multi_mass_")})


@dataclass(frozen=True)
class ModelTerms:
    """A structure as the engine sees it: its model table, dimensionless parameters, the
    frequency p [rad/s] of tau = p t and the length scale [m] of its dimensionless state;
    energy_scale [J/kg] turns the model's dimensionless energies into energies per unit of the
    total mass (None: g times the length scale, as for every model whose g is 1 in its units)."""

    model: str
    params: tuple
    p: float
    length_scale: float
    energy_scale: float | None = None
    #: a model with a table of its own (a user-defined model, a tower derived on demand): the
    #: table, its generated source (rocking.model_folders.ModelSource: picklable, it builds the
    #: model's engine on first use in a process), the slenderness [rad], the scale of each
    #: coordinate of its state [m or 1] and its name
    table: dict | None = None
    source: Any = None
    rocking_alpha: float | None = None
    coordinate_scales: tuple | None = None
    label: str | None = None
    #: (symbol, unit, doc) of each coordinate beside theta, for a model that names its own (a
    #: user-defined model): exports name them so; None: the shipped vocabulary (u [m] per mass)
    coordinates: tuple | None = None

    @property
    def name(self):
        """The model's name in the one vocabulary (MODEL_TABLES), or a user model's name."""
        return self.label if self.table is not None else MODEL_NAMES[self.model]

    @property
    def library(self):
        """The engine build of a model with a source of its own (compiled on first use); None:
        the shipped engine."""
        return self.source.library if self.source is not None else None

    @property
    def spec(self):
        """The model's table (rocking.generated.models, or a user model's own)."""
        return self.table if self.table is not None else tables.MODELS[self.model]

    @property
    def alpha(self):
        """The slenderness of a rocking model [rad]; None for a model that does not rock."""
        if self.rocking_alpha is not None:
            return self.rocking_alpha
        return self.params[0] if self.spec["theta_index"] is not None else None


class StructureLike(Protocol):
    """The one structure protocol: anything that gives its own :class:`ModelTerms` is a
    structure to simulate, sweep and map (the shipped structures, towers, user models)."""

    def model_terms(self) -> ModelTerms: ...


@dataclass(frozen=True)
class ExcitationTerms:
    """An excitation as the engine sees it (dimensionless, tau = p t, accelerations over g):
    a pulse's table name and parameters, or a record's samples. As the vertical component of a
    sweep, a pulse's ``params`` may also be an (n, k) array: one pulse per case."""

    kind: str
    params: tuple | np.ndarray = ()
    table: np.ndarray | None = None
    table_tau0: float = 0.0
    table_dtau: float = 1.0

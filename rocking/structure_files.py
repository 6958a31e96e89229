"""Structures described in TOML files (``rocking simulate --structure tower.toml``).

A file names its model and the model's parameters, dimensional or dimensionless, for example
a three-mass tower::

    model = "multi-mass"
    B = 2.0                          # half width of the base [m]
    heights = [5.0, 10.0, 15.0]      # heights of the masses [m], increasing
    masses = [1e5, 1e5, 1e5]         # [kg], from the base up
    stiffnesses = [4e7, 3e7, 2e7]    # storey stiffnesses [N/m], k1 from the base to mass 1
    zeta = 0.05                      # one ratio for every mode, or a list, one per mode [-]

The keys of each model (units in brackets; ``g`` [m/s^2] is optional everywhere):

- ``flexible``: ``H`` [m], ``B`` [m], ``omega_n`` [rad/s], ``zeta`` [-]; or ``p`` [rad/s],
  ``alpha`` [rad], ``omega_n_over_p`` [-], ``zeta`` [-];
- ``rigid`` (Housner's point mass) and ``rigid-block`` (rectangular block): ``H``, ``B`` [m];
  or ``p`` [rad/s], ``alpha`` [rad];
- ``linear``: ``omega_n`` [rad/s], ``zeta`` [-];
- ``multi-mass``: ``B``, ``heights``, ``masses``, ``stiffnesses``, ``zeta`` as above; or ``p``
  [rad/s], ``alpha`` [rad], ``mass_ratios``, ``height_ratios``, ``stiffness_ratios``, ``zeta``
  [-] (see :meth:`rocking.MultiMassStructure.from_dimensionless`);
- ``rocking-frame`` (:class:`rocking.RockingFrame`): ``H``, ``B`` [m] (half the height and the
  width of a column), ``column_mass``, ``beam_mass`` [kg], ``n_columns`` [-] (default 2);
- ``user``: a user-defined model (:mod:`rocking.usermodel`): ``folder``, the model's generated
  folder (``rocking.usermodel.generate``; relative to the file), and ``values``, a table of its
  parameters in SI units, for example::

      model = "user"
      folder = "tmd_block"              # written by rocking.usermodel.generate
      [values]
      B = 1.0
      h = 4.0
      m_b = 2e4

  A generated folder is Python that is run once its files match their manifest: name only
  folders you generated or trust.

Anything else (an unknown model or key, a missing or mistyped value) is a ValueError that says
what is wrong and what the file may hold.
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from .constants import DEFAULT_ZETA, G
from .multimass import MultiMassStructure
from .structures import FlexibleStructure, LinearOscillator, RigidBlock

__all__ = ["load_structure", "structure_from_mapping", "STRUCTURE_KEYS"]


def _flexible(v: dict[str, Any]) -> FlexibleStructure:
    if "p" in v:
        return FlexibleStructure.from_dimensionless(v["p"], v["alpha"], v["omega_n_over_p"], v["zeta"], v["g"])
    return FlexibleStructure(v["H"], v["B"], v["omega_n"], v["zeta"], v["g"])


def _rigid(kind: str) -> Callable[[dict[str, Any]], RigidBlock]:
    def make(v: dict[str, Any]) -> RigidBlock:
        if "p" in v:
            return RigidBlock.from_dimensionless(v["p"], v["alpha"], kind, v["g"])
        return RigidBlock(v["H"], v["B"], kind, v["g"])

    return make


def _multi_mass(v: dict[str, Any]) -> MultiMassStructure:
    if "p" in v:
        return MultiMassStructure.from_dimensionless(
            v["p"], v["alpha"], v["mass_ratios"], v["height_ratios"], v["stiffness_ratios"], v["zeta"], v["g"]
        )
    return MultiMassStructure(v["B"], v["heights"], v["masses"], v["stiffnesses"], v["zeta"], v["g"])


def _rocking_frame(v: dict[str, Any]) -> Any:
    from .frames import RockingFrame

    return RockingFrame(v["H"], v["B"], v["column_mass"], v["beam_mass"], v["n_columns"], v["g"])


# model -> (the accepted key sets, each a way to give the structure; the keys with defaults; the maker)
_MODELS: dict[str, tuple[tuple[frozenset[str], ...], dict[str, Any], Callable[[dict[str, Any]], Any]]] = {
    "flexible": (
        (frozenset({"H", "B", "omega_n"}), frozenset({"p", "alpha", "omega_n_over_p"})),
        {"zeta": DEFAULT_ZETA, "g": G},
        _flexible,
    ),
    "rigid": ((frozenset({"H", "B"}), frozenset({"p", "alpha"})), {"g": G}, _rigid("point-mass")),
    "rigid-block": ((frozenset({"H", "B"}), frozenset({"p", "alpha"})), {"g": G}, _rigid("rectangular")),
    "linear": (
        (frozenset({"omega_n"}),),
        {"zeta": DEFAULT_ZETA, "g": G},
        lambda v: LinearOscillator(v["omega_n"], v["zeta"], v["g"]),
    ),
    "multi-mass": (
        (
            frozenset({"B", "heights", "masses", "stiffnesses"}),
            frozenset({"p", "alpha", "mass_ratios", "height_ratios", "stiffness_ratios"}),
        ),
        {"zeta": DEFAULT_ZETA, "g": G},
        _multi_mass,
    ),
    "rocking-frame": (
        (frozenset({"H", "B", "column_mass", "beam_mass"}),),
        {"n_columns": 2, "g": G},
        _rocking_frame,
    ),
}
#: The keys each model's file may hold, by model name.
STRUCTURE_KEYS: dict[str, frozenset[str]] = {
    model: frozenset().union(*ways, defaults, {"model"}) for model, (ways, defaults, _) in _MODELS.items()
}


#: The keys of a user model's structure file.
USER_KEYS = frozenset({"model", "folder", "values", "g"})


def _user_structure(values: Mapping[str, Any], source: str, base: Path | None) -> Any:
    """The structure of a user-defined model that a mapping names (see the module notes)."""
    unknown = set(values) - USER_KEYS
    if unknown:
        raise ValueError(
            f"{source}: {', '.join(sorted(unknown))} is not a key of a user model's structure; "
            f"it takes {', '.join(sorted(USER_KEYS - {'model'}))}"
        )
    folder, parameters, g = values.get("folder"), values.get("values"), values.get("g", G)
    if not isinstance(folder, str) or not folder:
        raise ValueError(f"{source}: folder must name the model's generated folder (a string), got {folder!r}")
    if not isinstance(parameters, Mapping):
        raise ValueError(f"{source}: values must be a table of the model's parameters [SI], got {parameters!r}")
    for key, value in (*parameters.items(), ("g", g)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{source}: {key} must be a number, got {value!r}")
    path = Path(folder)
    if base is not None and not path.is_absolute():
        path = base / path
    from .usermodel import load

    try:
        return load(path).structure(g=g, **parameters)
    except ValueError as error:  # a damaged or missing folder, unknown or missing parameters
        raise ValueError(f"{source}: {error}") from None


def structure_from_mapping(values: Mapping[str, Any], source: str = "the structure", base: Path | None = None) -> Any:
    """The structure a mapping describes (the table of a structure file).

    Parameters
    ----------
    values : mapping
        ``model`` and the model's keys (see the module notes).
    source : str
        What to call the mapping in error messages (e.g. the file's name).
    base : pathlib.Path, optional
        The folder a user model's relative ``folder`` is in (the file's); default the
        working directory.

    Returns
    -------
    FlexibleStructure, RigidBlock, LinearOscillator, MultiMassStructure or UserStructure
    """
    if not isinstance(values, Mapping):
        raise ValueError(f"{source}: a structure is a table of keys, got {type(values).__name__}")
    model = values.get("model")
    if model == "user":
        return _user_structure(values, source, base)
    if model not in _MODELS:
        raise ValueError(f"{source}: model must be one of {', '.join([*_MODELS, 'user'])}, got {model!r}")
    ways, defaults, make = _MODELS[model]
    given = set(values) - {"model"}
    unknown = given - STRUCTURE_KEYS[model]
    if unknown:
        raise ValueError(
            f"{source}: {', '.join(sorted(unknown))} is not a key of a {model} structure; "
            f"it takes {', '.join(sorted(STRUCTURE_KEYS[model] - {'model'}))}"
        )
    chosen = [way for way in ways if way & given]
    if len(chosen) != 1 or not chosen[0] <= given:
        options = " or ".join("(" + ", ".join(sorted(way)) + ")" for way in ways)
        raise ValueError(
            f"{source}: a {model} structure needs exactly one of {options}, got {', '.join(sorted(given)) or 'no keys'}"
        )
    for key, value in values.items():
        if key != "model" and (isinstance(value, (bool, str, dict)) or value is None):
            raise ValueError(f"{source}: {key} must be a number or a list of numbers, got {value!r}")
    try:
        return make({**defaults, **{k: v for k, v in values.items() if k != "model"}})
    except ValueError as error:
        raise ValueError(f"{source}: {error}") from None
    except TypeError as error:  # e.g. a list where one number belongs
        raise ValueError(f"{source}: a value has the wrong form ({error})") from None


#: The largest structure file read [B] (a tower of the most masses is a few kB).
MAX_STRUCTURE_BYTES = 2**20


def load_structure(path: str | Path) -> Any:
    """The structure described by the TOML file at ``path`` (see the module notes).

    Parameters
    ----------
    path : str or Path
        A ``.toml`` file.

    Returns
    -------
    FlexibleStructure, RigidBlock, LinearOscillator, MultiMassStructure or UserStructure
    """
    from .records import read_input_text

    path = Path(path)
    text = read_input_text(path, MAX_STRUCTURE_BYTES, "the structure file")
    try:
        values = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"the structure file {str(path)!r} is not valid TOML: {error}") from None
    except RecursionError:
        raise ValueError(f"the structure file {str(path)!r} is nested too deeply to be a structure") from None
    return structure_from_mapping(values, source=f"structure file {str(path)!r}", base=path.parent)

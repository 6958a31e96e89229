"""The unit of every number that ``rocking paper`` finds, by its name in the findings.

A figure's findings (``result["found"]``) are nested dicts of numbers whose names were written
for a reader ("mean SDM (omega/p < 4)", "pga_g", a record's address). :func:`finding_units`
gives each number its unit (UDUNITS spelling, "1" for dimensionless numbers and counts, as
the NetCDF, CSV and ``--json`` outputs write it) from, in order: the unit its check states
(:func:`rocking.paper.check`'s ``unit``), the table of names :data:`FINDING_UNITS`, a unit in
brackets at the end of the name ("PGA pulse [g]"), and the table :data:`LABELLED_UNITS` of
the findings keyed by labels (records, bins, omega/p values), which take their parent's unit.
A number none of these names is refused: no finding leaves without its unit.
"""

from __future__ import annotations

import numbers
import re
from collections.abc import Mapping, Sequence
from typing import Any

from .intensity import IntensityMeasures

__all__ = ["FINDING_UNITS", "LABELLED_UNITS", "finding_units"]

#: The unit of a finding by its name [UDUNITS unit string]; a pattern matches a whole family of names.
FINDING_UNITS: dict[str, str] = {
    **IntensityMeasures.UNITS,  # the intensity measures, by the names rocking.intensity gives them
    # M&P wavelet fits
    "A": "m/s",
    "A (signed)": "m/s",
    "omega": "rad/s",
    "gamma": "1",
    "phi": "rad",
    "Ep": "1",
    "Eth": "1",
    "A/PGV": "1",
    "omega/(2 pi/T_p)": "1",
    # responses
    "theta_max_over_alpha": "1",
    "record_theta_max_over_alpha": "1",
    "wavelet_theta_max_over_alpha": "1",
    "u_max_linear_mm": "mm",
    "u_max_rocking_mm": "mm",
    "scale_factor": "1",
    "size_ratio": "1",
    "p_record": "rad/s",
    "p_wavelet": "rad/s",
    # counts
    "n": "1",
    "n_good_fits": "1",
    "n_records": "1",
    "n_impacts": "1",
    "n_uplifts": "1",
    # axes of the dimensionless maps: A p/(g tan alpha) [-]
    "amplitudes": "1",
    "amplitude axis top": "1",
    "spectra rows at (omega/p, A p/(g tan alpha))": "1",
    # statistics
    "tau": "1",
    "p_value": "1",
}

#: Families of names, each a regular expression -> unit: the SDM, the demand theta_max/alpha and
#: its differences and dispersions, shares of a map, probabilities (all dimensionless).
FINDING_PATTERNS: tuple[tuple[re.Pattern[str], str], ...] = (
    (re.compile(r"(?i)sdm"), "1"),
    (re.compile(r"demand"), "1"),
    (re.compile(r"^share "), "1"),
    (re.compile(r"\|record - (bin )?wavelet\|"), "1"),
    (re.compile(r"^mean \(wavelet - record\)"), "1"),
    (re.compile(r"MAD|max - median"), "1"),
    (re.compile(r"^sum P\(Bin\)"), "1"),
    (re.compile(r"^theta_max/alpha "), "1"),
    (re.compile(r"^mean \|(momentum|sticking) - rigid\|$"), "1"),
)

#: Findings keyed by labels (record addresses or names, bin names, omega/p values): the unit of
#: every number under the parent's name (a list: per position).
LABELLED_UNITS: dict[str, str | tuple[str, ...]] = {
    "sdm": "1",
    "bins_with_good_fits": "1",
    "mean_demand_by_omega_over_p": "1",
    "mean exceedance": "1",
    "fitted (gamma, phi [rad]) by record": ("1", "rad"),
    "|median(24) - median(rigid)|": "1",
    "mean SDM": "1",
    "mean E+/E- per impact (Fig. 2 pulse)": "1",
}

_BRACKETED = re.compile(r"\[([^\[\]]+)\]$")

Unit = str | list[str]


def _is_number(value: object) -> bool:
    return isinstance(value, numbers.Number) and not isinstance(value, bool)


def _by_name(name: str, parent: str | None) -> str | tuple[str, ...] | None:
    """The unit of a finding called ``name`` under ``parent`` by the tables, or None."""
    if name in FINDING_UNITS:
        return FINDING_UNITS[name]
    for pattern, unit in FINDING_PATTERNS:
        if pattern.search(name):
            return unit
    bracketed = _BRACKETED.search(name)
    if bracketed:
        unit = bracketed.group(1).strip()
        return "1" if unit == "-" else unit
    if parent is not None and parent in LABELLED_UNITS:
        return LABELLED_UNITS[parent]
    return None


def _leaf_unit(value: Any, unit: str | Sequence[str], where: str) -> Unit:
    """``unit`` for a number, or per element for a list of numbers."""
    if isinstance(unit, str):
        return unit
    if _is_number(value):
        raise ValueError(f"{where}: a unit per position ({unit}) for a single number")
    if len(unit) != len(value):
        raise ValueError(f"{where}: {len(unit)} units for {len(value)} numbers")
    return list(unit)


def _is_numbers(value: Any) -> bool:
    return (
        isinstance(value, (list, tuple))
        and bool(value)
        and all(_is_number(v) or v is None for v in value)
        and any(_is_number(v) for v in value)
    )


def _walk(
    value: Any, name: str, parent: str | None, path: str, stated: Any, found: dict[str, Unit], figure: str
) -> None:
    """Collect the unit of every number under ``value`` (called ``name``) into ``found``."""
    if _is_number(value) or _is_numbers(value):
        unit = stated if isinstance(stated, (str, tuple, list)) else None
        if isinstance(stated, Mapping):
            unit = stated.get(name)
        if unit is None:
            unit = _by_name(name, parent)
        if unit is None:
            raise ValueError(
                f"figure {figure}: no unit for the finding {path!r}; state it in its check (unit=) or "
                "add its name to rocking.paper_units"
            )
        found[path] = _leaf_unit(value, unit, f"figure {figure}, {path!r}")
    elif isinstance(value, Mapping):
        for key, item in value.items():
            _walk(item, str(key), name, f"{path}.{key}" if path else str(key), stated, found, figure)
    elif isinstance(value, Sequence) and not isinstance(value, str):
        for index, item in enumerate(value):
            _walk(item, name, parent, f"{path}.{index}", stated, found, figure)


def finding_units(found: Mapping[str, Any], figure: str = "?") -> dict[str, Unit]:
    """The unit of every number in a figure's findings.

    Parameters
    ----------
    found : dict
        ``result["found"]`` of a figure of :mod:`rocking.paper`: nested dicts and lists of
        numbers, with ``checks`` (each with its ``value`` and, where stated, ``unit``).
    figure : str
        The figure's name, for the message of a finding without a unit.

    Returns
    -------
    dict
        The dotted name of each number or list of numbers (list items by their index, from 0:
        ``checks.1.value``) -> its unit [UDUNITS unit string, "1" dimensionless], or a list of
        units, one per element, for a list of numbers of different units.

    Raises
    ------
    ValueError
        If a number has no unit by any of the rules (a programming error: name it in its check
        or in the tables here).
    """
    units: dict[str, Unit] = {}
    for key, value in found.items():
        if key == "checks":
            for index, item in enumerate(value):
                _walk(item["value"], "value", None, f"checks.{index}.value", item.get("unit"), units, figure)
        else:
            _walk(value, key, None, key, None, units, figure)
    return units

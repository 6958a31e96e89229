"""The JSON envelope of every ``--json`` output, and the units of its keys.

Every ``--json`` object is built by :func:`envelope`: the command's own keys, plus
``rocking_version``, ``inputs`` (what produced it: structure, excitation or record, law,
tolerances) and ``units`` (a unit for every numeric key, "1" for dimensionless numbers and
counts, as NetCDF and CSV write it: UDUNITS). Units come from one table, :data:`UNITS`, so that a key means the same everywhere.
"""

from __future__ import annotations

import numbers
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from collections.abc import Mapping

__all__ = ["UNITS", "envelope", "numeric_keys"]

#: The unit of each numeric key a command prints [unit string]; "1" is dimensionless or a count
#: (UDUNITS, as the NetCDF and CSV outputs write it).
UNITS = {
    # structures and excitations
    "p": "rad/s",
    "alpha": "rad",
    "zeta": "1",
    "omega_n": "rad/s",
    "omega_n_over_p": "1",
    "H": "m",
    "B": "m",
    "g": "m/s^2",
    "restitution": "1",
    "rtol": "1",
    "t_end": "s",
    "scale": "1",
    "scale_to_pga": "g",
    "scale_to_pgv": "m/s",
    "amplitude": "m/s^2",
    "omega": "rad/s",
    "duration": "s",
    # a simulation's summary
    "theta_max": "rad",
    "theta_max_over_alpha": "1",
    "t_theta_max": "s",
    "t_overturn": "s",
    "n_impacts": "1",
    "n_uplifts": "1",
    "n_energy_gaining_impacts": "1",
    "u_max": "m",
    "energy_balance_residual": "1",
    "n_steps": "1",
    "n_rejected_steps": "1",
    "t_free_contact": "s",
    "t_free_flight": "s",
    # spectra
    "sdm": "1",
    "sdm_bounds": "rad/s",
    "n_failed": "1",
    "u_max_linear": "m",
    "demand": "1",
    # intensity measures
    "pga_g": "g",
    "a_rms_g": "g",
    "miv": "m/s",
    "pgv": "m/s",
    "tm": "s",
    "tvs": "s",
    "tp": "s",
    "arias": "m/s",
    "d5_95": "s",
    # wavelet fits
    "A": "m/s",
    "gamma": "1",
    "phi": "rad",
    "t0": "s",
    "window": "s",
    "Ep": "1",
    "Eth": "1",
    "period": "s",
    # incremental dynamic analysis (the intensities' unit is the IM's: given per run)
    "resolution": "1",
    "tolerance": "1",
    "max_runs": "1",
    # the record catalogue
    "iterations": "1",
    "year": "1",
    "distance_km": "km",
    "id": "1",
    "pulses": "1",
}


def _version():
    from rocking._version import __version__

    return __version__


def numeric_keys(obj: object, prefix: str = "") -> set[str]:
    """The keys of ``obj`` (nested dicts and lists of dicts) whose values are numbers or lists of
    numbers (or None, for a number that is missing this time).

    Parameters
    ----------
    obj : object
        A dict (anything else has no keys), possibly nested, with lists of dicts.
    prefix : str
        Put before every name found (the outer keys, ``"outer."``).

    Returns
    -------
    set of str
        The names, nested ones as ``outer.inner``; list items share their key.
    """
    found = set()
    if isinstance(obj, dict):
        for key, value in obj.items():
            name = f"{prefix}{key}"
            if (
                _is_number(value)
                or (value is None and key in UNITS)
                or (
                    isinstance(value, (list, tuple))
                    and value
                    and all(_is_number(v) or v is None for v in value)
                    and any(_is_number(v) for v in value)
                )
            ):
                found.add(name)
            elif isinstance(value, dict):
                found |= numeric_keys(value, name + ".")
            elif isinstance(value, (list, tuple)):
                for item in value:
                    found |= numeric_keys(item, name + ".")
    return found


def _is_number(value):
    return isinstance(value, numbers.Number) and not isinstance(value, bool)


def envelope(
    payload: Mapping[str, Any],
    inputs: Mapping[str, Any],
    described: Mapping[str, str] | None = None,
    units: Mapping[str, str] | None = None,
) -> dict[str, Any]:
    """``payload`` with ``rocking_version``, ``inputs`` and ``units`` added: the unit of every
    numeric key of the payload and of the inputs, by its last name in :data:`UNITS`.

    Parameters
    ----------
    payload : dict
        The command's results, numbers in the units of :data:`UNITS`.
    inputs : dict
        What produced them (structure, excitation or record, law, tolerances).
    described : dict, optional
        A key prefix -> the sentence that gives the units of every number under it (the
        findings of ``rocking paper``, whose checks name their own quantities).
    units : dict, optional
        The units of keys that a run decides (an IDA's intensities are in its IM's unit), by
        their dotted names: they come before :data:`UNITS`.

    Returns
    -------
    dict
        ``rocking_version``, ``inputs``, ``units`` (key -> unit string) and the payload's keys.

    Raises
    ------
    ValueError
        If a numeric key has no unit: a programming error, so that no output leaves without
        its units.
    """
    described = described or {}
    given = dict(units or {})
    table = dict(described)
    for name in sorted(numeric_keys(payload) | {f"inputs.{k}" for k in numeric_keys(inputs)}):
        if any(name.startswith(prefix) for prefix in described):
            continue
        key = name.removeprefix("inputs.") if name.startswith("inputs.") else name
        leaf = name.rsplit(".", 1)[-1]
        if name in given:
            table[key] = given[name]
        elif leaf in UNITS:
            table[key] = UNITS[leaf]
        else:
            raise ValueError(f"no unit for the output key {name!r}; add it to rocking.cli.output.UNITS")
    return {"rocking_version": _version(), "inputs": inputs, "units": table, **payload}

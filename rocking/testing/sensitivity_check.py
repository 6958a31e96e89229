"""The independent check of the forward sensitivities: central finite differences of plain runs.

Each parameter is moved by +-h (its own constructor makes the moved structure, excitation, law
or initial state) and the same quantities are read from the two plain runs; a quantity whose
run changes its number of events, or whether it overturned, between the two has no finite
difference to compare (the Response's own flags say whether it has a derivative).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..impact import ImpactLaw
from ..sensitivity import _parameter
from ..simulate import simulate

__all__ = ["Comparison", "compare_with_differences"]

#: The scalar quantities compared, and how a plain Response gives each.
_SCALARS = {
    "theta_max": lambda r: r.theta_max,
    "t_theta_max": lambda r: r.t_theta_max,
    "t_overturn": lambda r: r.t_overturn,
    "u_max": lambda r: np.atleast_1d(r.u_max).astype(float),
}


@dataclass
class Comparison:
    """One quantity's sensitivity to one name: the engine's, the finite difference's (nan where
    the two runs differ in their events), their relative difference, and the Response's reason
    where it says the derivative does not exist."""

    quantity: str
    name: str
    analytic: np.ndarray
    finite_difference: np.ndarray
    relative_error: float
    reason: str | None
    comparable: bool


def _moved(args: dict, name: str, relative_step: float) -> tuple[dict, dict, float]:
    """simulate()'s arguments with ``name`` moved by -h and +h, and h (relative to its value)."""
    if name == "restitution":
        law = ImpactLaw.of(args["impact"])
        if law.restitution is None:
            raise ValueError("compare_with_differences: the law takes no restitution")
        value = float(law.restitution)

        def make(v: float) -> dict:
            return {**args, "impact": dataclasses.replace(law, restitution=v)}

    elif name.startswith("initial."):
        raise ValueError("compare_with_differences: initial.* is checked through its closed forms")
    else:
        excitation = name.startswith("excitation.")
        key = "excitation" if excitation else "structure"
        value, build = _parameter(args[key], name[len("excitation.") :] if excitation else name, f"the {key}")

        def make(v: float) -> dict:
            return {**args, key: build(v)}

    h = relative_step * max(abs(value), 1e-3)
    return make(value - h), make(value + h), h


def compare_with_differences(
    structure: Any,
    excitation: Any,
    names: Sequence[str],
    *,
    t_end: float,
    impact: Any = "rigid",
    options: Any = None,
    initial: Any = None,
    quantities: Sequence[str] = ("theta_max", "t_theta_max", "u_max", "t_overturn", "events.t"),
    relative_step: float = 1e-4,
) -> list[Comparison]:
    """The engine's sensitivities of ``quantities`` to ``names`` against central differences of
    plain runs, one :class:`Comparison` per quantity and name."""
    args = dict(
        structure=structure, excitation=excitation, t_end=t_end, impact=impact, options=options, initial=initial
    )
    response = simulate(**args, sensitivities=list(names))
    out = []
    for name in names:
        lo_args, hi_args, h = _moved(args, name, relative_step)
        lo, hi = simulate(**lo_args), simulate(**hi_args)
        same_events = len(lo.events) == len(hi.events) == len(response.events) and all(
            a.kind == b.kind for a, b in zip(lo.events, hi.events)
        )
        for quantity in quantities:
            analytic = np.atleast_1d(np.asarray(response.sensitivity(quantity, name), dtype=float))
            reason = response.sensitivity_reason(quantity, name)
            if quantity == "events.t":
                if same_events:
                    fd = (np.array([e.t for e in hi.events]) - np.array([e.t for e in lo.events])) / (2 * h)
                else:
                    fd = np.full(len(analytic), math.nan)
            else:
                read = _SCALARS[quantity]
                fd = np.atleast_1d((read(hi) - read(lo)) / (2 * h)).astype(float)
            comparable = (
                same_events
                and lo.overturned == hi.overturned == response.overturned
                and len(fd) == len(analytic)
                and bool(np.all(np.isfinite(fd)))
            )
            scale = float(np.max(np.abs(fd))) if comparable and len(fd) else 0.0
            error = (
                float(np.max(np.abs(analytic - fd))) / max(scale, 1e-300)
                if comparable and reason is None and len(fd)
                else math.nan
            )
            out.append(Comparison(quantity, name, analytic, fd, error, reason, comparable))
    return out

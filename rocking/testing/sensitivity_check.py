"""The independent check of the forward sensitivities: central finite differences of plain runs.

Each parameter is moved by +-h and +-h/2 (its own constructor makes the moved structure,
excitation or law), the same quantities are read from the four plain runs, and the two central
differences are extrapolated (Richardson: error O(h^4)); a quantity whose
run changes its number of events, or whether it overturned, between the two has no finite
difference to compare (the Response's own flags say whether it has a derivative).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..impact import ImpactLaw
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
    the two runs differ in their events; the estimate of the ladder of steps that agrees best
    with the next shorter one), every estimate of the ladder, their relative difference, and the
    Response's reason where it says the derivative does not exist."""

    quantity: str
    name: str
    analytic: np.ndarray
    finite_difference: np.ndarray
    relative_error: float
    reason: str | None
    comparable: bool
    estimates: tuple = ()

    def agrees(self, rtol: float = 1e-6, atol: float = 1e-8) -> bool:
        """Whether the engine's value agrees with the differences at one step of the ladder, to
        ``rtol`` of the largest difference, or ``atol`` [the quantity's unit over the
        parameter's] where that is about 0. (In a chattering or near-grazing run no one step
        suits every case: a long one has the truncation error of large higher derivatives, a
        short one the integration's error over the step.)"""
        if not self.comparable or self.reason is not None:
            return True  # nothing to compare
        scale = float(np.max(np.abs(self.finite_difference), initial=0.0))
        return any(
            bool(np.max(np.abs(self.analytic - estimate), initial=0.0) <= rtol * scale + atol)
            for estimate in (self.finite_difference, *self.estimates)
        )


def _moved(args: dict, name: str, relative_step: float) -> tuple[dict, dict, float]:
    """simulate()'s arguments with ``name`` moved by -h and +h, and h (relative to its value), by
    the objects' own constructors, as the calibration moves them."""
    from ..calibration import _value, _with

    if name.startswith("initial."):
        raise ValueError("compare_with_differences: initial.* is checked through its closed forms")
    value = _value(args, name)
    h = relative_step * max(abs(value), 1e-3)
    return _with(args, [name], [value - h]), _with(args, [name], [value + h]), h


def _differences(args: dict, name: str, relative_step: float, response: Any, quantities: Sequence[str]):
    """Richardson-extrapolated central differences of ``quantities`` at one step (None for a
    quantity whose four runs do not all have the response's events)."""
    lo_args, hi_args, h = _moved(args, name, relative_step)
    near_lo, near_hi, _ = _moved(args, name, relative_step / 2)
    runs = [simulate(**a) for a in (lo_args, hi_args, near_lo, near_hi)]
    same_events = all(
        len(run.events) == len(response.events)
        and all(a.kind == b.kind for a, b in zip(run.events, response.events))
        and run.overturned == response.overturned
        for run in runs
    )
    out: dict[str, np.ndarray | None] = {}
    for quantity in quantities:
        if not same_events:
            out[quantity] = None
            continue
        if quantity == "events.t":
            values = [np.array([e.t for e in run.events]) for run in runs]
        else:
            values = [np.atleast_1d(_SCALARS[quantity](run)).astype(float) for run in runs]
        wide, narrow = (values[1] - values[0]) / (2 * h), (values[3] - values[2]) / h
        out[quantity] = (4 * narrow - wide) / 3  # O(h^4)
    return out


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
    relative_steps: Sequence[float] = (1e-3, 1e-4, 1e-5, 1e-6),
) -> list[Comparison]:
    """The engine's sensitivities of ``quantities`` to ``names`` against central differences of
    plain runs, one :class:`Comparison` per quantity and name. The differences are taken at each
    of ``relative_steps`` and the one kept that agrees best with the next smaller step's (a
    near-grazing impact makes the higher derivatives large, so a step that suits one case is too
    long for another, and a shorter one is dominated by the integration's error)."""
    args = dict(
        structure=structure, excitation=excitation, t_end=t_end, impact=impact, options=options, initial=initial
    )
    response = simulate(**args, sensitivities=list(names))
    out = []
    for name in names:
        ladder = [_differences(args, name, step, response, quantities) for step in relative_steps]
        for quantity in quantities:
            analytic = np.atleast_1d(np.asarray(response.sensitivity(quantity, name), dtype=float))
            reason = response.sensitivity_reason(quantity, name)
            estimates = [found[quantity] for found in ladder]
            fd = np.full(len(analytic), math.nan)
            usable = [e for e in estimates if e is not None and len(e) == len(analytic) and np.all(np.isfinite(e))]
            if len(usable) == 1:
                fd = usable[0]
            elif usable:
                gaps = [float(np.max(np.abs(a - b), initial=0.0)) for a, b in itertools.pairwise(usable)]
                fd = usable[int(np.argmin(gaps)) + 1]  # the shorter step of the pair that agrees best
            comparable = len(usable) > 0
            scale = float(np.max(np.abs(fd), initial=0.0)) if comparable else 0.0
            error = (
                float(np.max(np.abs(analytic - fd), initial=0.0)) / max(scale, 1e-300)
                if comparable and reason is None and len(fd)
                else math.nan
            )
            out.append(Comparison(quantity, name, analytic, fd, error, reason, comparable, tuple(usable)))
    return out


@dataclass
class Case:
    """One random case of the finite-difference check: simulate()'s arguments and the names."""

    label: str
    args: dict
    names: tuple


def random_case(rng: np.random.Generator) -> Case:
    """A random, non-trivial case: a rigid block (either kind), the flexible structure or a tower
    of two masses, under an M&P wavelet, a sine pulse or a short synthetic record, with the rigid
    or the restitution law, and the names that apply."""
    from ..excitations import CosinePulse, GroundAcceleration, MPWavelet, RectangularPulse, SinePulse
    from ..multimass import MultiMassStructure
    from ..options import IntegratorOptions
    from ..structures import FlexibleStructure, RigidBlock

    g = 9.81
    p = float(rng.uniform(1.0, 3.0))
    alpha = float(rng.uniform(0.1, 0.3))
    model = str(rng.choice(["point-mass", "rectangular", "flexible", "tower"]))
    if model in ("point-mass", "rectangular"):
        structure: Any = RigidBlock.from_dimensionless(p, alpha, kind=model)
        names = ["H", "B"]
    elif model == "flexible":
        structure = FlexibleStructure.from_dimensionless(
            p, alpha, float(rng.uniform(3.0, 15.0)), float(rng.uniform(0.02, 0.1))
        )
        names = ["B", "omega_n", "zeta"]
    else:
        base = FlexibleStructure.from_dimensionless(p, alpha, 6.0, 0.05)
        h = base.H
        structure = MultiMassStructure(
            B=base.B, heights=(0.5 * h, h), masses=(1.0, 1.0), stiffnesses=(4e3 * h, 2e3 * h), zeta=0.05
        )
        names = ["B", "stiffnesses[0]"]
    kind = str(rng.choice(["wavelet", "sine", "cosine", "rectangular", "record"]))
    level = float(rng.uniform(1.2, 4.0)) * g * math.tan(alpha)  # above the uplift threshold
    if kind == "wavelet":
        omega = float(rng.uniform(1.0, 3.0)) * p
        gamma = float(rng.uniform(1.5, 3.0))
        excitation: Any = MPWavelet(
            A=level / omega, omega=omega, gamma=gamma, phi=float(rng.uniform(-1, 1)), t0=2 * math.pi * gamma / omega
        )
        names += ["excitation.A", "excitation.omega", "excitation.phi"]
    elif kind in ("sine", "cosine"):
        pulse = SinePulse if kind == "sine" else CosinePulse
        excitation = pulse(amplitude=level, omega=float(rng.uniform(1.0, 3.0)) * p)
        names += ["excitation.amplitude", "excitation.omega"]
    elif kind == "rectangular":
        excitation = RectangularPulse(amplitude=level, duration=float(rng.uniform(0.5, 2.0)) / p)
        names += ["excitation.amplitude", "excitation.duration"]
    else:
        t = np.arange(0.0, 4.0, 0.01)
        freqs = rng.uniform(0.5, 3.0, 3) * p
        phases = rng.uniform(0, 2 * math.pi, 3)
        a = np.sin(np.pi * t / 4.0) ** 2 * sum(np.sin(f * t + ph) for f, ph in zip(freqs, phases)) / 3
        excitation = GroundAcceleration(t, level * a / max(np.abs(a).max(), 1e-12), name="synthetic")
        names += ["excitation.scale"]
    law: Any = "rigid"
    if rng.random() < 0.5:
        law = ImpactLaw("restitution", float(rng.uniform(0.7, 0.95)))
        names.append("restitution")
    args = dict(
        structure=structure,
        excitation=excitation,
        t_end=float(rng.uniform(4.0, 8.0)),
        impact=law,
        options=IntegratorOptions(rtol=1e-12),
        initial=None,
    )
    return Case(f"{model} under a {kind}, {law if isinstance(law, str) else law.name}", args, tuple(names))

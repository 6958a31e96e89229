"""Equivalent models of a multi-mass rocking structure, beside the full model (docs:
*Equivalent models*).

From the full-contact modes of a :class:`~rocking.multimass.MultiMassStructure` (mass-normalised
shapes phi_j, Phi^T M Phi = I), with the participation factor Gamma_j = phi_j^T M 1 [sqrt(kg)]:

* the **coupled rocking oscillator of the first mode**: the paper's single-mass flexible rocking
  structure (a :class:`~rocking.structures.FlexibleStructure`) with the first mode's frequency
  omega_1 and damping ratio zeta_1, its effective mass M_1 = Gamma_1^2 [kg], its effective
  height h_1 = sum m_i phi_i1 h_i / sum m_i phi_i1 [m] (the height at which M_1 gives the first
  mode's base shear and overturning moment in full contact), and the effective base
  half-width B_1 = B h_1 / h_c [m] (h_c = sum m_i h_i / M), which keeps the slenderness
  atan(B / h_c) of the whole structure (so a nearly rigid structure and its oscillator uplift
  at the same ground acceleration, g tan(alpha), as every mode then moves with the ground;
  with the base's own B the oscillator would be slenderer). It carries the rocking: theta of the equivalent model is its theta;
* **uncoupled linear oscillators for the higher modes** j >= 2 (omega_j, zeta_j, effective mass
  M_j = Gamma_j^2), driven by the ground acceleration alone: they never rock.

Responses of the equivalent model, on the full model's output grid: the rocking angle of the
rocking oscillator; the base shear M_1 V_1 + sum_j M_j (omega_j^2 D_j + 2 zeta_j omega_j D_j')
with V_1 the rocking oscillator's base shear per unit mass and D_j the linear oscillators'
displacements; the top mass's relative displacement u_n = phi_n1 Gamma_1 u + sum_j phi_nj
Gamma_j D_j (u the rocking oscillator's) and its absolute acceleration: the first mode's part
placed at the top mass's height h_n on the rocking base (rocking.resultants.mass_accelerations)
plus sum_j phi_nj Gamma_j D_j''. In full contact all of this is the exact modal superposition
of the linear shear building; the model is approximate only while rocking.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import ArrayLike

from .impact import ImpactLaw
from .multimass import MultiMassStructure
from .options import IntegratorOptions
from .resultants import mass_accelerations
from .structures import FlexibleStructure, LinearOscillator

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

    from .excitations import Excitation
    from .records import Record
    from .simulate import Response

__all__ = ["EquivalentModel", "EquivalentComparison", "equivalent_model", "compare_equivalent"]


@dataclass(frozen=True)
class EquivalentModel:
    """The equivalent model of a multi-mass structure (see the module docstring).

    structure : the full model
    rocking : the first mode's coupled rocking oscillator
    higher : the linear oscillators of modes 2..n
    effective_masses : M_j = Gamma_j^2 of every mode [kg] (summing to the total mass)
    effective_height : h_1 of the first mode [m]
    effective_half_width : B_1 = B h_1 / h_c of the rocking oscillator [m]
    participation : Gamma_j = phi_j^T M 1 of every mode [sqrt(kg)]
    top_shape : phi_nj, the top mass's entry of every mass-normalised mode shape [1/sqrt(kg)]
    """

    structure: MultiMassStructure
    rocking: FlexibleStructure
    higher: tuple
    effective_masses: np.ndarray
    effective_height: float
    effective_half_width: float
    participation: np.ndarray
    top_shape: np.ndarray


def effective_modal_masses(structure: MultiMassStructure) -> np.ndarray:
    """M_j = Gamma_j^2, Gamma_j = phi_j^T M 1, of every full-contact mode [kg]."""
    gamma = structure.mode_shapes.T @ np.array(structure.masses)
    return gamma**2


def equivalent_model(structure: MultiMassStructure) -> EquivalentModel:
    """The :class:`EquivalentModel` of ``structure`` (a MultiMassStructure)."""
    if not isinstance(structure, MultiMassStructure):
        raise ValueError(f"the equivalent model is built from a MultiMassStructure, got {type(structure).__name__}")
    masses, heights = np.array(structure.masses), np.array(structure.heights)
    # a MultiMassStructure holds one damping ratio per mode once made
    shapes, omegas, zetas = structure.mode_shapes, structure.modal_frequencies, cast(tuple, structure.zeta)
    gamma = shapes.T @ masses
    first = shapes[:, 0]
    h_eff = float((masses * first) @ heights / (masses @ first))  # the first mode has one sign
    b_eff = structure.B * h_eff / structure.centroid_height  # the whole structure's slenderness
    rocker = FlexibleStructure(H=h_eff, B=b_eff, omega_n=float(omegas[0]), zeta=zetas[0], g=structure.g)
    higher = tuple(LinearOscillator(omega_n=float(w), zeta=z, g=structure.g) for w, z in zip(omegas[1:], zetas[1:]))
    return EquivalentModel(structure, rocker, higher, gamma**2, h_eff, b_eff, gamma, shapes[-1, :].copy())


@dataclass
class EquivalentComparison:
    """The full and the equivalent model under one excitation and law, on one time grid.

    t : time [s]
    theta_full, theta_equivalent : rocking angle [rad]
    base_shear_full, base_shear_equivalent : base shear [N]
    top_acceleration_full, top_acceleration_equivalent : horizontal absolute acceleration of the
        top mass [m/s^2]
    top_displacement_full, top_displacement_equivalent : u of the top mass [m]
    full, rocking, higher : the Responses of the full model, of the rocking oscillator and of
        each higher mode's linear oscillator
    model : the EquivalentModel
    """

    t: np.ndarray
    theta_full: np.ndarray
    theta_equivalent: np.ndarray
    base_shear_full: np.ndarray
    base_shear_equivalent: np.ndarray
    top_acceleration_full: np.ndarray
    top_acceleration_equivalent: np.ndarray
    top_displacement_full: np.ndarray
    top_displacement_equivalent: np.ndarray
    full: Response
    rocking: Response
    higher: list[Response]
    model: EquivalentModel

    def peaks(self) -> dict:
        """Peak absolute values of each response, full and equivalent, and their ratio
        (equivalent over full) [units of each response; the ratio -]."""
        out = {}
        for name in ("theta", "base_shear", "top_acceleration", "top_displacement"):
            full = float(np.abs(getattr(self, f"{name}_full")).max())
            equivalent = float(np.abs(getattr(self, f"{name}_equivalent")).max())
            out[name] = {"full": full, "equivalent": equivalent, "ratio": equivalent / full if full > 0 else math.nan}
        return out

    def to_dataset(self) -> xr.Dataset:
        """The histories as an xarray Dataset with a ``model`` dimension ("full", "equivalent"):
        theta [rad], base_shear [N], top_acceleration [m/s^2], top_displacement [m] against t [s]."""
        import xarray as xr

        variables = {
            "theta": ("rad", "rocking angle"),
            "base_shear": ("N", "base shear"),
            "top_acceleration": ("m/s^2", "horizontal absolute acceleration of the top mass"),
            "top_displacement": ("m", "deformation u of the top mass"),
        }
        data = {
            name: (
                ("model", "t"),
                np.vstack([getattr(self, f"{name}_full"), getattr(self, f"{name}_equivalent")]),
                {"units": unit, "long_name": long_name},
            )
            for name, (unit, long_name) in variables.items()
        }
        m = self.model
        attrs = {
            "title": "full and equivalent model of a multi-mass rocking structure",
            "structure": repr(m.structure),
            "excitation": repr(self.full.excitation),
            "impact_law": self.full.impact_law,
            "rocking_oscillator": repr(m.rocking),
            "effective_masses": np.asarray(m.effective_masses),
            "effective_masses_units": "kg",
            "effective_height": m.effective_height,
            "effective_height_units": "m",
            "effective_half_width": m.effective_half_width,
            "effective_half_width_units": "m",
        }
        if self.full.vertical is not None:  # and where both runs ended by it
            attrs["vertical"] = repr(self.full.vertical)
            attrs["t_free_flight"] = float(self.full.t_free_flight)
            attrs["t_free_flight_units"] = "s"
        coords = {"t": ("t", self.t, {"units": "s", "long_name": "time"}), "model": ["full", "equivalent"]}
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def plot(self, path: str | Path | None = None, title: str | None = None) -> Figure:
        """theta/alpha, base shear over M g and top acceleration over g against t, full and
        equivalent, with the ground acceleration on top; saved to ``path`` if given. Returns
        the matplotlib figure."""
        from .plots.base import panel_letters, subplots

        s = self.model.structure
        g, weight = s.g, s.total_mass * s.g
        fig, axes = subplots(4, 1, figsize=(7.0, 8.0), sharex=True, squeeze=False)
        axes = axes[:, 0]
        axes[0].plot(self.t, self.full.ground_acceleration / g, color="0.3", lw=0.7)
        axes[0].set_ylabel(r"$\ddot u_g$ [g]")
        axes[0].set_title("ground acceleration", fontsize=9)
        rows = (
            (r"$\theta/\alpha$ [-]", "rotation", self.theta_full / s.alpha, self.theta_equivalent / s.alpha),
            (r"$V/(Mg)$ [-]", "base shear", self.base_shear_full / weight, self.base_shear_equivalent / weight),
            (
                r"$\ddot X_n$ [g]",
                "acceleration of the top mass",
                self.top_acceleration_full / g,
                self.top_acceleration_equivalent / g,
            ),
        )
        for ax, (label, what, full, equivalent) in zip(axes[1:], rows):
            ax.plot(self.t, full, color="C0", lw=1.0, label="full model")
            ax.plot(self.t, equivalent, color="C1", lw=1.0, ls="--", label="equivalent model")
            ax.axhline(0, color="0.6", lw=0.5)
            ax.set_ylabel(label)
            ax.set_title(what, fontsize=9)
        axes[1].legend(loc="upper right", fontsize=8)
        axes[-1].set_xlabel(r"$t$ [s]")
        panel_letters(axes)
        fig.suptitle(title or f"{s.n_masses}-mass structure: full and equivalent model", fontsize=10)
        if path is not None:
            fig.savefig(path)
        return fig


def compare_equivalent(
    structure: MultiMassStructure,
    excitation: Excitation | Record,
    *,
    t_end: float | None = None,
    impact: ImpactLaw | str = "rigid",
    options: IntegratorOptions | None = None,
    t_eval: ArrayLike | None = None,
    vertical: Excitation | Record | None = None,
) -> EquivalentComparison:
    """Simulate ``structure`` and its equivalent model under the same excitation and impact law.

    Parameters
    ----------
    structure : MultiMassStructure
        The full model.
    excitation : Excitation or Record
        The ground motion, as for :func:`rocking.simulate`.
    t_end : float, optional
        End time [s], as for :func:`rocking.simulate`.
    impact : ImpactLaw or str
        The impact law of both models.
    options : IntegratorOptions, optional
        The integration of every run.
    t_eval : array_like, optional
        Output times of the full model [s] (the equivalent model runs on the same grid).
    vertical : Excitation or Record, optional
        The vertical ground acceleration [m/s^2], upwards, as for :func:`rocking.simulate`: the
        full model and the rocking oscillator run under it; the higher modes' linear oscillators
        do not feel it (gravity does not enter a shear building's lateral motion in full contact).
        Where the ground falls faster than g both rocking runs end, as they do alone.

    Returns
    -------
    EquivalentComparison, on the full model's output grid, up to the end of the shorter history
    (a model that overturns ends there; ``full.overturned`` and ``rocking.overturned`` say which).
    """
    from .simulate import simulate

    model = equivalent_model(structure)
    # both models start at rest: an initial state of the full model has no one counterpart in the
    # modal oscillators
    full = simulate(
        structure, excitation, t_end=t_end, impact=impact, options=options, t_eval=t_eval, vertical=vertical
    )
    t_out, t_last = full.t, float(full.t[-1])
    rocker = simulate(
        model.rocking, excitation, impact=impact, t_eval=t_out, t_end=t_last, options=options, vertical=vertical
    )
    higher = [
        simulate(oscillator, excitation, t_eval=t_out, t_end=t_last, options=options) for oscillator in model.higher
    ]
    n = min(len(full.t), len(rocker.t))  # a run that overturns ends there: compare up to it
    gamma, phi_top, masses = model.participation, model.top_shape, model.effective_masses
    res = rocker.resultants
    base_shear = masses[0] * rocker.base_shear[:n]
    # the first mode's part of the top mass: u_n = phi_n1 Gamma_1 u at h_n on the rocking base
    factor = phi_top[0] * gamma[0]
    top_u = factor * rocker.u[:n]
    top_acc, _ = mass_accelerations(
        top_u,
        factor * rocker.u_dot[:n],
        factor * res.u_ddot[0, :n],
        rocker.theta[:n],
        rocker.theta_dot[:n],
        res.theta_ddot[:n],
        rocker.phase[:n].astype(float),
        structure.B,
        structure.heights[-1],
        rocker.ground_acceleration[:n],
    )
    for j, r in enumerate(higher, start=1):
        oscillator = model.higher[j - 1]
        base_shear = base_shear + masses[j] * (
            oscillator.omega_n**2 * r.u[:n] + 2 * oscillator.zeta * oscillator.omega_n * r.u_dot[:n]
        )
        top_u = top_u + phi_top[j] * gamma[j] * r.u[:n]
        top_acc = top_acc + phi_top[j] * gamma[j] * r.resultants.u_ddot[0, :n]
    return EquivalentComparison(
        t=full.t[:n],
        theta_full=full.theta[:n],
        theta_equivalent=rocker.theta[:n],
        base_shear_full=full.base_shear[:n],
        base_shear_equivalent=base_shear,
        top_acceleration_full=full.top_acceleration[:n],
        top_acceleration_equivalent=top_acc,
        top_displacement_full=np.atleast_2d(full.u)[-1, :n],
        top_displacement_equivalent=top_u,
        full=full,
        rocking=rocker,
        higher=higher,
        model=model,
    )

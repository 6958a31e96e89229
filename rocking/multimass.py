"""Multi-mass flexible rocking structures (docs: *Model and derivation*, model.md section 10).

n point masses on an axially rigid, laterally flexible shear-type strut over a rigid base;
derive/multimass.py derives the model from its Lagrangian and generated/ holds it for the
numbers of masses in ``MULTI_MASS_COUNTS`` (one mass is the paper's FlexibleStructure); more
masses, up to ``rocking.ondemand.MAX_MASSES``, run on a model derived and compiled on their
first use and cached (:mod:`rocking.ondemand`).
The engine integrates it dimensionless: tau = p t with p of the rigid body of the same
point masses, lengths over that body's half diagonal R, masses over the total mass M.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._engine.terms import ModelTerms
from .constants import DEFAULT_ZETA, G
from .structures import PointMasses, _damping, _no_parameters_to_name, _positive, _representable, _slenderness, is_real

__all__ = ["MultiMassStructure", "MULTI_MASS_COUNTS"]

#: The numbers of masses generated/ holds (derive.catalogue.MULTI_MASS_COUNTS; one mass: FlexibleStructure);
#: others run on a model generated on demand (rocking.ondemand).
MULTI_MASS_COUNTS = (1, 2, 3, 4)


def _sequence(name, values, what):
    try:
        values = tuple(values)
    except TypeError:
        raise ValueError(f"{what}: {name} must be a sequence of numbers, got {values!r}") from None
    return tuple(_positive(f"{name}[{i}]", v, what) for i, v in enumerate(values))


@dataclass(frozen=True)
class MultiMassStructure:
    """n point masses on a flexible shear-type strut over a rocking rigid base.

    Parameters
    ----------
    B : float
        Half width of the rigid base [m].
    heights : sequence of float
        Heights h_1 < ... < h_n of the masses above the base [m].
    masses : sequence of float
        The masses m_1..m_n [kg].
    stiffnesses : sequence of float
        k_1 joins mass 1 to the base, k_i mass i to mass i-1 [N/m].
    zeta : float or sequence of float
        Classical damping ratio of every mode, or one ratio per mode [-].
    g : float
        Gravitational acceleration [m/s^2].

    Notes
    -----
    Each mass translates by u_i perpendicular to the strut, in the base's frame, exactly as
    the paper's single mass does. generated/ holds the models of 1 to 4 masses; 5 up to
    ``rocking.ondemand.MAX_MASSES`` (7, the engine's array sizes) run on a model derived and
    compiled on first use and cached (:mod:`rocking.ondemand`); more is a ValueError.
    """

    B: float
    heights: tuple
    masses: tuple
    stiffnesses: tuple
    zeta: Any = DEFAULT_ZETA  # a ratio or one per mode; one per mode once made
    g: float = G

    def __post_init__(self):
        what = "MultiMassStructure"
        object.__setattr__(self, "B", _positive("B", self.B, what))
        object.__setattr__(self, "g", _positive("g", self.g, what))
        for name in ("heights", "masses", "stiffnesses"):
            object.__setattr__(self, name, _sequence(name, getattr(self, name), what))
        n = len(self.masses)
        if n not in MULTI_MASS_COUNTS:
            from .ondemand import check_count

            check_count(n, what)  # more masses than the engine's arrays hold: a ValueError saying why
        if len(self.heights) != n or len(self.stiffnesses) != n:
            raise ValueError(
                f"{what}: heights, masses and stiffnesses need one entry per mass, got "
                f"{len(self.heights)}, {n} and {len(self.stiffnesses)}"
            )
        if any(b <= a for a, b in zip(self.heights, self.heights[1:])):
            raise ValueError(f"{what}: heights must increase from the lowest mass up, got {self.heights}")
        if is_real(self.zeta):
            zetas = (self.zeta,) * n
        else:
            try:
                zetas = tuple(self.zeta)
            except TypeError:
                raise ValueError(f"{what}: zeta must be a number or one number per mode, got {self.zeta!r}") from None
            if len(zetas) != n:
                raise ValueError(f"{what}: zeta needs one ratio per mode ({n}), got {len(zetas)}")
        object.__setattr__(self, "zeta", tuple(_damping(z, what) for z in zetas))
        _representable(self.R, self.p, what)
        # the modes' w^2 in the round-off of the largest: a storey without stiffness does not stand
        m_half = 1 / np.sqrt(np.array(self.masses))
        w2 = np.linalg.eigvalsh(m_half[:, None] * self.stiffness_matrix * m_half[None, :])
        if not (np.all(np.isfinite(w2)) and w2[0] > 1e-12 * w2[-1] and w2[0] / self.p**2 > 1e-12):
            raise ValueError(
                f"{what}: the stiffnesses {self.stiffnesses} N/m give a first natural frequency of "
                f"{math.sqrt(max(float(w2[0]), 0.0)):.6g} rad/s, no stable full contact (a storey that does "
                "not hold its masses); give each storey a physical stiffness"
            )

    @classmethod
    def from_dimensionless(
        cls,
        p: float,
        alpha: float,
        mass_ratios: Sequence[float],
        height_ratios: Sequence[float],
        stiffness_ratios: Sequence[float],
        zeta: float | Sequence[float],
        g: float = G,
        total_mass: float = 1.0,
    ) -> MultiMassStructure:
        """The structure of the dimensionless groups: frequency parameter p [rad/s] of the rigid
        body, slenderness alpha [rad] of the centroid, m_i/M [-] (summing to 1), h_i/h_c [-]
        (with sum m_i h_i / (M h_c) = 1), k_i/(M p^2) [-] and the damping ratios [-];
        total_mass M [kg] (the dimensionless response does not depend on it)."""
        what = "MultiMassStructure.from_dimensionless"
        p, total_mass = _positive("p", p, what), _positive("total_mass", total_mass, what)
        alpha = _slenderness(alpha, what)
        mu = np.array(_sequence("mass_ratios", mass_ratios, what))
        eta = np.array(_sequence("height_ratios", height_ratios, what))
        kappa = np.array(_sequence("stiffness_ratios", stiffness_ratios, what))
        if not (len(mu) == len(eta) == len(kappa)):
            raise ValueError(f"{what}: the mass, height and stiffness ratios need one entry per mass")
        if abs(mu.sum() - 1) > 1e-9 or abs(mu @ eta - 1) > 1e-9:
            raise ValueError(
                f"{what}: the mass ratios must sum to 1 and sum(m_i h_i)/(M h_c) to 1, got "
                f"{mu.sum():.12g} and {mu @ eta:.12g}"
            )
        J = float(mu @ (eta**2 * math.cos(alpha) ** 2 + math.sin(alpha) ** 2))
        R = _positive("g", g, what) / p / p / J  # p^2 = g M R / I_O = g / (J R)
        return cls(
            R * math.sin(alpha),
            tuple(eta * R * math.cos(alpha)),
            tuple(mu * total_mass),
            tuple(kappa * total_mass * p * p),
            zeta,
            g,
        )

    @property
    def n_masses(self) -> int:
        """Number of masses [-]."""
        return len(self.masses)

    @property
    def total_mass(self) -> float:
        """M = sum m_i [kg]."""
        return math.fsum(self.masses)

    @property
    def centroid_height(self) -> float:
        """h_c = sum m_i h_i / M [m]."""
        return math.fsum(m * h for m, h in zip(self.masses, self.heights)) / self.total_mass

    @property
    def alpha(self) -> float:
        """Slenderness atan(B / h_c) of the rigid body of the same masses [rad]."""
        return math.atan2(self.B, self.centroid_height)

    @property
    def R(self) -> float:
        """Half diagonal sqrt(B^2 + h_c^2) of the rigid body's centroid: the length scale [m]."""
        return math.hypot(self.B, self.centroid_height)

    @property
    def rotational_inertia(self) -> float:
        """I_O = sum m_i (h_i^2 + B^2) about a base corner [kg m^2]."""
        return math.fsum(m * (h * h + self.B**2) for m, h in zip(self.masses, self.heights))

    @property
    def p(self) -> float:
        """Frequency parameter sqrt(g M R / I_O) of the rigid body of the same masses [rad/s]."""
        return math.sqrt(self.g * self.total_mass * self.R / self.rotational_inertia)

    @property
    def mass_matrix(self) -> np.ndarray:
        """diag(m_i) [kg]."""
        return np.diag(self.masses)

    @property
    def stiffness_matrix(self) -> np.ndarray:
        """The shear-building stiffness matrix K [N/m]."""
        k, n = self.stiffnesses, self.n_masses
        K = np.zeros((n, n))
        for i in range(n):
            K[i, i] += k[i]
            if i + 1 < n:
                K[i, i] += k[i + 1]
                K[i, i + 1] = K[i + 1, i] = -k[i + 1]
        return K

    def _modes(self):
        # K phi = w^2 M phi with M diagonal: symmetric form M^-1/2 K M^-1/2
        m_half = 1 / np.sqrt(np.array(self.masses))
        w2, v = np.linalg.eigh(m_half[:, None] * self.stiffness_matrix * m_half[None, :])
        shapes = m_half[:, None] * v  # mass-normalised: shapes.T M shapes = I
        shapes *= np.sign(shapes[-1, :])  # the top mass moves positively in every mode
        return np.sqrt(w2), shapes

    @property
    def modal_frequencies(self) -> np.ndarray:
        """Natural frequencies omega_j in full contact, ascending [rad/s]."""
        return self._modes()[0]

    @property
    def mode_shapes(self) -> np.ndarray:
        """Mode shapes in full contact, one column per mode, mass-normalised
        (Phi^T M Phi = I, units 1/sqrt(kg)), the top mass positive."""
        return self._modes()[1]

    @property
    def damping_matrix(self) -> np.ndarray:
        """Classical damping C = M Phi diag(2 zeta_j omega_j) Phi^T M [N s/m]."""
        w, phi = self._modes()
        M = self.mass_matrix
        return M @ phi @ np.diag(2 * np.array(self.zeta) * w) @ phi.T @ M

    @property
    def modal_frequencies_over_p(self) -> np.ndarray:
        """omega_j / p [-]."""
        return self.modal_frequencies / self.p

    @property
    def dimensionless_groups(self) -> dict[str, Any]:
        """The similitude groups: alpha [rad], m_i/M, h_i/h_c, k_i/(M p^2), omega_j/p, zeta_j [-]."""
        M, p = self.total_mass, self.p
        return {
            "alpha": self.alpha,
            "mass_ratios": tuple(m / M for m in self.masses),
            "height_ratios": tuple(h / self.centroid_height for h in self.heights),
            "stiffness_ratios": tuple(k / (M * p * p) for k in self.stiffnesses),
            "frequency_ratios": tuple(self.modal_frequencies_over_p.tolist()),
            "zeta": self.zeta,
        }

    def model_params(self) -> tuple[float, ...]:
        """The dimensionless parameters of the model table, in its order (derive.multimass)."""
        if self.n_masses == 1:
            return (self.alpha, self.modal_frequencies_over_p[0], self.zeta[0])
        M, p, n = self.total_mass, self.p, self.n_masses
        groups = self.dimensionless_groups
        C = self.damping_matrix / (M * p)
        upper = tuple(float(C[i, j]) for i in range(n) for j in range(i, n))
        return (self.alpha, *groups["mass_ratios"], *groups["height_ratios"], *groups["stiffness_ratios"], *upper)

    @property
    def model_name(self) -> str:
        """The engine's model table of this structure."""
        return "flexible" if self.n_masses == 1 else f"multi_mass_{self.n_masses}"

    @property
    def generated_on_demand(self) -> bool:
        """Whether its model is not in generated/ but derived on its first use (rocking.ondemand) [bool]."""
        return self.n_masses not in MULTI_MASS_COUNTS

    def with_first_frequency(
        self, omega_n: float, *, stiffness: object = None, damping: object = None
    ) -> MultiMassStructure:
        """This tower with every stiffness scaled by one factor so that its first modal frequency
        is ``omega_n`` [rad/s]; geometry, masses, the distribution of stiffness and the modal
        damping ratios are kept (rocking.spectra.structure_spectrum). ``stiffness`` and
        ``damping`` name a user model's parameters to scale: not for a tower."""
        _no_parameters_to_name(stiffness, damping)
        scale = (float(omega_n) / float(self.modal_frequencies[0])) ** 2
        return dataclasses.replace(self, stiffnesses=tuple(k * scale for k in self.stiffnesses))

    def first_mode_damping_ratio(self) -> float:
        """The damping ratio of the first mode in full contact [-]."""
        return float(self.zeta[0])

    def point_masses(self) -> PointMasses:
        """Its masses [kg] at their heights [m] on the base of half width B [m]."""
        return PointMasses(np.array(self.masses), np.array(self.heights), self.B, False)

    def model_terms(self) -> ModelTerms:
        """The tower as the engine sees it: its multi-mass table (the ``flexible`` one for one
        mass) with :meth:`model_params`, tau = p t, lengths over R [m], energies over M R^2 p^2
        (derive/multimass.py); a tower of more masses than generated/ holds runs on the model
        derived on demand, with its own engine build."""
        if self.generated_on_demand:
            from .ondemand import model

            built = model(self.n_masses)
            return ModelTerms(
                self.model_name,
                self.model_params(),
                self.p,
                self.R,
                self.R**2 * self.p**2,
                table=built.table,
                source=built.source,
                rocking_alpha=self.alpha,
                label="multi-mass",
            )
        energy_scale = self.R**2 * self.p**2 if self.n_masses > 1 else None
        return ModelTerms(self.model_name, self.model_params(), self.p, self.R, energy_scale)

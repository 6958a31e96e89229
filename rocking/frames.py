"""The rocking frame of Makris & Vassiliou (2013): rigid columns that rock on their own corners
under a cap beam (docs: *Model and derivation*, mechanisms with several pivots).

The frame is a catalogue definition (``rocking.derive.catalogue.rocking_frame_definition``): a
mechanism of n column parts, each rocking on the corners of its own base, linked by the cap
beam they carry at their top corners opposite the pivot. ``rocking.derive.user`` derives it like
any model (the `rigid` law projects the momentum on the velocity field of rocking on the new
corners) and it runs as a user-defined model generated on its first use and cached
(:func:`rocking.usermodel.catalogue_model`).

Its closed forms, derived in docs/model.md and checked against the derivation by the tests: with
gamma = m_b / (n m), R = sqrt(B^2 + H^2) and p = sqrt(3 g / (4 R)) of one column, the frame rocks
as a rectangular block of the same alpha = atan(B/H) with p_hat = p sqrt((1 + 2 gamma) /
(1 + 3 gamma)), and its `rigid` impacts keep the ratio r_hat = (1 - 1.5 sin^2 alpha +
3 gamma cos 2 alpha) / (1 + 3 gamma) of theta'.
"""

from __future__ import annotations

import math

import numpy as np

from .constants import G
from .impact import ImpactLaw
from .structures import RigidBlock, _positive, is_real
from .usermodel import UserStructure, catalogue_model

__all__ = ["RockingFrame", "MAX_COLUMNS"]

#: The most columns a frame is derived for [-] (each is a part of the derivation; the motion
#: depends on n only through gamma = m_b / (n m)).
MAX_COLUMNS = 8


class RockingFrame(UserStructure):
    """A rocking frame: ``n_columns`` identical uniform columns 2H x 2B of mass ``column_mass``,
    free to rock on their bottom corners, under a rigid cap beam of mass ``beam_mass`` that rests
    on their tops without sliding (Makris & Vassiliou 2013).

    Parameters
    ----------
    H : float
        Half the height of a column [m].
    B : float
        Half the width of a column [m].
    column_mass : float
        The mass m of one column [kg].
    beam_mass : float
        The mass m_b of the cap beam [kg], >= 0.
    n_columns : int
        The number of columns n, 2 <= n <= :data:`MAX_COLUMNS` [-].
    g : float
        Gravitational acceleration [m/s^2].

    Its scales are those of the rigid mechanism (:class:`rocking.usermodel.UserStructure`): ``p``
    is the frame's frequency parameter p_hat [rad/s] and ``alpha`` atan(B/H) [rad]; ``R`` is the
    length scale R_col (1 + 2 gamma) / (1 + gamma) [m] with R_col = sqrt(B^2 + H^2), the arm of the
    frame's weight about the pivots.
    """

    def __init__(
        self, H: float, B: float, column_mass: float, beam_mass: float, n_columns: int = 2, g: float = G
    ) -> None:
        from .derive.catalogue import rocking_frame_definition

        what = "RockingFrame"
        self.H = _positive("H", H, what)
        self.B = _positive("B", B, what)
        self.column_mass = _positive("column_mass", column_mass, what)
        if not (is_real(beam_mass) and math.isfinite(beam_mass) and beam_mass >= 0):
            raise ValueError(f"{what}: beam_mass must be a finite number >= 0 [kg], got {beam_mass!r}")
        self.beam_mass = float(beam_mass)
        if isinstance(n_columns, np.integer):
            n_columns = int(n_columns)
        if not (isinstance(n_columns, int) and not isinstance(n_columns, bool)) or not 2 <= n_columns <= MAX_COLUMNS:
            raise ValueError(
                f"{what}: n_columns must be an integer from 2 to {MAX_COLUMNS}, got {n_columns!r} (the motion depends "
                "on n only through gamma = beam_mass / (n column_mass): a frame of more columns rocks as one of "
                f"{MAX_COLUMNS} with the beam's mass scaled to the same gamma)"
            )
        self.n_columns = n_columns
        model = catalogue_model(rocking_frame_definition(n_columns))
        super().__init__(model, {"H": self.H, "B": self.B, "m": self.column_mass, "m_b": self.beam_mass}, g)

    def __repr__(self) -> str:
        return (
            f"RockingFrame(H={self.H:g}, B={self.B:g}, column_mass={self.column_mass:g}, "
            f"beam_mass={self.beam_mass:g}, n_columns={self.n_columns}, g={self.g:g})"
        )

    @property
    def gamma(self) -> float:
        """The mass ratio m_b / (n m) of the beam to the columns [-]."""
        return self.beam_mass / (self.n_columns * self.column_mass)

    @property
    def equivalent_frequency_parameter(self) -> float:
        """p_hat = sqrt(3 g / (4 R_col)) sqrt((1 + 2 gamma) / (1 + 3 gamma)) [rad/s], in closed form."""
        gamma = self.gamma
        return math.sqrt(3 * self.g / (4 * math.hypot(self.B, self.H)) * (1 + 2 * gamma) / (1 + 3 * gamma))

    @property
    def equivalent_restitution(self) -> float:
        """r_hat = (1 - 1.5 sin^2 alpha + 3 gamma cos 2 alpha) / (1 + 3 gamma) [-], in closed form: the
        ratio theta'+ / theta'- of the frame's `rigid` impacts."""
        gamma, alpha = self.gamma, math.atan2(self.B, self.H)
        return (1 - 1.5 * math.sin(alpha) ** 2 + 3 * gamma * math.cos(2 * alpha)) / (1 + 3 * gamma)

    def equivalent_block(self) -> tuple[RigidBlock, ImpactLaw]:
        """The rectangular block that rocks as this frame under its `rigid` law, and the impact law
        that gives the frame's impacts: (RigidBlock of alpha = atan(B/H) and p_hat, the
        `restitution` law of r_hat) [SI]."""
        block = RigidBlock.from_dimensionless(
            self.equivalent_frequency_parameter, math.atan2(self.B, self.H), "rectangular", self.g
        )
        return block, ImpactLaw("restitution", self.equivalent_restitution)

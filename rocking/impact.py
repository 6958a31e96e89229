"""Impact laws: the map that takes the state across an impact (docs: *Impact laws*).

An :class:`ImpactLaw` is a value: it is checked once, when it is made, and every function that
takes a law (``impact=``) accepts either one or the law's name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .generated import models as _tables

__all__ = ["COEFFICIENT_LAWS", "IMPACT_LAWS", "LANDINGS", "ImpactLaw"]

#: The impact laws the derivation generates, by name (docs: *Impact laws*).
IMPACT_LAWS: tuple[str, ...] = tuple(_tables.LAWS)
#: The laws that take a coefficient (``restitution=r``): those whose derived map reads r.
COEFFICIENT_LAWS: tuple[str, ...] = tuple(_tables.COEFFICIENT_LAWS)
#: How an impact that ends in full contact (the end of a Zeno tail, an inadmissible post-impact
#: state) lands (docs: *Impact laws*, "Landing"): ``contact``, with the model's contact map (the
#: `sticking` velocities: the impulse stops the base alone, the masses keep their horizontal
#: velocity), or ``rest``, at rest relative to the ground (the structure rigid during the
#: impulse, as `rigid` assumes of every impact: the rigid law's own Zeno limit).
LANDINGS: tuple[str, ...] = ("contact", "rest")


@dataclass(frozen=True)
class ImpactLaw:
    """An impact law and its coefficient.

    Parameters
    ----------
    name : str
        One of :data:`IMPACT_LAWS`: ``rigid`` (perfectly inelastic, angular momentum about the
        new corner conserved), ``momentum`` (Housner's coefficient of the equivalent rigid
        body), ``sticking`` (the mass sticks, the base stops), ``restitution`` (the rotation
        rate times ``restitution``).
    restitution : float, optional
        The ratio of rotation rates after and before the impact, for the ``restitution`` law
        only [-], 0 <= r <= 1.
    landing : str
        One of :data:`LANDINGS`: how an impact that ends in full contact lands, ``contact``
        (default: the sticking velocities, which the paper's Table 2 SDMs support) or ``rest``
        (at rest relative to the ground; under `rigid`, the stiff structure then converges to
        Housner's block); not for a law that always ends in full contact (`sticking`).
    """

    name: str = "rigid"
    restitution: float | None = None
    landing: str = "contact"

    def __post_init__(self) -> None:
        if self.name not in IMPACT_LAWS:
            raise ValueError(f"impact law must be one of {IMPACT_LAWS}, got {self.name!r}")
        r = self.restitution
        if self.name in COEFFICIENT_LAWS:
            if not _is_real(r) or not 0.0 <= float(r) <= 1.0:  # type: ignore[arg-type]
                raise ValueError(
                    f"the `{self.name}` law needs restitution=r with 0 <= r <= 1 "
                    f"(the ratio of rotation rates), got {r!r}"
                )
            object.__setattr__(self, "restitution", float(r))  # type: ignore[arg-type]
        elif r is not None:
            takes = " and ".join(f"`{law}`" for law in COEFFICIENT_LAWS) or "no"
            plural = "laws" if len(COEFFICIENT_LAWS) != 1 else "law"
            raise ValueError(f"restitution=r is used by the {takes} {plural} only, not by {self.name!r}")
        if self.landing not in LANDINGS:
            raise ValueError(f"landing must be one of {LANDINGS}, got {self.landing!r}")

    @classmethod
    def of(cls, law: ImpactLaw | str) -> ImpactLaw:
        """``law`` as an ImpactLaw: an ImpactLaw as it is, a name as the law without a coefficient."""
        if isinstance(law, ImpactLaw):
            return law
        if isinstance(law, str):
            named = _NAMED.get(law)
            if named is None:  # made (and checked) once per name: a law is an immutable value
                named = _NAMED[law] = cls(law)
            return named
        raise ValueError(f"impact must be an ImpactLaw or one of {IMPACT_LAWS}, got {law!r}")

    @property
    def code(self) -> int:
        """The law's index in the generated tables [-]."""
        return IMPACT_LAWS.index(self.name)

    @property
    def coefficient(self) -> float:
        """The number the engine's impact map takes: r for a law of :data:`COEFFICIENT_LAWS`, else 0 [-]."""
        return 0.0 if self.restitution is None else self.restitution

    def __str__(self) -> str:
        text = self.name if self.restitution is None else f"{self.name} (r = {self.restitution:g})"
        return text if self.landing == "contact" else f"{text}, landing at rest"


#: The laws made by name through :meth:`ImpactLaw.of` (at most one per name in IMPACT_LAWS).
_NAMED: dict[str, ImpactLaw] = {}


def _is_real(value: object) -> bool:
    try:
        return not isinstance(value, bool) and math.isfinite(float(value))  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return False

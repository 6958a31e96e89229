"""User-defined planar rocking models, derived from their Lagrangians with the shipped pieces.

A user describes a structure on a massless rigid base of half-width B that rocks on its two
corners (x = +B and x = -B at the base's underside, y = 0): its generalised coordinates (the
rocking angle theta and the others, lengths or angles), the bodies it carries (point masses,
optionally with a moment of inertia) with their positions written in the base's frame, the
potential energy of its springs and a Rayleigh dissipation function (both in the base's
frame), and its parameters with their physical dimensions. :func:`derive` then builds, with the
same mechanics as ``derive/flexible.py`` and ``derive/multimass.py``:

* the kinetic and gravitational energy of each phase from the bodies (rocking on corner s:
  X = x_g + sB + (x - sB) cos(theta) + y sin(theta), Y = -(x - sB) sin(theta) + y cos(theta);
  full contact: X = x_g + x, Y = y), Lagrange's equations in mass-matrix form for rocking on
  either corner (s^2 = 1) and for full contact, checked against each other;
* the corner reactions in full contact (the Lagrange multiplier of the constraint that holds
  the other corner down) and the uplift guards, energies, powers, angular momenta;
* the four impact laws generalised from their assumptions (docs/impact-laws.md, "User-defined
  models"), with the energy change of each in closed form where its sign is known.

Mechanisms with several pivots (:class:`Part`): instead of the one base, rigid parts that each
rock on the corners of their own base, all by the one angle theta (rocking on side s, part k
turns about x = c_k + s b_k), linked by bodies they carry together (:class:`Carry`: a body that
translates with points of parts, which may depend on the pivot side, e.g. a cap beam on the
column tops opposite the pivots). The phases and the laws are derived for the mechanism: the
corner reactions become the generalised reaction of the lifting corners (its sign decides uplift),
and "the angular momentum about the new corner" of `rigid` and `momentum` becomes the moment of
momentum about every part's new corner, carried bodies counted at their new carrying points --
the projection of the momentum on the velocity field of rocking on the new corners, which the
impulses there do not change. The scales are those of the rigid mechanism: its weight's potential
is const + M g R cos(theta - s alpha) on either side, and I_O its generalised inertia at rest.
What is refused: parts not linked, carrying points that move apart, a part of zero width (a pin),
a body fixed to no part, a pivot-dependent place of a body that is not a carried one.

Dimensionless form: the units are the total mass M, the half diagonal R = sqrt(B^2 + h_c^2) of
the centroid h_c of the bodies at rest and 1/p with p^2 = g M R / I_O (I_O the moment of
inertia at rest about a corner, averaged over the two corners) -- the rigid body of the same
bodies, as for the multi-mass model. Because every expression is dimensionally homogeneous, the
dimensionless model is the dimensional one evaluated with each parameter over its scale
M^a R^b p^-c (from its declared dimension) and gravity g / (R p^2): no symbolic mapping is
needed, and two structures with the same groups give the same dimensionless response.
"""

from __future__ import annotations

import functools
import hashlib
import keyword
from dataclasses import dataclass, field

import sympy as sp

from . import symbols as S
from .builder import TableForm, write
from .mechanics import lagrange_equations, mass_matrix_form, reduce_pivot_sign, time_derivative
from .tables import Arg, FunctionSpec, Guard, ModelSpec

__all__ = [
    "Coordinate",
    "Parameter",
    "Body",
    "Part",
    "Carry",
    "PIVOT_SIDE",
    "RockingModel",
    "DerivedUserModel",
    "derive",
    "DIMENSIONS",
]

#: Named physical dimensions of a parameter: exponents of (mass, length, time).
DIMENSIONS = {
    "dimensionless": (0, 0, 0),
    "angle": (0, 0, 0),
    "mass": (1, 0, 0),
    "length": (0, 1, 0),
    "time": (0, 0, 1),
    "frequency": (0, 0, -1),
    "stiffness": (1, 0, -2),
    "damping": (1, 0, -1),
    "inertia": (1, 2, 0),
    "rotational_stiffness": (1, 2, -2),
    "rotational_damping": (1, 2, -1),
    "acceleration": (0, 1, -2),
    "force": (1, 1, -2),
}
#: Coordinate kinds: what their dimensionless state is (a length over R, an angle as it is).
COORDINATE_KINDS = ("rocking", "length", "angle")
#: Symbol names the derivation uses for itself.
RESERVED = {
    "theta",
    "th_d",
    "s",
    "a",
    "a_v",
    "r",
    "g",
    "x_g",
    "x_g_d",
    "theta_over",
    "clearance_ratio",
    "lam",
    # the generated functions' own names: input vectors, the casadi module
    "x",
    "params",
    "limits",
    "s_new",
    "tau",
    "ca",
    "theta_d_plus",
    "B_half_width",
}
#: The prefix of the common subexpressions in a user model's generated code (_cse0, _cse1, ...):
#: user names may not start with an underscore.
CSE_PREFIX = "_cse"

_xg, _xg_d = sp.symbols("x_g x_g_d", real=True)
#: Gravity [m/s^2]: the last parameter of every user model (the toolkit supplies it).
GRAVITY = sp.Symbol("g", positive=True)


@dataclass(frozen=True)
class Coordinate:
    """A generalised coordinate and its rate (SymPy symbols).

    ``kind``: "rocking" for the base's rotation theta [rad] (exactly one coordinate),
    "length" [m] or "angle" [rad] for the others. ``doc`` says what it is.
    """

    symbol: sp.Symbol
    kind: str
    rate: sp.Symbol = None
    doc: str = ""


@dataclass(frozen=True)
class Parameter:
    """A parameter (a SymPy symbol) with its physical dimension: a name of :data:`DIMENSIONS`
    or the exponents (mass, length, time), e.g. (1, 0, -2) for a stiffness [N/m]."""

    symbol: sp.Symbol
    dimension: object
    doc: str = ""

    @property
    def exponents(self) -> tuple[int, int, int]:
        """(mass, length, time) exponents of the dimension [-]."""
        if isinstance(self.dimension, str):
            return DIMENSIONS[self.dimension]
        mass, length, time = (int(v) for v in self.dimension)  # type: ignore[attr-defined]  # checked by validate()
        return mass, length, time


#: The pivot side s [-]: +1 while rocking on the right corners, -1 on the left. Only the points
#: that carry a body (:class:`Carry`) may depend on it, e.g. the top corner opposite the pivot of a
#: column 2h x 2b at (-s b, 2h).
PIVOT_SIDE = S.s


@dataclass(frozen=True)
class Part:
    """A rigid part of a mechanism that rocks on the corners of its own base.

    At rest its base spans x = centre - half_width .. centre + half_width [m] at y = 0 in the
    structure's frame. Rocking on side s (:data:`PIVOT_SIDE`), every part turns by the one angle
    theta about its own corner x = centre + s half_width: the parts of a mechanism are linked by
    the bodies they carry (:class:`Carry`), e.g. a cap beam on the tops of rocking columns.
    """

    name: str
    half_width: object
    centre: object = 0


@dataclass(frozen=True)
class Carry:
    """A point of a part that carries a body: (x, y) [m] in the part's frame (x from the centre
    of its base, y up from its underside); x and y may depend on the pivot side
    :data:`PIVOT_SIDE` (a corner opposite the pivot) and on parameters, not on coordinates."""

    part: str
    x: object
    y: object


@dataclass(frozen=True)
class Body:
    """A point mass ``mass`` [kg] at (x, y) [m] in the base's frame (x from the base's centre
    towards the right corner, y up from the base's underside), functions of the coordinates
    other than theta; optionally a moment of inertia ``inertia`` [kg m^2] about its centre of
    mass and its angle ``angle`` [rad] relative to the base (counter-clockwise).

    In a mechanism (:attr:`RockingModel.parts`) a body is either fixed to a part (``part``: its
    name; (x, y) and ``angle`` in that part's frame) or carried (``carried_by``: one or more
    :class:`Carry` points, which must move alike): a carried body translates with its carrying
    points from its position at rest (x, y) [m] in the structure's frame, and does not turn."""

    mass: object
    x: object
    y: object
    inertia: object = 0
    angle: object = 0
    name: str = ""
    part: str = ""
    carried_by: tuple = ()


@dataclass(frozen=True)
class RockingModel:
    """A planar rocking model defined by its user (see the module docstring).

    Parameters
    ----------
    name : str
        A Python identifier naming the model (its kernels are ``user_<name>_*``).
    coordinates : tuple of Coordinate
        The generalised coordinates, one of kind "rocking".
    bodies : tuple of Body
        The bodies it carries, positions in the base's frame [m].
    half_width : sympy expression or None
        B, half the width of the base: a length parameter or an expression [m]; None for a
        mechanism (``parts``), whose parts have their own.
    parameters : tuple of Parameter
        Every parameter the expressions use, in order.
    potential : sympy expression
        Potential energy of the springs, in the base's frame (gravity is added from the
        bodies) [J].
    dissipation : sympy expression
        Rayleigh dissipation function of the rates, in the base's frame [W].
    title : str
        A sentence saying what the model is.
    parts : tuple of Part
        The rigid parts of a mechanism with several pivots (empty: the bodies ride on the one
        base of half-width ``half_width``, centred at x = 0).
    """

    name: str
    coordinates: tuple
    bodies: tuple
    half_width: object
    parameters: tuple
    potential: object = 0
    dissipation: object = 0
    title: str = ""
    parts: tuple = ()

    def rocking_parts(self) -> tuple[Part, ...]:
        """The parts that rock: ``parts``, or the one base (name "") of half-width ``half_width`` [m]."""
        return tuple(self.parts) if self.parts else (Part("", self.half_width, 0),)


def _sym(expr):
    """A user's expression for the derivation: its floats as the rationals they print as (0.05 ->
    1/20), so that exact checks (a symmetric mass matrix, cancellations) do not fail on rounding."""
    expr = sp.sympify(expr)
    if isinstance(expr, sp.Basic) and expr.has(sp.Float):
        expr = sp.nsimplify(expr, rational=True)
    return expr


def _ordered_names(symbols):
    return sorted(str(x) for x in symbols)


#: The longest model name [characters]: it names the model's files, cache folders and C symbols.
MAX_NAME_LENGTH = 64
#: The longest title [characters].
MAX_TITLE_LENGTH = 300


def validate(model: RockingModel, shipped: bool = False) -> tuple[Coordinate, tuple[Coordinate, ...]]:
    """Collect every problem of a :class:`RockingModel` into one ValueError; returns the
    (theta coordinate, other coordinates) on success; theta may be the only coordinate (rigid
    bodies). ``shipped``: a model of derive.catalogue, whose table writes g in its own parameters
    (a user model's table has g as its last)."""
    problems = []
    if not (isinstance(model.name, str) and model.name.isidentifier() and model.name.isascii()):
        problems.append(f"name must be a Python identifier, got {model.name!r}")
    elif len(model.name) > MAX_NAME_LENGTH:  # it names files, folders and C symbols
        problems.append(f"name must have at most {MAX_NAME_LENGTH} characters, got {len(model.name)}")
    if not isinstance(model.title, str) or len(model.title) > MAX_TITLE_LENGTH:
        problems.append(
            f"title must be a text of at most {MAX_TITLE_LENGTH} characters, got {str(model.title)[:40]!r}..."
        )
    coords = tuple(model.coordinates)
    for c in coords:
        if not isinstance(c, Coordinate):
            problems.append(f"coordinates must be Coordinate objects, got {c!r}")
    coords = tuple(c for c in coords if isinstance(c, Coordinate))
    rocking = [c for c in coords if c.kind == "rocking"]
    if len(rocking) != 1:
        problems.append(
            f"exactly one coordinate must be the rocking angle theta (kind='rocking'), got "
            f"{len(rocking)}: add Coordinate(theta, 'rocking', rate=theta_d)"
            if not rocking
            else f"exactly one coordinate may be the rocking angle, got {[str(c.symbol) for c in rocking]}"
        )
    for c in coords:
        if c.kind not in COORDINATE_KINDS:
            problems.append(f"coordinate {c.symbol}: kind must be one of {COORDINATE_KINDS}, got {c.kind!r}")
        if not isinstance(c.symbol, sp.Symbol) or not isinstance(c.rate, sp.Symbol):
            problems.append(
                f"coordinate {c.symbol!r}: the coordinate and its rate must be SymPy symbols (rate={c.rate!r})"
            )
    others = tuple(c for c in coords if c.kind != "rocking")
    params = tuple(model.parameters)
    for p in params:
        if not isinstance(p, Parameter) or not isinstance(p.symbol, sp.Symbol):
            problems.append(f"parameters must be Parameter objects of SymPy symbols, got {p!r}")
        elif isinstance(p.dimension, str) and p.dimension not in DIMENSIONS:
            problems.append(
                f"parameter {p.symbol}: unknown dimension {p.dimension!r}; use one of "
                f"{sorted(DIMENSIONS)} or the exponents (mass, length, time)"
            )
        elif not isinstance(p.dimension, str) and not (
            isinstance(p.dimension, (tuple, list))
            and len(p.dimension) == 3
            and all(isinstance(e, int) and not isinstance(e, bool) for e in p.dimension)
        ):
            problems.append(
                f"parameter {p.symbol}: a dimension is a name or three integer exponents "
                f"(mass, length, time), got {p.dimension!r}"
            )
    params = tuple(p for p in params if isinstance(p, Parameter) and isinstance(p.symbol, sp.Symbol))
    bodies = tuple(model.bodies)
    if not bodies or not all(isinstance(b, Body) for b in bodies):
        problems.append("bodies must be a non-empty sequence of Body objects")
        bodies = tuple(b for b in bodies if isinstance(b, Body))
    names = [str(x) for c in coords for x in (c.symbol, c.rate) if x is not None] + [str(p.symbol) for p in params]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        problems.append(f"names used twice among coordinates, rates and parameters: {duplicates}")
    clash = sorted(n for n in names if n in RESERVED and not any(n in (str(c.symbol), str(c.rate)) for c in rocking))
    clash += sorted(
        n
        for n in names
        if n.startswith("_")
        or keyword.iskeyword(n)
        or not n.isidentifier()
        or n.endswith("_dd_")
        or len(n) > MAX_NAME_LENGTH
    )
    if clash:
        problems.append(
            f"these names are the derivation's own: {clash}; rename them (gravity g is supplied "
            "by the toolkit and added from the bodies)"
        )
    limit = 50 if shipped else 49  # rocking._engine.layout.MAX_PARAMS, g included in a user model's
    if len(params) > limit:
        problems.append(
            f"the engine takes at most {limit} parameters{'' if shipped else ' (and g)'}, got {len(params)}"
        )
    if 2 * len(coords) > 16:
        problems.append(f"the engine takes at most 8 coordinates, got {len(coords)}")
    if problems:
        raise ValueError("RockingModel " + repr(model.name) + ": " + "; ".join(problems))

    theta_c = rocking[0]
    q = {c.symbol for c in others}
    qd = {c.rate for c in others}
    known = {p.symbol for p in params}
    banned_theta = {theta_c.symbol, theta_c.rate}

    def check(expr, what, allowed):
        try:
            expr = _sym(expr)
        except (sp.SympifyError, TypeError):
            problems.append(f"{what} is not a SymPy expression: {expr!r}")
            return
        free = expr.free_symbols
        if free & banned_theta:
            problems.append(
                f"{what} depends on the rocking angle or its rate: it must be written in the "
                "base's frame (the toolkit adds the rocking)"
            )
        if PIVOT_SIDE in free and PIVOT_SIDE not in allowed:
            problems.append(
                f"{what} depends on the pivot side: a body fixed to the base or a part is where it is on "
                "either pivot; a point that changes with the pivot (a corner that carries a body) is a "
                "Carry(part, x, y) in the body's carried_by"
            )
        fixed = (free & (q | qd)) - allowed
        if fixed:
            problems.append(
                f"{what} depends on the coordinates {_ordered_names(fixed)}: parts and the points that carry "
                "bodies are fixed in their parts (a moving body goes in the bodies, its place a function of them)"
            )
        unknown = free - allowed - banned_theta - {PIVOT_SIDE} - fixed
        if unknown:
            pivot_hint = (
                "; the pivot side is rocking.usermodel.PIVOT_SIDE" if any(str(x) == "s" for x in unknown) else ""
            )
            problems.append(
                f"{what} uses unknown parameters {_ordered_names(unknown)}: declare each as a "
                f"Parameter (or a Coordinate){pivot_hint}"
            )

    part_names = _check_parts(model, bodies, problems)
    for i, b in enumerate(bodies):
        label = f"body {b.name or i}"
        for attr in ("mass", "inertia"):
            try:
                free = _sym(getattr(b, attr)).free_symbols
            except (sp.SympifyError, TypeError):
                free = set()  # check() says what is wrong with it
            if free & (q | qd):
                problems.append(
                    f"{label}'s {attr} depends on a coordinate or a rate: masses and inertias are constants"
                )
                continue
            check(getattr(b, attr), f"{label}'s {attr}", known)
        for attr in ("x", "y", "angle"):
            check(getattr(b, attr), f"{label}'s {attr}", known | q)
        for c in _carriers(b):
            if c.part in part_names:
                for attr in ("x", "y"):
                    check(
                        getattr(c, attr), f"{label}'s carrying point on part {c.part!r} ({attr})", known | {PIVOT_SIDE}
                    )
    for part in model.rocking_parts() if isinstance(model.parts, (tuple, list)) else ():
        if isinstance(part, Part):
            what = f"part {part.name!r}'s" if model.parts else "the base's"
            if part.half_width is None:
                problems.append(
                    f"{what} half_width is missing: give the half-width of the base [m]"
                    + ("" if model.parts else " (or parts=(Part(...), ...) for a mechanism)")
                )
                continue
            check(part.half_width, f"{what} half_width", known)
            check(part.centre, f"{what} centre", known)
    check(model.potential, "potential", known | q)
    check(model.dissipation, "dissipation", known | q | qd)
    if problems:
        raise ValueError("RockingModel " + repr(model.name) + ": " + "; ".join(problems))
    _check_carried_points(model, problems)
    used = set()
    for expr in [model.potential, model.dissipation] + [
        _sym(getattr(b, a)) for b in bodies for a in ("mass", "x", "y", "inertia", "angle")
    ]:
        used |= _sym(expr).free_symbols
    for c in others:
        if c.symbol not in used:
            problems.append(f"coordinate {c.symbol} moves no body and stores no energy")
    if not others and (_sym(model.potential) != 0 or _sym(model.dissipation) != 0):
        problems.append(
            "a rigid model (theta its only coordinate) has no springs or dashpots: give potential=0 and "
            "dissipation=0 (gravity is added from the bodies)"
        )
    if problems:
        raise ValueError("RockingModel " + repr(model.name) + ": " + "; ".join(problems))
    return theta_c, others


def _carriers(body) -> tuple:
    """The Carry points of a body (none where carried_by is not a sequence: validate says so)."""
    carried = body.carried_by
    return tuple(c for c in carried if isinstance(c, Carry)) if isinstance(carried, (tuple, list)) else ()


def _check_parts(model, bodies, problems) -> set:
    """Add to ``problems`` what makes the parts and the bodies' places not a mechanism the toolkit
    derives; returns the names of the parts (the one base: {""})."""
    if not isinstance(model.parts, (tuple, list)):
        problems.append(f"parts must be a sequence of Part objects, got {type(model.parts).__name__}")
        return set()
    parts = []
    for part in model.parts:
        if not isinstance(part, Part) or not (isinstance(part.name, str) and part.name.isidentifier()):
            problems.append(f"parts must be Part objects named by identifiers, got {part!r}")
        else:
            parts.append(part)
    names = [part.name for part in parts]
    if len(set(names)) != len(names):
        problems.append(f"part names used twice: {sorted({n for n in names if names.count(n) > 1})}")
    if model.parts and model.half_width is not None:
        problems.append("a mechanism's parts have their own half-widths: give half_width=None with parts")
    for part in parts:
        try:
            width = _sym(part.half_width)
        except (sp.SympifyError, TypeError):
            continue  # validate() says so
        if width is not None and (width.is_positive is False or width == 0):
            problems.append(
                f"part {part.name!r}: a part rocks on the two corners of its base, half_width > 0, got {width}; "
                "a pin (a leaning column) or a pivot that is not a corner is not a part the toolkit derives"
            )
    known_parts = set(names) if model.parts else {""}
    links: dict[str, set[str]] = {n: set() for n in known_parts}
    loaded: set[str] = set()
    for i, b in enumerate(bodies):
        label = f"body {b.name or i}"
        carried = b.carried_by
        if not isinstance(carried, (tuple, list)) or not all(isinstance(c, Carry) for c in carried):
            problems.append(f"{label}: carried_by must be a sequence of Carry(part, x, y) points, got {carried!r}")
            continue
        if carried and b.part:
            problems.append(f"{label} is fixed to part {b.part!r} and carried: give one of part= and carried_by=")
        elif not carried and b.part not in known_parts:
            problems.append(
                f"{label} belongs to no part: give part= one of {sorted(known_parts)} (fixed to it, turning with it) "
                "or carried_by=(Carry(part, x, y), ...) (translating with points of parts)"
                if model.parts and not b.part
                else f"{label} names part {b.part!r}, which is not one of {sorted(known_parts)}"
                if model.parts
                else f"{label} names part {b.part!r}, but the model has no parts: leave part='' (the base)"
            )
        for c in carried:
            if c.part not in known_parts:
                problems.append(f"{label} is carried by part {c.part!r}, which is not one of {sorted(known_parts)}")
        carriers = [c.part for c in carried if c.part in known_parts]
        loaded.update(carriers)
        if not carried and b.part in known_parts:
            loaded.add(b.part)
        for a in carriers:
            links[a].update(carriers)
        if carried and not _is_zero(b.angle):
            problems.append(f"{label} is carried (it translates, never turns): give angle=0")
        if carried and not _is_zero(b.inertia):
            problems.append(
                f"{label} is carried (it translates, never turns): its moment of inertia never enters, give inertia=0"
            )
    if model.parts:
        for name in sorted(known_parts - loaded):
            problems.append(f"part {name!r} carries no body: a part has mass or carries a body of the mechanism")
    reached, frontier = set(), sorted(known_parts)[:1]
    while frontier:
        name = frontier.pop()
        if name not in reached:
            reached.add(name)
            frontier.extend(links[name] - reached)
    if len(known_parts) > 1 and reached != known_parts:
        problems.append(
            f"the parts {sorted(known_parts - reached)} are not linked to {sorted(reached)}: the parts of a "
            "mechanism rock together only through bodies they carry together (e.g. a cap beam, "
            "carried_by=(Carry('left', -s b, 2h), Carry('right', -s b, 2h)) with s = PIVOT_SIDE); a beam "
            "written as a body of one column does not hold the others"
        )
    return known_parts


def _is_zero(expr) -> bool:
    """Whether a user's expression is 0 (one that is no expression counts: validate() says so)."""
    try:
        return _sym(expr) == 0
    except (sp.SympifyError, TypeError):
        return True


def _part_point(parts, part, x, y, side, theta):
    """A point (x, y) [m] of a part's frame while it rocks on ``side`` by ``theta``, and its place at
    rest (parts: name -> (centre, half-width) [m])."""
    c, b = parts[part]
    rocking = (
        c + side * b + (x - side * b) * sp.cos(theta) + y * sp.sin(theta),
        -(x - side * b) * sp.sin(theta) + y * sp.cos(theta),
    )
    return rocking, (c + x, y)


def _check_carried_points(model, problems):
    """Raise the ValueError of ``problems`` and of a body carried by points that move apart as the
    parts rock (on either side; exactly, or to 1e-12 of the parts' size where floats enter)."""
    parts = {part.name: (_sym(part.centre), _sym(part.half_width)) for part in model.rocking_parts()}
    for i, body in enumerate(model.bodies):
        moves = []
        for carry in _carriers(body):
            (px, py), (px0, py0) = _part_point(parts, carry.part, _sym(carry.x), _sym(carry.y), S.s, S.theta)
            moves.append((carry.part, px - px0, py - py0))
        for part, *move in moves[1:]:
            gaps = [_expand((a - b).subs(S.s, side)) for a, b in zip(moves[0][1:], move) for side in (1, -1)]
            if any(gap != 0 and not _negligible(gap, parts) for gap in gaps):
                problems.append(
                    f"body {body.name or i} is carried by points of parts {moves[0][0]!r} and {part!r} that move "
                    "apart as they rock (the parts would tear the body): carry it on points that move alike, "
                    "e.g. the corners opposite the pivot, (-s b, 2h) with s = PIVOT_SIDE, of identical columns"
                )
                break
    if problems:
        raise ValueError("RockingModel " + repr(model.name) + ": " + "; ".join(problems))


def _negligible(gap, parts) -> bool:
    """Whether an expression is zero but for float rounding: below 1e-12 of the parts' size at
    random positive parameter values and angles."""
    import random

    rng = random.Random(0)
    sizes = [abs(e) for c, b in parts.values() for e in (c, b)]
    free = set().union(gap.free_symbols, *(e.free_symbols for e in sizes)) - {S.theta}
    for _ in range(5):
        values = {x: rng.uniform(0.5, 2.0) for x in sorted(free, key=str)}
        values[S.theta] = rng.uniform(-1.0, 1.0)
        scale = max([float(s.subs(values)) for s in sizes] + [1.0])
        if abs(complex(gap.subs(values))) > 1e-12 * scale:
            return False
    return True


def _expand(expr):
    """Expanded, s reduced with s^2 = 1, sin(theta)^2 written as 1 - cos(theta)^2."""
    expr = sp.expand(expr)
    expr = sp.expand(expr.subs({sp.sin(S.theta) ** 2: 1 - sp.cos(S.theta) ** 2}))
    return reduce_pivot_sign(expr) if expr.has(S.s) else expr


def solve_symmetric(M: sp.Matrix, F: sp.Matrix) -> tuple[sp.Matrix, list[sp.Expr]]:
    """x with M x = F for a symmetric positive-definite M, by Gaussian elimination without
    pivoting (stable for such M), entries expanded after each step so that exact cancellations
    happen symbolically; returns (x, the pivots, whose product is det M)."""
    n = M.rows
    A, b = M.as_mutable(), F.as_mutable()
    pivots = []
    for k in range(n):
        pivot = A[k, k]
        if pivot == 0:
            raise ValueError("the mass matrix is singular: a coordinate carries no inertia")
        pivots.append(pivot)
        for i in range(k + 1, n):
            f = sp.cancel(A[i, k] / pivot)
            if f == 0:
                continue
            for j in range(k, n):
                A[i, j] = _expand(A[i, j] - f * A[k, j])
            b[i] = _expand(b[i] - f * b[k])
    x = [sp.Integer(0)] * n
    for i in reversed(range(n)):
        x[i] = (b[i] - sum((A[i, j] * x[j] for j in range(i + 1, n)), sp.Integer(0))) / A[i, i]
    return x, pivots


@dataclass
class DerivedUserModel:
    """Every derived piece of a user model (dimensional expressions that are also its
    dimensionless form, see the module docstring); the state is (q, theta, q', theta')."""

    model: RockingModel
    coordinates: tuple  # the coordinates other than theta, in order (Coordinate)
    state: tuple  # (q_1..q_n, theta, q_1'..q_n', th_d)
    params: tuple  # the parameters' symbols, then g
    mass_matrix: sp.Matrix  # rocking on s, q = (q_1..q_n, theta)
    forcing: sp.Matrix
    pivots: list  # of the elimination of the rocking mass matrix: det M is their product
    rhs: sp.Matrix
    contact_mass_matrix: sp.Matrix
    contact_forcing: sp.Matrix
    contact_rhs: sp.Matrix
    uplift_guards: sp.Matrix  # (rock on right, rock on left): reaction over M g of the corner(s) that lift
    # (a mechanism: the generalised reaction Q_theta over 2 b M g, b the parts' mean half-width)
    energy: sp.Matrix  # (kinetic, gravitational, elastic) rocking on s, frame of the ground
    contact_energy: sp.Matrix
    rest_energy: sp.Expr
    power: sp.Matrix  # (ground, damping)
    contact_power: sp.Matrix
    angular_momentum: sp.Matrix  # about the (right, left) corner, rocking on s
    impact: dict  # law -> (q'+ tuple, theta'+)
    impact_full_contact: dict
    impact_energy_change: dict
    assumptions: dict
    scales: dict  # total_mass, centroid_height, R, rotational_inertia, p, alpha: of the dimensional params
    alpha: sp.Expr  # atan(B/h_c) in the dimensionless parameters
    residuals: list = field(default_factory=list)
    # the same pieces under vertical ground motion (gravity g (1 + a_v), see _under_total_gravity):
    # forcing, rhs, contact_forcing, contact_rhs, uplift_guards (over the nominal M g), power, contact_power
    vertical: dict = field(default_factory=dict)


def _kinematics(model, s, theta):
    """Per body, while rocking on s (x_g included) and in full contact: (X, Y, absolute angle);
    and per body a function of a corner side k giving (X_ref, Y_ref, G_k) while rocking on s: the
    point whose moment of momentum about the ground point (G_k, 0) under corner k of its part
    counts the body (the body itself; a carried body's carrying point opposite k)."""
    parts = {part.name: (_sym(part.centre), _sym(part.half_width)) for part in model.rocking_parts()}

    def turned(part, x, y):
        return _part_point(parts, part, x, y, s, theta)

    def reference(part, x, y):
        """The moment-of-momentum reference of a point (x, y) of a part (x, y may depend on s)."""
        c, b = parts[part]

        def at(k):
            (X, Y), _ = turned(part, x.subs(S.s, k), y.subs(S.s, k))
            return X, Y, c + k * b

        return at

    rocking, contact, references = [], [], []
    for body in model.bodies:
        x, y, phi = _sym(body.x), _sym(body.y), _sym(body.angle)
        if body.carried_by:  # it translates with its first carrying point (validate: they move alike)
            first = body.carried_by[0]
            (px, py), (px0, py0) = turned(first.part, _sym(first.x), _sym(first.y))
            rocking.append((_xg + x + px - px0, y + py - py0, phi))
            references.append(reference(first.part, _sym(first.x), _sym(first.y)))
            contact.append((_xg + x, y, phi))
        else:
            (X, Y), (X0, _) = turned(body.part, x, y)
            rocking.append((_xg + X, Y, phi - theta))
            references.append(reference(body.part, x, y))
            contact.append((_xg + X0, y, phi))
    return rocking, contact, references


@functools.lru_cache(maxsize=32)
def _derive_cached(model, shipped):
    return _derive(model, shipped)


def derive(model: RockingModel, shipped: bool = False) -> DerivedUserModel:
    """Derive a :class:`RockingModel` (ValueError on bad input); cached per definition.
    ``shipped``: a model of derive.catalogue (see :func:`validate`)."""
    validate(model, shipped)
    try:
        hash(model)
    except TypeError:  # an unhashable definition (lists inside): derive without the cache
        return _derive(model, shipped)
    return _derive_cached(model, shipped)


def _derive(model, shipped=False):
    _, others = validate(model, shipped)
    bodies = tuple(model.bodies)
    n = len(others)
    q = tuple(c.symbol for c in others)
    qd = tuple(c.rate for c in others)
    qdd = tuple(sp.Symbol(f"{c.symbol}_dd_", real=True) for c in others)
    th_dd = sp.Symbol("th_dd_", real=True)
    coords, rates, accels = (*q, S.theta), (*qd, S.th_d), (*qdd, th_dd)
    g = GRAVITY
    ground = ((_xg, _xg_d), (_xg_d, S.a * g))
    masses = [_sym(b.mass) for b in bodies]
    inertias = [_sym(b.inertia) for b in bodies]

    def d_dt(expr):
        return time_derivative(expr, coords, rates, accels, ground[:1])

    V_user = _sym(model.potential)
    R_user = _sym(model.dissipation)
    # validate() keeps theta out of the positions: the kinematics add the rocking (S.theta)
    rocking, contact, references = _kinematics(model, S.s, S.theta)
    widths = [_sym(part.half_width) for part in model.rocking_parts()]
    B = widths[0] if len(widths) == 1 else sum(widths, sp.Integer(0)) / len(widths)

    def energies(kin):
        vel = [(d_dt(X), d_dt(Y), d_dt(phi)) for X, Y, phi in kin]
        T = sum((m * (vx**2 + vy**2) + I * w**2 for m, I, (vx, vy, w) in zip(masses, inertias, vel)), sp.Integer(0)) / 2
        Vg = g * sum((m * Y for m, (_, Y, _) in zip(masses, kin)), sp.Integer(0))
        return vel, T, Vg

    vel, T, Vg = energies(rocking)
    residuals = [_expand(r) for r in lagrange_equations(T - Vg - V_user, R_user, coords, rates, accels, ground)]
    if any(r.has(_xg) or r.has(_xg_d) for r in residuals):
        raise AssertionError("ground displacement or velocity left in the equations of motion")
    M, F = mass_matrix_form(residuals, accels)
    M, F = M.applyfunc(_expand), F.applyfunc(_expand)
    if (M - M.T).applyfunc(_expand) != sp.zeros(n + 1, n + 1):
        raise AssertionError("the rocking mass matrix is not symmetric")
    x, pivots = solve_symmetric(M, F)
    rhs = sp.Matrix([*qd, S.th_d, *x])

    # Full contact: the base stays down, theta = 0.
    vel_c, Tc, Vgc = energies(contact)
    if n:
        c_res = lagrange_equations(Tc - Vgc - V_user, R_user, q, qd, qdd, ground)
        Mc, Fc = mass_matrix_form([_expand(r) for r in c_res], qdd)
        Mc, Fc = Mc.applyfunc(_expand), Fc.applyfunc(_expand)
    else:  # a rigid body: nothing moves in full contact
        Mc, Fc = sp.zeros(0, 0), sp.zeros(0, 1)
    at_rest_angle = {S.theta: 0, S.th_d: 0}
    for i in range(n):  # the rocking equations at theta = theta' = theta'' = 0 are full contact's
        for j in range(n):
            if _expand(M[i, j].subs(at_rest_angle) - Mc[i, j]) != 0:
                raise AssertionError("the rocking mass matrix at theta = 0 is not full contact's")
        if _expand(F[i].subs(at_rest_angle) - Fc[i]) != 0:
            raise AssertionError("the rocking forcing at theta = 0 is not full contact's")
    xc, _ = solve_symmetric(Mc, Fc)
    contact_rhs = sp.Matrix([*qd, 0, *xc, 0])

    # Corner reactions in full contact: rocking about -k, the constraint that corner k stays
    # down (its height -(kB + kB) sin(theta) = 0) held by the multiplier lam, its upward force.
    total_mass = sum(masses, sp.Integer(0))
    reactions = {}
    for k in (1, -1):
        pivot = -k
        row = (sum((M[n, j] * xc[j] for j in range(n)), sp.Integer(0)) - F[n]).subs(S.s, pivot).subs(at_rest_angle)
        dphi = -2 * k * B  # d(height of corner k)/d(theta) at theta = 0, rocking on -k
        reactions[k] = row / dphi
    uplift = sp.Matrix([reactions[-1] / (total_mass * g), reactions[1] / (total_mass * g)])

    def relative(v):
        return tuple(_expand(c.subs(_xg_d, 0)) for c in v)

    vel_rel = [relative(v) for v in vel]
    kinetic = _expand(
        sum((m * (vx**2 + vy**2) + I * w**2 for m, I, (vx, vy, w) in zip(masses, inertias, vel_rel)), sp.Integer(0)) / 2
    )
    gravitational = _expand(Vg)
    energy = sp.Matrix([kinetic, gravitational, V_user])
    vel_c_rel = [relative(v) for v in vel_c]
    contact_kinetic = _expand(
        sum((m * (vx**2 + vy**2) + I * w**2 for m, I, (vx, vy, w) in zip(masses, inertias, vel_c_rel)), sp.Integer(0))
        / 2
    )
    contact_energy = sp.Matrix([contact_kinetic, _expand(Vgc), V_user])
    rest = {**dict.fromkeys(q, 0), **dict.fromkeys(qd, 0)}
    rest_energy = _expand(sum(contact_energy).subs(rest))
    damping_power = _expand(sum((r * sp.diff(R_user, r) for r in qd), sp.Integer(0)))
    ground_acc = S.a * g
    power = sp.Matrix(
        [_expand(-ground_acc * sum((m * v[0] for m, v in zip(masses, vel_rel)), sp.Integer(0))), damping_power]
    )
    contact_power = sp.Matrix(
        [_expand(-ground_acc * sum((m * v[0] for m, v in zip(masses, vel_c_rel)), sp.Integer(0))), damping_power]
    )

    def momentum(k, refs, vels):
        """Moment of momentum about the ground points under corners k (refs: reference(k) per body)."""
        return sum(
            (m * ((X - G) * vy - Y * vx) + I * w for m, I, (X, Y, G), (vx, vy, w) in zip(masses, inertias, refs, vels)),
            sp.Integer(0),
        )

    ang = sp.Matrix([_expand(momentum(k, [ref(k) for ref in references], vel_rel)) for k in (1, -1)])

    impact, full, d_energy, assumptions = _impact_maps(q, qd, masses, inertias, references, vel_rel, M, momentum)

    # Scales of the rigid mechanism of the same bodies at rest (dimensional parameters): its
    # weight's potential is const + M g R cos(theta - s alpha) on either side (averaged over s).
    at_rest = dict.fromkeys(q, 0)
    height = sum((m * Y for m, (_, Y, _) in zip(masses, rocking)), sp.Integer(0)).subs(at_rest)
    arms = [sp.diff(height, S.theta, order).subs(S.theta, 0) for order in (1, 2)]
    weight_arm = sum((_expand(side * arms[0].subs(S.s, side)) for side in (1, -1)), sp.Integer(0)) / 2
    weight_height = -sum((_expand(arms[1].subs(S.s, side)) for side in (1, -1)), sp.Integer(0)) / 2
    h_c, B_arm = sp.cancel(weight_height / total_mass), sp.cancel(weight_arm / total_mass)
    R = sp.sqrt(B_arm**2 + h_c**2)
    I_O = sum((_expand(M[n, n].subs(at_rest).subs({S.theta: 0, S.s: side})) for side in (1, -1)), sp.Integer(0)) / 2
    p = sp.sqrt(g * total_mass * R / I_O)
    alpha = sp.atan(sp.cancel(weight_arm / weight_height))
    scales = {
        "total_mass": total_mass,
        "centroid_height": h_c,
        "R": R,
        "rotational_inertia": I_O,
        "p": p,
        "alpha": alpha,
    }
    state = (*q, S.theta, *qd, S.th_d)
    params = (*(prm.symbol for prm in model.parameters), g)
    vertical = {
        "forcing": F.applyfunc(_under_total_gravity),
        "rhs": rhs.applyfunc(_under_total_gravity),
        "contact_forcing": Fc.applyfunc(_under_total_gravity),
        "contact_rhs": contact_rhs.applyfunc(_under_total_gravity),
        "uplift_guards": sp.Matrix([_under_total_gravity(reactions[k]) / (total_mass * g) for k in (-1, 1)]),
        "power": power + sp.Matrix([_vertical_power(masses, vel_rel), 0]),
        "contact_power": contact_power + sp.Matrix([_vertical_power(masses, vel_c_rel), 0]),
    }
    return DerivedUserModel(
        model,
        others,
        state,
        params,
        M,
        F,
        pivots,
        rhs,
        Mc,
        Fc,
        contact_rhs,
        uplift,
        energy,
        contact_energy,
        rest_energy,
        power,
        contact_power,
        ang,
        impact,
        full,
        d_energy,
        assumptions,
        scales,
        alpha,
        residuals,
        vertical,
    )


def _under_total_gravity(expr):
    """``expr`` (affine in g, as every force, rate and reaction of the derivation is) with gravity
    g (1 + a_v) where g acts as gravity: vertical ground motion of acceleration a_v g upwards is,
    in the frame of the ground, gravity g (1 + a_v). The ground's horizontal acceleration a g is
    written with the nominal g, so it is taken out before the gravity part is found [any]."""
    expr = sp.sympify(expr)
    gravity_part = sp.diff(expr.subs(S.a, 0), GRAVITY)
    return expr + S.a_v * GRAVITY * gravity_part if gravity_part != 0 else expr


def _vertical_power(masses, velocities):
    """The power of the vertical ground motion on the motion relative to the ground: the inertial
    force -m a_v g on each body times its vertical velocity (as the horizontal one's -m a g v_x) [W]."""
    return _expand(-S.a_v * GRAVITY * sum((m * v[1] for m, v in zip(masses, velocities)), sp.Integer(0)))


def _impact_maps(q, qd, masses, inertias, references, vel_rel, M, momentum):
    """The four laws at theta = 0, pre-impact pivot s, new pivot -s, each from its assumption.
    For a mechanism the "angular momentum about the new corner" is the moment of momentum about
    every part's new corner (a carried body at its new carrying point): the projection of the
    momentum on the velocity field of rocking on the new corners, which the impulses there do not
    change."""
    n = len(q)
    tp = sp.Symbol("theta_d_plus", real=True)
    at_zero = {S.theta: 0}

    def velocities(rates, theta_rate, pivot):
        out = []
        for v in vel_rel:
            sub = {**at_zero, S.s: pivot, S.th_d: theta_rate, **dict(zip(qd, rates))}
            out.append(tuple(_expand(c.subs(sub, simultaneous=True)) for c in v))
        return out

    v_minus = velocities(qd, S.th_d, S.s)
    # at theta = 0 the bodies are where they are in full contact, whatever the pivot
    pos_new = [(_expand(X.subs(at_zero)), Y.subs(at_zero), G) for X, Y, G in (ref(-S.s) for ref in references)]
    L_minus = _expand(momentum(-S.s, pos_new, v_minus))

    def rate_conserving_momentum(rates):
        expr = _expand(momentum(-S.s, pos_new, velocities(rates, tp, -S.s)) - L_minus)
        slope = _expand(sp.diff(expr, tp))
        if _expand(expr - slope * tp - expr.subs(tp, 0)) != 0:
            raise AssertionError("the angular momentum is not linear in the rotation rate")
        return -expr.subs(tp, 0) / slope

    zeros = tuple(sp.Integer(0) for _ in range(n))
    maps, full, assumptions = {}, {}, {}
    maps["rigid"], full["rigid"] = (zeros, rate_conserving_momentum(zeros)), False
    assumptions["rigid"] = (
        "the structure acts rigidly during the impulse through the new corner: every "
        "rate but theta's vanishes and the angular momentum about the new corner is conserved"
    )
    maps["momentum"], full["momentum"] = (tuple(qd), rate_conserving_momentum(qd)), False
    assumptions["momentum"] = "the angular momentum about the new corner is conserved and every other rate is unchanged"
    # sticking: the impulse acts on the base at the new corner only, so its generalised impulse has
    # no component along q: M_qq (q'+ - q'-) = M_q,theta theta'- (M at theta = 0, pivot s).
    M0 = M.subs(at_zero)
    dq, _ = solve_symmetric(M0[:n, :n], M0[:n, n] * S.th_d)
    maps["sticking"], full["sticking"] = (tuple(_expand(r + d) for r, d in zip(qd, dq)), sp.Integer(0)), True
    assumptions["sticking"] = (
        "both corners land and stay down (massless base): the impulse acts on the base "
        "only, so the momenta conjugate to the other coordinates are unchanged and theta' "
        "vanishes"
    )
    maps["restitution"], full["restitution"] = (tuple(qd), S.r * S.th_d), False
    assumptions["restitution"] = "a user coefficient r on the rotation rate, every other rate unchanged"

    def kinetic(vels):
        return (
            sum((m * (vx**2 + vy**2) + I * w**2 for m, I, (vx, vy, w) in zip(masses, inertias, vels)), sp.Integer(0))
            / 2
        )

    d_energy = {}
    # Carnot: the rigid law is the projection of v- in the kinetic-energy metric onto the rotation
    # about the new corner, so the change is minus the energy of the velocity difference;
    # sticking: M (v+ - v-) has only a theta entry and theta'+ = 0, the same form.
    # (expanded with the post-impact rate as a symbol, which is then put in: cheap and exact)
    v_rigid = velocities(zeros, tp, -S.s)
    d_energy["rigid"] = _expand(-kinetic([tuple(a - b for a, b in zip(u, w)) for u, w in zip(v_minus, v_rigid)])).subs(
        tp, maps["rigid"][1]
    )
    dv = sp.Matrix([*(d for d in dq), -S.th_d])
    d_energy["sticking"] = -(dv.T * M0 * dv)[0] / 2
    for law in ("momentum", "restitution"):
        rates, rate = maps[law]
        d_energy[law] = _expand(kinetic(velocities(rates, tp, -S.s)) - kinetic(v_minus)).subs(tp, rate)
    return maps, full, d_energy, assumptions


# --- The kernels and the table ------------------------------------------------------


def model_name(model: RockingModel) -> str:
    """The model table's name of a user model."""
    return f"user_{model.name}"


def function_specs(dm: DerivedUserModel) -> tuple[tuple[FunctionSpec, ...], ModelSpec]:
    """The FunctionSpecs and the ModelSpec of a derived user model (derive.builder.write)."""
    return write(dm, user_form(dm))


def user_form(dm: DerivedUserModel) -> TableForm:
    """A user model's table form: its own names, the derivation's expressions as they are (no
    normal form: large models would take long), the clearance of the mass matrix and the Carnot
    forms of the energy changes (derive.user._impact_maps)."""

    name = model_name(dm.model)
    n = len(dm.coordinates)
    q_doc = ", ".join(f"{c.symbol} [{'-' if c.kind == 'length' else 'rad'}]" for c in dm.coordinates)
    x_in = Arg(
        "x",
        dm.state,
        f"state ({q_doc + ', ' if q_doc else ''}theta [rad], their rates d/dtau [-]); lengths over R, "
        "tau = p t with R and p of the rigid body of the same bodies",
    )
    p_in = Arg("params", dm.params, "the parameters, each over its scale M^a R^b p^-c, then g/(R p^2) [-]")
    det = functools.reduce(lambda a, b: a * b, dm.pivots)
    det_rest = det.subs(dict.fromkeys(dm.state[:n], 0))
    clearance = (
        Guard(
            "clearance",
            "det M over its value at rest on the same pivot, less clearance_ratio^2: the "
            "rocking mass matrix becomes singular",
        ),
        det / det_rest - S.clearance_ratio**2,
    )

    def extra(form, out, dm_):
        return (
            FunctionSpec(
                name,
                f"{name}_contact_mass_matrix",
                "The full-contact mass matrix, row by row.",
                (x_in, p_in),
                (Arg("M", tuple(dm.contact_mass_matrix), "[-]"),),
                True,
            ),
            FunctionSpec(
                name,
                f"{name}_scales",
                "The scales of the rigid body (or mechanism) of the same bodies at rest, whose weight's potential "
                "is const + M g R cos(theta - s alpha), from the dimensional parameters: total mass M [kg], "
                "h_c = R cos(alpha) [m], R [m], I_O (the inertia of theta at rest) [kg m^2], p [rad/s], alpha [rad].",
                (Arg("params", dm.params, "the dimensional parameters, then g [m/s^2]"),),
                (
                    Arg(
                        "scales",
                        tuple(
                            dm.scales[k]
                            for k in ("total_mass", "centroid_height", "R", "rotational_inertia", "p", "alpha")
                        ),
                        "[SI]",
                    ),
                ),
                True,
            ),
        )

    return TableForm(
        name=name,
        module=name,
        title=dm.model.title or f"the user-defined model {dm.model.name}",
        x_in=x_in,
        p_in=p_in,
        normal="as-derived",
        clearance=clearance,
        energy_changes=dm.impact_energy_change,
        proved=NEVER_GAINING_LAWS,
        extra=extra,
    )


#: The laws whose energy change _impact_maps writes as minus a kinetic energy (of the velocity
#: change, in the bodies' own metric): they never add energy where every mass and rotational
#: inertia is >= 0. `sticking` is also the map to full contact. `momentum` can add energy and
#: `restitution` takes the user's r: neither is ever proved.
NEVER_GAINING_LAWS = ("rigid", "sticking")


def definition_digest(model: RockingModel) -> str:
    """A digest of a model's definition [hex str] (names, kinds, dimensions and expressions)."""
    h = hashlib.sha256()
    parts = [
        model.name,
        model.title,
        str(_sym(model.half_width)) if model.half_width is not None else "None",
        sp.srepr(_sym(model.potential)),
        sp.srepr(_sym(model.dissipation)),
    ]
    parts += [f"{c.symbol}:{c.kind}:{c.rate}" for c in model.coordinates]
    parts += [f"{p.symbol}:{p.exponents}" for p in model.parameters]
    parts += [sp.srepr(_sym(getattr(b, a))) for b in model.bodies for a in ("mass", "x", "y", "inertia", "angle")]
    if model.parts or any(b.part or b.carried_by for b in model.bodies):  # (one base: the digest it had)
        parts += [f"part {p.name}:{sp.srepr(_sym(p.half_width))}:{sp.srepr(_sym(p.centre))}" for p in model.parts]
        for i, b in enumerate(model.bodies):
            parts.append(f"body {i} on {b.part}")
            parts += [f"carried {i} by {c.part}:{sp.srepr(_sym(c.x))}:{sp.srepr(_sym(c.y))}" for c in b.carried_by]
    for part in parts:
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()

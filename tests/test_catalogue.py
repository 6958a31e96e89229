"""Derive twice: the shipped tables come from the one builder (derive.catalogue through
derive.user and derive.builder), and equal the independent derivations: term for term those of
derive/flexible.py and derive/rigid.py, and for the towers derive/multimass.py's compact kernels
(the equations of motion, guards and impact maps term for term, the rest as functions);
the builder refuses a hand-chosen form that the derivation does not bear out."""

import dataclasses

import pytest
import sympy as sp

from rocking.derive import catalogue, multimass, rigid
from rocking.derive import symbols as S
from rocking.derive.builder import LAWS, agree_at_points, write
from rocking.derive.mechanics import reduce_pivot_sign, tidy
from rocking.derive.model import build
from rocking.derive.tables import return_estimate
from rocking.derive.user import NEVER_GAINING_LAWS, derive


def _same(a, b):
    """Equal as expressions (s^2 = 1), whatever the form."""
    return tidy(reduce_pivot_sign(sp.expand(sp.sympify(a) - sp.sympify(b)))) == 0


@pytest.fixture(scope="module")
def tables():
    model = build()
    functions = {f.name: f for f in model.functions}
    return model, functions, {m.name: m for m in model.models}


def _outputs(functions, name):
    return [tuple(o.entries) for o in functions[name].outputs]


def test_every_rocking_table_comes_from_the_catalogue(tables):
    model, functions, models = tables
    assert [e.form.name for e in catalogue.entries()] == list(catalogue.NAMES)
    for name in catalogue.NAMES:
        fns, spec = catalogue.written(name)
        assert models[name] is spec
        assert all(functions[f.name] is f for f in fns)
    rocking = {m.name for m in model.models if m.theta_index is not None}
    assert rocking == set(catalogue.NAMES)
    assert {m.name for m in model.models} - rocking == {"linear"}  # the one table written by hand


def test_the_flexible_table_equals_derive_flexible_term_for_term(tables):
    model, functions, models = tables
    dl = model.dimensionless
    assert _outputs(functions, "flexible_mass_matrix") == [tuple(dl.mass_matrix)]
    assert _outputs(functions, "flexible_forcing") == [tuple(dl.forcing)]
    assert _outputs(functions, "flexible_rhs") == [tuple(dl.rhs), tuple(dl.power)]
    xdot, power = _outputs(functions, "flexible_contact_rhs")
    assert xdot == (S.uh_d, 0, dl.contact_rhs[1], 0) and power == tuple(dl.contact_power)
    assert _outputs(functions, "flexible_uplift_guards") == [tuple(dl.uplift_guards)]
    assert _outputs(functions, "flexible_energy") == [tuple(dl.energy)]
    assert _outputs(functions, "flexible_contact_energy") == [tuple(dl.contact_energy)]
    assert _outputs(functions, "flexible_angular_momentum") == [tuple(dl.angular_momentum)]
    for law, (u_plus, rate_plus) in dl.impact.items():
        (x_plus, _), full = _outputs(functions, f"flexible_impact_{law}"), dl.impact_full_contact[law]
        assert x_plus == (S.uh, 0, u_plus, rate_plus)
        assert (law in models["flexible"].full_contact_laws) == full
    # the indicator the catalogue writes by hand is the one derive.flexible derives
    ((indicator,),) = _outputs(functions, "flexible_momentum_energy_gain")
    assert _same(indicator, dl.momentum_gain_indicator)
    # the guards (the clearance is the distance of the mass from the vertical, less its margin)
    ((impact, overturn, peak, clearance),) = _outputs(functions, "flexible_guards")
    assert (impact, overturn, peak) == (S.s * S.theta, S.theta_over - S.s * S.theta, S.s * S.th_d)
    assert _same(clearance.subs(S.clearance_ratio, 0) ** 2, dl.determinant)
    ((rest,),) = _outputs(functions, "flexible_rest_energy")
    assert _same(rest, sum(dl.contact_energy).subs({S.uh: 0, S.uh_d: 0}))
    # each law's energy change is the change of derive.flexible's energies
    for law, (u_plus, rate_plus) in dl.impact.items():
        (_, (d_e,)) = _outputs(functions, f"flexible_impact_{law}")
        after = dl.contact_energy if dl.impact_full_contact[law] else dl.energy.subs(S.s, -S.s)
        plus = {S.uh_d: u_plus, S.th_d: rate_plus}
        change = sum(after).subs(S.theta, 0).subs(plus, simultaneous=True) - sum(dl.energy).subs(S.theta, 0)
        assert _same(sp.together(d_e - change), 0), law


@pytest.mark.parametrize("name", sorted(rigid.INERTIA_OVER_R2))
def test_housner_tables_equal_derive_rigid(tables, name):
    model, functions, models = tables
    m = model.housner[name]
    prefix = f"housner_{name}"
    xdot, power = _outputs(functions, f"{prefix}_rhs")
    assert xdot == tuple(m.rhs) and _same(power[0], m.ground_power) and power[1] == 0
    assert _outputs(functions, f"{prefix}_uplift_guards") == [tuple(m.uplift_guards)]
    assert _outputs(functions, f"{prefix}_energy") == [tuple(m.energy)]
    ((r,),) = _outputs(functions, f"{prefix}_restitution")
    assert _same(r, m.restitution)
    rates = [("rigid", m.restitution * S.th_d), ("momentum", m.restitution * S.th_d), ("sticking", 0)]
    for law, rate in [*rates, ("restitution", S.r * S.th_d)]:
        (x_plus, (d_e,)) = _outputs(functions, f"{prefix}_impact_{law}")
        assert x_plus[0] == 0 and _same(x_plus[1], rate)
        after = m.energy.subs({S.theta: 0, S.th_d: 0}) if law == "sticking" else m.energy.subs(S.s, -S.s)
        change = sum(after).subs(S.theta, 0).subs(S.th_d, rate) - sum(m.energy).subs(S.theta, 0)
        assert _same(d_e, change), law
    # the return estimate, from the catalogue's point mass, equals the one from derive.rigid's
    ((estimate,),) = _outputs(functions, f"{prefix}_return_estimate")
    assert estimate == return_estimate(list(model.housner["point_mass"].energy))
    assert models[name].energy_terms == ("kinetic", "gravitational")
    assert set(models[name].settle_laws) == {"rigid", "momentum", "sticking", "restitution"}


def test_the_flexible_table_settles_under_the_laws_proved_never_to_gain(tables):
    _, _, models = tables
    flexible_table = models["flexible"]
    assert flexible_table.settle_laws == ("rigid", "sticking")
    assert flexible_table.full_contact_laws == ("sticking",)
    assert {"settle_potential", "uplift_margin", "contact_matrix", "coordinate_reach"} <= set(flexible_table.kernels)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"determinant": S.alpha}, "determinant"),  # det M of the point mass is 1
        ({"energy_changes": {"rigid": sp.Integer(0)}}, "energy change"),  # the rigid law loses energy
        ({"clearance": (catalogue.Guard("clearance", "never vanishes with det M"), 1 + S.theta)}, "clearance"),
        ({"clearance": (catalogue.Guard("clearance", "identically zero"), sp.Integer(0))}, "clearance"),
        ({"energy_changes": {"rigid_law": sp.Integer(0)}}, "unknown laws"),
        ({"proved": ("rigid",)}, "without its closed form"),
        ({"normal": "as-derived"}, "without a normal form"),
    ],
    ids=["determinant", "energy change", "clearance", "zero clearance", "unknown law", "unproved", "no normal form"],
)
def test_the_builder_refuses_a_hand_chosen_form_the_derivation_does_not_bear_out(change, match):
    entry = catalogue.housner("point_mass")
    form = dataclasses.replace(entry.form, **change)
    with pytest.raises(AssertionError, match=match):
        write(derive(entry.definition, shipped=True), form)


def test_which_laws_take_a_coefficient_is_derived_once_and_read_by_the_runtime(tables):
    model, _, _ = tables
    from rocking import impact
    from rocking.generated import models as generated_tables

    assert model.coefficient_laws == generated_tables.COEFFICIENT_LAWS == impact.COEFFICIENT_LAWS == ("restitution",)
    for spec in model.models:  # every table that has the law agrees
        assert spec.coefficient_laws == tuple(law for law in spec.impact if law in model.coefficient_laws)
    with pytest.raises(ValueError, match="needs restitution=r"):
        impact.ImpactLaw("restitution")
    with pytest.raises(ValueError, match="used by the `restitution` law only"):
        impact.ImpactLaw("rigid", 0.5)


@pytest.fixture(scope="module", params=[2, pytest.param(3, marks=pytest.mark.slow)])
def tower_and_tables(request, tables):
    return multimass.derive(request.param, expanded=False), tables[1]


def test_the_tower_kernels_equal_derive_multimass(tower_and_tables):
    """The kernels the engine integrates (equations of motion, powers, the clearance guard, impact
    maps) are derive/multimass.py's compact forms term for term; the energies, rest energy,
    energy changes, angular momenta and uplift guards equal them as functions."""
    mm, functions = tower_and_tables
    name = catalogue.multi_mass_model_name(mm.sym.n)
    symbols = (*mm.sym.state, *mm.sym.params, S.r, S.a)
    assert _outputs(functions, f"{name}_rhs") == [tuple(mm.kernel_form("rhs")), tuple(mm.kernel_form("power"))]
    assert _outputs(functions, f"{name}_contact_rhs") == [
        tuple(mm.kernel_form("contact_rhs")),
        tuple(mm.kernel_form("contact_power")),
    ]
    (clearance,) = _outputs(functions, f"{name}_guards")[0][3:]
    assert clearance == mm.schur - (S.clearance_ratio * sp.sin(S.alpha)) ** 2
    for law in LAWS:
        (x_plus, (change,)) = _outputs(functions, f"{name}_impact_{law}")
        q_plus, rate_plus = mm.impact[law]
        assert x_plus == (*mm.sym.uh, 0, *q_plus, rate_plus)
        assert agree_at_points(change, mm.impact_energy_change[law], symbols), law
    at_rest = dict.fromkeys((*mm.sym.uh, *mm.sym.uh_d), 0)
    expected = {
        "uplift_guards": [mm.kernel_form("uplift_guards")],
        "energy": [mm.energy],
        "contact_energy": [mm.contact_energy],
        "rest_energy": [(sum(mm.contact_energy).subs(at_rest),)],
        "angular_momentum": [mm.angular_momentum],
    }
    for suffix, outputs in expected.items():
        for mine, theirs in zip(_outputs(functions, f"{name}_{suffix}"), outputs, strict=True):
            assert all(agree_at_points(a, b, symbols) for a, b in zip(mine, theirs, strict=True)), suffix
    assert not agree_at_points(mm.energy[0], mm.energy[0] * (1 + 1e-12), symbols)  # the check can fail


def test_the_tower_tables_settle_and_name_their_laws(tables):
    _, _, models = tables
    for n in catalogue.MULTI_MASS_COUNTS:
        table = models[catalogue.multi_mass_model_name(n)]
        assert table.settle_laws == NEVER_GAINING_LAWS
        assert table.full_contact_laws == ("sticking",) and table.coefficient_laws == ("restitution",)
        assert {"settle_potential", "uplift_margin", "contact_matrix", "coordinate_reach"} <= set(table.kernels)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"schur": sp.sin(S.alpha) ** 2}, "mass matrix's Schur complement is not"),
        (
            {"clearance": (catalogue.Guard("clearance", "not the Schur complement"), 1 - S.clearance_ratio)},
            "clearance guard is not the Schur complement",
        ),
        ({"energy_changes": {"rigid": sp.Integer(0)}}, "checks no closed energy change"),
        ({"proved": ("momentum",)}, "NEVER_GAINING_LAWS"),
        ({"normal": "expanded"}, "normal must be one of"),
        ({"determinant": sp.Integer(1)}, "not both"),
        ({"schur": None}, "checks a clearance guard against schur only"),
    ],
    ids=[
        "schur",
        "clearance",
        "closed form",
        "unprovable law",
        "unknown normal form",
        "two solves",
        "unchecked clearance",
    ],
)
def test_the_builder_refuses_a_tower_form_the_derivation_does_not_bear_out(change, match):
    entry = catalogue.tower(2)
    form = dataclasses.replace(entry.form, **change)
    with pytest.raises(AssertionError, match=match):
        write(derive(entry.definition, shipped=True), form)


def test_a_non_arrow_mass_matrix_is_refused_by_the_schur_hint():
    """A mass matrix whose coordinates beside theta couple through their inertia is not an arrow
    matrix, and the hint must say so; nor is one whose diagonal may vanish."""
    from rocking.derive.builder import _arrow_solve

    a, b = sp.symbols("a b", positive=True)
    with pytest.raises(AssertionError, match="not an arrow matrix"):
        _arrow_solve(sp.Matrix([[a, b, 0], [b, a, 0], [0, 0, a]]), [0, 0, 0], a, "coupled")
    c = sp.Symbol("c", real=True)  # a diagonal entry not provably > 0: det M = prod(M_ii) schur proves nothing
    with pytest.raises(AssertionError, match="not provably > 0"):
        _arrow_solve(sp.Matrix([[c, b], [b, a]]), [0, 0], a - b**2 / c, "unsigned")

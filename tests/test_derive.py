"""The symbolic derivation against the paper, Housner, and model.md (exact, in SymPy)."""

import dataclasses

import pytest
import sympy as sp

from rocking.derive import excitation as E
from rocking.derive import model as derived
from rocking.derive import symbols as S
from rocking.derive.mechanics import reduce_pivot_sign, time_derivative
from rocking.derive.model import build

H, B, g, wn, z, ug = S.H, S.B, S.g, S.omega_n, S.zeta, S.ug_dd
u, th, ud, thd, udd, thdd = S.u, S.theta, S.u_d, S.theta_d, S.u_dd, S.theta_dd
R0 = sp.sqrt(H**2 + B**2)
ALPHA = sp.atan(B / H)


@pytest.fixture(scope="module")
def model():
    return build()


def _zero(expr):
    """Exact zero test for trigonometric expressions in theta and alpha = atan(B/H)."""
    expr = sp.expand(sp.expand_trig(expr))
    return sp.simplify(expr) == 0


def _derived_residuals(model, sign):
    M = model.dimensional.mass_matrix.subs(S.s, sign)
    F = model.dimensional.forcing.subs(S.s, sign)
    return list(M * sp.Matrix([udd, thdd]) - F)


@pytest.mark.parametrize("sign", [1, -1], ids=["right corner (upper sign)", "left corner (lower sign)"])
def test_rocking_equations_equal_paper_eq1(model, sign):
    """Eq. 1a and 1b of the paper, upper sign = s = +1, typed in as printed."""
    eq1a = udd + H * thdd + (sign * B - u) * thd**2 + 2 * z * wn * ud + wn**2 * u - (-ug * sp.cos(th) + g * sp.sin(th))
    eq1b = (
        (R0**2 + u**2 - sign * 2 * B * u) * thdd
        + H * udd
        - sign * 2 * thd * ud * (B - sign * u)
        - (
            ug * (-R0 * sp.cos(ALPHA - sign * th) + u * sp.sin(th))
            + g * (-sign * R0 * sp.sin(ALPHA - sign * th) + u * sp.cos(th))
        )
    )
    res_a, res_b = _derived_residuals(model, sign)
    assert _zero(res_a - eq1a)
    assert _zero(res_b - eq1b)


def test_full_contact_is_the_linear_oscillator(model):
    assert sp.simplify(model.dimensional.contact_forcing - (-2 * z * wn * ud - wn**2 * u - ug)) == 0
    assert sp.simplify(model.linear_oscillator.rhs[1] - model.dimensional.contact_forcing) == 0


@pytest.mark.parametrize("sign", [1, -1])
def test_flexible_with_u_zero_is_housner_point_mass(model, sign):
    """Row 2 with u = u' = u'' = 0 is Housner's inverted pendulum (model.md section 4)."""
    _, res_b = _derived_residuals(model, sign)
    rigid = res_b.subs({u: 0, ud: 0, udd: 0})
    p2 = g / R0
    housner = thdd + p2 * (sp.sin(sign * ALPHA - th) + (ug / g) * sp.cos(sign * ALPHA - th))
    assert _zero(rigid / R0**2 - housner)
    pm = model.housner["point_mass"]
    assert sp.simplify(pm.p_squared - p2) == 0
    assert _zero(pm.theta_dd.subs(S.s, sign) - (thdd - housner))


def test_rectangular_block_frequency_and_restitution(model):
    blk = model.housner["rectangular_block"]
    R = sp.sqrt(H**2 + B**2)
    assert sp.simplify(blk.p_squared - 3 * g / (4 * R)) == 0
    assert sp.simplify(blk.restitution - (1 - sp.Rational(3, 2) * sp.sin(S.alpha) ** 2)) == 0
    assert sp.simplify(model.housner["point_mass"].restitution - sp.cos(2 * S.alpha)) == 0


def test_rigid_uplift_from_rest_at_g_tan_alpha(model):
    """Uplift of a rigid block from rest when |ug''| > g tan(alpha); ug'' > 0 rocks on the left."""
    for h in model.housner.values():
        right, left = h.uplift_guards
        assert sp.simplify(right.subs(S.a, -sp.tan(S.alpha))) == 0
        assert sp.simplify(left.subs(S.a, sp.tan(S.alpha))) == 0
        assert right.subs({S.a: -1, S.alpha: sp.Rational(1, 5)}).evalf() < 0
        assert left.subs({S.a: 1, S.alpha: sp.Rational(1, 5)}).evalf() < 0


def test_uplift_guards_equal_closed_form(model):
    """model.md section 2: the lifting corner's reaction vanishes on the stated closed form."""
    lam = model.dimensional.reactions
    elastic = H * (wn**2 * u + 2 * z * wn * ud)
    # rocking starts on the right corner (left corner lifts) when elastic >= g (B - u)
    assert sp.simplify(2 * B * lam[-1] - (g * (B - u) - elastic)) == 0
    # rocking starts on the left corner when elastic <= -g (B + u)
    assert sp.simplify(2 * B * lam[1] - (g * (B + u) + elastic)) == 0
    # The two reactions carry the weight.
    assert sp.simplify(lam[1] + lam[-1] - g) == 0
    # Dimensionless guards are the same reactions over g.
    right, _left = model.dimensionless.uplift_guards
    closed = sp.sin(S.alpha) - S.uh - sp.cos(S.alpha) * (S.Omega**2 * S.uh + 2 * z * S.Omega * S.uh_d)
    assert sp.simplify(right * 2 * sp.sin(S.alpha) - closed) == 0


def _law(model, name):
    return next(m for m in model.impact_maps if m.name == name)


def test_impact_maps_reproduce_model_table(model):
    s = S.s
    rigid = _law(model, "rigid")
    assert rigid.u_d == 0
    expect = (H * ud + (H**2 + u**2 - B**2) * thd) / (H**2 + (u + s * B) ** 2)
    assert sp.simplify(reduce_pivot_sign(rigid.theta_d - expect)) == 0
    mom = _law(model, "momentum")
    assert mom.u_d == ud
    assert sp.simplify(reduce_pivot_sign(mom.theta_d - (H**2 + u**2 - B**2) / (H**2 + (u + s * B) ** 2) * thd)) == 0
    stick = _law(model, "sticking")
    assert stick.theta_d == 0 and stick.full_contact
    assert sp.simplify(stick.u_d - (ud + H * thd)) == 0
    rest = _law(model, "restitution")
    assert rest.u_d == ud and sp.simplify(rest.theta_d - S.r * thd) == 0


@pytest.mark.parametrize("name", ["rigid", "momentum"])
def test_rigid_limit_of_impact_is_cos_2alpha(model, name):
    law = _law(model, name)
    ratio = (law.theta_d / thd).subs({u: 0, ud: 0}).subs({B: H * sp.tan(S.alpha)})
    assert sp.simplify(ratio - sp.cos(2 * S.alpha)) == 0


def test_sticking_loss_and_rigid_loss_closed_forms(model):
    from rocking.derive.flexible import impact_energy_change

    stick = impact_energy_change(_law(model, "sticking"), None)
    assert sp.simplify(reduce_pivot_sign(stick + (u - S.s * B) ** 2 * thd**2 / 2)) == 0
    # rigid: the loss is the kinetic energy of the removed radial component.
    rigid = impact_energy_change(_law(model, "rigid"), None)
    d = sp.Matrix([u + S.s * B, H])
    v = sp.Matrix([ud + H * thd, -(u - S.s * B) * thd])
    radial = v.dot(d) ** 2 / d.dot(d) / 2
    assert sp.simplify(reduce_pivot_sign(sp.together(rigid + radial))) == 0


def test_momentum_energy_gain_region(model):
    """The exact region where `momentum` adds energy: theta'-[u'-(B + s u) + B H theta'-] < 0.

    delta E = -2 B H / (H^2 + (u + s B)^2) * indicator, and the factor is positive.
    """
    law = _law(model, "momentum")
    v_minus = sp.Matrix([ud + H * thd, -(u - S.s * B) * thd])
    v_plus = sp.Matrix([law.u_d + H * law.theta_d, -(u + S.s * B) * law.theta_d])
    dE = (v_plus.dot(v_plus) - v_minus.dot(v_minus)) / 2
    indicator = thd * (ud * (B + S.s * u) + B * H * thd)
    factor = 2 * B * H / (H**2 + (u + S.s * B) ** 2)
    assert sp.simplify(reduce_pivot_sign(sp.together(dE + factor * indicator))) == 0
    # The generated indicator is this one, made dimensionless.
    dl = model.dimensionless.momentum_gain_indicator
    expect = S.th_d * (S.uh_d * (sp.sin(S.alpha) + S.s * S.uh) + sp.sin(S.alpha) * sp.cos(S.alpha) * S.th_d)
    assert sp.simplify(dl - expect) == 0


@pytest.mark.parametrize("sign", [1, -1])
def test_energy_balance_along_the_motion(model, sign):
    """dE/dt = ground power - damping power exactly, for the derived E, powers and EOM."""
    dim = model.dimensional
    M = dim.mass_matrix.subs(S.s, sign)
    F = dim.forcing.subs(S.s, sign)
    acc = M.LUsolve(F)
    E = (dim.kinetic + dim.gravitational + dim.elastic).subs(S.s, sign)
    dE = time_derivative(E, (u, th), (ud, thd), (udd, thdd)).subs({udd: acc[0], thdd: acc[1]})
    balance = dE - (dim.ground_power - dim.damping_power).subs(S.s, sign)
    assert sp.simplify(sp.together(sp.expand(balance))) == 0


def test_dimensionless_rhs_matches_dimensional():
    """The runtime's dimensionless rhs is the dimensional rhs rescaled (numeric spot check)."""
    model = build()
    dl = model.dimensionless
    vals = {H: 9.7, B: 1.47, g: 9.81, wn: 10.0, z: 0.05, u: 0.13, th: 0.02, ud: -0.4, thd: 0.3, ug: 2.0}
    for sign in (1, -1):
        M = model.dimensional.mass_matrix.subs(S.s, sign).subs(vals)
        F = model.dimensional.forcing.subs(S.s, sign).subs(vals)
        acc = [float(v) for v in M.LUsolve(F)]
        R0v = (vals[H] ** 2 + vals[B] ** 2) ** 0.5
        pv = (vals[g] / R0v) ** 0.5
        dless = {
            S.alpha: sp.atan(vals[B] / vals[H]),
            S.Omega: vals[wn] / pv,
            z: vals[z],
            S.uh: vals[u] / R0v,
            th: vals[th],
            S.uh_d: vals[ud] / (R0v * pv),
            S.th_d: vals[thd] / pv,
            S.a: vals[ug] / vals[g],
            S.s: sign,
        }
        rhs = [float(e.subs(dless)) for e in dl.rhs]
        assert rhs[2] == pytest.approx(acc[0] / (R0v * pv**2), rel=1e-12)
        assert rhs[3] == pytest.approx(acc[1] / pv**2, rel=1e-12)


def test_a_pulse_normal_form_that_does_not_hold_is_refused():
    """derive checks each pulse's normal form on its formula (the batched free-flight search
    relies on it): a scale that leaves omega/p out is refused."""
    pulse = E.mp_wavelet()
    wrong = dataclasses.replace(pulse, normal_form=dataclasses.replace(pulse.normal_form, scale=((E.A, 1),)))
    with pytest.raises(AssertionError, match="normal form of mp_wavelet does not hold"):
        derived._normal_form(wrong, derived._support(wrong))
    assert derived._normal_form(pulse, derived._support(pulse))["shape"] == ("gamma", "phi")

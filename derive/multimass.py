"""Multi-mass flexible rocking structures (model.md section 10), derived from their Lagrangian.

n point masses m_1..m_n at heights h_1 < ... < h_n on an axially rigid, laterally flexible
shear-type strut over a massless rigid base of half-width B. Mass i translates by u_i
perpendicular to the strut, in the base's frame, exactly as the paper's single mass does;
the base rocks by theta on corner s (+1 right, -1 left; s^2 = 1).

Dimensionless form (the choice of this module, documented in docs/model.md): the units are
the total mass M = sum m_i, the half diagonal R = sqrt(B^2 + h_c^2) of the centroid
h_c = sum m_i h_i / M, and 1/p with p the rocking frequency of the rigid body of the same
point masses, p^2 = g M R / I_O, I_O = sum m_i (h_i^2 + B^2). Then

* B = R sin(alpha), h_i = eta_i R cos(alpha) with alpha = atan(B / h_c), eta_i = h_i / h_c,
* m_i = mu_i M with mu_i = m_i / M (sum mu_i = 1, sum mu_i eta_i = 1),
* g = J R p^2 with J = I_O / (M R^2) = sum mu_i (eta_i^2 cos^2(alpha) + sin^2(alpha)),
* k_i = kappa_i M p^2 (stiffness ratios) and the classical damping matrix C = c M p,
* u_i = R uh_i, tau = p t, ground acceleration ug'' = a g.

For one mass (mu = eta = J = 1, kappa_1 = (omega_n/p)^2, c_11 = 2 zeta omega_n/p) this is the
paper's dimensionless model exactly (tests/test_multimass.py checks it symbolically), and
with every kappa_i -> infinity it is Housner's equation theta'' = -sin(alpha - s theta) s of
the rigid body, tau = p t. Energies are over M R^2 p^2 (= M g R / J), powers over M R^2 p^3,
angular momenta over M R^2 p, reactions over M g.

Because the Lagrangian is written in these units, no dimensional mapping is needed: the
derivation below is the dimensional one with M = R = p = 1.

This is the towers' independent derivation: their tables are written from derive.catalogue.tower
by derive.builder, and tests/test_catalogue.py compares the two ("derive twice").
"""

import functools
from dataclasses import dataclass

import sympy as sp

from . import symbols as S
from .mechanics import lagrange_equations, mass_matrix_form, time_derivative
from .mechanics import polynomial_normal as _expand
from .symbols import MultiMassSymbols, multi_mass_symbols

_xg, _xg_d = sp.symbols("x_g x_g_d", real=True)
_A = sp.Symbol("A_g", real=True)  # ground acceleration in units R p^2 (= a J)
GRAVITY = sp.Symbol("J_gravity", positive=True)  # g / (R p^2) = J while deriving (substituted at the end)


@dataclass
class MultiMass:
    """Every derived piece of the n-mass model, dimensionless (see the module docstring)."""

    sym: MultiMassSymbols
    gravity: sp.Expr  # J = g / (R p^2)
    mass_matrix: sp.Matrix  # M(q) of M q'' = F while rocking on s, q = (uh_1..uh_n, theta)
    forcing: sp.Matrix  # F(q, q', a)
    schur: sp.Expr  # D = sum mu_i (uh_i - s sin alpha)^2: det M = prod(mu) D
    rhs: sp.Matrix  # d(state)/dtau while rocking on s
    contact_mass: sp.Matrix  # diag(mu): full contact M u'' + C u' + K u = -M 1 a J
    contact_rhs: sp.Matrix  # d(state)/dtau in full contact
    uplift_guards: sp.Matrix  # (rock on right, rock on left): reaction / (M g) of the corner that lifts
    energy: sp.Matrix  # (kinetic, gravitational, elastic) over M R^2 p^2, rocking on s
    contact_energy: sp.Matrix
    power: sp.Matrix  # (ground, damping) over M R^2 p^3, rocking on s
    contact_power: sp.Matrix
    angular_momentum: sp.Matrix  # about (right, left) corner over M R^2 p, rocking on s
    impact: dict  # law -> (uh_d+ tuple, th_d+) at theta = 0, new pivot -s
    impact_full_contact: dict  # law -> bool
    impact_energy_change: dict  # law -> E after - E before (closed form where its sign is proved)
    rigid_restitution: sp.Expr  # theta'+ / theta'- of the rigid body (all u = u' = 0)
    assumptions: dict  # law -> the sentence it was derived from
    compact: dict | None = None  # rhs, contact_rhs, power, contact_power, uplift_guards with J as GRAVITY:
    # the same equations, short (J substituted unexpanded): the catalogue's tower kernels equal these

    def kernel_form(self, name: str) -> sp.Expr:
        """The compact form ``name`` of ``compact`` with J substituted, not expanded (for codegen)."""
        if self.compact is None:
            raise ValueError("this derivation has no compact forms")
        return self.compact[name].subs(GRAVITY, self.gravity)


def _positions(sym, s):
    """(X_i, Y_i) relative to the ground while rocking on corner s, and in full contact."""
    sa, ca = sp.sin(S.alpha), sp.cos(S.alpha)
    B = sa
    rocking, contact = [], []
    for u, eta in zip(sym.uh, sym.eta):
        h = eta * ca
        rocking.append(
            (
                s * B + (u - s * B) * sp.cos(S.theta) + h * sp.sin(S.theta),
                -(u - s * B) * sp.sin(S.theta) + h * sp.cos(S.theta),
            )
        )
        contact.append((u, h))
    return rocking, contact


def _velocity_at_zero(sym, rates, theta_rate, pivot):
    """Velocities (X_i', Y_i') at theta = 0 while rocking on ``pivot``."""
    ca = sp.cos(S.alpha)
    return [
        sp.Matrix([ud + eta * ca * theta_rate, -(u - pivot * sp.sin(S.alpha)) * theta_rate])
        for u, ud, eta in zip(sym.uh, rates, sym.eta)
    ]


@functools.cache
def derive(n: int, expanded: bool = True) -> MultiMass:
    """Derive the n-mass model (seconds for n = 3, tens of seconds for n = 5 to 7); cached per n.

    Parameters
    ----------
    n : int
        The number of masses, >= 1.
    expanded : bool
        Also form the expanded normal forms of the equations of motion, powers and corner
        reactions and check the compact forms (gravity J one symbol, the form the catalogue's
        tower kernels take) against them. False keeps only the compact forms, with J substituted unexpanded, in
        ``forcing``, ``rhs``, ``contact_rhs``, ``power``, ``contact_power`` and
        ``uplift_guards``, and checks the constrained equations against full contact on them:
        the same forms in a fifth less time.

    Returns
    -------
    MultiMass
        Its equations of motion, guards, energies and impact maps, dimensionless.
    """
    sym = multi_mass_symbols(n)
    mu, eta = sym.mu, sym.eta
    sa, ca = sp.sin(S.alpha), sp.cos(S.alpha)
    J = sum(m * (e**2 * ca**2 + sa**2) for m, e in zip(mu, eta))
    coords, rates = (*sym.uh, S.theta), (*sym.uh_d, S.th_d)
    accels = (*sym.uh_dd, S.th_dd)
    ground = ((_xg, _xg_d), (_xg_d, _A))
    C, K = sym.damping_matrix(), sym.stiffness_matrix()
    u_vec, ud_vec = sp.Matrix(sym.uh), sp.Matrix(sym.uh_d)
    elastic = _expand((u_vec.T * K * u_vec)[0] / 2)
    rayleigh = (ud_vec.T * C * ud_vec)[0] / 2
    # The derivation keeps gravity J as one symbol (GRAVITY) and substitutes it at the end: the
    # equations stay short (the compact forms the kernels are generated from), and the expanded
    # normal forms below are those forms with J written out.
    to_a = {_A: S.a * GRAVITY}

    def full(expr):
        return _expand(expr.subs(GRAVITY, J)) if expanded else expr.subs(GRAVITY, J)

    def d_dt(expr):
        return time_derivative(expr, coords, rates, accels, ground[:1])

    rocking, contact = _positions(sym, S.s)
    vel = [(d_dt(_xg + X), d_dt(Y)) for X, Y in rocking]
    T = sum(m * (vx**2 + vy**2) for m, (vx, vy) in zip(mu, vel)) / 2
    V = GRAVITY * sum(m * Y for m, (_, Y) in zip(mu, rocking)) + elastic
    residuals = [_expand(r) for r in lagrange_equations(T - V, rayleigh, coords, rates, accels, ground)]
    if any(r.has(_xg) or r.has(_xg_d) for r in residuals):
        raise AssertionError("ground displacement or velocity left in the equations of motion")
    M, F_compact = mass_matrix_form(residuals, accels)
    F_compact = F_compact.applyfunc(lambda e: _expand(e.subs(to_a)))
    M, F = M.applyfunc(_expand), F_compact.applyfunc(full)

    # M is an arrow matrix: diag(mu) for the u_i, mu_i h_i beside it, and sum mu_i (d_i^2 + h_i^2)
    # in the corner (d_i = u_i - s B); its Schur complement is D = sum mu_i d_i^2, so the solve
    # is explicit for every n: theta'' = (F_th - sum h_i F_i) / D, u_i'' = F_i / mu_i - h_i theta''.
    h = [e * ca for e in eta]
    arrow = sp.zeros(n + 1, n + 1)
    for i in range(n):
        arrow[i, i] = mu[i]
        arrow[i, n] = arrow[n, i] = mu[i] * h[i]
    arrow[n, n] = sum(m * ((u - S.s * sa) ** 2 + hi**2) for m, u, hi in zip(mu, sym.uh, h))
    if (M - arrow).applyfunc(_expand) != sp.zeros(n + 1, n + 1):
        raise AssertionError("the rocking mass matrix is not the arrow matrix of the point masses")
    D = sum(m * (sa - S.s * u) ** 2 for m, u in zip(mu, sym.uh))

    def solve(forcing):
        th_dd = (forcing[n] - sum(hi * forcing[i] for i, hi in enumerate(h))) / D
        return sp.Matrix([*sym.uh_d, S.th_d, *(forcing[i] / mu[i] - h[i] * th_dd for i in range(n)), th_dd])

    rhs, rhs_compact = solve(F), solve(F_compact)

    # Full contact: X_i = x_g + u_i, Y_i = h_i: the linear shear building.
    Tc = sum(m * d_dt(_xg + X) ** 2 for m, (X, _) in zip(mu, contact)) / 2
    Vc = GRAVITY * sum(m * Y for m, (_, Y) in zip(mu, contact)) + elastic
    c_res = lagrange_equations(Tc - Vc, rayleigh, sym.uh, sym.uh_d, sym.uh_dd, ground)
    Mc, Fc = mass_matrix_form([_expand(r) for r in c_res], sym.uh_dd)
    if Mc != sp.diag(*mu):
        raise AssertionError("the full-contact mass matrix is not diag(m_i)")
    contact_compact = [_expand(Fc[i].subs(to_a) / mu[i]) for i in range(n)]
    contact_u_dd = [full(e) for e in contact_compact]
    zero = sp.Integer(0)
    contact_rhs = sp.Matrix([*sym.uh_d, zero, *contact_u_dd, zero])
    contact_rhs_compact = sp.Matrix([*sym.uh_d, zero, *contact_compact, zero])

    # Corner reactions in full contact: rocking about -k with the constraint that corner k
    # stays down (its height phi = 0) enforced by the multiplier lam, its upward force.
    lam = sp.Symbol("lam", real=True)
    reactions, compact_reactions = {}, {}
    for k in (1, -1):
        pivot = -k
        phi = -(k * sa - pivot * sa) * sp.sin(S.theta)
        grad = sp.Matrix([sp.diff(phi, q) for q in coords])
        qdd = sp.Matrix([*sym.uh_dd, 0])
        # the same reaction from the compact forms (gravity one symbol), for the kernel
        eqs_c = (M.subs(S.s, pivot) * qdd - F_compact.subs(S.s, pivot) - lam * grad).subs({S.theta: 0, S.th_d: 0})
        row_c = _expand(eqs_c[n].subs(dict(zip(sym.uh_dd, contact_compact))))
        lam_c = -row_c.subs(lam, 0) / sp.diff(row_c, lam)
        compact_reactions[k] = lam_c / GRAVITY
        if not expanded:  # the u rows carry no multiplier: they are the full-contact equations
            for i in range(n):
                residual = _expand(eqs_c[i].subs(sym.uh_dd[i], contact_compact[i]))
                if residual != 0 or eqs_c[i].has(lam):
                    raise AssertionError(f"the constrained rocking equations disagree with full contact: {residual}")
            reactions[k] = compact_reactions[k].subs(GRAVITY, J)
            continue
        eqs = (M.subs(S.s, pivot) * qdd - F.subs(S.s, pivot) - lam * grad).subs({S.theta: 0, S.th_d: 0})
        for i in range(n):  # the u rows carry no multiplier: they are the full-contact equations
            residual = _expand(eqs[i].subs(sym.uh_dd[i], contact_u_dd[i]))
            if residual != 0 or eqs[i].has(lam):
                raise AssertionError(f"the constrained rocking equations disagree with full contact: {residual}")
        row = _expand(eqs[n].subs(dict(zip(sym.uh_dd, contact_u_dd))))
        sol = {lam: -row.subs(lam, 0) / sp.diff(row, lam)}
        reactions[k] = sp.factor_terms(_expand(sol[lam] / J))
        if (
            sp.diff(row_c, lam) != sp.diff(row, lam)
            or _expand(row_c.subs(lam, 0).subs(GRAVITY, J) - row.subs(lam, 0)) != 0
        ):
            raise AssertionError("the compact corner reaction is not the expanded one")
    uplift = sp.Matrix([reactions[-1], reactions[1]])  # left lifts: rock on right; and the mirror

    # Energies, powers and angular momenta in the frame of the ground.
    vel_rel = [(_expand(vx.subs(_xg_d, 0)), _expand(vy)) for vx, vy in vel]
    kinetic = _expand(sum(m * (vx**2 + vy**2) for m, (vx, vy) in zip(mu, vel_rel)) / 2)
    gravitational = J * sum(m * Y for m, (_, Y) in zip(mu, rocking))
    energy = sp.Matrix([kinetic, _expand(gravitational), elastic])
    contact_energy = sp.Matrix(
        [
            _expand(sum(m * ud**2 for m, ud in zip(mu, sym.uh_d)) / 2),
            _expand(J * sum(m * hi for m, hi in zip(mu, h))),
            elastic,
        ]
    )
    damping_power = _expand((ud_vec.T * C * ud_vec)[0])
    power_compact = sp.Matrix([_expand(-S.a * GRAVITY * sum(m * vx for m, (vx, _) in zip(mu, vel_rel))), damping_power])
    contact_power_compact = sp.Matrix(
        [_expand(-S.a * GRAVITY * sum(m * ud for m, ud in zip(mu, sym.uh_d))), damping_power]
    )
    power, contact_power = power_compact.applyfunc(full), contact_power_compact.applyfunc(full)
    ang = sp.Matrix(
        [
            _expand(sum(m * ((X - k * sa) * vy - Y * vx) for m, (X, Y), (vx, vy) in zip(mu, rocking, vel_rel)))
            for k in (1, -1)
        ]
    )

    impact, full_contact, d_energy, assumptions = _impact_maps(sym, energy, contact_energy)
    rigid_r = sp.factor_terms(
        _expand(impact["momentum"][1].subs(dict.fromkeys(sym.uh, 0)).subs(dict.fromkeys(sym.uh_d, 0)) / S.th_d)
    )
    compact = {
        "rhs": rhs_compact,
        "contact_rhs": contact_rhs_compact,
        "power": power_compact,
        "contact_power": contact_power_compact,
        "uplift_guards": sp.Matrix([compact_reactions[-1], compact_reactions[1]]),
    }
    return MultiMass(
        sym,
        J,
        M,
        F,
        D,
        rhs,
        sp.diag(*mu),
        contact_rhs,
        uplift,
        energy,
        contact_energy,
        power,
        contact_power,
        ang,
        impact,
        full_contact,
        d_energy,
        rigid_r,
        assumptions,
        compact,
    )


def _impact_maps(sym, energy, contact_energy):
    """The four laws at theta = 0, pre-impact pivot s, new pivot -s, each from its assumption."""
    mu, n = sym.mu, sym.n
    sa = sp.sin(S.alpha)
    v_minus = _velocity_at_zero(sym, sym.uh_d, S.th_d, S.s)
    tp = sp.Symbol("theta_d_plus", real=True)
    # Positions relative to the new corner (-s B, 0) at theta = 0.
    arms = [sp.Matrix([u + S.s * sa, eta * sp.cos(S.alpha)]) for u, eta in zip(sym.uh, sym.eta)]

    def momentum_new_corner(vels):
        return sum(m * (d[0] * v[1] - d[1] * v[0]) for m, d, v in zip(mu, arms, vels))

    L_minus = momentum_new_corner(v_minus)
    maps, full, assumptions = {}, {}, {}
    zeros = tuple(sp.Integer(0) for _ in range(n))
    # rigid: the structure is rigid during the impulse, which acts through the new corner: the
    # motion after it is a rotation about the new corner (u' = 0) whose rate conserves the
    # angular momentum about that corner (the impulse has no moment about it). This is the
    # mass-weighted projection of the velocities on the rigid rotation (Carnot: no gain).
    rate = _linear_root(momentum_new_corner(_velocity_at_zero(sym, zeros, tp, -S.s)) - L_minus, tp)
    maps["rigid"], full["rigid"] = (zeros, rate), False
    assumptions["rigid"] = (
        "the structure acts rigidly during the impulse through the new corner: "
        "the elastic rates vanish and the angular momentum about the new corner "
        "is conserved"
    )
    # momentum: angular momentum about the new corner conserved, every u_i' unchanged.
    rate = _linear_root(momentum_new_corner(_velocity_at_zero(sym, sym.uh_d, tp, -S.s)) - L_minus, tp)
    maps["momentum"], full["momentum"] = (tuple(sym.uh_d), rate), False
    assumptions["momentum"] = (
        "the angular momentum about the new corner is conserved and every elastic rate u_i' is unchanged"
    )
    # sticking: both corners land and stay (massless base); the impulse on each mass is vertical
    # (along the axially rigid strut) and destroys its vertical velocity: X_i' is kept.
    maps["sticking"] = (tuple(_expand(v[0]) for v in v_minus), sp.Integer(0))
    full["sticking"] = True
    assumptions["sticking"] = (
        "both corners land and stay down (massless base): the impulse on each "
        "mass is vertical and destroys its vertical velocity"
    )
    maps["restitution"], full["restitution"] = (tuple(sym.uh_d), S.r * S.th_d), False
    assumptions["restitution"] = "a user coefficient r on the rotation rate, every u_i' unchanged"

    before = sum(energy).subs(S.theta, 0)
    d_energy, in_rate = {}, {}
    for law, (ud_plus, td_plus) in maps.items():
        plus = dict(zip(sym.uh_d, ud_plus))
        plus[S.th_d] = tp
        after = sum(contact_energy if full[law] else energy.subs(S.s, -S.s)).subs(S.theta, 0)
        in_rate[law] = _expand(after.subs(plus, simultaneous=True) - before)
        d_energy[law] = in_rate[law].subs(tp, td_plus)
    # The closed forms whose sign shows, checked against the direct difference as polynomials
    # (the rate's denominator cleared), not by simplification.
    v_rigid = _velocity_at_zero(sym, zeros, tp, -S.s)
    closed = {
        "rigid": -sum(m * (a - b).dot(a - b) for m, a, b in zip(mu, v_minus, v_rigid)) / 2,
        "sticking": -sum(m * v[1] ** 2 for m, v in zip(mu, v_minus)) / 2,
    }
    for law, form in closed.items():
        num, den = sp.fraction(maps[law][1]) if maps[law][1] != 0 else (sp.Integer(0), sp.Integer(1))
        if not vanishes_at(_expand(form - in_rate[law]), tp, num, den):
            raise AssertionError(f"the energy change of the {law!r} law is not its closed form")
        d_energy[law] = form.subs(tp, maps[law][1])
    return maps, full, d_energy, assumptions


def vanishes_at(expr: sp.Expr, x: sp.Symbol, num: sp.Expr, den: sp.Expr) -> bool:
    """Whether the polynomial ``expr`` in ``x`` vanishes at x = num/den on s^2 = 1 and
    sin(alpha)^2 + cos(alpha)^2 = 1: its numerator sum_k c_k num^k den^(d-k), formed in SymPy's
    polynomial ring (far cheaper than expanding expressions), reduces to 0 modulo those two
    relations (a Groebner basis: their leading terms are coprime). An exact proof, not a test
    at points.

    Parameters
    ----------
    expr : sympy.Expr
        A polynomial in ``x`` (coefficients polynomial in the other symbols, sin and cos of alpha).
    x : sympy.Symbol
        Its variable.
    num, den : sympy.Expr
        The root's numerator and denominator (polynomials).

    Returns
    -------
    bool
    """
    from sympy.polys.domains import QQ
    from sympy.polys.rings import ring

    sa, ca = sp.Symbol("sin_alpha"), sp.Symbol("cos_alpha")
    trig = {sp.sin(S.alpha): sa, sp.cos(S.alpha): ca}
    expr, num, den = (sp.sympify(e).subs(trig) for e in (expr, num, den))
    others = (expr.free_symbols | num.free_symbols | den.free_symbols) - {x, sa, ca}
    R, *gens = ring((x, sa, ca, *sorted(others, key=str)), QQ)
    poly, N, D = R(expr), R(num), R(den)
    if not poly:
        return True
    degree = poly.degree(gens[0])
    cleared = R(0)
    for monom, coeff in poly.terms():
        k = monom[0]
        cleared += R({(0, *monom[1:]): coeff}) * N**k * D ** (degree - k)
    s_gen = gens[3 + sorted(others, key=str).index(S.s)] if S.s in others else None
    relations = [gens[1] ** 2 + gens[2] ** 2 - 1] + ([s_gen**2 - 1] if s_gen is not None else [])
    return not cleared.rem(relations)


def _linear_root(expr, x):
    """The root of an expression linear in x, numerator and denominator in normal form."""
    expr = _expand(expr)
    slope = _expand(sp.diff(expr, x))
    if _expand(expr - slope * x - expr.subs(x, 0)) != 0:
        raise AssertionError(f"{expr} is not linear in {x}")
    return sp.factor_terms(_expand(-expr.subs(x, 0))) / sp.factor_terms(slope)

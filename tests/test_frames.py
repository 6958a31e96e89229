"""Mechanisms with several pivots (issue 27): the rocking frame of Makris & Vassiliou (2013) derived
as a mechanism of column parts under a carried cap beam, against the closed forms of its
equivalent block (derived by hand in docs/model.md), over whole histories; a mechanism of the
user's own; and the descriptions that are not mechanisms the toolkit derives, refused."""

import math

import numpy as np
import pytest
import sympy as sp

import rocking as R
from rocking import usermodel as U
from rocking.derive import catalogue
from rocking.derive import symbols as S
from rocking.derive.user import GRAVITY, derive

m, m_b = sp.symbols("m m_b", positive=True)


@pytest.mark.parametrize("n_columns", [2, 3])
def test_the_derived_frame_is_the_closed_form_block(n_columns):
    """alpha, p_hat^2 and the `rigid` law's theta'+/theta'- of the derivation equal the closed forms."""
    dm = derive(catalogue.rocking_frame_definition(n_columns))
    gamma = m_b / (n_columns * m)
    alpha = sp.atan(S.B / S.H)
    p_squared = 3 * GRAVITY / (4 * sp.sqrt(S.B**2 + S.H**2))
    assert sp.simplify(dm.scales["alpha"] - alpha) == 0
    assert sp.simplify(dm.scales["p"] ** 2 - p_squared * (1 + 2 * gamma) / (1 + 3 * gamma)) == 0
    r_hat = (1 - sp.Rational(3, 2) * sp.sin(alpha) ** 2 + 3 * gamma * sp.cos(2 * alpha)) / (1 + 3 * gamma)
    assert sp.simplify(sp.expand_trig(dm.impact["rigid"][1] / S.th_d - r_hat)) == 0
    # uplift on the right corner where the ground acceleration reaches -g tan(alpha), and so on the left
    for entry, side in zip(dm.uplift_guards, (1, -1)):
        at = sp.solve(sp.Eq(entry.subs({S.s: side}), 0), S.a)
        assert [sp.simplify(a + side * S.B / S.H) for a in at] == [0]  # the ground pushes the other way
    # the rigid law loses energy: -(1 - r_hat^2) of the kinetic energy
    kinetic = dm.energy[0].subs(S.theta, 0)
    assert sp.simplify(dm.impact_energy_change["rigid"] + (1 - r_hat**2) * kinetic) == 0


@pytest.fixture(scope="module")
def frames():
    """Frames of a light and of a heavy beam, two and three columns."""
    return {
        (2, "light"): R.RockingFrame(H=2.0, B=0.3, column_mass=2000.0, beam_mass=500.0),
        (2, "heavy"): R.RockingFrame(H=2.0, B=0.3, column_mass=2000.0, beam_mass=12000.0),
        (3, "heavy"): R.RockingFrame(H=1.5, B=0.2, column_mass=1000.0, beam_mass=9000.0, n_columns=3),
    }


def _events(response):
    return [(e.kind, e.phase_before, e.phase_after) for e in response.events], [e.t for e in response.events]


@pytest.mark.parametrize("key", [(2, "light"), (2, "heavy"), (3, "heavy")])
@pytest.mark.parametrize("excitation", ["wavelet", "record"])
def test_the_frame_rocks_as_its_equivalent_block_over_whole_histories(frames, key, excitation):
    """theta(t) to 1e-9 relative and events equal: the frame under its `rigid` law against the
    rectangular block of p_hat under the `restitution` law of r_hat (closed forms). The record
    (a near-fault one at 0.6 of its amplitude) overturns the three-column frame, which ends both
    histories there."""
    frame = frames[key]
    block, law = frame.equivalent_block()
    assert frame.p == pytest.approx(block.p, rel=1e-13) and frame.alpha == pytest.approx(block.alpha, rel=1e-13)
    if excitation == "wavelet":  # 1.3 times the uplift acceleration at 2 p: theta_max about 0.4 alpha
        omega = 2.0 * frame.p
        pulse = R.MPWavelet(A=1.3 * 9.81 * math.tan(frame.alpha) / omega, omega=omega, gamma=2.0, phi=0.0)
        t_end = 15.0
    else:
        record = R.records.load("p695:nearfield_pulse:1:a").as_ground_acceleration()
        pulse = R.GroundAcceleration(record.t, 0.6 * record.a)
        t_end = 25.0
    t_eval = np.linspace(0.0, t_end, 2001)
    mine, theirs = (
        R.simulate(s, pulse, impact=i, t_end=t_end, t_eval=t_eval) for s, i in ((frame, "rigid"), (block, law))
    )
    assert theirs.n_uplifts >= 1 and len(theirs.events) >= 10
    assert _events(mine)[0] == _events(theirs)[0] and mine.overturned == theirs.overturned
    np.testing.assert_allclose(_events(mine)[1], _events(theirs)[1], rtol=1e-9, atol=1e-12)
    assert mine.t.shape == theirs.t.shape  # an overturn ends both histories
    scale = np.max(np.abs(theirs.theta))
    np.testing.assert_allclose(mine.theta, theirs.theta, rtol=1e-9, atol=1e-9 * scale)
    assert theirs.overturned == (key == (3, "heavy") and excitation == "record")


def test_a_heavier_beam_makes_the_frame_rock_as_a_larger_block(frames):
    """Makris & Vassiliou's observation, from the derived frames: at one alpha, p_hat falls as gamma
    grows (the frame rocks as a larger, more stable block) and its impacts lose more (r_hat tends
    to cos 2 alpha < 1 - 1.5 sin^2 alpha)."""
    light, heavy = frames[(2, "light")], frames[(2, "heavy")]
    assert heavy.gamma > light.gamma and heavy.alpha == pytest.approx(light.alpha)
    assert heavy.p < light.p and heavy.equivalent_restitution < light.equivalent_restitution
    assert math.cos(2 * heavy.alpha) < heavy.equivalent_restitution


def test_frame_inputs_are_checked():
    for bad, match in (
        (dict(H=-1.0), "H"),
        (dict(beam_mass=-1.0), "beam_mass"),
        (dict(beam_mass=math.nan), "beam_mass"),
        (dict(n_columns=1), "n_columns"),
        (dict(n_columns=2.0), "n_columns"),
        (dict(n_columns=99), "gamma"),
    ):
        with pytest.raises(ValueError, match=match):
            R.RockingFrame(**{**dict(H=2.0, B=0.3, column_mass=2000.0, beam_mass=500.0), **bad})


# --- A mechanism of the user's own, and the descriptions refused ----------------------

theta, theta_d, u, u_d = sp.symbols("theta theta_d u u_d", real=True)
h, b, mc, mb, mr, k, c = sp.symbols("h b m_c m_b m_r k c", positive=True)
s = U.PIVOT_SIDE
PARAMETERS = (
    U.Parameter(h, "length"),
    U.Parameter(b, "length"),
    U.Parameter(mc, "mass"),
    U.Parameter(mb, "mass"),
)


ROCKING = (U.Coordinate(theta, "rocking", theta_d),)


def _frame(bodies, parts=None, coordinates=ROCKING, **extra):
    parts = parts or (U.Part("left", b, -2 * b), U.Part("right", b, 2 * b))
    return U.RockingModel(
        "my_frame", coordinates, bodies, None, extra.pop("parameters", PARAMETERS), parts=parts, **extra
    )


def _columns():
    return tuple(U.Body(mc, 0, h, inertia=mc * (b**2 + h**2) / 3, part=name) for name in ("left", "right"))


def _beam(*carriers, x=0):
    return U.Body(
        mb,
        x,
        2 * h,
        name="beam",
        carried_by=carriers or (U.Carry("left", -s * b, 2 * h), U.Carry("right", -s * b, 2 * h)),
    )


def test_a_users_frame_is_the_catalogues(frames, tmp_path):
    """The frame written with the user API (the tutorial's) runs as RockingFrame does."""
    mine = U.load(U.generate(_frame((*_columns(), _beam())), tmp_path / "frame")).structure(
        h=2.0, b=0.3, m_c=2000.0, m_b=500.0
    )
    theirs = frames[(2, "light")]
    assert mine.p == pytest.approx(theirs.p, rel=1e-14) and mine.alpha == pytest.approx(theirs.alpha, rel=1e-14)
    omega = 2.0 * theirs.p
    pulse = R.MPWavelet(A=1.3 * 9.81 * math.tan(theirs.alpha) / omega, omega=omega, gamma=2.0, phi=0.3)
    a, z = (R.simulate(x, pulse, t_end=10.0, t_eval=np.linspace(0, 10, 501)) for x in (mine, theirs))
    assert _events(a)[0] == _events(z)[0] and a.n_uplifts >= 1
    np.testing.assert_allclose(a.theta, z.theta, rtol=1e-10, atol=1e-12)


def test_a_mechanism_with_a_flexible_roof(tmp_path):
    """A frame whose beam carries a roof mass on a spring (a coordinate beside theta): in full
    contact the roof oscillates at sqrt(k/m_r); the `rigid` law never adds energy."""
    roof = U.Body(mr, u, 2 * h, name="roof", carried_by=(U.Carry("left", -s * b, 2 * h),))
    model = _frame(
        (*_columns(), _beam(), roof),
        coordinates=(U.Coordinate(theta, "rocking", theta_d), U.Coordinate(u, "length", u_d, "roof displacement")),
        parameters=(*PARAMETERS, U.Parameter(mr, "mass"), U.Parameter(k, "stiffness"), U.Parameter(c, "damping")),
        potential=k * u**2 / 2,
        dissipation=c * u_d**2 / 2,
    )
    structure = U.load(U.generate(model, tmp_path / "roof")).structure(
        h=2.0, b=0.3, m_c=2000.0, m_b=500.0, m_r=1000.0, k=4e5, c=2e3
    )
    assert structure.natural_frequencies()[0] == pytest.approx(math.sqrt(4e5 / 1000.0), rel=1e-12)
    omega = 2.0 * structure.p
    pulse = R.MPWavelet(A=1.5 * 9.81 * math.tan(structure.alpha) / omega, omega=omega, gamma=2.0, phi=0.0)
    response = R.simulate(structure, pulse, t_end=12.0)
    impacts = [e for e in response.events if e.kind == "impact" and not e.returned_to_contact]
    assert response.n_uplifts >= 1 and impacts
    assert all(e.energy_after <= e.energy_before + 1e-9 * abs(e.energy_before) for e in impacts)
    assert all(e.angular_momentum_after == pytest.approx(e.angular_momentum_before, rel=1e-9) for e in impacts)


@pytest.mark.parametrize(
    ("bodies", "parts", "match"),
    [
        # the beam as a point mass fixed to one column: the other column is not held
        ((*_columns(), U.Body(mb, 0, 2 * h, part="left")), None, "not linked"),
        # a beam on columns of two heights: their tops move apart
        (
            (*_columns(), _beam(U.Carry("left", -s * b, 2 * h), U.Carry("right", -s * b, 3 * h))),
            None,
            "move apart",
        ),
        # a pin, not a corner
        ((*_columns(), _beam()), (U.Part("left", 0, -2 * b), U.Part("right", b, 2 * b)), "half_width > 0"),
        # a body on no part
        ((*_columns(), U.Body(mb, 0, 2 * h)), None, "belongs to no part"),
        # a pivot-dependent place of a fixed body
        ((U.Body(mc, -s * b, h, part="left"), _columns()[1], _beam()), None, "pivot side"),
        # fixed and carried at once
        ((*_columns(), U.Body(mb, 0, 2 * h, part="left", carried_by=_beam().carried_by)), None, "one of part="),
        # a part that carries nothing
        (
            (*_columns(), _beam()),
            (U.Part("left", b, -2 * b), U.Part("right", b, 2 * b), U.Part("idle", b, 6 * b)),
            "carries no body",
        ),
        # a carrier that is not a part
        ((*_columns(), _beam(U.Carry("left", -s * b, 2 * h), U.Carry("middle", -s * b, 2 * h))), None, "not one of"),
    ],
)
def test_what_is_not_a_mechanism_is_refused(bodies, parts, match):
    with pytest.raises(ValueError, match=match):
        derive(_frame(bodies, parts))


def test_a_half_width_beside_parts_and_a_stray_pivot_symbol_are_refused():
    with pytest.raises(ValueError, match="half_width=None"):
        derive(
            U.RockingModel(
                "x",
                (U.Coordinate(theta, "rocking", theta_d),),
                (*_columns(), _beam()),
                b,
                PARAMETERS,
                parts=(U.Part("left", b, -2 * b), U.Part("right", b, 2 * b)),
            )
        )
    stray = sp.Symbol("s")
    with pytest.raises(ValueError, match="PIVOT_SIDE"):
        derive(_frame((*_columns(), _beam(U.Carry("left", -stray * b, 2 * h), U.Carry("right", -stray * b, 2 * h)))))


def test_a_frame_maps_and_sweeps_on_processes_as_its_block(frames):
    """A demand map of the frame is the equivalent block's under r_hat; a sweep of frames on
    spawned processes (each builds the frame's engine from the cases' verified source) equals the
    threaded run bit for bit."""
    import concurrent.futures as cf
    import multiprocessing

    frame = frames[(2, "heavy")]
    block, law = frame.equivalent_block()
    grid = dict(omega_over_p=[2.0, 4.0], amplitude=[0.6, 1.2])
    mine = R.maps.demand_map("1B", structure=frame, **grid)
    theirs = R.maps.demand_map("1B", structure=block, impact=law, **grid)
    np.testing.assert_allclose(mine["demand"].values, theirs["demand"].values, rtol=1e-9)
    assert np.all(mine["demand"].values > 0)
    structures = [R.RockingFrame(H=2.0, B=0.3, column_mass=2000.0, beam_mass=mb) for mb in (0.0, 2000.0, 8000.0)]
    cases = U.sweep_cases(structures, R.MPWavelet(A=0.4, omega=4.0, gamma=2.0, phi=0.0))
    threads = R.sweep.run_sweep(cases, R.Execution(workers=2, use_cache=False, chunk_size=1)).summaries
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        procs = R.sweep.run_sweep(cases, R.Execution(workers=pool, use_cache=False, chunk_size=1)).summaries
    np.testing.assert_array_equal(procs, threads)


def test_a_structure_file_describes_a_frame(tmp_path):
    from rocking.structure_files import load_structure

    path = tmp_path / "frame.toml"
    path.write_text('model = "rocking-frame"\nH = 2.0\nB = 0.3\ncolumn_mass = 2000.0\nbeam_mass = 500.0\n')
    frame = load_structure(path)
    assert isinstance(frame, R.RockingFrame) and frame.n_columns == 2 and frame.beam_mass == 500.0
    path.write_text('model = "rocking-frame"\nH = 2.0\nB = 0.3\ncolumn_mass = 2000.0\n')
    with pytest.raises(ValueError, match="column_mass"):
        load_structure(path)
    path.write_text('model = "rocking-frame"\nH = 2.0\nB = 0.3\ncolumn_mass = 2000.0\nbeam_mass = 1.0\nn_columns = 1\n')
    with pytest.raises(ValueError, match="n_columns"):
        load_structure(path)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: U.RockingModel("x", ROCKING, (U.Body(mc, 0, h),), None, PARAMETERS), "half_width is missing"),
        (lambda: U.RockingModel("x", ROCKING, (U.Body(mc, 0, h),), b, PARAMETERS, parts=None), "a sequence of Part"),
        (lambda: _frame((*_columns(), _beam()), (U.Part("left", None, -2 * b), U.Part("right", b, 2 * b))), "missing"),
        (lambda: _frame((*_columns(), _beam()), (U.Part(3, b, -2 * b), U.Part("right", b, 2 * b))), "identifiers"),
        (
            lambda: _frame(
                (*_columns(), _beam(U.Carry("left", -s * b + u, 2 * h), U.Carry("right", -s * b, 2 * h))),
                coordinates=(*ROCKING, U.Coordinate(u, "length", u_d)),
                potential=u**2,
            ),
            "fixed in their parts",
        ),
        (lambda: _frame((*_columns(), U.Body(mb, 0, 2 * h, part="rigth"))), "names part 'rigth'"),
        (
            lambda: _frame((*_columns(), U.Body(mb, 0, 2 * h, inertia=mb, carried_by=_beam().carried_by))),
            "give inertia=0",
        ),
        (
            lambda: _frame((*_columns(), U.Body(mb, 0, 2 * h, inertia=object(), carried_by=_beam().carried_by))),
            "not a SymPy expression",
        ),
    ],
)
def test_half_described_mechanisms_get_a_message_not_a_traceback(make, match):
    """Found by a review: each of these once raised an AttributeError or a TypeError."""
    with pytest.raises(ValueError, match=match):
        derive(make())


def test_a_carried_body_on_one_base_has_a_digest_of_its_own():
    on_base = (U.Body(mc, 0, h), U.Body(mb, 0, 2 * h, carried_by=(U.Carry("", -s * b, 2 * h),)))
    a = U.RockingModel("x", ROCKING, on_base, b, PARAMETERS)
    c = U.RockingModel("x", ROCKING, (on_base[0], U.Body(mb, 0, 2 * h)), b, PARAMETERS)
    assert U.definition_digest(a) != U.definition_digest(c)
    # and a catalogue model is cached by its definition, not by its name alone
    assert U.catalogue_model(a).digest != U.catalogue_model(c).digest


def test_lists_and_float_round_off_are_taken():
    """Sequences where tuples are written, and carrying points equal but for float rounding."""
    parts = [U.Part("left", b, -2 * b), U.Part("right", b, 2 * b)]
    beam = U.Body(
        mb, 0, 2 * h, carried_by=[U.Carry("left", -s * b, 2 * h), U.Carry("right", -s * b, (0.1 + 0.2) * h / 0.15)]
    )
    dm = derive(U.RockingModel("lists", ROCKING, (*_columns(), beam), None, PARAMETERS, parts=parts))
    assert dm.scales["alpha"] == sp.atan(b / h)

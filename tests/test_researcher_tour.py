"""A researcher's tour of the one model pipeline: the paper's structure, a shipped tower and a
user-defined model each go through simulate(), a demand map, a rocking spectrum and a sweep on
threads, on spawned processes and on a Dask LocalCluster, by the same calls, and stop early alike
(a settled run keeps the whole run's theta_max, bit for bit)."""

import concurrent.futures as cf
import multiprocessing

import numpy as np
import pytest
from test_usermodel import tmd_model, tmd_structure

import rocking as R
from rocking import usermodel as um
from rocking._engine import layout

SETTLED = R.IntegratorOptions(stop_when_settled=True)
WHOLE = R.IntegratorOptions(stop_when_settled=False)
FAMILY = (2.0, 4.0, 8.0, 16.0)  # omega_n/p of the family's first mode [-]


@pytest.fixture(scope="module")
def structures(tmp_path_factory):
    user = um.load(um.generate(tmd_model(), tmp_path_factory.mktemp("tmd")))
    return {
        "paper": R.FlexibleStructure(H=10.0, B=1.5, omega_n=8.0, zeta=0.05),
        "tower": R.MultiMassStructure(
            B=1.5, heights=(4.0, 8.0, 12.0), masses=(1.0, 1.0, 1.5), stiffnesses=(6e3, 5e3, 4e3), zeta=0.03
        ),
        "user model": tmd_structure(user),
    }


@pytest.fixture(scope="module")
def pool():
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as executor:
        yield executor


@pytest.fixture(scope="module")
def client():
    import distributed  # a test extra: the cluster part is never skipped

    with (
        distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as cl,
        distributed.Client(cl) as c,
    ):
        yield c


def _pulse(structure):
    """A pulse at three times p that rocks each structure to about half its slenderness."""
    terms = structure.model_terms()
    return R.MPWavelet(A=0.5 * 9.81 * np.tan(terms.alpha), omega=3 * terms.p, gamma=2.0, phi=0.0)


@pytest.mark.parametrize("name", ["paper", "tower", "user model"])
def test_each_structure_takes_the_same_calls_everywhere_and_stops_early_alike(structures, pool, client, name):
    structure = structures[name]
    terms = structure.model_terms()
    pulse = _pulse(structure)
    assert 0.1 < R.simulate(structure, pulse).theta_max / terms.alpha < 1

    demand = R.maps.demand_map("1B", structure=structure, omega_over_p=[2.0, 4.0], amplitude=[0.5, 1.0])
    assert demand["demand"].shape == (2, 2) and np.all(np.isfinite(demand["demand"].values))

    grid = np.array(FAMILY) * terms.p
    spectrum = R.spectra.structure_spectrum(pulse, structure, omega_n=grid)
    assert np.all(np.isfinite(spectrum.theta_max_over_alpha)) and len(set(spectrum.theta_max_over_alpha)) > 1

    family = [R.spectra.with_first_frequency(structure, w) for w in grid]

    def sweep(options, workers):
        cases = R.sweep.structure_cases(family, pulse, dim="omega_n", coords=grid, t_end=60 / terms.p, options=options)
        return R.sweep.run_sweep(cases, R.Execution(workers=workers, use_cache=False, chunk_size=1))

    threads = sweep(SETTLED, 2)
    settled = threads.summaries[:, layout.SUM["SETTLED"]]
    assert np.all(settled == 1), f"{name}: every run settles early after the pulse"
    whole = sweep(WHOLE, 2).summaries
    assert not np.any(whole[:, layout.SUM["SETTLED"]])
    theta_max = layout.SUM["THETA_MAX"]
    np.testing.assert_array_equal(threads.summaries[:, theta_max], whole[:, theta_max])
    np.testing.assert_array_equal(sweep(SETTLED, pool).summaries, threads.summaries)
    np.testing.assert_array_equal(sweep(SETTLED, client).summaries, threads.summaries)


@pytest.mark.parametrize("name", ["paper", "tower", "user model"])
def test_a_sweep_under_vertical_motion_is_the_same_everywhere(structures, pool, client, name):
    """A vertical pulse that falls faster than g part of the time: every case on threads, on
    processes and on Dask equals its single run, free flight included."""
    structure = structures[name]
    terms = structure.model_terms()
    pulse = _pulse(structure)
    vertical = R.SinePulse(-1.2 * 9.81, 0.6 * terms.p)  # gravity falls, then 1 + a_v/g < 0 where sin > 1/1.2
    grid = np.array(FAMILY) * terms.p
    family = [R.spectra.with_first_frequency(structure, w) for w in grid]
    cases = R.sweep.structure_cases(family, pulse, dim="omega_n", coords=grid, vertical=vertical)

    def run(workers):
        return R.sweep.run_sweep(cases, R.Execution(workers=workers, use_cache=False, chunk_size=1))

    threads = run(2)
    np.testing.assert_array_equal(run(pool).summaries, threads.summaries)
    np.testing.assert_array_equal(run(client).summaries, threads.summaries)
    with pytest.warns(RuntimeWarning, match="free flight"):
        alone = [R.simulate(s, pulse, vertical=vertical) for s in family]
    np.testing.assert_allclose(threads.field("theta_max"), [r.theta_max for r in alone], rtol=1e-12)
    assert np.all(threads.field("theta_max") > 0.02 * terms.alpha), "the check needs runs that rock first"
    assert threads.field("free_flight").tolist() == [1.0] * len(family)
    assert all(r.t_free_flight == pytest.approx(alone[0].t_free_flight, rel=1e-12) for r in alone)

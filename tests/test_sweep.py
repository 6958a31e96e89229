"""The sweep engine: agreement with simulate(), the cache, resumption, failures, executors."""

import concurrent.futures as cf
import math

import numpy as np
import pytest

import rocking as R
from rocking import Execution, IntegratorOptions, sweep
from rocking._engine import build as engine
from rocking._engine import layout as L

G = 9.81


def _small_cases(**over):
    coords = dict(omega_n_over_p=[4.0, 24.0], omega_over_p=[2.0, 5.0], amplitude=[0.4, 1.2], gamma=1.0, phi=0.3)
    coords.update(over)
    return sweep.wavelet_cases(coords, alpha=0.15, zeta=0.05)


def test_a_sweep_point_equals_the_single_simulation(tmp_path):
    cases = _small_cases()
    ds = sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path)).to_dataset()
    alpha, i, j, k = 0.15, 1, 0, 1
    s = R.FlexibleStructure.from_dimensionless(1.0, alpha, cases.coords["omega_n_over_p"][i], 0.05)
    w = R.MPWavelet(1.2 * G * math.tan(alpha), 2.0, 1.0, 0.3)
    one = R.simulate(s, w)
    # the same compiled integration of the same dimensionless problem: equal to round-off
    assert float(ds.theta_max_over_alpha[i, j, k]) == pytest.approx(one.theta_max_over_alpha, rel=1e-12)
    assert int(ds.n_impacts[i, j, k]) == one.n_impacts


def test_rigid_sweep_point_equals_housner_simulation():
    cases = sweep.wavelet_cases(
        dict(omega_n_over_p="rigid", omega_over_p=[3.0], amplitude=[0.8], gamma=1.0, phi=0.0), alpha=0.2
    )
    value = float(sweep.run_sweep(cases, execution=Execution(use_cache=False)).to_dataset().theta_max_over_alpha[0, 0])
    one = R.simulate(R.RigidBlock.from_dimensionless(1.0, 0.2), R.MPWavelet(0.8 * G * math.tan(0.2), 3.0, 1.0, 0.0))
    assert value == pytest.approx(one.theta_max_over_alpha, rel=1e-12)


def test_record_cases_equal_simulate_with_the_record():
    t = np.arange(0, 6, 0.01)
    rec = R.GroundAcceleration(t, 3.0 * np.sin(2.5 * t) * np.exp(-0.3 * t))
    cases = sweep.excitation_cases(rec, p=1.2, alpha=0.15, omega_n_over_p=[5.0, 12.0], zeta=0.05)
    ds = sweep.run_sweep(cases, execution=Execution(use_cache=False)).to_dataset()
    for i, ratio in enumerate([5.0, 12.0]):
        one = R.simulate(R.FlexibleStructure.from_dimensionless(1.2, 0.15, ratio, 0.05), rec)
        assert float(ds.theta_max_over_alpha[i]) == pytest.approx(one.theta_max_over_alpha, rel=1e-12)


def test_cache_hit_returns_identical_data(tmp_path):
    cases = _small_cases()
    first = sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=3))
    second = sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=3))
    assert first.n_computed_chunks == 3 and second.n_cached_chunks == 3 and second.n_computed_chunks == 0
    np.testing.assert_array_equal(first.summaries, second.summaries)


def test_changed_parameter_or_code_version_misses(tmp_path, monkeypatch):
    sweep.run_sweep(_small_cases(), execution=Execution(cache_dir=tmp_path))
    changed = sweep.run_sweep(_small_cases(phi=0.31), execution=Execution(cache_dir=tmp_path))
    assert changed.n_cached_chunks == 0
    monkeypatch.setattr(engine, "code_version", lambda: "another-version")
    assert sweep.run_sweep(_small_cases(), execution=Execution(cache_dir=tmp_path)).n_cached_chunks == 0


def test_no_cache_writes_nothing(tmp_path):
    sweep.run_sweep(_small_cases(), execution=Execution(cache_dir=tmp_path, use_cache=False))
    assert not any(tmp_path.iterdir())


def test_an_interrupted_sweep_resumes_without_recomputing_finished_chunks(tmp_path, monkeypatch):
    cases = _small_cases()
    real = sweep._run_chunk
    calls = []

    def interrupted(cfg, *rest):
        calls.append(len(cfg))
        if len(calls) == 2:
            raise KeyboardInterrupt  # the user stops the sweep during the second chunk
        return real(cfg, *rest)

    monkeypatch.setattr(sweep, "_run_chunk", interrupted)
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=2))
    assert len(list(tmp_path.glob("*.chunk"))) == 1
    monkeypatch.setattr(sweep, "_run_chunk", real)
    resumed = sweep.run_sweep(cases, execution=Execution(cache_dir=tmp_path, chunk_size=2))
    assert resumed.n_cached_chunks == 1 and resumed.n_computed_chunks == 3
    fresh = sweep.run_sweep(cases, execution=Execution(use_cache=False, chunk_size=2))
    np.testing.assert_array_equal(resumed.summaries, fresh.summaries)
    assert not list(tmp_path.glob(".tmp-*"))  # no partial file left by the interruption


def test_a_failed_case_is_reported_without_losing_the_others():
    cases = _small_cases()
    cases.icfg[3, L.ICFG["MAX_STEPS"]] = 5  # cannot finish, even when retried
    with pytest.warns(RuntimeWarning, match="1 of 8 cases failed"):
        result = sweep.run_sweep(cases, execution=Execution(use_cache=False))
    ds = result.to_dataset()
    flat = ds.theta_max_over_alpha.values.ravel()
    assert np.isnan(flat[3]) and np.all(np.isfinite(np.delete(flat, 3)))
    assert ds.status.values.ravel()[3] == -1 and ds.attrs["n_failed"] == 1


def test_a_chunk_that_raises_is_reported_and_the_others_kept(monkeypatch):
    real = sweep._run_chunk

    def flaky(cfg, icfg, exc, table):
        if exc[0, 1] == 5.0 and icfg[0, 0] == 0 and cfg[0, L.CFG["PARAMS"] + 1] == 24.0:  # omega_n/p
            raise RuntimeError("worker lost")
        return real(cfg, icfg, exc, table)

    monkeypatch.setattr(sweep, "_run_chunk", flaky)
    with pytest.warns(RuntimeWarning):
        result = sweep.run_sweep(_small_cases(), execution=Execution(use_cache=False, chunk_size=2))
    assert result.errors and "worker lost" in result.errors[0][1]
    assert result.failed.sum() == 2 and np.isfinite(result.field("theta_max")).sum() == 6


def test_threads_and_processes_equal_the_serial_run():
    cases = _small_cases()
    serial = sweep.run_sweep(cases, execution=Execution(use_cache=False, chunk_size=2)).summaries
    threads = sweep.run_sweep(cases, execution=Execution(workers=2, use_cache=False, chunk_size=2)).summaries
    np.testing.assert_array_equal(serial, threads)
    with cf.ProcessPoolExecutor(2) as pool:
        procs = sweep.run_sweep(cases, execution=Execution(workers=pool, use_cache=False, chunk_size=2)).summaries
    np.testing.assert_array_equal(serial, procs)


def test_a_dask_local_cluster_run_equals_the_local_run():
    distributed = pytest.importorskip("distributed")
    cases = _small_cases()
    local = sweep.run_sweep(cases, execution=Execution(use_cache=False, chunk_size=3)).summaries
    with (
        distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as cl,
        distributed.Client(cl) as client,
    ):
        remote = sweep.run_sweep(cases, execution=Execution(workers=client, use_cache=False, chunk_size=3)).summaries
    np.testing.assert_array_equal(local, remote)


def test_dataset_has_coordinates_units_and_parameters(tmp_path):
    ds = sweep.run_sweep(_small_cases(), execution=Execution(cache_dir=tmp_path)).to_dataset()
    assert ds.theta_max_over_alpha.dims == ("omega_n_over_p", "omega_over_p", "amplitude")
    assert ds.attrs["alpha"] == 0.15 and ds.attrs["gamma"] == 1.0 and ds.attrs["code_version"]
    assert ds.omega_over_p.attrs["units"] == "1"
    path = tmp_path / "map.nc"
    ds.to_netcdf(path, engine="scipy")
    import xarray as xr

    back = xr.load_dataset(path, engine="scipy")
    np.testing.assert_array_equal(back.theta_max_over_alpha.values, ds.theta_max_over_alpha.values)


@pytest.mark.parametrize(
    "coords, message",
    [
        (dict(omega_n_over_p=4.0, omega_over_p=[-1.0], amplitude=1.0, gamma=1.0, phi=0.0), "omega/p"),
        (dict(omega_n_over_p="elastic", omega_over_p=[2.0], amplitude=1.0, gamma=1.0, phi=0.0), "model"),
        (dict(omega_n_over_p=4.0, omega_over_p=[2.0], amplitude=1.0, gamma=1.0), "phi"),
        (dict(omega_n_over_p=4.0, omega_over_p=[np.nan], amplitude=1.0, gamma=1.0, phi=0.0), "finite"),
        (dict(omega_n_over_p=4.0, omega_over_p=[2.0], amplitude=1.0, gamma=1.0, phi=0.0, beta=1), "unknown"),
    ],
)
def test_bad_sweep_input_is_a_clear_value_error(coords, message):
    with pytest.raises(ValueError, match=message):
        sweep.wavelet_cases(coords, alpha=0.15)


@pytest.mark.parametrize(
    "bad, message",
    [
        (dict(alpha=2.0), "alpha"),
        (dict(alpha=-0.1), "alpha"),
        (dict(options=IntegratorOptions), "IntegratorOptions"),
        (dict(free_tau=-5.0), "free_tau"),
        (dict(zeta=5.0), "zeta"),
    ],
)
def test_wavelet_cases_validate_as_simulate_does(bad, message):
    coords = dict(omega_n_over_p=4.0, omega_over_p=[2.0], amplitude=0.5, gamma=1.0, phi=0.0)
    with pytest.raises(ValueError, match=message):
        sweep.wavelet_cases(coords, **{"alpha": 0.15, **bad})

"""Demand maps: agreement with simulate(), statistics over bins, Fig. 10 regions, SDM map,
figures, and the `map` / `exceedance` commands through an argparse harness."""

import math

import numpy as np
import pytest
import xarray as xr

from rocking import Execution, FlexibleStructure, G, MPWavelet, RigidBlock, bins, constants, maps, simulate
from rocking.cli.options import parse_grid

from cli_helper import run
from map_fixtures import synthetic_bin_maps

# The map and simulate() run the same compiled engine with the same tolerances; they differ
# only by the dimensional scaling (p = 1.3 rad/s below), i.e. by rounding.
SAME_ENGINE_RTOL = 1e-9


@pytest.fixture
def cache(tmp_path):
    return tmp_path / "sweeps"


def test_bad_map_inputs(cache):
    with pytest.raises(ValueError, match="alpha"):
        maps.demand_map("1A", 4.0, [2.0], [0.5], alpha=2.0, execution=Execution(cache_dir=cache))
    with pytest.raises(ValueError, match="omega_n_over_p"):
        maps.demand_map("1A", -4.0, [2.0], [0.5], execution=Execution(cache_dir=cache))
    with pytest.raises(ValueError, match="rigid"):
        maps.demand_map("1A", "stiff", [2.0], [0.5], execution=Execution(cache_dir=cache))
    with pytest.raises(ValueError, match="amplitude"):
        maps.demand_map("1A", 4.0, [2.0], [0.0, 0.5], execution=Execution(cache_dir=cache))
    with pytest.raises(ValueError, match="gamma > 0"):
        maps.demand_map((0.0, 0.1), 4.0, [2.0], [0.5], execution=Execution(cache_dir=cache))


@pytest.mark.parametrize("structure, amplitude", [(4.0, 0.8), ("rigid", 0.6)])
def test_a_map_point_is_the_single_simulation(structure, amplitude, cache):
    b = bins.get_bin("2B")
    ds = maps.demand_map("2B", structure, [1.8, 2.5], [0.3, amplitude], execution=Execution(cache_dir=cache))
    p, alpha = 1.3, 0.15
    body = (
        RigidBlock.from_dimensionless(p, alpha)
        if structure == "rigid"
        else FlexibleStructure.from_dimensionless(p, alpha, structure, 0.05)
    )
    response = simulate(body, MPWavelet(amplitude * G * math.tan(alpha) / p, 2.5 * p, b.gamma, b.phi))
    point = ds.sel(omega_over_p=2.5, amplitude=amplitude)
    assert response.theta_max_over_alpha > 0.05  # a point that rocks, so the check means something
    assert float(point.theta_max_over_alpha) == pytest.approx(response.theta_max_over_alpha, rel=SAME_ENGINE_RTOL)
    assert bool(point.overturned) == response.overturned


def test_bins_in_one_sweep_are_each_bins_own_map(cache):
    """Stacking the bins' cases keeps each row with its bin: bin_maps agrees with demand_map per bin."""
    grid = ([2.0, 3.5], [0.4, 0.9])
    together = maps.bin_maps(10.0, *grid, execution=Execution(cache_dir=cache))
    assert together.demand.dims == ("bin", "omega_over_p", "amplitude") and together.sizes["bin"] == 20
    for name in ("1A", "3C", "5D"):
        alone = maps.demand_map(name, 10.0, *grid, execution=Execution(use_cache=False))
        np.testing.assert_array_equal(
            together.theta_max_over_alpha.sel(bin=name).values, alone.theta_max_over_alpha.values
        )
        assert float(together.gamma.sel(bin=name)) == bins.get_bin(name).gamma
    assert together.demand.max() > 0  # the maps are not trivially zero


def test_demand_is_capped_at_one_and_one_when_overturned():
    theta = xr.DataArray([0.3, 1.7, 0.95, np.nan])
    overturned = xr.DataArray([False, False, True, False])
    np.testing.assert_array_equal(maps.capped_demand(theta, overturned).values, [0.3, 1.0, 1.0, np.nan])


def test_statistics_over_bins_on_known_values():
    values = np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [4.0, 0.0], [10.0, 5.0]])  # (bin, point)
    ds = xr.Dataset({"demand": (("bin", "point"), values)}, coords={"bin": list("abcde")})
    stats = maps.bin_statistics(ds)
    np.testing.assert_array_equal(stats["median"], [3.0, 0.0])
    np.testing.assert_array_equal(stats["maximum"], [10.0, 5.0])
    # MAD: median |x - 3| of [2, 1, 0, 1, 7] = 1; median |x - 0| of [0, 0, 0, 0, 5] = 0
    np.testing.assert_array_equal(stats["mad"], [1.0, 0.0])
    ds["demand"][0, 1] = np.nan  # a failed case
    stats = maps.bin_statistics(ds)
    assert np.isnan(stats["median"][1]) and np.isnan(stats["mad"][1]) and stats["median"][0] == 3.0
    with pytest.raises(ValueError, match="no 'bin'"):
        maps.bin_statistics(ds.isel(bin=0))


def test_fig10_regions():
    regions = maps.sensitivity_regions([3.0, 4.0, 5.0], [0.2, 0.3])
    assert regions.sensitive_rocking.dims == ("omega_over_p", "amplitude")
    np.testing.assert_array_equal(regions.sensitive_rocking, [[True, True], [False, False], [False, False]])
    # A omega/(g tan alpha) = amplitude * omega/p: 0.6 0.9 | 0.8 1.2 | 1.0 1.5 against 1.25
    np.testing.assert_array_equal(regions.sensitive_uplift, [[True, True], [True, True], [True, False]])
    np.testing.assert_array_equal(regions.reliable, [[False, False], [False, False], [False, True]])
    np.testing.assert_allclose(maps.sensitive_uplift_curve([1.0, 2.5]), [1.25, 0.5])


def test_sdm_map_is_the_mean_of_its_spectra(cache):
    ds = maps.sdm_map("1A", [2.0, 3.0], [0.6, 1.2], n_omega_n=4, execution=Execution(cache_dir=cache))
    omega_n = ds.omega_n_over_p.values
    np.testing.assert_allclose(omega_n, [2, 18, 34, 50])
    expected = np.trapezoid(ds.demand.values, omega_n, axis=0) / 48.0
    np.testing.assert_allclose(ds.sdm.values, expected, rtol=1e-12)  # same trapezoid sum, rounding only
    assert 0 < ds.sdm.max() <= 1
    with pytest.raises(ValueError, match="omega_n0"):
        maps.sdm_map("1A", [2.0], [0.5], omega_n0=50, omega_nf=2, execution=Execution(cache_dir=cache))


def test_figures_draw(tmp_path):
    from rocking import probability
    from rocking.plots import maps as plot_maps

    maps_ds = synthetic_bin_maps()
    one = maps_ds.isel(bin=0).assign_coords(gamma=1.0, phi=0.0)
    stats = maps.bin_statistics(maps_ds)
    lam = probability.exceedance(maps_ds, [0.1, 0.25]).expand_dims(structure=["4.0"])
    figures = {
        "map.png": lambda path: plot_maps.plot_demand_map(one, path),
        "fig15.png": lambda path: plot_maps.plot_bin_statistics([stats, stats], path),
        "fig16.png": lambda path: plot_maps.plot_mad([stats], path),
        "fig18.png": lambda path: plot_maps.plot_exceedance(xr.Dataset({"exceedance": lam}), path),
        "pbin.png": lambda path: plot_maps.plot_bin_probabilities(probability.bin_probabilities(), path),
    }
    for name, draw in figures.items():
        draw(tmp_path / name)
        assert (tmp_path / name).stat().st_size > 10_000, name  # a real image, not an empty canvas


# --- the commands -----------------------------------------------------------------------------


def test_parse_grid():
    np.testing.assert_allclose(parse_grid("1:8:3", "--x"), [1, 4.5, 8])
    for bad in ("1:8", "1:8:0", "a:b:c", "1:8:3:4"):
        with pytest.raises(ValueError, match="START:STOP:N"):
            parse_grid(bad, "--x")


def test_cli_map_writes_netcdf_that_reads_back(tmp_path, capsys):
    out, png = tmp_path / "m.nc", tmp_path / "m.png"
    status, stdout, _ = run(
        [
            "map",
            "--bin",
            "1B",
            "--omega-n-over-p",
            "4",
            "--omega-over-p",
            "2:4:3",
            "--amplitude",
            "0.4:1.2:3",
            "--cache",
            str(tmp_path / "c"),
            "--out",
            str(out),
            "--plot",
            str(png),
        ],
        capsys,
    )
    assert status == 0 and str(out) in stdout and png.stat().st_size > 10_000
    back = xr.open_dataset(out, engine="scipy")
    direct = maps.demand_map("1B", 4.0, [2, 3, 4], [0.4, 0.8, 1.2], execution=Execution(use_cache=False))
    np.testing.assert_array_equal(back.theta_max_over_alpha.values, direct.theta_max_over_alpha.values)
    np.testing.assert_array_equal(back.overturned.values, direct.overturned.values.astype(np.int8))
    assert back.attrs["structure"] == "4.0"


def test_cli_map_full_runs_turns_the_early_stop_off(tmp_path, capsys):
    """`rocking map` stops runs whose demand is settled unless --full-runs; both give the same
    theta_max, only the full runs count every impact."""
    grid = ["--bin", "1B", "--omega-n-over-p", "4", "--omega-over-p", "2:4:2", "--amplitude", "0.6:1.0:2", "--no-cache"]
    maps_of = {}
    for extra in ([], ["--full-runs"]):
        out = tmp_path / f"m{len(extra)}.nc"
        status, _, _ = run(["map", *grid, "--out", str(out), *extra], capsys)
        assert status == 0
        maps_of[bool(extra)] = xr.open_dataset(out, engine="scipy")
    stopped, full = maps_of[False], maps_of[True]
    assert stopped.attrs["n_settled"] > 0 and full.attrs["n_settled"] == 0
    np.testing.assert_array_equal(stopped.theta_max_over_alpha.values, full.theta_max_over_alpha.values)


def test_cli_map_all_bins_and_exceedance(tmp_path, capsys):
    grid = ["--omega-over-p", "2:4:2", "--amplitude", "0.5:1:2", "--cache", str(tmp_path / "c")]
    status, _, _ = run(
        ["map", "--all-bins", "--omega-n-over-p", "rigid", *grid, "--out", str(tmp_path / "b.nc")], capsys
    )
    assert status == 0
    back = xr.open_dataset(tmp_path / "b.nc", engine="scipy")
    assert list(back.bin.values.astype(str)) == list(bins.BIN_NAMES)
    np.testing.assert_array_equal(back.median_demand.values, back.demand.median("bin").values)
    status, stdout, _ = run(
        ["exceedance", "--omega-n-over-p", "4,rigid", "--x", "0.1,0.25", *grid, "--out", str(tmp_path / "e.nc")], capsys
    )
    assert status == 0 and "sum P(Bin) = 0.873" in stdout and "P695" in stdout
    lam = xr.open_dataset(tmp_path / "e.nc", engine="scipy").exceedance
    assert lam.dims == ("structure", "x", "omega_over_p", "amplitude") and lam.shape == (2, 2, 2, 2)
    assert float(lam.max()) > 0 and bool((lam.sel(x=0.1) >= lam.sel(x=0.25)).all())


@pytest.mark.parametrize(
    "argv, message",
    [
        (["map", "--omega-n-over-p", "4", "--out", "x.nc"], "pulse shape"),
        (["map", "--gamma", "1", "--omega-n-over-p", "4", "--out", "x.nc"], "--gamma and --phi"),
        (["map", "--bin", "9Z", "--omega-n-over-p", "4", "--out", "x.nc", "--omega-over-p", "2:3:2"], "unknown bin"),
        (["map", "--bin", "1A", "--omega-n-over-p", "soft", "--out", "x.nc"], "omega-n-over-p"),
        (["map", "--bin", "1A", "--omega-n-over-p", "4", "--amplitude", "1:2", "--out", "x.nc"], "START:STOP:N"),
        (["exceedance", "--omega-n-over-p", "4", "--x", "a", "--out", "x.nc"], "--x"),
        (
            [
                "exceedance",
                "--omega-n-over-p",
                "4",
                "--x",
                "0.1",
                "--gamma-normal",
                "2",
                "--out",
                "x.nc",
                "--omega-over-p",
                "2:3:1",
                "--amplitude",
                "1:1:1",
            ],
            "MEAN,SD",
        ),
    ],
)
def test_cli_bad_input_is_one_line_and_status_2(argv, message, capsys, tmp_path):
    status, _, err = run(argv, capsys)
    assert status == 2 and message in err and len(err.strip().splitlines()) == 1


def test_cli_sdm_map_writes_netcdf(tmp_path, capsys):
    import xarray as xr

    out = tmp_path / "sdm.nc"
    status, _, err = run(
        [
            "map",
            "--sdm",
            "--bin",
            "1A",
            "--omega-over-p",
            "2:6:2",
            "--amplitude",
            "0.5:1:2",
            "--omega-n",
            "2:50:4",
            "--out",
            str(out),
            "--no-cache",
        ],
        capsys,
    )
    assert status == 0, err
    ds = xr.load_dataset(out, engine="scipy")
    assert ds.sdm.shape == (2, 2) and np.all((ds.sdm >= 0) & (ds.sdm <= 1))
    status, _, err = run(["map", "--sdm", "--omega-n-over-p", "4", "--bin", "1A", "--out", str(out)], capsys)
    assert status == 2 and "--sdm" in err


def test_the_permissible_amplitude_is_derived_from_a_max():
    """Issue 11: the paper's permissible range A <= 1.5 m/s, A p/(g tan alpha) <= 1.01 for its
    structure, is derived (not typed) and bounds the default amplitude axis."""
    assert constants.A_MAX == 1.5
    bound = maps.permissible_amplitude(1.0, 0.15)
    assert bound == pytest.approx(1.5 / (9.81 * math.tan(0.15)), rel=1e-12)
    assert round(bound, 2) == 1.01
    assert maps.permissible_amplitude(0.5, 0.15) == pytest.approx(bound / 2, rel=1e-12)
    assert maps.DEFAULT_AMPLITUDE[0] == maps.AMPLITUDE_MIN and maps.DEFAULT_AMPLITUDE[-1] == pytest.approx(bound)
    assert maps.amplitude_grid(5, alpha=0.2)[-1] == pytest.approx(maps.permissible_amplitude(1.0, 0.2))
    assert maps.amplitude_grid(5, beyond_permissible=True)[-1] == maps.EXTENDED_AMPLITUDE_MAX
    for bad in (dict(p=0.0), dict(alpha=0.0), dict(alpha=2.0), dict(a_max=-1.0), dict(p=float("nan"))):
        with pytest.raises(ValueError, match="permissible_amplitude needs"):
            maps.permissible_amplitude(**bad)


def test_map_amplitude_axis_defaults_to_the_permissible_range(tmp_path, capsys):
    ds = maps.demand_map("1A", "rigid", [2.0], None, execution=Execution(use_cache=False))
    assert float(ds.amplitude.max()) == pytest.approx(maps.permissible_amplitude(1.0, 0.15))
    assert ds.attrs["permissible_amplitude"] == pytest.approx(maps.permissible_amplitude(1.0, 0.15))
    common = ["map", "--bin", "1A", "--omega-n-over-p", "rigid", "--omega-over-p", "2:2:1", "--no-cache"]
    status, _, _ = run([*common, "--out", str(tmp_path / "a.nc")], capsys)
    assert status == 0
    amplitude = xr.open_dataset(tmp_path / "a.nc", engine="scipy").amplitude.values
    assert amplitude.size == 30 and amplitude.max() == pytest.approx(maps.permissible_amplitude(1.0, 0.15))
    status, _, _ = run([*common, "--beyond-permissible", "--out", str(tmp_path / "b.nc")], capsys)
    assert status == 0
    assert xr.open_dataset(tmp_path / "b.nc", engine="scipy").amplitude.values.max() == pytest.approx(1.5)
    status, _, err = run(
        [*common, "--beyond-permissible", "--amplitude", "0.1:2:3", "--out", str(tmp_path / "c.nc")], capsys
    )
    assert status == 2 and "not both" in err


def test_cli_exceedance_can_normalise_p_bin(tmp_path, capsys):
    grid = ["--omega-over-p", "2:4:2", "--amplitude", "0.5:1:2", "--cache", str(tmp_path / "c")]
    status, stdout, _ = run(
        [
            "exceedance",
            "--omega-n-over-p",
            "rigid",
            "--x",
            "0.1",
            *grid,
            "--normalize",
            "--out",
            str(tmp_path / "n.nc"),
        ],
        capsys,
    )
    assert status == 0 and "sum P(Bin) = 0.873, normalised to 1" in stdout
    ds = xr.open_dataset(tmp_path / "n.nc", engine="scipy")
    assert float(ds.p_bin.sum()) == pytest.approx(1.0, rel=1e-9) and ds.attrs["normalized"] == 1


def test_a_model_name_in_place_of_omega_n_over_p_says_what_it_takes():
    # regression: "model must be 'flexible', ... got 'flexible'"
    from rocking import maps

    with pytest.raises(ValueError, match=r"got 'flexible'; for the flexible structure give its omega_n/p as numbers"):
        maps.demand_map("1B", "flexible", [2.0], [0.5])


def test_any_rocking_structure_stands_for_its_own_groups_in_a_map():
    # a FlexibleStructure passed in place of omega_n_over_p is the map of its own omega_n/p
    import rocking as R
    from rocking import maps

    s = R.FlexibleStructure.from_dimensionless(2.0, 0.15, 4.0, 0.05)
    by_structure = maps.demand_map("1B", s, [2.0, 3.0], [0.3, 0.6], alpha=s.alpha, zeta=s.zeta)
    by_numbers = maps.demand_map("1B", 4.0, [2.0, 3.0], [0.3, 0.6], alpha=s.alpha, zeta=s.zeta)
    np.testing.assert_allclose(
        by_structure["theta_max_over_alpha"].values.ravel(),
        by_numbers["theta_max_over_alpha"].values.ravel(),
        rtol=1e-12,
    )
    with pytest.raises(ValueError, match="does not rock"):
        maps.demand_map("1B", R.LinearOscillator(5.0, 0.05), [2.0], [0.5], alpha=0.15)

"""What spectra are compared with (rocking.comparisons): Kendall's tau of Table 2, and scaled
records against their wavelets (Figs. 7-9)."""

import math

import numpy as np
import pytest

from rocking import Execution
from rocking.comparisons import kendall_table, record_wavelet_spectra
from rocking.records import load
from rocking.spectra import rocking_spectrum

ALPHA, ZETA = 0.15, 0.05  # the paper's structure (Sect. 3.1.1)


@pytest.fixture(scope="module")
def record():
    return load("p695:nearfield_pulse:1:a")


def test_kendall_table_known_ranking():
    # x against sdm: of the 6 pairs, 5 concordant and 1 discordant (the last two): tau = 4/6.
    table = [
        {"pgv": 1.0, "tp": 4.0, "pga_g": 0.3},
        {"pgv": 2.0, "tp": 3.0, "pga_g": 0.3},
        {"pgv": 3.0, "tp": 2.0, "pga_g": 0.3},
        {"pgv": 4.0, "tp": 1.0, "pga_g": 0.3},
    ]
    sdm = [0.1, 0.2, 0.4, 0.3]
    result = kendall_table(table, sdm, ims=("pgv", "tp", "pga_g"))
    assert result["pgv"].tau == pytest.approx(2 / 3, rel=1e-12) and result["pgv"].n == 4
    assert result["tp"].tau == pytest.approx(-2 / 3, rel=1e-12)
    assert math.isnan(result["pga_g"].tau)  # the same for every record: no ranking
    assert 0 < result["pgv"].p_value <= 1


def test_kendall_table_on_scaled_records(record):
    """Scaled copies of one record: every amplitude measure grows with the factor, so it ranks the
    SDMs exactly when they grow too (tau = 1) and inversely when they fall (tau = -1)."""
    records = [record.scaled(f) for f in (0.5, 1.0, 1.5, 2.0, 3.0)]
    ims = ("pga_g", "a_rms_g", "miv", "pgv")
    fast = dict(periods=np.array([1.0, 2.0]))  # T_vs is not ranked here: skip its 400-period spectrum
    rising = kendall_table(records, [0.1, 0.2, 0.3, 0.5, 0.9], ims=ims, **fast)
    falling = kendall_table(records, [0.9, 0.5, 0.3, 0.2, 0.1], ims=ims, **fast)
    assert all(rising[name].tau == pytest.approx(1.0) for name in ims)
    assert all(falling[name].tau == pytest.approx(-1.0) for name in ims)


def test_kendall_table_bad_input(record):
    with pytest.raises(ValueError, match="2 records but"):
        kendall_table([{"pgv": 1}, {"pgv": 2}], [0.1, 0.2, 0.3], ims=["pgv"])
    with pytest.raises(ValueError, match="no intensity measure 'pgv'"):
        kendall_table([{"pga_g": 1}, {"pga_g": 2}], [0.1, 0.2], ims=["pgv"])
    with pytest.raises(ValueError, match="finite"):
        kendall_table([{"pgv": 1}, {"pgv": 2}], [0.1, math.nan], ims=["pgv"])
    with pytest.raises(ValueError, match="not a Record"):
        kendall_table([1.0, 2.0], [0.1, 0.2])


def test_record_against_wavelet(record, tmp_path):
    """For a good fit (El Centro #6: Ep 0.04, Eth 0.92) at omega/p = 5, A p/(g tan alpha) = 0.3, the
    paper (Sect. 3.3.2) finds the wavelet within 0.1 alpha of the record's response; so do we
    (measured 0.04 alpha)."""
    grid = np.linspace(2.0, 30.0, 15)
    c = record_wavelet_spectra(record, [(5.0, 0.3)], omega_n_over_p=grid, execution=Execution(use_cache=False))
    assert c.record.shape == c.wavelet.shape == (1, grid.size)
    assert np.max(c.record_capped) > 0.1  # it rocks
    assert np.max(np.abs(c.record_capped - c.wavelet_capped)) < 0.1
    # The record's spectrum is the rocking spectrum of the scaled record on a structure of size p
    # (omega_n = grid * p, divided by p again inside: round-off in omega_n/p, 4e-15 measured).
    s = c.scaled[0]
    direct = rocking_spectrum(
        s.record, p=s.p, alpha=ALPHA, zeta=ZETA, omega_n=grid * s.p, execution=Execution(use_cache=False)
    )
    np.testing.assert_allclose(direct.theta_max_over_alpha, c.record[0], rtol=1e-12, atol=0)
    ds = c.to_dataset()
    assert ds["p"].values[0] == s.p and ds["record_theta_max_over_alpha"].shape == (1, grid.size)
    png = tmp_path / "fig7.png"
    c.plot(png)
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_record_against_wavelet_bad_input(record):
    with pytest.raises(ValueError, match="at least one target"):
        record_wavelet_spectra(record, [])
    with pytest.raises(ValueError, match="pairs"):
        record_wavelet_spectra(record, [5.0])

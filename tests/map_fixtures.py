"""Synthetic demand maps for tests that draw or reduce maps without running a sweep."""

import numpy as np
import xarray as xr

from rocking import bins


def synthetic_bin_maps():
    """A demand map of each of the 20 bins on a 6 x 5 (omega/p, A p/(g tan alpha)) grid, each a
    scaled copy of one smooth field capped at 1 [-], labelled as the structure omega_n/p = 4."""
    w, a = np.linspace(1, 8, 6), np.linspace(0.1, 1.5, 5)
    field = np.minimum(np.outer(w, a) / 6, 1.0)
    return xr.Dataset(
        {"demand": (("bin", "omega_over_p", "amplitude"), np.stack([field * (0.5 + k / 20) for k in range(20)]))},
        coords={"bin": list(bins.BIN_NAMES), "omega_over_p": w, "amplitude": a},
        attrs={"structure": "4.0"},
    )

"""The bins of Table 3 (rocking.bins): their ranges, representative wavelets and the binning of fits."""

import math

import pytest

from rocking import bins
from rocking.bins import GAMMA_BINS, PHI_BINS, pulse_bin


def test_twenty_bins_with_their_representative_wavelets():
    assert bins.BIN_NAMES == tuple(f"{n}{c}" for n in "12345" for c in "ABCD")
    assert (bins.get_bin("1B").gamma, bins.get_bin("1B").phi) == (1.0, math.pi / 4)
    assert bins.get_bin("5c").gamma == 3.375 and bins.get_bin("5C").gamma_range == (2.75, 4.0)
    assert bins.get_bin("3A").phi == 0.0 and bins.get_bin("2D").phi == pytest.approx(3 * math.pi / 4)
    for b in bins.BINS:  # the ranges are fitting's, and fitting bins each representative into its own bin
        assert b.gamma_range in GAMMA_BINS and b.phi_range in PHI_BINS
        assert pulse_bin(b.gamma, b.phi) == b.name
    assert bins.wavelet_shape("4d") == (bins.get_bin("4D").gamma, bins.get_bin("4D").phi)
    assert bins.wavelet_shape((1.5, 0.2)) == (1.5, 0.2)


@pytest.mark.parametrize("bad", ["6A", "1E", "", None])
def test_unknown_bin_is_a_clear_error(bad):
    with pytest.raises(ValueError, match=r"bin|shape"):
        bins.wavelet_shape(bad)

"""Smoothing of the wear distribution (wearlib/update/smoothing.py): ISO 16610-21 Gaussian, area-conserving."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wearlib.update.smoothing import (
    gaussian_sigma,
    gaussian_transmission,
    smooth_distribution,
    trapezoid_weights,
    worn_area,
)

CUTOFF = 5e-3  # m


def _amplitude(s, d, wavelength, interior):
    """Least-squares amplitude of the sinusoid of ``wavelength`` in d over the ``interior`` mask."""
    k = 2 * np.pi / wavelength
    basis = np.column_stack((np.ones(interior.sum()), np.sin(k * s[interior]), np.cos(k * s[interior])))
    coef, *_ = np.linalg.lstsq(basis, d[interior], rcond=None)
    return math.hypot(coef[1], coef[2])


def test_sigma_matches_iso_definition():
    # ISO 16610-21: sigma = alpha lc / sqrt(2 pi), alpha = sqrt(ln2 / pi): 0.18739 lc
    assert gaussian_sigma(1.0) == pytest.approx(0.187390625, rel=1e-6)
    assert gaussian_transmission(CUTOFF, CUTOFF) == pytest.approx(0.5, rel=1e-12)


def test_area_conserved_on_nonuniform_grid_with_wear_at_the_ends():
    rng = np.random.default_rng(7)
    s = np.cumsum(rng.uniform(0.05e-3, 0.3e-3, 600))
    d = np.abs(rng.normal(0, 1e-6, s.size))
    d[:20] += 5e-6  # wear against both ends of the grid: the kernel must not leak it out
    d[-15:] += 4e-6
    out = smooth_distribution(s, d, CUTOFF)
    assert worn_area(s, out) == pytest.approx(worn_area(s, d), rel=1e-3)
    assert abs(worn_area(s, out) / worn_area(s, d) - 1) < 1e-12  # in fact to rounding
    assert out.min() >= 0.0


def test_narrow_spike_is_spread_to_the_gaussian_kernel():
    h = 0.05e-3
    s = np.arange(0, 0.1, h)
    d = np.zeros_like(s)
    centre = s.size // 2
    d[centre - 2 : centre + 3] = 1e-5  # a 0.25 mm wide spike, 20 times narrower than the cutoff
    out = smooth_distribution(s, d, CUTOFF)
    area = worn_area(s, d)
    sigma = gaussian_sigma(CUTOFF)
    # a spike much narrower than the kernel becomes the kernel itself: peak = area / (sigma sqrt(2 pi))
    assert out.max() == pytest.approx(area / (sigma * math.sqrt(2 * math.pi)), rel=0.01)
    assert out.max() < 0.15 * d.max()  # the peak falls by a factor of ~9
    above = s[out > 0.5 * out.max()]
    assert above[-1] - above[0] == pytest.approx(2 * math.sqrt(2 * math.log(2)) * sigma, rel=0.05)  # FWHM
    assert out.min() >= 0.0


@pytest.mark.parametrize("ratio", [10.0, 3.0, 1.0, 0.5])
def test_sinusoid_transmission_follows_iso(ratio):
    wavelength = ratio * CUTOFF
    h = 0.05e-3
    s = np.arange(0, 0.3, h)
    d = 2e-5 + 1e-5 * np.sin(2 * np.pi * s / wavelength)
    out = smooth_distribution(s, d, CUTOFF)
    interior = (s > 6 * gaussian_sigma(CUTOFF)) & (s < s[-1] - 6 * gaussian_sigma(CUTOFF))
    measured = _amplitude(s, out, wavelength, interior) / 1e-5
    expected = math.exp(-math.pi * (math.sqrt(math.log(2) / math.pi) / ratio) ** 2)
    assert measured == pytest.approx(expected, abs=3e-3)
    if ratio >= 10:
        assert measured > 0.99  # a long wave passes nearly unchanged
    if ratio == 1.0:
        assert measured == pytest.approx(0.5, abs=3e-3)


def test_zero_cutoff_is_identity_and_bad_inputs_are_named():
    s = np.linspace(0, 0.01, 11)
    d = np.linspace(0, 1e-6, 11)
    np.testing.assert_array_equal(smooth_distribution(s, d, 0.0), d)
    with pytest.raises(ValueError, match="strictly increasing"):
        smooth_distribution(s[::-1], d, CUTOFF)
    with pytest.raises(ValueError, match="cutoff"):
        smooth_distribution(s, d, -1.0)
    with pytest.raises(ValueError, match="finite"):
        smooth_distribution(s, np.full(11, np.nan), CUTOFF)


def test_trapezoid_weights_sum_to_span():
    s = np.array([0.0, 0.1, 0.35, 0.4])
    assert trapezoid_weights(s).sum() == pytest.approx(0.4)


def test_smoothing_acts_along_the_arc_length_of_the_profile():
    """On a 70 deg face a kernel of width sigma along the surface spans sigma cos(70 deg) laterally."""
    from types import SimpleNamespace

    from wearlib.update.cascade import grid_arc_length

    slope = np.tan(np.radians(70.0))
    y = np.linspace(-0.02, 0.02, 4001)
    face = SimpleNamespace(y=y, z=-slope * y)
    s = grid_arc_length(face, y)
    np.testing.assert_allclose(np.diff(s), np.diff(y) / np.cos(np.radians(70.0)), rtol=1e-9)
    d = np.zeros_like(y)
    d[2000] = 1e-5  # one-node spike
    out = smooth_distribution(s, d, CUTOFF)
    above = y[out > 0.5 * out.max()]
    fwhm_lateral = above[-1] - above[0]
    expected = 2 * math.sqrt(2 * math.log(2)) * gaussian_sigma(CUTOFF) * np.cos(np.radians(70.0))
    assert fwhm_lateral == pytest.approx(expected, rel=0.03)
    assert worn_area(s, out) == pytest.approx(worn_area(s, d), rel=1e-12)

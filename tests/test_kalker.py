"""Tests of wearlib.contact.kalker: the table (checked against the reference CSV), interpolation in nu,
asymptotes, flexibilities (geometry.md check values)."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from wearlib.contact.kalker import (
    flexibilities,
    kalker_coefficients,
    kalker_coefficients_nb,
)


def _reference_rows(reference_dir):
    with open(reference_dir / "kalker_creep_coefficients.csv", newline="") as fh:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(fh)]


def test_tabulated_points_reproduced(reference_dir):
    rows = _reference_rows(reference_dir)
    assert len(rows) == 19
    for row in rows:
        g = row["a_over_b"]
        if g > 1.0:  # the CSV rounds a/b = 1/0.9, 1/0.8, ... to 4 decimals; the table is in b/a
            g = 1.0 / round(1.0 / g, 1)
        for nu, tag in ((0.0, "nu0"), (0.25, "nu025"), (0.5 - 1e-12, "nu05")):
            c11, c22, c23, _ = kalker_coefficients(g, nu)
            assert c11 == pytest.approx(row[f"C11_{tag}"], rel=1e-9), (row["a_over_b"], tag)
            assert c22 == pytest.approx(row[f"C22_{tag}"], rel=1e-9), (row["a_over_b"], tag)
            assert c23 == pytest.approx(row[f"C23_{tag}"], rel=1e-9), (row["a_over_b"], tag)


def test_nu_interpolation_quadratic_in_inverse():
    # 1/C through (0, 1/2.88), (0.25, 1/3.62), (0.5, 1/4.83) at a/b = 0.5, nu = 0.28 (hand Lagrange)
    l0 = (0.28 - 0.25) * (0.28 - 0.5) / ((0 - 0.25) * (0 - 0.5))
    l1 = (0.28 - 0.0) * (0.28 - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5))
    l2 = (0.28 - 0.0) * (0.28 - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25))
    expected = 1.0 / (l0 / 2.88 + l1 / 3.62 + l2 / 4.83)
    c11, _, _, _ = kalker_coefficients(0.5, 0.28)
    assert c11 == pytest.approx(expected, rel=1e-12)
    assert c11 == pytest.approx(3.7335, abs=1e-4)


def test_flexibility_check_values_geometry_md():
    # a = 6.304 mm, b = 12.61 mm, nu = 0.28, G = 82 GPa: L1 = 5.491e-5, L2 = 6.776e-5, L3 = 4.525e-5 mm^3/N
    L1, L2, L3 = flexibilities(6.304e-3, 12.61e-3, 82e9, 0.28)
    mm3_per_N = 1e-9
    assert L1 / mm3_per_N == pytest.approx(5.491e-5, rel=5e-4)
    assert L2 / mm3_per_N == pytest.approx(6.776e-5, rel=5e-4)
    assert L3 / mm3_per_N == pytest.approx(4.525e-5, rel=5e-4)


def test_interpolation_between_rows_is_linear_in_the_half_table():
    c_lo = kalker_coefficients(0.3, 0.0)[0]
    c_hi = kalker_coefficients(0.4, 0.0)[0]
    assert kalker_coefficients(0.35, 0.0)[0] == pytest.approx(0.5 * (c_lo + c_hi), rel=1e-12)
    # a > b: linear in b/a
    c5 = kalker_coefficients(5.0, 0.0)[2]
    c10 = kalker_coefficients(10.0, 0.0)[2]
    assert kalker_coefficients(1.0 / 0.15, 0.0)[2] == pytest.approx(0.5 * (c5 + c10), rel=1e-12)


@pytest.mark.parametrize("nu", [0.0, 0.25, 0.3, 0.45])
def test_continuous_at_the_table_ends_and_tends_to_kalker_asymptotes(nu):
    for g in (0.1, 10.0):
        inside = np.array(kalker_coefficients(g, nu)[:3])
        outside = np.array(kalker_coefficients(g * (1 - 1e-9) if g < 1 else g * (1 + 1e-9), nu)[:3])
        np.testing.assert_allclose(outside, inside, rtol=1e-6)
    # a << b: C11 -> pi^2/(4(1-nu)), C22 -> pi^2/4, C23 ~ pi sqrt(g)/(3(1-nu)) (1 + nu (ln(16/g) - 5))
    g = 1e-4
    c11, c22, c23, _ = kalker_coefficients(g, nu)
    assert c11 == pytest.approx(math.pi**2 / (4 * (1 - nu)), rel=2e-3)
    assert c22 == pytest.approx(math.pi**2 / 4, rel=2e-3)
    assert c23 == pytest.approx(math.pi * math.sqrt(g) / (3 * (1 - nu)) * (1 + nu * (math.log(16 / g) - 5)),
                                rel=2e-3)
    # a >> b: C11 grows like (a/b) / ln(16 (a/b)^2) (Kalker's asymptote)
    c_big = kalker_coefficients(1e4, nu)[0]
    al = math.log(16e8)
    assert c_big == pytest.approx(2 * math.pi * 1e4 / (al - 2 * nu) * (1 + (3 - math.log(4)) / (al - 2 * nu)),
                                  rel=2e-3)


def test_coefficients_increase_with_ellipticity_and_are_finite():
    g = np.geomspace(1e-3, 1e3, 300)
    for nu in (0.0, 0.28, 0.49):
        c = np.array(kalker_coefficients(g, nu))
        assert np.all(np.isfinite(c)) and np.all(c > 0)
        assert np.all(np.diff(c[2]) > 0)  # C23 grows with a/b


def test_numba_and_numpy_agree_and_c33_is_the_documented_approximation():
    c = kalker_coefficients_nb(2.0, 0.28)
    assert c == kalker_coefficients(2.0, 0.28)
    # C33 = 32/(15 pi) C23 (b/a)^1.5 (FASTSIM-consistent approximation, module docstring)
    assert c[3] == pytest.approx(32 / (15 * math.pi) * c[2] * 0.5**1.5, rel=1e-12)


def test_bad_input():
    with pytest.raises(ValueError, match="a_over_b"):
        kalker_coefficients(0.0, 0.28)
    with pytest.raises(ValueError, match="nu"):
        kalker_coefficients(1.0, 0.5)
    with pytest.raises(ValueError, match="G"):
        flexibilities(1e-3, 1e-3, -1.0, 0.28)


def test_continuous_at_a_over_b_one():
    lo = np.array(kalker_coefficients(1.0 - 1e-9, 0.28)[:3])
    hi = np.array(kalker_coefficients(1.0 + 1e-9, 0.28)[:3])
    np.testing.assert_allclose(lo, hi, rtol=1e-7)

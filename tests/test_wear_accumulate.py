"""Grid deposits: exact bin means of the semi-ellipse (eq. 2) and of contiguous strips (eq. 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wearlib.wear.accumulate import (
    deposit_semi_ellipse_nb,
    deposit_strips_nb,
    deposit_uniform_nb,
    grid_for_range,
)


def _exact_semi_ellipse_bins(y0, h, n, yc, w, amount):
    """Bin means of 2 A / (pi w) sqrt(1 - ((y - yc)/w)^2) from the exact primitive (math.asin)."""

    def prim(t):
        t = min(1.0, max(-1.0, t))
        return (t * math.sqrt(1 - t * t) + math.asin(t)) / math.pi

    edges = y0 + (np.arange(n + 1) - 0.5) * h
    f = np.array([prim((e - yc) / w) for e in edges])
    return amount * np.diff(f) / h


@pytest.mark.parametrize("yc, w", [(0.00123, 5e-3), (-0.0301, 0.37e-3), (0.0, 0.04e-3), (0.01, 0.1e-3)])
def test_semi_ellipse_bins_exact(yc, w):
    grid = grid_for_range(-0.05, 0.05, 1e-4)
    out1, out2 = np.zeros(grid.size), np.zeros(grid.size)
    deposit_semi_ellipse_nb(grid[0], 1e-4, yc, w, 2.0, 3.0, out1, out2, np.empty(grid.size + 2))
    exact = _exact_semi_ellipse_bins(grid[0], 1e-4, grid.size, yc, w, 2.0)
    np.testing.assert_allclose(out1, exact, rtol=0, atol=2e-8 * 2.0 / 1e-4)
    assert out1.sum() * 1e-4 == pytest.approx(2.0, rel=1e-13)  # telescoping: exact total
    np.testing.assert_allclose(out2, 1.5 * out1, rtol=1e-14)


def test_strips_merge_equals_strip_by_strip():
    rng = np.random.default_rng(7)
    grid = grid_for_range(-0.02, 0.02, 1e-4)
    for _ in range(50):
        ns = int(rng.integers(2, 30))
        width = rng.uniform(0.01e-3, 0.8e-3)
        start = rng.uniform(-0.015, -0.005)  # all strips inside the grid
        amounts = rng.uniform(0, 1, ns) * (rng.random(ns) > 0.3)
        a1, a2 = np.zeros(grid.size), np.zeros(grid.size)
        deposit_strips_nb(grid[0], 1e-4, start, width, amounts, 2.0, 0.5, a1, a2)
        b1, b2 = np.zeros(grid.size), np.zeros(grid.size)
        for j in range(ns):
            y1 = start + j * width
            deposit_uniform_nb(grid[0], 1e-4, y1, y1 + width, 2.0 * amounts[j], 0.5 * amounts[j], b1, b2)
        np.testing.assert_allclose(a1, b1, rtol=1e-9, atol=1e-12 * b1.max())
        np.testing.assert_allclose(a2, b2, rtol=1e-9, atol=1e-12 * b2.max())
        assert a1.sum() * 1e-4 == pytest.approx(2.0 * amounts.sum(), rel=1e-12)


def test_grid_points_are_multiples_of_the_step():
    g = grid_for_range(-0.07, 0.06, 1e-4)
    assert g[0] == pytest.approx(-0.07) and g[-1] == pytest.approx(0.06) and g.size == 1301
    np.testing.assert_allclose(g / 1e-4, np.round(g / 1e-4), atol=1e-9)
    with pytest.raises(ValueError, match="fewer than two points"):
        grid_for_range(0.0, 0.5e-4, 1e-4)

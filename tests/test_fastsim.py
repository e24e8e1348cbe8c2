"""Tests of wearlib.contact.fastsim: linear theory, saturation, published creep curves, slip-speed strategies,
full slip, grid convergence and properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wearlib.contact.fastsim import (
    BOUND_PARABOLIC,
    FLEX_LINEAR,
    FLEX_ORIGINAL,
    FLEX_SQUARED,
    FLEX_THREE,
    bound_code,
    fastsim,
    fastsim_batch,
    fastsim_batch_cells_nb,
    fastsim_patch_nb,
    flexibility_code,
)
from wearlib.contact.kalker import flexibilities, kalker_coefficients

G = 82e9
NU = 0.28
STRATEGIES = ("three", "original", "linear", "squared")


def _linear(a, b, xi, eta, phi):
    """Kalker linear theory (interfaces.md signs): forces on the wheel."""
    c11, c22, c23, _ = kalker_coefficients(a / b, NU)
    c = math.sqrt(a * b)
    return -G * c * c * c11 * xi, -G * c * c * c22 * eta - G * c**3 * c23 * phi


# ------------------------------------------------------------------------------------------- linear theory
@pytest.mark.parametrize("a_over_b", [0.2, 1.0, 5.0])
def test_small_creepage_reproduces_linear_theory(a_over_b):
    a = 6e-3
    b = a / a_over_b
    N, mu = 80e3, 0.3
    for xi, eta, phi in ((1e-8, 0, 0), (0, 1e-8, 0), (0, 0, 1e-6)):
        r = fastsim(a, b, xi, eta, phi, N, mu, G, NU, nx=40, ny=40)  # 40 x 40: grid error < 0.2 %
        fx, fy = _linear(a, b, xi, eta, phi)
        if xi:
            assert r.Fx == pytest.approx(fx, rel=1e-2)
            assert abs(r.Fy) < 1e-9 * abs(fx)
        else:
            assert r.Fy == pytest.approx(fy, rel=1e-2)
            assert abs(r.Fx) < 1e-9 * abs(fy)
        assert r.adhesion_fraction > 0.99


# ----------------------------------------------------------------------------------------------- saturation
@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
def test_large_creepage_saturates_at_mu_n_and_bound_holds(bound):
    a, b, N, mu = 6e-3, 9e-3, 60e3, 0.35
    r = fastsim(a, b, 0.5, 0.0, 0.0, N, mu, G, NU, nx=30, ny=30, bound=bound, return_cells=True)
    assert r.Fx == pytest.approx(-mu * N, rel=1e-9)  # grid-normalised pressure: exactly mu N in full slip
    assert r.adhesion_fraction == 0.0
    for creep in ((3e-3, -2e-3, 0.0), (1e-3, 1e-3, 3.0), (-4e-4, 2e-4, -1.5), (0.2, 0.1, 20.0)):
        r = fastsim(a, b, *creep, N, mu, G, NU, nx=30, ny=30, bound=bound, return_cells=True)
        c = r.cells
        tract = np.hypot(c.px, c.py)
        assert np.all(tract <= mu * c.pz * (1 + 1e-12))
        assert math.hypot(r.Fx, r.Fy) <= mu * N * (1 + 1e-12)
    # pure translation at large creepage: |F| = mu N; with three flexibilities Kalker's FASTSIM points the
    # traction along the scaled creepage (xi/L1, eta/L2) (paper eq. 5: n_x, n_y), not along (xi, eta)
    r = fastsim(a, b, 0.3, -0.4, 0.0, N, mu, G, NU, nx=30, ny=30, bound=bound)
    L1, L2, _ = flexibilities(a, b, G, NU)
    n = np.array([0.3 / L1, -0.4 / L2])
    n /= np.linalg.norm(n)
    assert r.Fx == pytest.approx(-mu * N * n[0], rel=1e-6) and r.Fy == pytest.approx(-mu * N * n[1], rel=1e-6)


def test_forces_odd_in_the_creepages():
    a, b, N, mu = 7e-3, 5e-3, 70e3, 0.3
    for creep in ((1e-3, 0, 0), (0, -8e-4, 0), (0, 0, 1.2), (6e-4, 5e-4, -0.8)):
        for flex in STRATEGIES:
            p = fastsim(a, b, *creep, N, mu, G, NU, flexibility=flex)
            m = fastsim(a, b, *(-c for c in creep), N, mu, G, NU, flexibility=flex)
            scale = mu * N
            assert m.Fx == pytest.approx(-p.Fx, abs=1e-12 * scale)
            assert m.Fy == pytest.approx(-p.Fy, abs=1e-12 * scale)
            assert m.Mz == pytest.approx(-p.Mz, abs=1e-12 * scale * a)
            assert m.adhesion_fraction == p.adhesion_fraction
    # pure spin gives no longitudinal force (px odd in y)
    assert abs(fastsim(a, b, 0, 0, 2.0, N, mu, G, NU).Fx) < 1e-12 * mu * N


def test_linear_theory_signs_of_moment():
    a, b, N, mu = 6e-3, 6e-3, 80e3, 0.3
    assert fastsim(a, b, 0, 1e-7, 0, N, mu, G, NU).Mz > 0  # Mz = +G c^3 C23 eta
    assert fastsim(a, b, 0, 0, 1e-5, N, mu, G, NU).Mz < 0  # Mz = -G c^4 C33 phi


# --------------------------------------------------------------------------------- published cases (CONTACT)
XI = [1e-5, 4e-4, 8e-4, 1.2e-3, 1.6e-3, 2.0e-3, 2.4e-3, 2.8e-3, 3.2e-3, 4.0e-3]
FASTSIM_PUBLISHED = [0.007126, 0.2577, 0.4653, 0.6281, 0.7521, 0.8433, 0.9075, 0.9505, 0.9770, 0.9978]


def test_published_longitudinal_curve():
    """reference/geometry.md, pure xi, N = 106.7 kN, a = 6.304, b = 12.61 mm, mu = 0.33 (FASTSIM column).

    The published column starts 3.1 % above Kalker's linear theory with the table C11 (0.007126 versus
    G c^2 C11 xi / (mu N) = 0.006912 at xi = 1e-5; it is above its own "exact" column, 0.007015, too): it
    was computed (CONTACT) on a 40-element grid whose first-order leading-edge step overestimates the slope.
    FASTSIM depends on xi only through the non-dimensional creepage a xi / (mu p0 L1) (paper eq. 5), so we
    compare (1) at equal non-dimensional creepage, with the slope ratio taken from the published
    small-creepage point: within 1.5 % over the whole curve, and (2) the raw values within 3.5 %."""
    a, b, N, mu = 6.304e-3, 12.61e-3, 106.7e3, 0.33
    lin = -_linear(a, b, 1e-5, 0, 0)[0] / (mu * N)
    assert lin == pytest.approx(0.006912, rel=1e-3)
    slope_ratio = FASTSIM_PUBLISHED[0] / lin
    assert slope_ratio == pytest.approx(1.031, abs=2e-3)
    for xi, pub in zip(XI, FASTSIM_PUBLISHED):
        raw = -fastsim(a, b, xi, 0, 0, N, mu, G, NU, nx=40, ny=40).Fx / (mu * N)
        scaled = -fastsim(a, b, xi * slope_ratio, 0, 0, N, mu, G, NU, nx=40, ny=40).Fx / (mu * N)
        assert scaled == pytest.approx(pub, rel=0.015), xi
        assert raw == pytest.approx(pub, rel=0.035), xi


def test_published_lateral_spin_case():
    """reference/geometry.md: a = 8, b = 4 mm, N = 82 kN, mu = 0.3, eta = -6.25e-4, phi = 0.625 1/m.
    Elliptic bound: within 2 % of the published FASTSIM value -0.6016. Parabolic bound: wearlib's Kalker
    FASTSIM (three flexibilities, spin terms with L3 as paper eq. 5) gives -0.651, 6.4 % beyond the
    published -0.6118 (CONTACT's modified FASTSIM, which blends the flexibilities towards one and steps
    differently at the leading edge); the test holds it to that documented difference and to the exact
    half-space value -0.6074 within 8 %."""
    a, b, N, mu = 8e-3, 4e-3, 82e3, 0.3
    ell = fastsim(a, b, 0, -6.25e-4, 0.625, N, mu, G, NU, nx=40, ny=40, bound="elliptic").Fy / (mu * N)
    assert ell == pytest.approx(-0.6016, rel=0.02)
    par = fastsim(a, b, 0, -6.25e-4, 0.625, N, mu, G, NU, nx=40, ny=40, bound="parabolic").Fy / (mu * N)
    assert par == pytest.approx(-0.6118, rel=0.07)
    assert par == pytest.approx(-0.6074, rel=0.08)


# ------------------------------------------------------------------------------------- slip-speed strategies
@pytest.mark.parametrize("creep", [(2e-3, 0, 0), (0, -1.5e-3, 0), (0, 0, 3.0)])
@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
def test_pure_creepage_all_strategies_agree(creep, bound):
    a, b, N, mu, V = 6e-3, 8e-3, 70e3, 0.3, 25.0
    ref = fastsim(a, b, *creep, N, mu, G, NU, V=V, bound=bound, return_cells=True)
    assert ref.cells.slip.any()
    for flex in STRATEGIES[1:]:
        r = fastsim(a, b, *creep, N, mu, G, NU, V=V, bound=bound, flexibility=flex, return_cells=True)
        assert (r.Fx, r.Fy, r.Mz, r.adhesion_fraction) == (ref.Fx, ref.Fy, ref.Mz, ref.adhesion_fraction)
        scale = V * np.abs(ref.cells.w).max()
        np.testing.assert_allclose(r.cells.wx, ref.cells.wx, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(r.cells.wy, ref.cells.wy, rtol=0, atol=1e-12 * scale)


def test_mixed_creepage_with_large_spin_original_gives_larger_slip_speeds():
    """With xi = 5e-4, eta = 5e-4, phi = 2 1/m on a = 6, b = 8 mm (sqrt(ab) phi = 1.4e-2 >> xi, eta) the
    equivalent flexibilities order L_org > L_lin, L_org > L_sqr (Cauchy-Schwarz; paper eqs. 8-10), so with the
    same traction (the same |p - p_H| in every cell) the slip speeds of ``original`` are larger."""
    a, b, N, mu, V = 6e-3, 8e-3, 70e3, 0.3, 20.0
    creep = (5e-4, 5e-4, 2.0)
    res = {f: fastsim(a, b, *creep, N, mu, G, NU, V=V, flexibility=f, return_cells=True) for f in STRATEGIES}
    L1, L2, L3 = flexibilities(a, b, G, NU)
    c = math.sqrt(a * b)
    s = np.abs([creep[0], creep[1], c * creep[2]])
    L = np.array([L1, L2, L3])
    l_org = s @ L / np.linalg.norm(s)
    l_lin = s @ L / s.sum()
    l_sqr = (s**2) @ L / (s**2).sum()
    assert l_org > l_lin and l_org > l_sqr
    slipping = res["original"].cells.slip
    assert slipping.sum() > 0.3 * slipping.size
    w = {f: res[f].cells.w[slipping] for f in STRATEGIES}
    np.testing.assert_allclose(w["original"] / w["linear"], l_org / l_lin, rtol=1e-12)
    np.testing.assert_allclose(w["original"] / w["squared"], l_org / l_sqr, rtol=1e-12)
    mean = {f: w[f].mean() for f in STRATEGIES}
    assert mean["original"] > 1.05 * mean["linear"] and mean["original"] > 1.05 * mean["squared"]
    # the three-flexibility slip speed stays with the Vollebregt-Voltr expressions (paper Fig. 3 finding)
    assert abs(mean["three"] / mean["squared"] - 1) < abs(mean["original"] / mean["squared"] - 1)
    # forces do not depend on the strategy
    assert len({(r.Fx, r.Fy, r.Mz) for r in res.values()}) == 1


def _run_kernel(a, b, creep, N, mu, c11, c22, c23, V, n, flex, bound=BOUND_PARABOLIC):
    out = [np.zeros((n, n)) for _ in range(6)]
    slip = np.zeros((n, n), dtype=np.uint8)
    f = fastsim_patch_nb(a, b, *creep, N, mu, G, c11, c22, c23, V, n, n, flex, bound, *out, slip)
    return f, out, slip


def test_three_flexibilities_reduce_to_one_when_they_are_equal():
    """If L1 = L2 = L3 = L the weighted means (9), (10) give L_eq = L, so the three-flexibility slip velocity
    (each traction part with its own flexibility) must equal theirs for any mixed creepage. Eq. (8) is not a
    mean: L_org = L |s|_1 / |s|_2 > L, which is why ``original`` overestimates the slip speed."""
    a, b, N, mu, V = 6e-3, 8e-3, 70e3, 0.3, 10.0
    c11 = c22 = 4.0
    c23 = 3.0 * math.pi * math.sqrt(a / b) * c11 / 32.0  # makes L3 = L1
    creep = (6e-4, -9e-4, 1.7)
    (f3, out3, s3) = _run_kernel(a, b, creep, N, mu, c11, c22, c23, V, 24, FLEX_THREE)
    assert s3.sum() > 50
    scale = np.abs(out3[5]).max()
    for flex in (FLEX_LINEAR, FLEX_SQUARED):
        (f1, out1, s1) = _run_kernel(a, b, creep, N, mu, c11, c22, c23, V, 24, flex)
        assert f1 == f3 and np.array_equal(s1, s3)
        for k in (3, 4, 5):
            np.testing.assert_allclose(out1[k], out3[k], rtol=0, atol=1e-12 * scale)
    (f1, out1, s1) = _run_kernel(a, b, creep, N, mu, c11, c22, c23, V, 24, FLEX_ORIGINAL)
    s = np.abs([creep[0], creep[1], math.sqrt(a * b) * creep[2]])
    np.testing.assert_allclose(out1[5], out3[5] * s.sum() / np.linalg.norm(s), rtol=1e-12, atol=1e-12 * scale)


def test_slip_velocity_matches_the_analytic_strip_solution():
    """Pure xi, parabolic bound: in the slip zone p = -mu pz, so w = V (xi - L1 dp/dx)... exactly
    w = V (xi - 2 L1 mu p0 x / a^2) (linear in x, hence exact as a step mean at the step midpoint x_slip)."""
    a, b, N, mu, V, xi = 6e-3, 8e-3, 70e3, 0.3, 30.0, 1.5e-3
    for flex in STRATEGIES:
        r = fastsim(a, b, xi, 0, 0, N, mu, G, NU, V=V, nx=30, ny=30, flexibility=flex, return_cells=True)
        c = r.cells
        L1 = flexibilities(a, b, G, NU)[0]
        aj2 = (c.x[:, :1] + 0.5 * c.dx[:, None]) ** 2  # (leading-edge x)^2 per strip
        p0 = c.pz / ((aj2 - c.x**2) / a**2)
        both = c.slip[:, 1:] & c.slip[:, :-1]  # this cell and its predecessor slip
        assert both.sum() > 50
        expected = V * (xi - 2.0 * L1 * mu * p0[:, 1:] * c.x_slip[:, 1:] / a**2)
        np.testing.assert_allclose(c.wx[:, 1:][both], expected[both], rtol=1e-9)
        assert np.all(c.wy == 0.0)
        assert np.all(c.w[~c.slip] == 0.0)


@pytest.mark.parametrize("flex,base", [("three", (0.02, -0.015, 3.0))]
                         + [(f, c) for f in STRATEGIES for c in ((0.02, 0, 0), (0, -0.015, 0), (0, 0, 3.0))])
def test_full_slip_velocity_tends_to_rigid_slip(flex, base):
    """Three flexibilities: for any creepage. One equivalent flexibility (paper eq. 7): for a single creepage
    (for mixed creepage see test_full_slip_one_flexibility_scales_the_rigid_slip). The relative difference
    |w - V s| / (V |s|) falls as 1/creepage (the elastic term V L dp/dx stays bounded)."""
    a, b, N, mu, V = 6e-3, 8e-3, 70e3, 0.3, 20.0
    base = np.array(base)
    errors = []
    scales = (10.0, 100.0, 1000.0, 10000.0)
    for scale in scales:
        xi, eta, phi = base * scale
        r = fastsim(a, b, xi, eta, phi, N, mu, G, NU, V=V, nx=20, ny=20, flexibility=flex, return_cells=True)
        c = r.cells
        assert c.slip.all()
        # rigid slip where the slip velocity is sampled (step midpoint x_slip)
        sx = xi - phi * c.y
        sy = eta + phi * c.x_slip
        rigid = V * np.hypot(sx, sy)
        moving = rigid > 0.05 * rigid.max()  # (pure spin: skip the cells around the spin pole)
        errors.append(np.max(np.abs(c.w - rigid)[moving] / rigid[moving]))
        if scale == scales[-1]:
            # direction too: w parallel to the rigid slip
            far = rigid > 0.2 * rigid.max()  # near the spin pole the elastic term decays slowest
            cosang = (c.wx * sx + c.wy * sy)[far] / (c.w * np.hypot(sx, sy))[far]
            assert np.all(cosang > 1 - 1e-5)
    assert errors[0] > errors[1] > errors[2] > errors[3]
    assert errors[3] < 2e-3


def test_full_slip_one_flexibility_scales_the_rigid_slip():
    """Mixed creepage, one equivalent flexibility: eq. (7) dimensionalises the magnitude of the scaled slip
    (n_x - y' f_x, n_y + x' f_y) with one L_eq, so in full slip w -> V L_eq |(xi/L1 - phi y/L3,
    eta/L2 + phi x/L3)|, not V |s| (which only ``three`` reproduces)."""
    a, b, N, mu, V = 6e-3, 8e-3, 70e3, 0.3, 20.0
    xi, eta, phi = 20.0, -15.0, 3000.0  # a limit test: creepages far beyond practice
    L1, L2, L3 = flexibilities(a, b, G, NU)
    c = math.sqrt(a * b)
    s = np.abs([xi, eta, c * phi])
    Ls = np.array([L1, L2, L3])
    leq = {"original": s @ Ls / np.linalg.norm(s), "linear": s @ Ls / s.sum(), "squared": s**2 @ Ls / (s**2).sum()}
    for flex, L in leq.items():
        cells = fastsim(a, b, xi, eta, phi, N, mu, G, NU, V=V, nx=20, ny=20, flexibility=flex,
                        return_cells=True).cells
        scaled = V * L * np.hypot(xi / L1 - phi * cells.y / L3, eta / L2 + phi * cells.x_slip / L3)
        np.testing.assert_allclose(cells.w, scaled, rtol=5e-3)
        assert np.max(np.abs(cells.w / (V * np.hypot(xi - phi * cells.y, eta + phi * cells.x_slip)) - 1)) > 0.05


# ------------------------------------------------------------------------------------------ grid convergence
@pytest.mark.parametrize("bound", ["parabolic", "elliptic"])
def test_grid_convergence_40_to_80(bound):
    """Forces change < 0.5 % from 40 x 40 to 80 x 80 for the published cases (geometry.md). FASTSIM is first
    order in the slip zone when the slip direction turns (spin; Vollebregt & Wilders 2011, FASTSIM2 paper):
    for a spin-dominated case (a = b = 6 mm, phi = 1 1/m) the change is 0.7 %, halving with each doubling."""
    cases = [
        (6.304e-3, 12.61e-3, 1.2e-3, 0, 0, 106.7e3, 0.33),
        (6.304e-3, 12.61e-3, 4e-4, 0, 0, 106.7e3, 0.33),
        (8e-3, 4e-3, 0, -6.25e-4, 0.625, 82e3, 0.3),
    ]
    for a, b, xi, eta, phi, N, mu in cases:
        r40 = fastsim(a, b, xi, eta, phi, N, mu, G, NU, nx=40, ny=40, bound=bound)
        r80 = fastsim(a, b, xi, eta, phi, N, mu, G, NU, nx=80, ny=80, bound=bound)
        f80 = math.hypot(r80.Fx, r80.Fy)
        assert abs(r40.Fx - r80.Fx) < 5e-3 * f80 and abs(r40.Fy - r80.Fy) < 5e-3 * f80
    # spin-dominated: first-order convergence (the 40 -> 80 change is about half the 20 -> 40 one)
    f = [fastsim(6e-3, 6e-3, 4e-4, 3e-4, 1.0, 60e3, 0.3, G, NU, nx=n, ny=n, bound=bound).Fy for n in (20, 40, 80)]
    assert abs(f[1] - f[2]) < 0.01 * abs(f[2])
    assert 0.4 < abs(f[1] - f[2]) / abs(f[0] - f[1]) < 0.75


# ---------------------------------------------------------------------------------------------- properties
@settings(max_examples=60, deadline=None)
@given(
    a=st.floats(2e-3, 1.2e-2),
    ratio=st.floats(0.1, 10.0),
    xi=st.floats(-5e-3, 5e-3),
    eta=st.floats(-5e-3, 5e-3),
    phi=st.floats(-6.0, 6.0),
    N=st.floats(1e3, 2e5),
    mu=st.floats(0.05, 0.6),
    flex=st.sampled_from(STRATEGIES),
    bound=st.sampled_from(["parabolic", "elliptic"]),
    n=st.integers(4, 16),
)
def test_properties_force_bounded_and_finite(a, ratio, xi, eta, phi, N, mu, flex, bound, n):
    b = a / ratio
    r = fastsim(a, b, xi, eta, phi, N, mu, G, NU, nx=n, ny=n, flexibility=flex, bound=bound, V=15.0,
                return_cells=True)
    assert all(math.isfinite(v) for v in (r.Fx, r.Fy, r.Mz, r.adhesion_fraction))
    assert math.hypot(r.Fx, r.Fy) <= mu * N * (1 + 1e-12)
    assert 0.0 <= r.adhesion_fraction <= 1.0
    c = r.cells
    for field in (c.pz, c.px, c.py, c.wx, c.wy, c.w):
        assert np.all(np.isfinite(field))
    assert np.all(np.hypot(c.px, c.py) <= mu * c.pz * (1 + 1e-12))
    assert np.all(c.w[~c.slip] == 0.0)


# -------------------------------------------------------------------------------------------- batch and API
def test_batch_matches_single_patches_and_handles_unloaded():
    rng = np.random.default_rng(3)
    m = 40
    a = rng.uniform(3e-3, 9e-3, m)
    b = rng.uniform(3e-3, 9e-3, m)
    xi = rng.normal(0, 1e-3, m)
    eta = rng.normal(0, 1e-3, m)
    phi = rng.normal(0, 1.0, m)
    N = rng.uniform(1e4, 1e5, m)
    N[5] = 0.0
    mu = np.full(m, 0.3)
    V = np.full(m, 20.0)
    for flex in ("three", "squared"):
        for bound in ("parabolic", "elliptic"):
            out = fastsim_batch(a, b, xi, eta, phi, N, mu, V, G=G, nu=NU, nx=12, ny=10, flexibility=flex,
                                bound=bound)
            for k in (0, 5, 17):
                r = fastsim(a[k], b[k], xi[k], eta[k], phi[k], N[k], mu[k], G, NU, nx=12, ny=10,
                            flexibility=flex, bound=bound, V=V[k])
                assert (out["Fx"][k], out["Fy"][k], out["Mz"][k], out["adhesion_fraction"][k]) == (
                    r.Fx, r.Fy, r.Mz, r.adhesion_fraction)
            assert out["Fx"][5] == 0.0 and out["Fy"][5] == 0.0
    # scalars broadcast
    out = fastsim_batch(a, b, 1e-3, 0.0, 0.0, N, 0.3, 20.0, G=G, nu=NU)
    assert out["Fx"].shape == (m,)


def test_batch_cells_kernel_matches_single_patches():
    m, ny, nx = 6, 7, 9
    rng = np.random.default_rng(5)
    a = rng.uniform(3e-3, 9e-3, m)
    b = rng.uniform(3e-3, 9e-3, m)
    xi, eta, phi = rng.normal(0, 1e-3, m), rng.normal(0, 1e-3, m), rng.normal(0, 1.0, m)
    N, mu, V = rng.uniform(1e4, 1e5, m), np.full(m, 0.3), np.full(m, 20.0)
    f = [np.empty(m) for _ in range(4)]
    cells = [np.empty((m, ny, nx)) for _ in range(6)] + [np.empty((m, ny, nx), dtype=np.uint8)]
    fastsim_batch_cells_nb(a, b, xi, eta, phi, N, mu, V, G, NU, nx, ny, FLEX_SQUARED, BOUND_PARABOLIC, *f, *cells)
    for k in range(m):
        r = fastsim(a[k], b[k], xi[k], eta[k], phi[k], N[k], mu[k], G, NU, nx=nx, ny=ny, flexibility="squared",
                    V=V[k], return_cells=True)
        assert (f[0][k], f[1][k], f[2][k], f[3][k]) == (r.Fx, r.Fy, r.Mz, r.adhesion_fraction)
        for arr, ref in zip(cells, (r.cells.pz, r.cells.px, r.cells.py, r.cells.wx, r.cells.wy, r.cells.w,
                                    r.cells.slip)):
            assert np.array_equal(arr[k], ref)


def test_codes_and_bad_input():
    assert flexibility_code("three") == FLEX_THREE and bound_code("parabolic") == BOUND_PARABOLIC
    with pytest.raises(ValueError, match="flexibility"):
        flexibility_code("kalker")
    with pytest.raises(ValueError, match="bound"):
        fastsim(6e-3, 6e-3, 0, 0, 0, 1e4, 0.3, G, NU, bound="square")
    with pytest.raises(ValueError, match="a"):
        fastsim(-1.0, 6e-3, 0, 0, 0, 1e4, 0.3, G, NU)
    with pytest.raises(ValueError, match="nx"):
        fastsim(6e-3, 6e-3, 0, 0, 0, 1e4, 0.3, G, NU, nx=0)
    with pytest.raises(ValueError, match="xi"):
        fastsim(6e-3, 6e-3, math.nan, 0, 0, 1e4, 0.3, G, NU)
    with pytest.raises(ValueError, match=r"b\[1\]"):
        fastsim_batch([6e-3, 6e-3], [6e-3, 0.0], 0, 0, 0, 1e4, 0.3, 20.0, G=G, nu=NU)
    with pytest.raises(ValueError, match=r"eta\[0\]"):
        fastsim_batch([6e-3], [6e-3], 0, np.inf, 0, 1e4, 0.3, 20.0, G=G, nu=NU)


def test_kernel_callable_from_other_numba_code_and_v_scaling():
    from numba import njit

    @njit
    def caller(V):
        n = 12
        pz = np.empty((n, n))
        px = np.empty((n, n))
        py = np.empty((n, n))
        wx = np.empty((n, n))
        wy = np.empty((n, n))
        w = np.empty((n, n))
        slip = np.empty((n, n), dtype=np.uint8)
        f = fastsim_patch_nb(6e-3, 8e-3, 1e-3, 5e-4, 0.5, 5e4, 0.3, 82e9, 3.5, 3.2, 1.4, V, n, n,
                             FLEX_THREE, BOUND_PARABOLIC, pz, px, py, wx, wy, w, slip)
        return f, w.sum()

    (f1, w1), (f2, w2) = caller(10.0), caller(30.0)
    assert f1 == f2  # forces do not depend on the rolling speed
    assert w2 == pytest.approx(3.0 * w1, rel=1e-12) and w1 > 0  # slip velocities scale with V


def test_spin_moment_matches_the_documented_c33_approximation():
    """At vanishing spin FASTSIM gives Mz = -(8 a^2 b^3 / 15) phi / L3 = -G c^4 C33 phi with the C33 that
    kalker_coefficients returns (its documented FASTSIM-consistent approximation)."""
    for g in (0.3, 1.0, 3.0):
        a = 6e-3
        b = a / g
        phi = 1e-6
        _, _, _, c33 = kalker_coefficients(g, NU)
        mz = fastsim(a, b, 0, 0, phi, 8e4, 0.3, G, NU, nx=60, ny=60).Mz
        assert mz == pytest.approx(-G * (a * b) ** 2 * c33 * phi, rel=5e-3)

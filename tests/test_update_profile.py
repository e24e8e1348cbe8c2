"""Material removal along the normal (wearlib/update/profile_update.py)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from wearlib.update.profile_update import inward_normal, remove_wear, remove_wear_arrays

FB, FS = -0.060, 0.050  # default protected-zone limits (m)


def _remove(y, z, depth, **kw):
    kw.setdefault("flange_back_limit", FB)
    kw.setdefault("field_side_limit", FS)
    return remove_wear_arrays(y, z, y, depth, **kw)


def test_inward_normal_points_into_the_material():
    y = np.linspace(-0.01, 0.01, 21)
    n = inward_normal(y, np.zeros_like(y))
    np.testing.assert_allclose(n, np.tile([0.0, -1.0], (21, 1)), atol=1e-15)
    n = inward_normal(y, -2.0 * y)  # flange-like face rising towards negative y
    np.testing.assert_allclose(n[5], np.array([-2.0, -1.0]) / np.sqrt(5), atol=1e-12)


def test_uniform_depth_on_a_flat_segment_moves_it_by_that_depth():
    y = np.linspace(-0.03, 0.03, 601)
    z = np.zeros_like(y)
    r = _remove(y, z, np.full_like(y, 0.1e-3))
    assert r.valid, r.reason
    np.testing.assert_allclose(r.z, -0.1e-3, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(r.y, y)


@pytest.mark.parametrize("slope_deg", [30.0, 70.0])
def test_uniform_depth_on_an_inclined_segment_moves_it_along_the_normal(slope_deg):
    m = np.tan(np.radians(slope_deg))
    y = np.linspace(-0.03, 0.03, 1201)
    z = np.where(y < 0, -m * y, 0.0)  # an inclined face meeting a flat tread at y = 0
    d = 0.2e-3
    r = _remove(y, z, np.full_like(y, d))
    assert r.valid, r.reason
    face = y < -0.005
    # the inclined line offset by d along its normal is z = -m y - d sqrt(1 + m^2): a vertical drop of
    # d / cos(slope), not d
    np.testing.assert_allclose(r.z[face], -m * y[face] - d * np.sqrt(1 + m * m), rtol=0, atol=1e-12)
    flat = y > 0.005
    np.testing.assert_allclose(r.z[flat], -d, rtol=0, atol=1e-12)


def test_uniform_depth_on_a_convex_arc_shrinks_its_radius():
    R, d = 0.012, 0.5e-3  # the S1002 flange tip is an R12 arc
    y = np.linspace(-0.0115, 0.0115, 921)
    z = np.sqrt(R * R - y * y)
    r = _remove(y, z, np.full_like(y, d))
    assert r.valid, r.reason
    inner = np.abs(y) < 0.009
    np.testing.assert_allclose(np.hypot(y[inner], r.z[inner]), R - d, rtol=0, atol=2e-9)


def test_protected_zones_are_untouched_and_wear_is_along_the_normal_on_s1002():
    from wearlib.profiles import s1002

    p = s1002()
    grid = np.arange(-0.075, 0.065, 1e-4)
    d = 0.1e-3
    r = remove_wear(p, grid, np.full_like(grid, d), flange_back_limit=FB, field_side_limit=FS)
    assert r.valid, r.reason
    assert r.profile is not None and r.profile.kind == "wheel"
    outside = (p.y < FB) | (p.y > FS)
    np.testing.assert_array_equal(r.profile.z[outside], p.z[outside])  # bit for bit
    np.testing.assert_array_equal(r.profile.y, p.y)
    old = shapely.LineString(np.column_stack((p.y, p.z)))
    inner = (p.y > FB + 1.5e-3) & (p.y < FS - 1.5e-3)
    pts = shapely.points(np.column_stack((p.y[inner], r.profile.z[inner])))
    dist = shapely.distance(pts, old)
    np.testing.assert_allclose(dist, d, rtol=5e-3)  # every worn point lies d from the old surface
    assert np.all(r.profile.z[inner] < p.z[inner])  # material only removed
    assert shapely.LineString(np.column_stack((r.profile.y, r.profile.z))).is_simple


def test_depth_beyond_the_convex_radius_is_reported_not_raised():
    R = 0.003
    y = np.linspace(-0.0028, 0.0028, 281)
    z = np.sqrt(R * R - y * y)
    r = _remove(y, z, np.full_like(y, 4e-3))  # deeper than the arc's radius: the offset curve folds
    assert not r.valid
    assert "self-intersects" in r.reason or "folds" in r.reason
    np.testing.assert_array_equal(r.z, z)  # the profile is handed back unchanged


def test_a_sharp_depth_step_on_the_flange_face_folds_the_profile():
    from wearlib.profiles import s1002

    p = s1002()
    grid = np.asarray(p.y)
    depth = np.where(np.abs(grid + 0.039) < 0.2e-3, 1.0e-3, 0.0)  # 1 mm deep, 0.4 mm wide notch on the face
    r = remove_wear(p, grid, depth, flange_back_limit=FB, field_side_limit=FS)
    assert not r.valid and r.profile is None
    assert "-39" in r.reason or "-38" in r.reason  # names where
    assert r.where is not None and abs(r.where + 0.039) < 1e-3


def test_bad_inputs_raise_clear_errors():
    y = np.linspace(0, 0.01, 11)
    with pytest.raises(ValueError, match="negative"):
        _remove(y, np.zeros(11), np.full(11, -1e-6))
    with pytest.raises(ValueError, match="strictly increasing"):
        remove_wear_arrays(y[::-1], np.zeros(11), y, np.zeros(11), flange_back_limit=FB, field_side_limit=FS)


def test_optional_profile_smoothing_acts_on_the_change_only():
    from wearlib.update.smoothing import gaussian_sigma, worn_area

    y = np.linspace(-0.065, 0.055, 2401)
    z = np.where(y < -0.02, 0.5 * (y + 0.02) ** 2 / 0.02, 0.0)  # a curved part that must not be flattened
    d = np.where(np.abs(y - 0.01) < 0.25e-3, 0.1e-3, 0.0)  # a 0.5 mm wide notch on the flat tread
    plain = _remove(y, z, d)
    smooth = _remove(y, z, d, profile_smoothing_cutoff=2e-3)
    assert plain.valid and smooth.valid
    change_plain, change_smooth = z - plain.z, z - smooth.z
    assert change_plain.max() == pytest.approx(0.1e-3)
    # the change is spread by the Gaussian (sigma = 0.375 mm for a 2 mm cutoff): its peak falls, its area stays
    sigma = gaussian_sigma(2e-3)
    assert change_smooth.max() < 0.6 * change_plain.max()
    assert worn_area(y, change_smooth) == pytest.approx(worn_area(y, change_plain), rel=1e-6)
    far = np.abs(y - 0.01) > 6 * sigma
    np.testing.assert_allclose(smooth.z[far], z[far], rtol=0, atol=1e-12)  # the unworn shape is kept exactly
    outside = (y < FB) | (y > FS)
    np.testing.assert_array_equal(smooth.z[outside], z[outside])

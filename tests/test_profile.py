"""The Profile type against analytic curves (circle, parabola, line)."""

from __future__ import annotations

import numpy as np
import pytest

from wearlib.profiles import Profile, ProfileError


def circle_rail(radius: float = 0.3, half_width: float = 0.03, n: int = 601) -> Profile:
    """A rail crown that is a circle of the given radius (z downwards, convex)."""
    y = np.linspace(-half_width, half_width, n)
    return Profile(y, radius - np.sqrt(radius**2 - y**2), "rail", "circle")


def test_z_slope_curvature_of_circle():
    r = 0.08
    p = circle_rail(r, 0.03, 301)
    yq = np.linspace(-0.029, 0.029, 777)
    assert np.max(np.abs(p.z_at(yq) - (r - np.sqrt(r**2 - yq**2)))) < 1e-10
    assert np.max(np.abs(p.slope_at(yq) - yq / np.sqrt(r**2 - yq**2))) < 1e-7
    # convex rail crown: curvature +1/R
    assert np.max(np.abs(p.curvature_at(yq) - 1.0 / r)) < 1e-4 / r
    assert np.max(np.abs(p.curvature[5:-5] - 1.0 / r)) < 1e-4 / r


def test_wheel_curvature_sign_and_normals():
    # a wheel "flange tip": z = radius increase with a maximum -> convex -> positive curvature
    r = 0.012
    y = np.linspace(-0.011, 0.011, 401)
    z = 0.01 + np.sqrt(r**2 - y**2)
    w = Profile(y, z, "wheel", "tip")
    assert np.allclose(w.curvature_at([-0.005, 0.0, 0.005]), 1.0 / r, rtol=1e-4)
    # outward normal of the wheel points to +z (radius increase), of the rail to -z
    i0 = 200
    assert np.allclose(w.normal[i0], [0.0, 1.0], atol=1e-9)
    rail = circle_rail()
    assert np.allclose(rail.normal[300], [0.0, -1.0], atol=1e-9)
    assert np.allclose(np.hypot(*w.tangent.T), 1.0)
    assert np.allclose(np.einsum("ij,ij->i", w.tangent, w.normal), 0.0, atol=1e-12)
    # wheel normal on the right of the tip (y > 0, z falling) tilts to +y
    assert w.normal[300, 0] > 0


def test_arc_length_of_circle_arc():
    r = 0.3
    p = circle_rail(r, 0.03, 61)
    expected = 2 * r * np.arcsin(0.03 / r)
    assert abs(p.length - expected) < 1e-9
    assert p.arc_length[0] == 0.0
    assert abs(p.arc_length[-1] - expected) < 1e-9


def test_resample_y_and_arclength():
    p = circle_rail(0.05, 0.03, 97)
    q = p.resample_y(1e-4)
    assert np.allclose(np.diff(q.y), np.diff(q.y)[0], rtol=1e-9, atol=0)
    assert np.diff(q.y)[0] <= 1e-4
    assert q.y[0] == p.y[0] and q.y[-1] == p.y[-1]
    assert np.max(np.abs(q.z - (0.05 - np.sqrt(0.05**2 - q.y**2)))) < 1e-9
    a = p.resample_arclength(2e-4)
    seg = np.hypot(np.diff(a.y), np.diff(a.z))
    # uniform in arc length: on a circle equal arcs have equal chords
    assert np.ptp(seg) < 1e-9
    assert seg.max() <= 2e-4


def test_outside_range_is_nan_and_scalar_in_scalar_out():
    p = circle_rail()
    assert np.isnan(p.z_at(0.031))
    assert isinstance(p.z_at(0.0), float)
    assert p.z_at(np.zeros((2, 3))).shape == (2, 3)


def test_points_are_read_only_and_attributes():
    p = circle_rail()
    with pytest.raises(ValueError):
        p.y[0] = 1.0
    assert p.kind == "rail" and not p.is_wheel and p.inclination == 0.0 and len(p) == 601


@pytest.mark.parametrize(
    ("y", "z", "kind", "needle"),
    [
        (np.linspace(0, 0.05, 10), np.zeros(10), "rail", "at least 20"),
        (np.linspace(0, 0.05, 30), np.r_[np.zeros(29), np.nan], "rail", "point 29"),
        (np.linspace(0.05, 0, 30), np.zeros(30), "rail", "reverse order"),
        (np.r_[np.linspace(0, 0.05, 29), 0.05], np.zeros(30), "rail", "duplicated point"),
        (np.linspace(0, 0.05, 30), np.zeros(30), "ground", "kind must be"),
        (np.linspace(0, 5e-4, 30), np.zeros(30), "wheel", "wrong length units"),
        (np.linspace(-0.03, 0.03, 30), -np.linspace(0, 0.03, 30), "rail", "plausible range"),
    ],
)
def test_construction_validates(y, z, kind, needle):
    with pytest.raises(ProfileError, match=needle):
        Profile(y, z, kind, "bad")


def test_wheel_with_flange_on_positive_side_rejected():
    y = np.linspace(-0.06, 0.07, 200)
    z = np.where(y > 0.04, 0.028 * (y - 0.04) / 0.03, 0.0)
    with pytest.raises(ProfileError, match="flange on the negative side"):
        Profile(y, z, "wheel", "mirrored")


def test_self_intersection_is_reported():
    t = np.linspace(0, 1, 40)
    y = 0.02 * np.sin(2 * np.pi * t) + 0.03 * t
    z = 0.02 * np.cos(2 * np.pi * t) * t
    with pytest.raises(ProfileError, match="intersects itself"):
        Profile(y, z + 0.02, "rail", "loop")

"""UIC60 head from its arcs against geometry.md and the de-inclined Manchester rail."""

from __future__ import annotations

import numpy as np

from wearlib.profiles import Profile, uic60, uic60_z
from wearlib.profiles.uic60 import uic60_z_mm


def test_arc_junctions_of_geometry_md():
    z = uic60_z_mm([0.0, 10.50, 25.99, 36.00, -10.5, -36.0])
    assert abs(z[0]) < 1e-12
    assert abs(z[1] - 0.184) < 1e-3 and abs(z[2] - 2.253) < 2e-3 and abs(z[3] - 14.26) < 5e-3
    assert z[4] == z[1] and z[5] == z[3]  # symmetric


def test_drawn_head_geometry():
    r = uic60()
    assert r.kind == "rail" and r.inclination == 0.0
    # head width 72 mm at the end of the R13 arcs
    from wearlib.profiles.uic60 import Y34

    assert abs(2 * Y34 - 72.0) < 1e-3
    # crown curvature 1/0.3 m, convex; flank slope 20 (1:20 from the vertical)
    assert abs(r.curvature_at(0.0) - 1 / 0.300) < 1e-3
    assert abs(r.curvature_at(0.018) - 1 / 0.080) < 1e-3
    assert abs(r.curvature_at(0.031) - 1 / 0.013) < 1e-2
    assert abs(r.slope_at(0.0365) - 20.0) < 1e-3 and abs(r.slope_at(-0.0365) + 20.0) < 1e-3
    yq = np.linspace(-0.0367, 0.0367, 3001)
    assert np.max(np.abs(r.z_at(yq) - uic60_z(yq))) < 1e-7


def test_inclined_round_trip():
    r = uic60()
    ri = uic60(inclination=1 / 40)
    assert ri.inclination == 1 / 40
    # referenced at the highest point of the inclined head, gauge side (y < 0) lower
    assert -1e-15 <= ri.z.min() < 1e-8 and ri.z[0] > ri.z[-1]
    assert abs(ri.z_at(0.0)) < 1e-15 and abs(ri.slope_at(0.0)) < 1e-9
    back = ri.deinclined()
    yq = np.linspace(-0.036, 0.036, 721)
    assert np.max(np.abs(back.z_at(yq) - r.z_at(yq))) < 1e-8


def _points(path):
    block, inside = [], False
    for line in path.read_text().splitlines():
        s = line.strip()
        if s == "point.begin":
            inside = True
        elif s == "point.end":
            inside = False
        elif inside and s and s[0] != "!":
            block.append([float(v) for v in s.split()[:2]])
    return np.array(block) * 1e-3


def test_against_manchester_rail_deinclined(manchester_profiles):
    pts = _points(manchester_profiles / "MBench_UIC60_v3.prr")
    p = Profile(pts[:, 0], pts[:, 1], "rail", "MBench_UIC60_v3", inclination=1 / 40).deinclined()
    head = np.abs(p.y) <= 0.036
    dev = p.z[head] - uic60_z(p.y[head])
    assert np.max(np.abs(dev)) < 5e-6  # m: 5e-3 mm
    assert np.max(np.abs(dev[np.abs(p.y[head]) <= 0.030])) < 1e-7
    # de-inclined, the file is symmetric: both flanks end at the same depth and width
    assert abs(p.y[0] + p.y[-1]) < 1e-6 and abs(p.z[0] - p.z[-1]) < 1e-6


def test_curvature_is_piecewise_constant_up_to_the_junctions():
    from wearlib.profiles.uic60 import Y12, Y23, Y34

    r = uic60()
    pieces = [(0.0, Y12, 1 / 300), (Y12, Y23, 1 / 80), (Y23, Y34, 1 / 13), (Y34, 36.7, 0.0)]
    for lo, hi, k in pieces:
        y = np.linspace(lo + 0.03, hi - 0.03, 400) * 1e-3  # up to 0.03 mm from each junction
        for sign in (1, -1):
            assert np.max(np.abs(r.curvature_at(sign * y) - k * 1e3)) < 0.01 * max(k * 1e3, 1.0), (lo, hi)


def test_deinclined_ignores_where_the_stored_origin_is():
    r = uic60(n_points=1201, depth=0.035)
    ri = r.inclined(1 / 40)
    yq = np.linspace(-0.036, 0.036, 401)
    for dy, dz in ((0.0, 0.0), (-0.0075, 0.0001), (0.012, -0.002)):
        moved = Profile(ri.y + dy, ri.z + dz, "rail", "moved", inclination=1 / 40)
        back = moved.deinclined()
        assert np.max(np.abs(back.z_at(yq) - r.z_at(yq))) < 1e-9


def test_arclength_resampling_of_the_flanks():
    r = uic60(n_points=801)
    q = r.resample_arclength(0.2e-3)
    seg = np.hypot(np.diff(q.y), np.diff(q.z))
    assert seg.max() <= 0.2e-3 and np.ptp(seg) < 1e-7  # uniform also on the near-vertical 1:20 flanks
    assert abs(q.length - r.length) < 1e-9

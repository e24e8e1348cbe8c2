"""S1002 from the EN 13715 section formulas against the checks of reference/geometry.md and the Manchester file."""

from __future__ import annotations

import numpy as np

from wearlib.profiles import s1002, s1002_z
from wearlib.profiles.s1002 import FLANGE_ANGLE, s1002_F_mm


def test_formula_checks_from_the_standard():
    f = s1002_F_mm([0.0, -55.0, -70.0, -37.5, 60.0])
    assert abs(f[0]) < 1e-9  # F(0) = 0
    assert abs(f[1] - 28.0) < 1e-6  # flange tip
    assert abs(f[2] - 9.519) < 1e-3  # flange back
    assert abs(f[3] - 10.0) < 1e-4  # Sd point: F = 10 at S = -37.5
    assert abs(FLANGE_ANGLE - 70.0) < 0.01
    # tread slope in section A is 1/15
    sa = np.linspace(33.0, 59.0, 5)
    assert np.allclose(np.diff(s1002_F_mm(sa)) / np.diff(sa), -1 / 15, rtol=1e-6)


def test_continuity_between_sections():
    from wearlib.profiles.s1002 import BREAKPOINTS_MM

    for b in BREAKPOINTS_MM:
        left, right = s1002_F_mm([b + 1e-9, b - 1e-9])
        assert abs(left - right) < 1.2e-4, b  # geometry.md: steps below 1.2e-4 mm at -26 and -35 only


def test_generated_profile_interpolates_the_formula():
    p = s1002()
    assert p.is_wheel and p.y[0] == -0.070 and p.y[-1] == 0.060
    assert np.max(np.diff(p.y)) <= 0.05e-3 + 1e-12
    yq = np.linspace(-0.0699, 0.0599, 20011)
    far = (np.abs(yq + 0.026) > 1e-4) & (np.abs(yq + 0.035) > 1e-4)  # the standard's tiny steps
    assert np.max(np.abs(p.z_at(yq[far]) - s1002_z(yq[far]))) < 1e-8  # m: 1e-5 mm


def test_against_manchester_points(manchester_profiles):
    block = []
    inside = False
    for line in (manchester_profiles / "MBench_S1002_v3.prw").read_text().splitlines():
        s = line.strip()
        if s == "point.begin":
            inside = True
        elif s == "point.end":
            inside = False
        elif inside and s and s[0] not in "!":
            block.append([float(v) for v in s.split()[:2]])
    pts = np.array(block)
    S, F = -pts[:, 0], pts[:, 1]  # the file holds y = -S, z = F (mirror.y = 1)
    assert np.max(np.abs(s1002_F_mm(S) - F)) < 1e-5
    assert np.max(np.abs(s1002().z_at(S * 1e-3) * 1e3 - F)) < 1e-5

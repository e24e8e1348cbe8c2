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


def _formula_curvature(y_m: np.ndarray, continuous: bool = False) -> np.ndarray:
    """Convex-positive curvature (1/m) of the wheel from central differences of the formula (h = 0.01 mm)."""
    h, s = 1e-2, y_m * 1e3
    f0, fp, fm = (s1002_F_mm(s + d, continuous) for d in (0.0, h, -h))
    d1, d2 = (fp - fm) / (2 * h), (fp - 2 * f0 + fm) / h**2
    return -d2 / (1 + d1**2) ** 1.5 * 1e3


def test_curvature_follows_the_formula_away_from_the_joints():
    from wearlib.profiles.s1002 import BREAKPOINTS_MM

    p = s1002()
    y = np.linspace(-0.0695, 0.0595, 4001)
    far = np.all(np.abs(y[:, None] * 1e3 - BREAKPOINTS_MM[None, :]) > 0.3, axis=1)
    k, kt = p.curvature_at(y[far]), _formula_curvature(y[far])
    assert np.max(np.abs(k - kt)) < 0.05  # 1/m, against curvatures of 0 ... 83 1/m (R12 flange tip)
    # flange root arc R13 (section D, concave) and flange tip arc R12 (section G, convex)
    assert abs(p.curvature_at(-0.0368) + 1 / 0.013) < 0.05
    assert abs(p.curvature_at(-0.055) - 1 / 0.012) < 0.05


def test_continuous_variant_closes_the_steps():
    from wearlib.profiles.s1002 import S_BC, S_CD, STEP_BC, STEP_CD

    assert 3e-5 < STEP_BC < 4e-5 and 1.1e-4 < STEP_CD < 1.2e-4  # geometry.md: steps below 1.2e-4 mm
    for b in (S_BC, S_CD):
        left, right = s1002_F_mm([b + 1e-9, b - 1e-9], continuous=True)
        assert abs(left - right) < 1e-8  # slope x 2e-9 mm
    s = np.linspace(-34.99, -26.01, 500)
    assert np.max(np.abs(s1002_F_mm(s, True) - s1002_F_mm(s))) <= STEP_CD + 1e-12
    # no curvature oscillation at the joints: within 0.5 1/m of the formula's curvature, except within
    # 0.03 mm of the joints, where the curvature of the standard profile itself jumps
    p = s1002(continuous=True)
    y = np.linspace(-0.0365, -0.0245, 2401)
    y = y[(np.abs(y - S_BC * 1e-3) > 3e-5) & (np.abs(y - S_CD * 1e-3) > 3e-5)]
    assert np.max(np.abs(p.curvature_at(y) - _formula_curvature(y, True))) < 0.5
    # the exact variant does oscillate there (the reason for the option)
    assert np.max(np.abs(s1002().curvature_at(y) - _formula_curvature(y))) > 5.0

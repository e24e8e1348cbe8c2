"""Tests of wearlib.contact.geometry: the rigid contact search, the contact table and what is derived from it.

Independent yardsticks: CONTACT's results for the Manchester contact benchmark (case A-2.2), an analytic gap
model for synthetic profiles, a brute-force dense search in plain numpy, analytic conicities.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq

from wearlib.contact import geometry as geo
from wearlib.profiles import read_profile, s1002, s1002_z, uic60, uic60_z

MM = 1e-3

# Manchester contact benchmark, case A-2.2 (S1002 / UIC60 1:40, gauge 1435, back-to-back 1360, r0 = 460 mm,
# 10 kN per wheel), CONTACT's results as published with its distribution: eve70a/CONTACT,
# examples/mbench_a22_left.ref_out and examples/mbench_a22_right.ref_out (CONTACT rev. 2447, 2023; the input
# files examples/mbench_a22_*.inp). CONTACT's y_tr points to the right, so its lateral displacement Y_ws
# equals our shift u = -Y_ws. Columns: Y_ws (mm), YCP(W) (mm, contact reference point on the wheel from the
# taping line, in CONTACT's unmirrored track direction), DELTCP(TR) (rad), ROLL_WS (rad, the benchmark's roll).
# The benchmark yaws the wheelset by 2.4 mrad per mm of shift, and CONTACT's point is that of the elastic
# patch: both move the lateral position by well under the 0.5 mm tolerance on the tread.
MBENCH_FLANGE_AWAY = [  # left wheel, moving away from its flange (our u = -Y_ws < 0, left side)
    (1.5, -7.5089, 0.0152, -8.103e-05),
    (2.0, -8.5660, 0.0134, -1.128e-04),
    (2.5, -9.4982, 0.0121, -1.457e-04),
    (3.0, -10.3382, 0.0110, -1.803e-04),
    (3.5, -11.1063, 0.0102, -2.168e-04),
    (4.0, -11.8167, 0.0096, -2.557e-04),
    (4.5, -12.4799, 0.0091, -2.977e-04),
]
MBENCH_FLANGE_TOWARDS = [  # right wheel, moving towards its flange (our u = -Y_ws < 0, right side)
    (1.5, -10.1558, -0.0753),
    (2.0, -11.1296, -0.0806),
    (2.5, -12.0933, -0.0862),
    (3.5, -14.1700, -0.0994),
    (4.0, -15.3505, -0.1078),
    (4.5, -16.7104, -0.1185),
]
# The benchmark's roll angles around flange contact (same input files): 6.0 mm -> -6.272e-4, 6.5 mm -> -4.376e-3.
MBENCH_ROLL_FLANGE = [(6.0, -6.272e-04), (6.5, -4.376e-03), (7.0, -6.393e-03)]


@pytest.fixture(scope="module")
def new_pair():
    return s1002(), uic60()


@pytest.fixture(scope="module")
def coarse_table(new_pair):
    """S1002 / UIC60 1:40 over -8 ... 8 mm by 0.25 mm (a cheap stand-in for the default 601 shifts)."""
    w, r = new_pair
    return geo.contact_table(w, r, shifts=np.round(np.arange(-32, 33) * 0.25e-3, 12))


def _row(table, shift, side, patch=0):
    t = table[np.isclose(table["shift"], shift, atol=1e-12) & (table["side"] == side) & (table["patch"] == patch)]
    assert len(t) == 1, f"no unique row for shift {shift}, {side}, patch {patch}"
    return t.iloc[0]


def _touching(table, shift, side):
    t = geo.touching_patches(table)
    return t[np.isclose(t["shift"], shift, atol=1e-12) & (t["side"] == side)].iloc[0]


# ------------------------------------------------------------------------------------------------ new pair

def test_centred_contact_on_the_field_side_near_the_taping_line(new_pair, coarse_table):
    for side in geo.SIDES:
        row = _touching(coarse_table, 0.0, side)
        # geometry.md: a rigid search lands a few mm from the taping line on the field side
        assert 0.0 < row["y_wheel"] < 5 * MM
        assert abs(row["y_contact"]) == pytest.approx(0.750 + row["y_wheel"], abs=1e-6)
        assert 0.0 < row["delta"] < 0.05
        assert row["r"] == pytest.approx(0.46 + row["z_wheel"], abs=1e-12)
    assert _touching(coarse_table, 0.0, "left")["roll"] == pytest.approx(0.0, abs=1e-12)
    # nearly conformal: the gap stays within 0.016 mm over a wide part of the tread (geometry.md: ~18 mm)
    zone = geo.near_contact_zone(*new_pair, shift=0.0, threshold=0.016 * MM)
    assert 8 * MM < zone.width < 30 * MM
    assert zone.y_from < zone.y_contact_point < zone.y_to


@pytest.mark.parametrize("pair", ["analytic", "manchester"])
def test_manchester_benchmark_contact_positions(pair, new_pair, request):
    if pair == "analytic":
        wheel, rail = new_pair
    else:
        folder = request.getfixturevalue("manchester_profiles")
        wheel = read_profile(folder / "MBench_S1002_v3.prw")
        rail = read_profile(folder / "MBench_UIC60_v3.prr", inclination=1 / 40)
    ys = sorted({y for y, *_ in MBENCH_FLANGE_AWAY} | {y for y, *_ in MBENCH_FLANGE_TOWARDS})
    table = geo.contact_table(wheel, rail, shifts=[-y * MM for y in reversed(ys)])
    for y_ws, ycp_w, delta, roll in MBENCH_FLANGE_AWAY:
        row = _touching(table, -y_ws * MM, "left")
        assert row["y_wheel"] == pytest.approx(-ycp_w * MM, abs=0.5 * MM)  # left: field side is -y_tr
        assert row["delta"] == pytest.approx(delta, abs=2e-3)
        assert row["roll"] == pytest.approx(roll, rel=0.1)
    for y_ws, ycp_w, delta in MBENCH_FLANGE_TOWARDS:
        row = _touching(table, -y_ws * MM, "right")
        assert row["y_wheel"] == pytest.approx(ycp_w * MM, abs=0.5 * MM)  # right: field side is +y_tr
        assert row["delta"] == pytest.approx(-delta, abs=3e-3)  # CONTACT mirrors the right wheel's angle


def test_flange_contact_appears_where_the_benchmark_rolls_jump(coarse_table, new_pair):
    table = geo.contact_table(*new_pair, shifts=np.round(np.arange(100, 161) * 0.05e-3, 12))
    tp = geo.touching_patches(table)
    left = tp[tp["side"] == "left"]
    flange = left[left["delta"] > 1.0]  # on the flange face (S1002 flange: 70 deg)
    u_flange = float(flange["shift"].min())
    assert 6.0 * MM < u_flange <= 6.5 * MM  # the benchmark's roll jumps between 6.0 and 6.5 mm
    for y_ws, roll in MBENCH_ROLL_FLANGE:
        row = _touching(table, y_ws * MM, "left")
        assert row["roll"] == pytest.approx(-roll, rel=0.1)
    # at flange contact the left contact point lies on the flange face, close to the gauge corner of the rail
    row = _touching(table, 7.0 * MM, "left")
    assert -45 * MM < row["y_wheel"] < -35 * MM
    assert row["y_rail"] < -25 * MM


def test_symmetry_u_and_minus_u_mirror_left_and_right(coarse_table):
    t = coarse_table
    for u in (0.25 * MM, 1.5 * MM, 4.75 * MM, 7.0 * MM):
        for side, other in (("left", "right"), ("right", "left")):
            a = t[np.isclose(t["shift"], u) & (t["side"] == side)].sort_values("patch")
            b = t[np.isclose(t["shift"], -u) & (t["side"] == other)].sort_values("patch")
            assert len(a) == len(b)
            for col in ("y_wheel", "y_rail", "z_wheel", "delta", "r", "gap", "dz", "ky_wheel", "B"):
                np.testing.assert_allclose(a[col].to_numpy(), b[col].to_numpy(), atol=2e-7, rtol=1e-5)
            np.testing.assert_allclose(a["y_contact"].to_numpy(), -b["y_contact"].to_numpy(), atol=2e-7)
            np.testing.assert_allclose(a["roll"].to_numpy(), -b["roll"].to_numpy(), atol=1e-9)


def _dense_brute_force(u, *, gauge=1.435, fbd=1.360, incl=1 / 40, r0=0.46, step=2e-6):
    """Independent rigid search on the exact S1002 and UIC60 formulas: vertical gaps on a dense common grid
    (2 um, linear interpolation between exact points), the roll by bisection on the left-right difference."""
    yr = np.arange(-36.0e-3, 36.0e-3, step)
    zr = uic60_z(yr)
    th = math.atan(incl)
    a = yr * math.cos(th) + zr * math.sin(th)  # inclined towards the track centre (field side up)
    q = yr * math.sin(th) - zr * math.cos(th)
    q = q - q.max()
    top = int(np.argmax(q))
    k = np.nonzero(q[:top] <= -0.014)[0][-1]
    ag = np.interp(-0.014, [q[k], q[k + 1]], [a[k], a[k + 1]])  # gauge point, 14 mm below the top
    rail_p = gauge / 2 - ag + a
    yw = np.arange(-55.0e-3, 60.0e-3, step)  # from the flange tip to the field side
    zw = s1002_z(yw)

    def min_gap(sign, phi):
        c, s = math.cos(sign * phi), math.sin(sign * phi)
        p0 = fbd / 2 + 0.070 + yw
        q0 = -(r0 + zw)
        wp = sign * u + c * p0 - s * q0
        wq = r0 + s * p0 + c * q0
        grid = np.arange(max(wp.min(), rail_p.min()), min(wp.max(), rail_p.max()), step)
        gap = np.interp(grid, wp, wq) - np.interp(grid, rail_p, q)
        j = int(np.argmin(gap))
        return gap[j], float(np.interp(grid[j], wp, yw))

    lo, hi = -0.02, 0.02
    for _ in range(55):
        mid = 0.5 * (lo + hi)
        if min_gap(1, mid)[0] - min_gap(-1, mid)[0] > 0:
            hi = mid
        else:
            lo = mid
    phi = 0.5 * (lo + hi)
    return phi, min_gap(1, phi)[1], min_gap(-1, phi)[1]


def test_agrees_with_an_independent_brute_force_search(new_pair):
    shifts = [-3.0 * MM, 2.2 * MM, 5.5 * MM, 8.0 * MM]
    table = geo.contact_table(*new_pair, shifts=shifts)
    for u in shifts:
        phi, yl, yr = _dense_brute_force(u)
        assert _touching(table, u, "left")["roll"] == pytest.approx(phi, abs=1e-7)
        assert _touching(table, u, "left")["y_wheel"] == pytest.approx(yl, abs=0.02 * MM)
        assert _touching(table, u, "right")["y_wheel"] == pytest.approx(yr, abs=0.02 * MM)


def test_normal_and_vertical_search_agree_on_touching_points_and_differ_on_gaps(new_pair):
    shifts = [-5.0 * MM, 4.5 * MM, 7.0 * MM]
    tn = geo.contact_table(*new_pair, shifts=shifts, method="normal")
    tv = geo.contact_table(*new_pair, shifts=shifts, method="vertical")
    for u in shifts:
        for side in geo.SIDES:
            a, b = _touching(tn, u, side), _touching(tv, u, side)
            assert a["y_wheel"] == pytest.approx(b["y_wheel"], abs=2e-6)
            assert a["delta"] == pytest.approx(b["delta"], abs=1e-4)
            assert a["roll"] == pytest.approx(b["roll"], abs=1e-10)
    # a second (flange-root) patch at 4.5 mm: its normal clearance is about cos(delta) times the vertical one
    a, b = _row(tn, 4.5 * MM, "left", 1), _row(tv, 4.5 * MM, "left", 1)
    assert 0 < a["gap"] < b["gap"]
    assert a["gap"] == pytest.approx(b["gap"] * math.cos(a["delta"]), rel=0.05)


def test_curvatures_and_hertz_relative_curvatures(coarse_table):
    row = _touching(coarse_table, -3.0 * MM, "left")
    # rail crown R300 (reference/geometry.md); the wheel normal-section curvature cos(delta_w) / r
    assert row["ky_rail"] == pytest.approx(1 / 0.300, rel=2e-3)
    assert row["kx_rail"] == 0.0
    # delta_w, the profile slope angle in the wheel's own frame, is the track-frame angle less the roll (left)
    assert row["kx_wheel"] == pytest.approx(math.cos(row["delta"] - row["roll"]) / row["r"], rel=1e-7)
    assert row["A"] == pytest.approx(0.5 * (row["kx_wheel"] + row["kx_rail"]))
    assert row["B"] == pytest.approx(0.5 * (row["ky_wheel"] + row["ky_rail"]))
    assert not coarse_table["conformal"].any() and (coarse_table["B"] > 0).all()


def test_conformal_patches_get_a_positive_b_and_a_flag():
    # a hollow tread of lateral radius 301 mm on the 300 mm crown: B = (1/0.300 - 1/0.301) / 2, below 0.01 A
    rail, y_gauge = _crowned_rail(0.300)
    crown_on_wheel = (1.435 / 2 - y_gauge) - (1.360 / 2 + 0.070)
    wheel = _synthetic_wheel(lambda y: (y - crown_on_wheel) ** 2 / (2 * 0.301))
    t = geo.contact_table(wheel, rail, inclination=0.0, shifts=[0.0])
    row = _touching(t, 0.0, "left")
    assert row["y_wheel"] == pytest.approx(crown_on_wheel, abs=0.05 * MM)
    assert row["ky_wheel"] + row["ky_rail"] == pytest.approx(1 / 0.300 - 1 / 0.301, rel=0.02)
    assert row["conformal"] and row["B"] == pytest.approx(geo.B_FLOOR_RATIO * row["A"])


def test_noisy_measured_profile_keeps_every_shift_and_smoothing_restores_the_curvatures(new_pair, coarse_table):
    wheel, rail = new_pair
    rng = np.random.default_rng(7)
    noisy = _profile(wheel.y, wheel.z + rng.normal(0.0, 0.5e-6, wheel.y.size), "wheel", "noisy S1002")
    shifts = coarse_table["shift"].unique()
    raw = geo.contact_table(noisy, rail, shifts=shifts)
    assert raw["shift"].nunique() == shifts.size  # micro-minima of the noise do not lose a shift
    smooth = geo.contact_table(noisy, rail, shifts=shifts, smoothing_wavelength=0.004)
    a, b = geo.touching_patches(coarse_table), geo.touching_patches(smooth)
    m = a.merge(b, on=["shift", "side"], suffixes=("_clean", "_smooth"))
    sel = m[(m["shift"].abs() >= 1.5 * MM) & (m["shift"].abs() <= 4.5 * MM)]
    np.testing.assert_allclose(sel["y_wheel_smooth"], sel["y_wheel_clean"], atol=0.1 * MM)
    np.testing.assert_allclose(sel["B_smooth"], sel["B_clean"], rtol=0.15)
    assert geo.equivalent_conicity(smooth) == pytest.approx(geo.equivalent_conicity(coarse_table), abs=2e-3)
    assert np.abs(geo.touching_patches(raw)["ky_wheel"]).max() > 10 * np.abs(b["ky_wheel"]).max()


def test_different_left_and_right_wheels_mirror_when_swapped(new_pair):
    wheel, rail = new_pair
    worn = _profile(wheel.y, wheel.z - 0.6 * MM * np.exp(-((wheel.y - 4 * MM) / (12 * MM)) ** 2), "wheel", "worn")
    shifts = np.array([-4.0, -1.0, 0.0, 2.5, 6.5]) * MM
    a = geo.contact_table(wheel, rail, wheel_right=worn, shifts=shifts)
    b = geo.contact_table(worn, rail, wheel_right=wheel, shifts=-shifts[::-1])
    ta, tb = geo.touching_patches(a), geo.touching_patches(b)
    for u in shifts:
        for side, other in (("left", "right"), ("right", "left")):
            ra = ta[np.isclose(ta["shift"], u) & (ta["side"] == side)].iloc[0]
            rb = tb[np.isclose(tb["shift"], -u) & (tb["side"] == other)].iloc[0]
            assert ra["y_wheel"] == pytest.approx(rb["y_wheel"], abs=1e-6)
            assert ra["r"] == pytest.approx(rb["r"], abs=1e-9)
            assert ra["roll"] == pytest.approx(-rb["roll"], abs=1e-9)
    # the same wheel passed for the right side changes nothing
    same = geo.contact_table(wheel, rail, wheel_right=wheel, rail_right=rail, shifts=shifts)
    pd.testing.assert_frame_equal(same, geo.contact_table(wheel, rail, shifts=shifts))
    # the axle ends lie r above their contact points: roll = difference of (z_contact + r) over the distance
    # between the contact points (the worn right wheel touches lower on its rail's gauge side)
    row_l, row_r = _touching(a, 0.0, "left"), _touching(a, 0.0, "right")
    lift = (row_l["z_contact"] + row_l["r"]) - (row_r["z_contact"] + row_r["r"])
    assert row_l["roll"] == pytest.approx(lift / (row_l["y_contact"] - row_r["y_contact"]), rel=0.02)
    assert row_l["roll"] > 0


# ------------------------------------------------------------------------------------------ synthetic pairs

def _profile(y, z, kind, name):
    return SimpleNamespace(y=np.asarray(y, float), z=np.asarray(z, float), kind=kind, name=name, inclination=0.0)


def _synthetic_wheel(tread):
    """Wheel with a simple flange (tip at -62 mm) and the given tread z(y) for y > -40 mm."""
    y = np.linspace(-0.070, 0.060, 2601)
    z = tread(y)
    fl = y < -0.040
    z[fl] = tread(np.full(fl.sum(), -0.040)) + 0.028 * np.sin(np.clip((-0.040 - y[fl]) / 0.022, 0, 1)
                                                               * np.pi / 2) ** 2
    back = y < -0.062
    z[back] = z[~back][0] - 0.4 * (-0.062 - y[back])
    return _profile(y, z, "wheel", "synthetic")


def _crowned_rail(radius, half_width=0.025):
    """Rail head: a circular crown of ``radius`` (None: flat) over |y| <= half_width, flanks of slope 20."""
    edge = half_width + 0.0008
    y = np.linspace(-edge, edge, 2 * int(round(edge / 5e-5)) + 1)
    a = np.abs(y)
    c = np.minimum(a, half_width)
    z = np.zeros_like(y) if radius is None else radius - np.sqrt(radius ** 2 - c ** 2)
    z_edge = 0.0 if radius is None else radius - math.sqrt(radius ** 2 - half_width ** 2)
    z = np.where(a > half_width, z_edge + 20.0 * (a - half_width), z)
    y_gauge = -(half_width + (0.014 - z_edge) / 20.0)  # the 14 mm gauge point on the flank
    return _profile(y, z, "rail", f"crown {radius}"), y_gauge


def test_flat_wheel_on_flat_rail_gives_zero_angle_and_constant_radius():
    wheel = _synthetic_wheel(lambda y: np.zeros_like(y))
    rail, _ = _crowned_rail(None)
    shifts = np.array([-3.0, -1.0, 0.0, 2.0, 4.0]) * MM
    t = geo.contact_table(wheel, rail, inclination=0.0, shifts=shifts)
    tp = geo.touching_patches(t)
    assert len(tp) == 2 * shifts.size
    np.testing.assert_allclose(tp["delta"], 0.0, atol=1e-6)
    np.testing.assert_allclose(tp["r"], 0.46, atol=1e-9)
    np.testing.assert_allclose(tp["roll"], 0.0, atol=1e-9)
    np.testing.assert_allclose(geo.rolling_radius_difference(t)["delta_r"], 0.0, atol=1e-9)


def test_a_known_lateral_offset_of_the_profiles_moves_the_contact_point_by_it(new_pair):
    wheel, rail = new_pair
    d_w, d_r = 1.7 * MM, -2.3 * MM
    wheel2 = _profile(wheel.y + d_w, wheel.z, "wheel", "shifted wheel")
    rail2 = _profile(rail.y + d_r, rail.z, "rail", "shifted rail")
    shifts = [-4.0 * MM, 0.5 * MM, 3.0 * MM]
    t1 = geo.contact_table(wheel, rail, shifts=shifts)
    # the wheel's coordinates moved by d_w: the taping line (and its distance to the flange back) with them
    t2 = geo.contact_table(wheel2, rail2, shifts=shifts, taping_line_offset=0.070 - d_w)
    for col, off in (("y_wheel", d_w), ("y_rail", d_r), ("y_contact", 0.0), ("delta", 0.0), ("roll", 0.0)):
        np.testing.assert_allclose(t2[col].to_numpy(), t1[col].to_numpy() + off, atol=2e-6)
    # and a wheelset shift moves the contact in the track frame with the wheelset on a cylinder-on-crown pair
    wheel_c = _synthetic_wheel(lambda y: np.zeros_like(y))
    rail_c, _ = _crowned_rail(0.300)
    tc = geo.contact_table(wheel_c, rail_c, inclination=0.0, shifts=[0.0, 2.0 * MM])
    a, b = _row(tc, 0.0, "left"), _row(tc, 2.0 * MM, "left")
    assert b["y_contact"] == pytest.approx(a["y_contact"], abs=1e-6)  # stays on the crown of the rail
    assert b["y_wheel"] - a["y_wheel"] == pytest.approx(-2.0 * MM, abs=1e-6)  # moves across the wheel by u


def test_hollow_worn_tread_gives_two_patches_where_the_gap_model_predicts():
    h, w, radius = 0.3 * MM, 10 * MM, 0.300
    rail, y_gauge = _crowned_rail(radius)
    crown_on_wheel = (1.435 / 2 - y_gauge) - (1.360 / 2 + 0.070)  # wheel y above the rail crown when centred
    wheel = _synthetic_wheel(lambda y: -h * np.exp(-(((y - crown_on_wheel) / w) ** 2)))
    # analytic vertical gap about the crown: h exp(-(x/w)^2) + (R - sqrt(R^2 - x^2)); its minima are at +-x*
    dgap = lambda x: -2 * h * x / w ** 2 * math.exp(-((x / w) ** 2)) + x / math.sqrt(radius ** 2 - x ** 2)  # noqa
    x_star = brentq(dgap, 1 * MM, 20 * MM)
    t = geo.contact_table(wheel, rail, inclination=0.0, shifts=[0.0, 0.5 * MM, 3.0 * MM])
    centred = t[np.isclose(t["shift"], 0.0) & (t["side"] == "left")].sort_values("patch")
    assert len(centred) == 2
    np.testing.assert_allclose(centred["y_wheel"], [crown_on_wheel + x_star, crown_on_wheel - x_star],
                               atol=0.02 * MM)  # field side first
    np.testing.assert_allclose(centred["gap"], 0.0, atol=1e-7)
    shifted = t[np.isclose(t["shift"], 0.5 * MM) & (t["side"] == "left")]
    assert len(shifted) == 2
    # moving the groove by u off the crown opens the other minimum by about 2 u x* / R
    assert shifted["gap"].max() == pytest.approx(2 * 0.5 * MM * x_star / radius, rel=0.25)
    assert len(t[np.isclose(t["shift"], 3.0 * MM) & (t["side"] == "left")]) == 1  # beyond the 0.1 mm threshold


# ------------------------------------------------------------------------------------ conicity and jumps

def test_equivalent_conicity_of_a_cone_on_a_narrow_crown():
    # A cone of slope g on a circular crown of radius R: the rail contact lies where the crown's slope equals the
    # cone's, g + phi in the track frame once the wheelset rolls by phi, so it slides R phi over the crown; the
    # roll also carries the wheel's contact point r0 phi across the wheel. With phi = Delta r / (2 e):
    # Delta r = 2 g (u + (r0 + R) phi), so gamma_e = g / (1 - g (r0 + R) / e), linear in u; e is the lateral
    # distance of a contact point from the track centre.
    g, radius, half = 1 / 20, 0.010, 0.007
    wheel = _synthetic_wheel(lambda y: -g * y)
    rail, y_gauge = _crowned_rail(radius, half_width=half)
    t = geo.contact_table(wheel, rail, inclination=0.0, shifts=np.arange(-16, 17) * 0.25 * MM)
    e = 1.435 / 2 - y_gauge - radius * math.sin(math.atan(g))  # rail crown point of slope g
    r0 = 0.46 - g * (e - (1.360 / 2 + 0.070))
    expected = g / (1 - g * (r0 + radius) / e)
    assert geo.equivalent_conicity(t, 0.003) == pytest.approx(expected, rel=2e-4)
    assert geo.equivalent_conicity(t, 0.003, method="klingel") == pytest.approx(expected, rel=1e-3)


def test_harmonic_linearisation_matches_its_closed_form():
    # Delta r = 2 g y + c y^3 over y = A sin t: first Fourier coefficient gives g + (3/8) c A^2
    g, c, amp = 0.15, 400.0, 0.003
    u = np.arange(-200, 201) * 0.025 * MM
    t = _synthetic_table(u, r_left=0.46 + g * u + 0.5 * c * u ** 3, r_right=0.46 - g * u - 0.5 * c * u ** 3)
    assert geo.equivalent_conicity(t, amp) == pytest.approx(g + 3 / 8 * c * amp ** 2, rel=1e-4)
    rrd = geo.rolling_radius_difference(t)
    np.testing.assert_allclose(rrd["delta_r"], 2 * g * u + c * u ** 3, atol=1e-15)


def _synthetic_table(u, r_left, r_right, y_left=None, y_right=None):
    n = u.size
    rows = {c: np.zeros(2 * n) for c in geo.TABLE_COLUMNS if c not in ("side", "patch")}
    rows["shift"] = np.repeat(u, 2)
    rows["r"] = np.column_stack([r_left, r_right]).ravel()
    rows["y_wheel"] = np.column_stack([np.zeros(n) if y_left is None else y_left,
                                       np.zeros(n) if y_right is None else y_right]).ravel()
    rows["y_contact"] = np.tile([0.75, -0.75], n)
    df = pd.DataFrame(rows)
    df["side"] = np.tile(["left", "right"], n)
    df["patch"] = 0
    return df[list(geo.TABLE_COLUMNS)]


def test_contact_point_jumps_are_counted_and_located():
    u = np.arange(-10, 11) * 0.05 * MM
    yl = np.where(u > 0.2 * MM, -9 * MM, 2 * MM) + 0.3 * u
    t = _synthetic_table(u, 0.46 + 0 * u, 0.46 + 0 * u, y_left=yl, y_right=0.3 * u)
    jumps = geo.contact_point_jumps(t, threshold=1 * MM)
    assert jumps.count == 1
    j = jumps.where.iloc[0]
    assert j["side"] == "left"
    assert j["shift_before"] == pytest.approx(0.2 * MM) and j["shift_after"] == pytest.approx(0.25 * MM)
    assert j["jump"] == pytest.approx(-11 * MM, abs=0.1 * MM)


def test_new_pair_conicity_and_jumps_are_those_of_s1002_on_uic60(coarse_table):
    # EN 15302 tables quote about 0.15-0.2 for new S1002 / UIC60 1:40 at standard gauge and 3 mm amplitude
    assert 0.12 < geo.equivalent_conicity(coarse_table, 0.003) < 0.25
    jumps = geo.contact_point_jumps(coarse_table, threshold=2 * MM)
    assert jumps.count >= 2
    assert set(jumps.where["side"]) == {"left", "right"}


# ------------------------------------------------------------------------------------- arrays and files

def test_arrays_for_numba_follow_the_table(coarse_table):
    arr = geo.contact_table_arrays(coarse_table, max_patches=2)
    ns = coarse_table["shift"].nunique()
    assert arr["shift"].shape == (ns,) and arr["roll"].shape == (ns,)
    for name in geo.ARRAY_FIELDS:
        assert arr[name].shape == (ns, 2, 2)
    assert arr["valid"].sum() == len(coarse_table)
    assert np.all(arr["valid"][:, :, 0])
    k = int(np.searchsorted(arr["shift"], -4.5 * MM - 1e-12))
    row = _row(coarse_table, arr["shift"][k], "right", 1)
    assert arr["y_wheel"][k, 1, 1] == row["y_wheel"] and arr["gap"][k, 1, 1] == row["gap"]
    assert np.all(np.isnan(arr["y_wheel"][~arr["valid"]]))
    assert (arr["n_patches"] > 1).any()
    with pytest.warns(RuntimeWarning, match="more than 1 patches"):
        one = geo.contact_table_arrays(coarse_table, max_patches=1)
    assert np.all(one["gap"][:, :, 0] == 0.0)  # the touching patch is kept


def test_arrays_keep_the_smallest_gaps_when_truncating():
    u = np.array([0.0])
    t = _synthetic_table(u, [0.46], [0.46])
    extra = t.iloc[[0, 0]].copy()
    extra["patch"] = [1, 2]
    extra["gap"] = [5e-5, 1e-6]
    extra["y_wheel"] = [-0.01, -0.03]
    t = pd.concat([t, extra]).sort_values(["shift", "side", "patch"]).reset_index(drop=True)
    with pytest.warns(RuntimeWarning, match="more than 2 patches"):
        arr = geo.contact_table_arrays(t, max_patches=2)
    np.testing.assert_array_equal(arr["gap"][0, 0], [0.0, 1e-6])
    np.testing.assert_array_equal(arr["y_wheel"][0, 0], [0.0, -0.03])


def test_parquet_round_trip_is_exact(coarse_table, tmp_path):
    path = tmp_path / "sub" / "contact_table.parquet"
    geo.save_contact_table(coarse_table, path)
    back = geo.load_contact_table(path)
    pd.testing.assert_frame_equal(back, coarse_table, check_exact=True)
    assert back.attrs.get("gauge") == 1.435
    assert not list(path.parent.glob(".*.tmp"))


# -------------------------------------------------------------------------------------------- bad input

def test_bad_input_is_rejected_with_a_clear_message(new_pair):
    wheel, rail = new_pair
    with pytest.raises(geo.ContactGeometryError, match="strictly increasing"):
        geo.contact_table(wheel, rail, shifts=[0.001, 0.0])
    with pytest.raises(geo.ContactGeometryError, match="metres"):
        geo.contact_table(wheel, rail, shifts=[3.0])
    with pytest.raises(geo.ContactGeometryError, match="kind 'rail'"):
        geo.contact_table(wheel, wheel)
    with pytest.raises(geo.ContactGeometryError, match="gauge"):
        geo.contact_table(wheel, rail, gauge=1435)
    with pytest.raises(geo.ContactGeometryError, match="method"):
        geo.contact_table(wheel, rail, method="closest")
    mm_wheel = _profile(wheel.y * 1e3, wheel.z * 1e3, "wheel", "in mm")
    with pytest.raises(geo.ContactGeometryError, match="expected metres"):
        geo.contact_table(mm_wheel, rail)
    shallow = _profile(np.linspace(-0.03, 0.03, 200), np.zeros(200), "rail", "no gauge face")
    with pytest.raises(geo.ContactGeometryError, match="14.0 mm below the top"):
        geo.contact_table(wheel, shallow)
    with pytest.raises(geo.ContactGeometryError, match="do not cover"):
        geo.equivalent_conicity(geo.contact_table(wheel, rail, shifts=[-1e-3, 0.0, 1e-3]), 0.003)
    with pytest.raises(geo.ContactGeometryError, match="lacks columns"):
        geo.contact_table_arrays(pd.DataFrame({"shift": [0.0]}))

"""Profile files: CSV and SIMPACK round trips, every SIMPACK header option, the Manchester files, bad input."""

from __future__ import annotations

from decimal import Decimal
from pathlib import Path

import numpy as np
import pytest

from wearlib.profiles import Profile, ProfileError, read_profile, s1002, uic60, write_profile
from wearlib.profiles.s1002 import s1002_F_mm
from wearlib.profiles.uic60 import uic60_z_mm

OPTION_DEFAULTS = {
    "point.dist.min": "0", "shift.y": "0", "shift.z": "0", "rotate": "0",
    "bound.y.min": "1", "bound.y.max": "0", "bound.z.min": "1", "bound.z.max": "0",
    "mirror.y": "0", "mirror.z": "0", "inversion": "0", "units.len.f": "1000",
}


def simpack_text(rows: list[tuple[str, str]], kind: str, **options: str) -> str:
    """A SIMPACK profile file with the given point rows (texts) and spline options."""
    opts = dict(OPTION_DEFAULTS)
    opts.update({k.replace("_", "."): v for k, v in options.items()})
    lines = ["! test file", "  header.begin", "    version = 1", f"    type = {1 if kind == 'wheel' else 0}",
             "  header.end", "  spline.begin"]
    lines += [f"    {k} = {v}   ! option" for k, v in opts.items()]
    lines += ["    point.begin", "    ! y z"]
    lines += [f"{a}\t{b}" for a, b in rows]
    lines += ["    point.end", "  spline.end", ""]
    return "\n".join(lines)


def mm_rows(y_mm, z_mm) -> list[tuple[str, str]]:
    return [(repr(float(a)), repr(float(b))) for a, b in zip(y_mm, z_mm, strict=True)]


S_MM = np.round(np.linspace(-69.5, 59.5, 259), 6)  # a coarse S1002 (0.5 mm)
F_MM = np.round(s1002_F_mm(S_MM), 9)
R_MM = np.round(np.linspace(-36.5, 36.5, 147), 6)
RZ_MM = np.round(uic60_z_mm(R_MM), 9)


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def exact(values_mm) -> np.ndarray:
    """Metres as the reader computes them: the decimal text divided by 1000, correctly rounded."""
    return np.array([float(Decimal(repr(float(v))) / 1000) for v in values_mm])


# ------------------------------------------------------------------------------------------ Manchester files
def test_manchester_wheel_reads_in_wearlib_convention(manchester_profiles):
    p = read_profile(manchester_profiles / "MBench_S1002_v3.prw")
    assert p.kind == "wheel" and len(p) == 399  # the commented-out point '!7.0000000E+01 ...' is skipped
    assert p.y[0] == pytest.approx(-0.069612628, abs=1e-12) and p.y[-1] == pytest.approx(0.060, abs=1e-12)
    # y = S (flange back negative), z = F: flange tip +28 mm near S = -55, tread slope 1/15 at the field side
    i = int(np.argmax(p.z))
    assert p.y[i] == pytest.approx(-0.055, abs=0.4e-3) and p.z[i] == pytest.approx(0.028, abs=1e-6)
    assert np.max(np.abs(s1002_F_mm(p.y * 1e3) - p.z * 1e3)) < 1e-5
    # the analytic generator against the file: max deviation over the common range
    assert np.max(np.abs(s1002().z_at(p.y) - p.z)) * 1e3 < 1e-5


def test_manchester_rail_read_with_its_inclination(manchester_profiles):
    p = read_profile(manchester_profiles / "MBench_UIC60_v3.prr", inclination=1 / 40)
    assert p.kind == "rail" and p.inclination == 1 / 40
    # stored inclined towards the track centre: gauge side (y < 0) deeper, reference near the highest point
    assert p.z[0] > p.z[-1] and abs(p.z_at(0.0)) < 1e-7
    d = p.deinclined()
    head = np.abs(d.y) <= 0.036
    assert np.max(np.abs(d.z[head] * 1e3 - uic60_z_mm(d.y[head] * 1e3))) < 5e-3
    # without the stated inclination the head is not symmetric: the comparison would fail
    flat = read_profile(manchester_profiles / "MBench_UIC60_v3.prr")
    assert flat.inclination == 0.0 and abs(flat.z[0] - flat.z[-1]) > 1e-3


def test_written_prw_follows_manchester_layout(tmp_path, manchester_profiles):
    def skeleton(path: Path) -> tuple[list[str], list[str]]:
        blocks, keys = [], []
        for line in path.read_text().splitlines():
            s = line.split("!")[0].strip()
            if s.endswith((".begin", ".end")):
                blocks.append(s)
            elif "=" in s:
                keys.append(s.split("=")[0].strip())
        return blocks, keys

    ours = write_profile(s1002(n_points=300), tmp_path / "w.prw")
    assert skeleton(ours) == skeleton(manchester_profiles / "MBench_S1002_v3.prw")
    rail = write_profile(uic60(n_points=301), tmp_path / "r.prr")
    assert skeleton(rail) == skeleton(manchester_profiles / "MBench_UIC60_v3.prr")


# ------------------------------------------------------------------------------------------ round trips
@pytest.mark.parametrize("profile", [s1002(n_points=500), uic60(n_points=401), uic60(1 / 40, n_points=401)],
                         ids=["wheel", "rail", "rail-inclined"])
def test_round_trips_csv_simpack(tmp_path, profile):
    ext = ".prw" if profile.is_wheel else ".prr"
    a = write_profile(profile, tmp_path / f"a{ext}")
    b = read_profile(a)
    assert np.array_equal(b.y, profile.y) and np.array_equal(b.z, profile.z)
    assert b.kind == profile.kind and b.inclination == profile.inclination
    c = write_profile(b, tmp_path / "c.csv")
    d = read_profile(c)
    assert np.array_equal(d.y, profile.y) and np.array_equal(d.z, profile.z) and d.inclination == profile.inclination
    # the text is a fixed point: writing what was read gives the same bytes
    (tmp_path / "x").mkdir()
    (tmp_path / "y").mkdir()
    first = write_profile(read_profile(a), tmp_path / "x" / a.name)
    second = write_profile(read_profile(first), tmp_path / "y" / a.name)
    assert first.read_bytes() == second.read_bytes()
    points = [ln for ln in a.read_text().splitlines() if ln and ln[0] in "-0123456789"]
    assert points == [ln for ln in first.read_text().splitlines() if ln and ln[0] in "-0123456789"]
    assert len(points) == len(profile)


def test_csv_header_and_values(tmp_path):
    p = write_profile(s1002(n_points=200), tmp_path / "w.csv")
    lines = p.read_text().splitlines()
    assert lines[0] == "# wearlib profile kind=wheel convention=EN13715 units=mm name=S1002"
    assert lines[1] == "y_mm,z_mm"
    assert lines[2] == "-70,9.519259302"
    r = write_profile(uic60(1 / 40, n_points=101), tmp_path / "r.csv").read_text().splitlines()[0]
    assert "kind=rail" in r and "convention=head-centre-z-down" in r and "inclination=0.025" in r


def test_stated_inclination_must_agree_with_the_file(tmp_path):
    p = write_profile(uic60(1 / 40, n_points=101), tmp_path / "r.csv")
    assert read_profile(p, inclination=1 / 40).inclination == 1 / 40
    with pytest.raises(ProfileError, match="inclination"):
        read_profile(p, inclination=0.0)


# ------------------------------------------------------------------------------------------ header options
def reference_wheel() -> Profile:
    return Profile(exact(S_MM), exact(F_MM), "wheel")


def reference_rail() -> Profile:
    return Profile(exact(R_MM), exact(RZ_MM), "rail")


def same(a: Profile, b: Profile) -> bool:
    return np.array_equal(a.y, b.y) and np.array_equal(a.z, b.z)


def test_plain_wheel_file_field_side_first(tmp_path):
    rows = mm_rows(S_MM[::-1], F_MM[::-1])  # SIMPACK order for a wheel: field side first
    assert same(read_profile(write(tmp_path, "w.prw", simpack_text(rows, "wheel"))), reference_wheel())


def test_mirror_y_and_inversion_as_in_manchester(tmp_path):
    rows = mm_rows(-S_MM, F_MM)  # y = -S listed from the flange back, like MBench_S1002_v3.prw
    f = write(tmp_path, "w.prw", simpack_text(rows, "wheel", mirror_y="1", inversion="1"))
    assert same(read_profile(f), reference_wheel())


def test_inversion_alone_and_its_absence(tmp_path):
    rows = mm_rows(R_MM[::-1], RZ_MM[::-1])
    f = write(tmp_path, "r.prr", simpack_text(rows, "rail", inversion="1"))
    assert same(read_profile(f), reference_rail())
    g = write(tmp_path, "g.prr", simpack_text(rows, "rail"))
    with pytest.raises(ProfileError, match="reverse order.*set inversion"):
        read_profile(g)


def test_mirror_z(tmp_path):
    rows = mm_rows(R_MM, -RZ_MM)
    f = write(tmp_path, "r.prr", simpack_text(rows, "rail", mirror_z="1"))
    assert same(read_profile(f), reference_rail())


def test_shift_is_applied_before_mirroring(tmp_path):
    # SIMPACK step 2 (shift) precedes step 5 (mirror): y = -(y_file + shift.y), z = z_file + shift.z
    ys = [str(Decimal(repr(float(-s))) - Decimal("5.25")) for s in S_MM]
    zs = [str(Decimal(repr(float(f))) - Decimal("1.5")) for f in F_MM]
    text = simpack_text(list(zip(ys, zs, strict=True)), "wheel", mirror_y="1", inversion="1",
                        shift_y="5.25", shift_z="1.5")
    assert same(read_profile(write(tmp_path, "w.prw", text)), reference_wheel())


def test_units_factor(tmp_path):
    rows = [(str(Decimal(repr(float(a))) / 1000), str(Decimal(repr(float(b))) / 1000)) for a, b in zip(R_MM, RZ_MM, strict=True)]
    f = write(tmp_path, "r.prr", simpack_text(rows, "rail", units_len_f="1"))  # values in metres
    assert same(read_profile(f), reference_rail())
    rows_um = [(str(Decimal(repr(float(a))) * 1000), str(Decimal(repr(float(b))) * 1000)) for a, b in zip(R_MM, RZ_MM, strict=True)]
    g = write(tmp_path, "g.prr", simpack_text(rows_um, "rail", units_len_f="1e6"))  # micrometres
    assert same(read_profile(g), reference_rail())


def test_bounds_and_minimum_point_distance(tmp_path):
    rows = mm_rows(R_MM, RZ_MM)
    f = write(tmp_path, "r.prr", simpack_text(rows, "rail", bound_y_min="-20", bound_y_max="20"))
    p = read_profile(f)
    assert p.y[0] == pytest.approx(-0.020) and p.y[-1] == pytest.approx(0.020) and len(p) == 81
    # extra points 0.001 mm after every tenth point are dropped by a minimum point distance of 0.01 mm
    crowded = []
    for k, (a, b) in enumerate(rows):
        crowded.append((a, b))
        if k % 10 == 5:
            crowded.append((str(Decimal(a) + Decimal("0.001")), b))
    g = write(tmp_path, "g.prr", simpack_text(crowded, "rail", point_dist_min="0.01"))
    assert same(read_profile(g), reference_rail())
    h = write(tmp_path, "h.prr", simpack_text(crowded, "rail"))
    assert len(read_profile(h)) == len(rows) + 15


def test_rotate_is_refused(tmp_path):
    f = write(tmp_path, "r.prr", simpack_text(mm_rows(R_MM, RZ_MM), "rail", rotate="0.025"))
    with pytest.raises(ProfileError, match=r"rotate = 0.025 is not supported.*inclination"):
        read_profile(f)


def test_writer_refuses_wrong_extension(tmp_path):
    with pytest.raises(ProfileError, match=r"\.prr"):
        write_profile(uic60(n_points=101), tmp_path / "r.prw")
    assert not (tmp_path / "r.prw").exists()


def test_round_trip_is_exact_for_arbitrary_floats(tmp_path_factory):
    from hypothesis import given, settings
    from hypothesis import strategies as st

    folder = tmp_path_factory.mktemp("rt")

    @settings(max_examples=15, deadline=None)
    @given(st.lists(st.floats(min_value=0.01, max_value=1.0), min_size=20, max_size=60),
           st.floats(min_value=-0.06, max_value=-0.02), st.integers(min_value=0, max_value=2**32 - 1))
    def check(weights, start, seed):
        w = np.asarray(weights)
        c = np.cumsum(w) - w[0]
        y = start + 0.06 * c / c[-1]  # always spans 60 mm, a plausible rail width
        z = np.random.default_rng(seed).uniform(0.0, 0.02, y.size)
        p = Profile(y, z, "rail", "rt")
        for ext in (".csv", ".prr"):
            q = read_profile(write_profile(p, folder / f"p{ext}"))
            assert np.array_equal(q.y, p.y) and np.array_equal(q.z, p.z)

    check()

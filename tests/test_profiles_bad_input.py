"""Malformed profile files: each is refused with a ProfileError naming the file, the place and the expectation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wearlib.profiles import ProfileError, read_profile
from wearlib.profiles.s1002 import s1002_F_mm
from wearlib.profiles.uic60 import uic60_z_mm

S = np.round(np.linspace(-69.5, 59.5, 130), 6)
F = np.round(s1002_F_mm(S), 9)
RY = np.round(np.linspace(-36.0, 36.0, 73), 6)
RZ = np.round(uic60_z_mm(RY), 9)
WHEEL_HEAD = "# wearlib profile kind=wheel convention=EN13715 units=mm\ny_mm,z_mm\n"
RAIL_HEAD = "# wearlib profile kind=rail convention=head-centre-z-down units=mm inclination=0\ny_mm,z_mm\n"


def csv_rows(y, z) -> list[str]:
    return [f"{a!r},{b!r}" for a, b in zip(y.tolist(), z.tolist(), strict=True)]


def good_wheel_csv() -> list[str]:
    return csv_rows(S, F)


def simpack(rows: list[str], kind: str = "wheel", close: bool = True, **opts: str) -> str:
    o = {"mirror.y": "0", "mirror.z": "0", "inversion": "0", "units.len.f": "1.0e3"}
    o.update({k.replace("_", "."): v for k, v in opts.items()})
    head = ["  header.begin", f"    type = {1 if kind == 'wheel' else 0}", "  header.end", "  spline.begin"]
    head += [f"    {k} = {v}" for k, v in o.items()] + ["    point.begin"]
    tail = ["    point.end", "  spline.end"] if close else []
    return "\n".join(head + rows + tail) + "\n"


def wheel_simpack_rows() -> list[str]:
    return [f"{a!r}\t{b!r}" for a, b in zip(S[::-1].tolist(), F[::-1].tolist(), strict=True)]  # field side first


def expect(tmp_path: Path, name: str, text: str, *needles: str, **kw) -> ProfileError:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ProfileError) as info:
        read_profile(path, **kw)
    msg = str(info.value)
    assert str(path) in msg, msg
    for needle in needles:
        assert needle in msg, f"{needle!r} not in {msg!r}"
    assert isinstance(info.value, ValueError)
    return info.value


def test_empty_file(tmp_path):
    expect(tmp_path, "empty.csv", "", "empty")
    expect(tmp_path, "blank.prw", "\n  \n", "empty")


def test_header_only_csv(tmp_path):
    expect(tmp_path, "head.csv", WHEEL_HEAD, "header only", "no points")
    expect(tmp_path, "head2.csv", WHEEL_HEAD.splitlines()[0] + "\n", "header only")


def test_header_only_simpack(tmp_path):
    text = "  header.begin\n    type = 1\n  header.end\n  spline.begin\n    mirror.y = 0\n  spline.end\n"
    expect(tmp_path, "head.prw", text, "header only", "point.begin")


def test_truncated_simpack(tmp_path):
    rows = wheel_simpack_rows()[:70]
    expect(tmp_path, "cut.prw", simpack(rows, close=False), "truncated", "point.end")


def test_truncated_csv_row(tmp_path):
    rows = good_wheel_csv()
    rows[40] = rows[40].split(",")[0] + ","
    err = expect(tmp_path, "cut.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "line 43", "z_mm")
    assert "is not a number" in str(err) or "expected two values" in str(err)


def test_nan_value(tmp_path):
    rows = good_wheel_csv()
    rows[10] = f"{float(S[10])!r},nan"
    expect(tmp_path, "nan.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "line 13", "point 10", "finite")


def test_text_in_a_number_csv(tmp_path):
    rows = good_wheel_csv()
    rows[5] = "-66.9,1O.2"  # letter O instead of zero
    expect(tmp_path, "text.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "line 8", "'1O.2' is not a number")


def test_text_in_a_number_simpack(tmp_path):
    rows = wheel_simpack_rows()
    rows[3] = "5.8E+01\tabc"
    err = expect(tmp_path, "text.prw", simpack(rows), "'abc' is not a number")
    assert err.location.startswith("line ")


def test_duplicated_points(tmp_path):
    rows = good_wheel_csv()
    rows.insert(21, rows[20])
    expect(tmp_path, "dup.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "duplicated point", "line 24", "line 23")


def test_reversed_csv(tmp_path):
    rows = good_wheel_csv()[::-1]
    expect(tmp_path, "rev.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "reverse order", "strictly increasing")


def test_reversed_simpack_wheel(tmp_path):
    rows = wheel_simpack_rows()[::-1]  # flange back first but no inversion
    expect(tmp_path, "rev.prw", simpack(rows), "reverse order", "inversion = 0", "set inversion")


def test_unordered_point(tmp_path):
    rows = good_wheel_csv()
    rows[50] = f"{float(S[49]) - 0.1!r},{float(F[50]) + 5.0!r}"  # an overhang: folds back without crossing
    expect(tmp_path, "fold.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "strictly increasing", "line 53", "point 50")


def test_swapped_points_cross(tmp_path):
    rows = good_wheel_csv()
    rows[50], rows[51] = rows[51], rows[50]
    expect(tmp_path, "swap.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "intersects itself", "line 52", "out of order")


def test_self_intersecting(tmp_path):
    t = np.linspace(0.0, 1.0, 60)
    y = 60.0 * t - 30.0 + 15.0 * np.sin(2 * np.pi * t)  # folds back twice: a loop
    z = 5.0 + 4.0 * np.cos(2 * np.pi * t) * (t - 0.5)
    rows = [f"{a!r},{b!r}" for a, b in zip(y.tolist(), z.tolist(), strict=True)]
    expect(tmp_path, "loop.csv", RAIL_HEAD + "\n".join(rows) + "\n", "intersects itself", "line ")


def test_wrong_units_csv_in_metres(tmp_path):
    rows = csv_rows(S / 1000, F / 1000)
    expect(tmp_path, "metres.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "wrong length units", "values are in mm")


def test_wrong_units_factor_simpack(tmp_path):
    expect(tmp_path, "units.prw", simpack(wheel_simpack_rows(), units_len_f="1"), "wrong length units",
           "units.len.f = 1")


def test_negative_units_factor(tmp_path):
    expect(tmp_path, "neg.prw", simpack(wheel_simpack_rows(), units_len_f="-1000"), "units.len.f", "positive")


def test_wrong_kind_requested(tmp_path):
    rows = csv_rows(RY, RZ)
    expect(tmp_path, "rail.csv", RAIL_HEAD + "\n".join(rows) + "\n", "holds a rail profile", "expected a wheel",
           kind="wheel")


def test_wrong_kind_in_simpack_header(tmp_path):
    text = simpack(wheel_simpack_rows()).replace("type = 1", "type = 0")
    expect(tmp_path, "kind.prw", text, "type = 0", "rail profile", ".prw")


def test_wheel_mirrored_in_y(tmp_path):
    # Manchester-like y = -S data without mirror.y: the flange lands on the positive side
    rows = [f"{a!r}\t{b!r}" for a, b in zip((-S).tolist(), F.tolist(), strict=True)]
    expect(tmp_path, "mirror.prw", simpack(rows), "flange on the negative side", "mirror.y = 0")


def test_rail_upside_down(tmp_path):
    rows = [f"{a!r}\t{b!r}" for a, b in zip(RY.tolist(), (-RZ).tolist(), strict=True)]
    expect(tmp_path, "updown.prr", simpack(rows, kind="rail"), "plausible range", "mirror.z = 0")


def test_too_few_points(tmp_path):
    rows = good_wheel_csv()[::10]
    expect(tmp_path, "few.csv", WHEEL_HEAD + "\n".join(rows) + "\n", "13 points", "at least 20")


def test_missing_header_and_wrong_convention(tmp_path):
    rows = good_wheel_csv()
    expect(tmp_path, "bare.csv", "y_mm,z_mm\n" + "\n".join(rows) + "\n", "no '# wearlib profile", "kind=")
    expect(tmp_path, "conv.csv", WHEEL_HEAD.replace("EN13715", "SIMPACK") + "\n".join(rows) + "\n",
           "convention='SIMPACK'", "EN13715", "line 1")
    expect(tmp_path, "cols.csv", WHEEL_HEAD.replace("y_mm,z_mm", "y,z") + "\n".join(rows) + "\n",
           "columns 'y,z'", "line 2")


def test_unknown_extension_and_missing_file(tmp_path):
    expect(tmp_path, "prof.txt", "1 2\n", "unknown profile file type", ".csv")
    with pytest.raises(ProfileError, match="no such file"):
        read_profile(tmp_path / "absent.csv")


def test_bare_csv_is_read_when_the_kind_is_given(tmp_path):
    p = tmp_path / "bare.csv"
    p.write_text("y_mm,z_mm\n" + "\n".join(good_wheel_csv()) + "\n", encoding="utf-8")
    assert read_profile(p, "wheel").kind == "wheel"


def test_binary_file(tmp_path):
    expect(tmp_path, "bin.prw", "", "empty")
    p = tmp_path / "bin.csv"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR")
    with pytest.raises(ProfileError, match="not a text file"):
        read_profile(p)


def test_bom_and_crlf_are_accepted(tmp_path):
    p = tmp_path / "win.csv"
    p.write_bytes(("\ufeff" + WHEEL_HEAD + "\n".join(good_wheel_csv()) + "\n").replace("\n", "\r\n").encode("utf-8"))
    assert read_profile(p).kind == "wheel"

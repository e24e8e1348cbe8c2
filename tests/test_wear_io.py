"""wear.csv / wear_stats.json writer and reader."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wearlib.wear import compute_wear, read_wear, write_wear
from wearlib.wear.io import WearFileError
from wearlib.wear.synthetic import uniform_contacts

PROFILE_Y = np.linspace(-0.07, 0.06, 131)


@pytest.fixture(scope="module")
def result():
    df = uniform_contacts(4, V=20.0, xi=4e-3, side=np.array(["left", "right", "left", "right"]),
                          t=np.array([0.0, 0.0, 1e-3, 1e-3]), y_wheel=np.array([0.0, 0.001, 0.002, 0.003]))
    return compute_wear(df, "global", PROFILE_Y)


def test_round_trip(tmp_path, result):
    csv, js, rail = tmp_path / "wear.csv", tmp_path / "wear_stats.json", tmp_path / "wear_rail.csv"
    write_wear(result, csv, js, rail)
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("# wearlib wear: strategy=global")
    header = next(line for line in lines if not line.startswith("#"))
    assert header.split(",") == ["y_mm", "y_m", "ws1_left_mm", "ws1_left_m", "ws1_right_mm", "ws1_right_m"]
    table = read_wear(csv)
    assert table.strategy == "global"
    np.testing.assert_allclose(table.grid, result.grid, rtol=1e-10, atol=0)
    np.testing.assert_allclose(table.depth.to_numpy(), result.depth.to_numpy(), rtol=1e-10, atol=0)
    assert list(table.depth.columns) == ["ws1_left", "ws1_right"]
    stats = json.loads(js.read_text())
    assert stats["strategy"] == "global"
    assert stats["wheels"]["ws1_left"]["volume_m3"] == result.volume["ws1_left"]
    assert stats["wheels"]["ws1_left"]["area_m2"] == result.area["ws1_left"]
    assert stats["zone_share"]["mild1"] == 1.0
    k = int(np.argmax(result.depth["ws1_right"]))
    assert stats["wheels"]["ws1_right"]["max_depth_y_m"] == result.grid[k]
    assert "ws1_left_mm" not in rail.read_text() and "left_m" in rail.read_text()
    assert not list(tmp_path.glob(".*.tmp"))  # atomic writes leave nothing behind


def test_read_errors(tmp_path, result):
    with pytest.raises(WearFileError, match="not found"):
        read_wear(tmp_path / "missing.csv")
    other = tmp_path / "other.csv"
    other.write_text("y_m,ws1_left_m\n0,0\n0.001,0\n")
    with pytest.raises(WearFileError, match="first line must start with '# wearlib wear'"):
        read_wear(other)
    csv = tmp_path / "wear.csv"
    write_wear(result, csv, tmp_path / "s.json")
    lines = csv.read_text().splitlines()
    data_start = next(i for i, line in enumerate(lines) if not line.startswith("#")) + 1
    parts = lines[data_start + 3].split(",")
    parts[3] = "nan"
    lines[data_start + 3] = ",".join(parts)
    csv.write_text("\n".join(lines) + "\n")
    with pytest.raises(WearFileError, match=r"column 'ws1_left_m' data row 3: not a finite number"):
        read_wear(csv)

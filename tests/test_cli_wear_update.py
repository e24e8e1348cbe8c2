"""``wearlib wear`` and ``wearlib update``: wear and one profile update from a contacts file, without the workflow.

The commands must give the same numbers as the library calls, refuse bad input with a message naming the file
or the value and a nonzero exit, and leave no output behind when they fail.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from wearlib.cli import main
from wearlib.contacts import write_contacts
from wearlib.profiles import read_profile, s1002, write_profile
from wearlib.settings import UpdateSettings
from wearlib.wear import compute_wear, read_wear
from wearlib.wear.synthetic import random_contacts

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def contacts_csv(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("contacts") / "contacts.csv"
    write_contacts(random_contacts(240, seed=3, n_wheelsets=2), path)
    return path


@pytest.fixture(scope="module")
def wear_dir(contacts_csv, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wear") / "out"
    assert main(["wear", str(contacts_csv), "--wheel", "S1002", "--strategy", "global", "-o", str(out)]) == 0
    return out


def test_wear_writes_what_compute_wear_gives(contacts_csv, wear_dir):
    table = read_wear(wear_dir / "wear.csv")
    expected = compute_wear(contacts_csv, "global", s1002())
    assert table.strategy == "global"
    np.testing.assert_allclose(table.grid, expected.grid, rtol=0, atol=1e-15)
    for wheel in expected.wheels:
        np.testing.assert_allclose(table.depth[wheel], expected.depth[wheel], rtol=1e-9, atol=0)
    stats = json.loads((wear_dir / "wear_stats.json").read_text())
    assert stats["strategy"] == "global" and stats["track_length_m"] == pytest.approx(expected.track_length)


def test_wear_takes_the_settings_of_the_config(contacts_csv, tmp_path, capsys):
    cfg = tmp_path / "my.yaml"
    cfg.write_text("materials:\n  hardness_pa: 5.2e+9\n")
    out = tmp_path / "out"
    args = ["wear", str(contacts_csv), "--wheel", "S1002", "--strategy", "local-three",
            "--config", str(REPO / "config" / "config.yaml"), "--config", str(cfg), "-o", str(out)]
    assert main(args) == 0, capsys.readouterr().err
    stats = json.loads((out / "wear_stats.json").read_text())
    assert stats["settings"]["materials"]["hardness_pa"] == 5.2e9 and stats["strategy"] == "local-three"


def test_update_writes_the_next_profile_and_metrics(wear_dir, tmp_path, capsys):
    out = tmp_path / "upd"
    assert main(["update", str(wear_dir / "wear.csv"), "--wheel", "S1002", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "status: last-iteration" in printed
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "last-iteration" and metrics["valid"]
    # one step of the default adaptive control: its first (smallest) depth
    assert metrics["max_depth_m"] == pytest.approx(UpdateSettings().min_depth_per_step, rel=1e-9)
    new = read_profile(out / "profile_worn.csv")
    assert np.all(new.z <= s1002().z + 1e-12) and np.any(new.z < s1002().z)
    assert (out / "contact_table_worn.parquet").stat().st_size > 0


def _fails(args: list[str], capsys, *expected: str) -> str:
    assert main(args) == 1
    err = capsys.readouterr().err
    for text in expected:
        assert text in err, err
    return err


def test_wear_refuses_bad_input_naming_it(contacts_csv, tmp_path, capsys):
    out = tmp_path / "never"
    base = ["--wheel", "S1002", "-o", str(out)]
    _fails(["wear", str(contacts_csv), "--strategy", "local-cubic", *base], capsys, "--strategy 'local-cubic'")
    _fails(["wear", str(tmp_path / "missing.csv"), "--strategy", "global", *base], capsys, "missing.csv",
           "not found")
    # a units line that says mm over values in m: refused by the plausibility checks, the column named
    text = contacts_csv.read_text().replace("y_wheel=m", "y_wheel=mm").replace("r=m", "r=mm")
    mm = tmp_path / "mm.csv"
    mm.write_text(text)
    _fails(["wear", str(mm), "--strategy", "global", *base], capsys, "mm.csv", "column 'r'")
    bad_cfg = tmp_path / "bad.yaml"
    bad_cfg.write_text("wear:\n  mu: 0.4\n")
    _fails(["wear", str(contacts_csv), "--strategy", "global", "--config", str(REPO / "config" / "config.yaml"),
            "--config", str(bad_cfg), *base], capsys, "unknown configuration key wear.mu")
    _fails(["wear", str(contacts_csv), "--strategy", "global", "--wheel", str(tmp_path / "no_wheel.csv"),
            "-o", str(out)], capsys, "no_wheel.csv")
    # contacts computed on another profile: the patches do not lie on this wheel
    narrow = s1002()
    keep = narrow.y > 0.0
    from wearlib.profiles import Profile

    half = write_profile(Profile(narrow.y[keep], narrow.z[keep], kind="wheel"), tmp_path / "half.csv")
    _fails(["wear", str(contacts_csv), "--strategy", "global", "--wheel", str(half), "-o", str(out)], capsys,
           "outside the wheel profile grid")
    assert not out.exists(), "a failed command left output behind"


def test_update_refuses_bad_input_naming_it(wear_dir, tmp_path, capsys):
    out = tmp_path / "never"
    _fails(["update", str(tmp_path / "nope.csv"), "--wheel", "S1002", "-o", str(out)], capsys, "nope.csv")
    lonely = tmp_path / "lonely"
    lonely.mkdir()
    (lonely / "wear.csv").write_bytes((wear_dir / "wear.csv").read_bytes())
    _fails(["update", str(lonely / "wear.csv"), "--wheel", "S1002", "-o", str(out)], capsys, "wear_stats.json",
           "track_length_m")
    not_wear = tmp_path / "x.csv"
    not_wear.write_text("a,b\n1,2\n")
    _fails(["update", str(not_wear), "--stats", str(wear_dir / "wear_stats.json"), "--wheel", "S1002", "-o",
            str(out)], capsys, "x.csv", "wearlib wear")
    assert not out.exists(), "a failed command left output behind"

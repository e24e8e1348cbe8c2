"""Tests of the workflow steps (wearlib/steps.py): the track rule's two files (track and irregularities) and
the simulate step running on them (a pure function of its input files); the wear step of a mission of
weighted load cases (each case's wear with its own materials, their weighted sum, the iteration's status over
the cases)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wearlib.contacts import write_contacts
from wearlib.profiles import s1002, write_profile
from wearlib.settings import IrregularitySettings, Materials, SettingsError, TrackSettings
from wearlib.steps import (
    IRREGULARITY_MARGIN_M,
    _combined_status,
    contact_table_step,
    irregularities_step,
    profiles_step,
    simulate_step,
    track_step,
    wear_step,
)
from wearlib.track import Track, generate_irregularities, read_irregularities, straight
from wearlib.update import (
    IterationMetrics,
    SimulationStatus,
    read_simulation_status,
    write_metrics,
    write_simulation_status,
)
from wearlib.wear import compute_wear, read_wear
from wearlib.wear.synthetic import random_contacts

ROOT = Path(__file__).resolve().parents[1]


def _settings(source: Path, **irr) -> dict:
    return {"source": str(source), "irregularities": irr}


def test_track_step_writes_the_irregularities_of_its_settings(tmp_path):
    source = straight(300.0, 25.0).to_csv(tmp_path / "mine.csv")
    track_step(_settings(source, spectrum="german_low", seed=4, gauge=True), tmp_path / "track.csv",
               tmp_path / "irregularities.csv")
    track = Track.from_csv(tmp_path / "track.csv")
    irr = read_irregularities(tmp_path / "irregularities.csv")
    want = generate_irregularities(300.0 + 2 * IRREGULARITY_MARGIN_M,
                                   IrregularitySettings(spectrum="german_low", seed=4, gauge=True),
                                   start=-IRREGULARITY_MARGIN_M)
    assert irr.start == track.start - IRREGULARITY_MARGIN_M and irr.end >= track.end + IRREGULARITY_MARGIN_M
    assert np.array_equal(irr.lateral_m, want.lateral_m) and np.array_equal(irr.gauge_m, want.gauge_m)
    assert irr.gauge_m.any() and irr.cross_level_m.any()
    track_step(_settings(source), tmp_path / "track2.csv", tmp_path / "off.csv")  # default: off
    assert read_irregularities(tmp_path / "off.csv") is None


def test_a_load_case_gets_the_irregularities_of_its_own_track_settings(tmp_path):
    """irregularities_step on the track rule's CSV: the case's own seed gives its own realisation; the
    campaign's settings give the track rule's file byte for byte."""
    source = straight(300.0, 25.0).to_csv(tmp_path / "mine.csv")
    campaign = _settings(source, spectrum="german_low", seed=4)
    track_step(campaign, tmp_path / "track.csv", tmp_path / "irregularities.csv")
    irregularities_step(tmp_path / "track.csv", campaign, tmp_path / "same.csv")
    assert (tmp_path / "same.csv").read_bytes() == (tmp_path / "irregularities.csv").read_bytes()
    irregularities_step(tmp_path / "track.csv", _settings(source, spectrum="german_low", seed=5), tmp_path / "s5.csv")
    own = read_irregularities(tmp_path / "s5.csv")
    want = generate_irregularities(300.0 + 2 * IRREGULARITY_MARGIN_M, IrregularitySettings(spectrum="german_low",
                                                                                            seed=5),
                                   start=-IRREGULARITY_MARGIN_M)
    assert np.array_equal(own.lateral_m, want.lateral_m)
    assert not np.array_equal(own.lateral_m, read_irregularities(tmp_path / "irregularities.csv").lateral_m)


def test_track_settings_refuse_bad_irregularities():
    with pytest.raises(SettingsError, match=r"track\.irregularities\.spectrum = 'erri-low': expected one of"):
        TrackSettings.from_config({"source": "reference", "irregularities": {"spectrum": "erri-low"}})
    with pytest.raises(SettingsError, match=r"track\.irregularities\.level = -0\.5: expected a value >= 0"):
        TrackSettings.from_config({"source": "reference", "irregularities": {"level": -0.5}})
    with pytest.raises(SettingsError, match=r"unknown configuration key track\.irregularities\.amplitude"):
        TrackSettings.from_config({"source": "reference", "irregularities": {"amplitude": 1.0}})
    assert TrackSettings.from_config({"source": "reference"}).irregularities.off  # default off


def test_simulate_step_runs_on_the_irregularities_file(tmp_path):
    """The simulate step reads the track rule's irregularities: on them the wheelsets move, off they do not,
    and the same files give the same contacts bit for bit."""
    source = straight(150.0, 120 / 3.6).to_csv(tmp_path / "mine.csv")
    profiles_step({"wheel": "S1002", "rail": "UIC60"}, tmp_path / "wheel.csv", tmp_path / "rail.csv")
    vehicle = ROOT / "config" / "vehicles" / "aln663.yaml"
    contact_table_step(tmp_path / "wheel.csv", tmp_path / "rail.csv", vehicle, {}, tmp_path / "table.parquet")
    results = {}
    for name, irr in (("off", {}), ("on", {"spectrum": "erri_b176_low", "seed": 2}), ("again", {
            "spectrum": "erri_b176_low", "seed": 2})):
        d = tmp_path / name
        d.mkdir()
        track_step(_settings(source, **irr), d / "track.csv", d / "irregularities.csv")
        simulate_step(table=tmp_path / "table.parquet", wheel=tmp_path / "wheel.csv", rail=tmp_path / "rail.csv",
                      track=d / "track.csv", vehicle=vehicle, materials={}, fastsim={},
                      simulation={"output_rate_hz": 50.0, "output_precision": "float64"},
                      out_contacts=d / "contacts.parquet", out_states=d / "states.parquet",
                      out_status=d / "simulation.json", irregularities=d / "irregularities.csv")
        results[name] = (pd.read_parquet(d / "contacts.parquet"), pd.read_parquet(d / "states.parquet"))
    assert np.max(np.abs(results["off"][1]["ws1_y"])) < 1e-6
    assert np.max(np.abs(results["on"][1]["ws1_y"])) > 2e-4
    pd.testing.assert_frame_equal(results["on"][0], results["again"][0], check_exact=True)
    # states keep every simulation.states_decimation-th (default 2nd) output sample, the contacts every one
    contacts, states = results["on"]
    assert np.allclose(np.diff(states["t"]), 2 / 50.0)
    assert set(states["t"]) <= set(contacts["t"]) and len(states) == (contacts["t"].nunique() + 1) // 2


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    root = tmp_path_factory.mktemp("steps")
    wheel = root / "wheel.csv"
    write_profile(s1002(), wheel)
    out = {"wheel": wheel}
    for name, seed in (("a", 1), ("b", 2)):
        write_contacts(random_contacts(200, seed=seed), root / f"{name}.parquet")
        out[name] = root / f"{name}.parquet"
    for status in ("ok", "failed"):
        write_simulation_status(SimulationStatus(status, "" if status == "ok" else "derailed", 1.5, 30.0, 1, "left"),
                                root / f"{status}.json")
        out[status] = root / f"{status}.json"
    return out


def _cases(files, second_status="ok"):
    return [{"name": "a", "weight": 0.6, "contacts": files["a"], "simulation": files["ok"],
             "materials": {"friction": 0.35}},
            {"name": "b", "weight": 0.4, "contacts": files["b"], "simulation": files[second_status],
             "materials": {"friction": 0.15}, "overrides": {"materials.friction": 0.15}}]


def test_wear_step_sums_the_cases_with_their_own_materials(files, tmp_path):
    out = {k: tmp_path / f"{k}" for k in ("wear.csv", "wear_stats.json", "simulation.json")}
    wear_step(wheel=files["wheel"], strategy="local-three", wear=None, materials=None, fastsim=None,
              out_wear=out["wear.csv"], out_stats=out["wear_stats.json"], load_cases=_cases(files),
              out_status=out["simulation.json"])
    wheel = s1002()
    a = compute_wear(files["a"], "local-three", wheel, materials=Materials(friction=0.35))
    b = compute_wear(files["b"], "local-three", wheel, materials=Materials(friction=0.15))
    expected = 0.6 * a.depth.to_numpy() + 0.4 * b.depth.to_numpy()
    np.testing.assert_allclose(read_wear(out["wear.csv"]).depth.to_numpy(), expected, rtol=1e-9,
                               atol=1e-9 * expected.max())
    stats = json.loads(out["wear_stats.json"].read_text())
    assert [(c["name"], c["weight"]) for c in stats["load_cases"]] == [("a", 0.6), ("b", 0.4)]
    assert stats["load_cases"][1]["overrides"] == {"materials.friction": 0.15}
    assert stats["track_length_m"] == pytest.approx(0.6 * a.track_length + 0.4 * b.track_length, rel=1e-12)
    assert read_simulation_status(out["simulation.json"]).status == "ok"


def test_one_failed_case_fails_the_iteration_and_carries_the_previous_wear(files, tmp_path):
    prev_wear, prev_stats = tmp_path / "prev_wear.csv", tmp_path / "prev_stats.json"
    prev_wear.write_text("previous wear\n")
    prev_stats.write_text("{}\n")
    metrics = tmp_path / "metrics.json"
    write_metrics(IterationMetrics(iteration=0, max_iterations=3, status="continue"), metrics)
    out = {k: tmp_path / f"{k}" for k in ("wear.csv", "wear_stats.json", "simulation.json")}
    wear_step(wheel=files["wheel"], strategy="global", wear=None, materials=None, fastsim=None,
              out_wear=out["wear.csv"], out_stats=out["wear_stats.json"], load_cases=_cases(files, "failed"),
              out_status=out["simulation.json"], previous_metrics=metrics, previous_wear=prev_wear,
              previous_stats=prev_stats)
    assert out["wear.csv"].read_text() == "previous wear\n"
    status = read_simulation_status(out["simulation.json"])
    assert status.status == "failed" and status.reason == "load case b: derailed"
    assert (status.t_s, status.s_m, status.wheelset, status.side) == (1.5, 30.0, 1, "left")


def test_combined_status():
    ok, carried = SimulationStatus("ok"), SimulationStatus("carried", "the cascade stopped before")
    failed = SimulationStatus("failed", "flange climb", 2.0, 40.0, 2, "right")
    assert _combined_status([ok, ok], ["a", "b"]) == ok
    assert _combined_status([carried, carried], ["a", "b"]) == carried
    both = _combined_status([failed, failed], ["a", "b"])
    assert both.reason == "load case a: flange climb (and 1 more load case(s): b)" and both.wheelset == 2
    assert _combined_status([ok, failed], ["a", "b"]).reason == "load case b: flange climb"


def test_default_single_case_writes_the_files_of_its_wear_alone(files, tmp_path):
    wear_step(contacts=files["a"], simulation=files["ok"], wheel=files["wheel"], strategy="global", wear=None,
              materials=None, fastsim=None, out_wear=tmp_path / "wear.csv", out_stats=tmp_path / "stats.json")
    from wearlib.wear import write_wear

    write_wear(compute_wear(files["a"], "global", s1002()), tmp_path / "own.csv", tmp_path / "own.json")
    assert (tmp_path / "wear.csv").read_bytes() == (tmp_path / "own.csv").read_bytes()
    assert (tmp_path / "stats.json").read_bytes() == (tmp_path / "own.json").read_bytes()
    assert "load_cases" not in json.loads((tmp_path / "stats.json").read_text())

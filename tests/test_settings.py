"""wearlib.settings: one declaration per setting; defaults, units, validation naming the key, round trip, the
generated schema and reference, the campaign files."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import jsonschema
import pytest
import yaml

from wearlib.settings import (
    CampaignSettings,
    ContactSettings,
    FastsimSettings,
    Materials,
    SettingsError,
    UpdateSettings,
    WearSettings,
    config_reference,
    config_schema,
    load_config,
    merge_configs,
)

REPO = Path(__file__).resolve().parents[1]
MINIMAL = {"campaign": "x", "track": {"source": "reference"}, "vehicle": "v.yaml",
           "profiles": {"wheel": "S1002", "rail": "UIC60"}, "strategies": ["global"], "max_iterations": 1}


def test_defaults_are_si():
    m = Materials()
    assert (m.youngs_modulus, m.poisson_ratio, m.shear_modulus, m.friction, m.hardness) == (210e9, 0.28, 82e9, 0.3,
                                                                                          2.6e9)
    assert m.estar == pytest.approx(210e9 / (2 * (1 - 0.28**2)))
    assert FastsimSettings() == FastsimSettings(20, 20, "parabolic")
    c = ContactSettings()
    assert (c.gauge, c.flange_back_distance, c.shift_step) == (1.435, 1.360, 5e-5)
    assert c.shifts.size == 601 and c.shifts[0] == -0.015 and c.shifts[-1] == 0.015
    u = UpdateSettings()
    assert u.step_control == "adaptive" and (u.min_depth_per_step, u.max_depth_per_step) == (6.25e-6, 1e-4)
    assert u.step_tolerance == 0.1 and u.distance_per_step == 1e6 and u.smoothing_cutoff == 5e-3
    assert (u.limits.Sd_min, u.limits.Sh_max, u.limits.qR_min) == (0.022, 0.036, 0.0065)
    assert u.stability.max_curvature == 250.0  # 0.25 1/mm
    w = WearSettings()
    assert w.grid_step == 1e-4 and w.rail_grid_min == -0.06 and w.map.names == ["mild1", "severe", "mild2", "seizure"]


def test_config_units_convert_to_si():
    s = CampaignSettings.from_config({**MINIMAL, "contact": {"gauge_mm": 1668.0, "flange_back_distance_mm": 1592.0, "shift_step_mm": 0.1},
                                      "update": {"max_depth_per_step_mm": 0.05, "distance_per_step_km": 200,
                                                 "stability": {"max_curvature_per_mm": 0.5}}})
    assert s.contact.gauge == 1.668 and s.contact.shift_step == 1e-4
    assert s.update.max_depth_per_step == 5e-5 and s.update.distance_per_step == 2e5
    assert s.update.stability.max_curvature == 500.0


def test_round_trip_is_exact():
    s = CampaignSettings.from_config(MINIMAL)
    again = CampaignSettings.from_config(s.to_config())
    assert again == s
    assert again.to_config() == s.to_config()
    cfg = s.to_config()
    assert cfg["update"]["max_depth_per_step_mm"] == 0.1 and cfg["wear"]["grid_step_mm"] == 0.1


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ({"update": {"max_depth_per_step": 0.1}}, "unknown configuration key update.max_depth_per_step;"),
        ({"iterations": 3}, "unknown configuration key iterations;"),
        ({"fastsim": {"nx": "twenty"}}, "fastsim.nx = 'twenty': expected a number"),
        ({"fastsim": {"nx": 20.5}}, "fastsim.nx = 20.5: expected an integer"),
        ({"fastsim": {"ny": True}}, "fastsim.ny = True: expected an integer"),
        ({"update": {"max_depth_per_step_mm": -0.1}}, "update.max_depth_per_step_mm = -0.1: expected a value > 0"),
        ({"update": {"limits": {"Sd_min_mm": -1}}}, "update.limits.Sd_min_mm = -1"),
        ({"update": {"limits": {"Sd_mm": 22}}}, "unknown configuration key update.limits.Sd_mm"),
        ({"update": {"smooth_profile": 1}}, "update.smooth_profile = 1: expected true or false"),
        ({"update": {"step_control": "depth"}}, "update.step_control = 'depth': expected one of"),
        ({"update": {"wheel": "ws5_left"}}, "update.wheel = 'ws5_left'"),
        ({"update": {"stability": {"max_curvature_per_mm": math.nan}}}, "expected a finite number"),
        ({"update": {"flange_back_limit_mm": 60.0}}, "update.flange_back_limit_mm = 60 must be below"),
        ({"materials": {"hardness_pa": "2.6e9"}}, "YAML 1.1 reads 2.6e9 as text"),
        ({"materials": {"poisson_ratio": 0.5}}, "materials.poisson_ratio = 0.5: expected a value < 0.5"),
        ({"materials": {"friction": 0.0}}, "materials.friction = 0.0: expected a value > 0"),
        ({"materials": {"shear_modulus_pa": 60e9}}, "not consistent with youngs_modulus_pa"),
        ({"fastsim": {"bound": "square"}}, "fastsim.bound = 'square': expected one of ['parabolic', 'elliptic']"),
        ({"wear": {"global_slip": "spin"}}, "wear.global_slip = 'spin'"),
        ({"wear": {"mu": 0.3}}, "unknown configuration key wear.mu"),
        ({"wear": {"rail_grid_min_mm": 70}}, "wear.rail_grid_max_mm = 60 must exceed wear.rail_grid_min_mm = 70"),
        ({"wear": {"map": {"zones": [{"name": "a", "k": 1e-4, "v_m_s": "[0, 1)", "p_over_h": "[0, inf)"}]}}},
         "no zone covers v = 1 m/s"),
        ({"contact": {"shift_step_mm": 0.07}}, "does not divide the shift range"),
        ({"contact": {"flange_back_distance_mm": 1500}}, "must be below contact.gauge_mm"),
        ({"contact": {"patch": "cubic"}}, "contact.patch = 'cubic': expected one of"),
        ({"simulation": {"output_rate_hz": 0}}, "simulation.output_rate_hz = 0: expected a value > 0"),
        ({"max_iterations": 0}, "max_iterations = 0: expected a value >= 1"),
        ({"strategies": ["global", "local-cubic"]}, "'local-cubic' is not a strategy"),
        ({"strategies": ["global", "global"]}, "listed more than once"),
        ({"campaign": "no spaces"}, "campaign = 'no spaces': expected text matching"),
        ({"materials": [1, 2]}, "materials: expected a mapping"),
    ],
)
def test_errors_name_the_key_and_value(override, message):
    cfg = merge_configs(MINIMAL, override)
    with pytest.raises(SettingsError) as info:
        CampaignSettings.from_config(cfg)
    assert message in str(info.value)


def test_required_keys_are_named():
    cfg = dict(MINIMAL)
    del cfg["vehicle"]
    with pytest.raises(SettingsError, match="configuration key vehicle is missing"):
        CampaignSettings.from_config(cfg)


def test_merge_is_nested_like_snakemake():
    merged = merge_configs({"a": {"b": 1, "c": 2}, "d": 1}, {"a": {"c": 3}}, {"d": 4})
    assert merged == {"a": {"b": 1, "c": 3}, "d": 4}


def test_schema_is_generated_and_current():
    schema = config_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    committed = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert committed == schema, "workflow/schemas/config.schema.yaml is stale: run `wearlib config-schema -o ...`"


def test_schema_accepts_what_the_settings_produce_and_defaults_agree():
    s = CampaignSettings.from_config(MINIMAL)
    jsonschema.validate(s.to_config(), config_schema())
    # the schema's defaults are the settings' defaults (generated from the same declarations)
    props = config_schema()["properties"]
    assert props["materials"]["properties"]["friction"]["default"] == Materials().friction
    assert props["update"]["properties"]["limits"]["properties"]["Sd_min_mm"]["default"] == 22.0
    assert props["contact"]["properties"]["shift_step_mm"]["default"] == 0.05


def _objects(schema):
    if isinstance(schema, dict):
        if schema.get("type") == "object":
            yield schema
        for value in schema.values():
            yield from _objects(value)
    elif isinstance(schema, list):
        for value in schema:
            yield from _objects(value)


def test_schema_rejects_unknown_keys_everywhere():
    objects = list(_objects(config_schema()))
    assert len(objects) >= 12
    for obj in objects:
        assert obj.get("additionalProperties") is False, obj.get("description", obj)


def test_reference_doc_is_current():
    doc = (REPO / "docs" / "configuration.md").read_text()
    assert doc == config_reference(), "docs/configuration.md is stale: run `wearlib config-reference -o ...`"


def test_campaign_files_are_valid():
    default = load_config(REPO / "config" / "config.yaml")
    assert default.campaign == "reference" and default.max_iterations >= 1
    tiny = load_config(REPO / "config" / "config.yaml", REPO / "tests" / "workflow" / "config.yaml")
    assert tiny.max_iterations == 2 and tiny.strategies == ("global", "local-three")
    assert tiny.contact.shift_step == 1e-4
    # the campaign file names the campaign only; every physics setting keeps its single default
    raw = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    assert not set(raw) & {"materials", "fastsim", "contact", "simulation", "wear", "update"}


def test_load_config_names_a_missing_file(tmp_path):
    with pytest.raises(SettingsError, match="configuration file .*nope.yaml"):
        load_config(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("a: [1\n")
    with pytest.raises(SettingsError, match="not valid YAML"):
        load_config(bad)


def test_settings_are_frozen():
    m = Materials()
    with pytest.raises(AttributeError):
        m.friction = 0.4  # type: ignore[misc]
    assert copy.deepcopy(m) == m

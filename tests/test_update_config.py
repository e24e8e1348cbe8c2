"""The update configuration (wearlib/update/config.py): defaults, validation messages naming the key."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wearlib.update.config import DEFAULT_UPDATE_CONFIG, UpdateConfigError, validate_update_config


def test_defaults_validate_and_convert_to_si():
    cfg = validate_update_config()
    si = cfg["si"]
    assert si["max_depth_per_step"] == pytest.approx(1e-4)
    assert si["Sd_min"] == pytest.approx(0.022) and si["Sh_max"] == pytest.approx(0.036)
    assert si["qR_min"] == pytest.approx(0.0065) and si["conicity_max"] == 0.4
    assert validate_update_config(cfg)["si"] == si  # idempotent


@pytest.mark.parametrize(
    "override, message",
    [
        ({"max_depth_per_step": 0.1}, "update.max_depth_per_step: unknown key"),
        ({"max_depth_per_step_mm": "0.1"}, "update.max_depth_per_step_mm"),
        ({"max_depth_per_step_mm": -0.1}, "positive"),
        ({"smoothing_cutoff_mm": 0}, "update.smoothing_cutoff_mm"),
        ({"smooth_profile": 1}, "update.smooth_profile"),
        ({"step_control": "depth"}, "update.step_control"),
        ({"wheel": "leading"}, "update.wheel"),
        ({"limits": {"Sd_mm": 22}}, "update.limits.Sd_mm: unknown key"),
        ({"limits": {"Sd_min_mm": True}}, "update.limits.Sd_min_mm"),
        ({"stability": {"max_curvature_per_mm": float("nan")}}, "finite"),
        ({"flange_back_limit_mm": 60.0}, "flange_back_limit_mm"),
    ],
)
def test_bad_values_name_the_key(override, message):
    with pytest.raises(UpdateConfigError, match=message):
        validate_update_config(override)


def test_wheel_column_names_are_accepted():
    assert validate_update_config({"wheel": "ws2_right"})["wheel"] == "ws2_right"


def test_campaign_config_mirrors_the_defaults():
    path = Path(__file__).resolve().parents[1] / "config" / "config.yaml"
    if not path.is_file():
        pytest.skip("config/config.yaml not present")
    update = yaml.safe_load(path.read_text())["update"]
    assert update == DEFAULT_UPDATE_CONFIG

"""The workflow's configuration: config/config.yaml, its JSON schema, and the library defaults agree."""

from __future__ import annotations

import copy
from pathlib import Path

import jsonschema
import pytest
import yaml
from snakemake.utils import validate

from wearlib.update.config import DEFAULT_UPDATE_CONFIG, validate_update_config
from wearlib.wear.config import DEFAULT_WEAR_CONFIG, wear_config

REPO = Path(__file__).resolve().parents[2]
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


def load(path: Path) -> dict:
    with open(path, encoding="utf-8") as f:
        return yaml.safe_load(f)


def with_defaults(cfg: dict) -> dict:
    """Validate like the Snakefile does (Snakemake's validator, filling the schema's defaults)."""
    cfg = copy.deepcopy(cfg)
    validate(cfg, str(SCHEMA))
    return cfg


def test_default_config_is_valid():
    with_defaults(load(REPO / "config" / "config.yaml"))


def test_tiny_config_merged_is_valid():
    base = load(REPO / "config" / "config.yaml")
    tiny = load(REPO / "tests" / "workflow" / "config.yaml")
    merged = copy.deepcopy(base)
    for key, value in tiny.items():
        if isinstance(value, dict):
            merged.setdefault(key, {}).update(value)
        else:
            merged[key] = value
    cfg = with_defaults(merged)
    assert cfg["max_iterations"] == 2 and len(cfg["strategies"]) == 2


def test_config_sections_mirror_library_defaults():
    cfg = load(REPO / "config" / "config.yaml")
    assert cfg["wear"] == DEFAULT_WEAR_CONFIG
    assert cfg["update"] == DEFAULT_UPDATE_CONFIG


def test_schema_defaults_are_library_defaults():
    # An empty section filled by the schema's defaults equals the library's defaults (the wear map has no
    # schema default: config.yaml carries it, checked above).
    cfg = with_defaults({"campaign": "x", "vehicle": "v.yaml", "strategies": ["global"], "max_iterations": 1})
    expected_wear = {k: v for k, v in DEFAULT_WEAR_CONFIG.items() if k != "map"}
    assert cfg["wear"] == expected_wear
    assert cfg["update"] == DEFAULT_UPDATE_CONFIG
    # ... and the library accepts what the schema produces.
    wear_config(cfg["wear"])
    validate_update_config(cfg["update"])


def test_schema_knows_every_library_key():
    schema = load(SCHEMA)
    assert set(schema["properties"]["wear"]["properties"]) == set(DEFAULT_WEAR_CONFIG)
    assert set(schema["properties"]["update"]["properties"]) == set(DEFAULT_UPDATE_CONFIG)
    for sub in ("limits", "stability"):
        props = schema["properties"]["update"]["properties"][sub]["properties"]
        assert set(props) == set(DEFAULT_UPDATE_CONFIG[sub])


def _objects(schema):
    """Every object-typed subschema of the schema."""
    if isinstance(schema, dict):
        if schema.get("type") == "object":
            yield schema
        for value in schema.values():
            yield from _objects(value)
    elif isinstance(schema, list):
        for value in schema:
            yield from _objects(value)


def test_schema_rejects_unknown_keys_everywhere():
    objects = list(_objects(load(SCHEMA)))
    assert len(objects) >= 8
    for obj in objects:
        assert obj.get("additionalProperties") is False, obj.get("description", obj)


@pytest.mark.parametrize(
    ("section", "key", "value", "named"),
    [
        ("update", "max_depth_per_stepmm", 0.1, "max_depth_per_stepmm"),  # unknown key
        ("update", "max_depth_per_step_mm", "0.1", "max_depth_per_step_mm"),  # wrong type
        ("update", "max_depth_per_step_mm", -0.1, "max_depth_per_step_mm"),  # negative
        ("wear", "nx", 2.5, "nx"),
        ("simulation", "output_rate_hz", 0, "output_rate_hz"),
        (None, "max_iterations", 0, "max_iterations"),
        (None, "strategies", ["local-cubic"], "strategies"),
    ],
)
def test_schema_errors_name_the_key(section, key, value, named):
    cfg = load(REPO / "config" / "config.yaml")
    (cfg[section] if section else cfg)[key] = value
    with pytest.raises(Exception) as info:
        with_defaults(cfg)
    text = str(info.value)
    cause = info.value.__cause__ or (info.value.args[1] if len(info.value.args) > 1 else None)
    if isinstance(cause, jsonschema.ValidationError):
        text += " " + str(cause)
    assert named in text

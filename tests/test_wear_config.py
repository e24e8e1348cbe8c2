"""The wear config section: defaults, merging, validation messages."""

from __future__ import annotations

import pytest

from wearlib.wear.config import DEFAULT_WEAR_CONFIG, WearConfigError, wear_config
from wearlib.wear.maps import KTH_MAP_CONFIG


def test_defaults():
    cfg = wear_config(None)
    assert cfg["hardness_pa"] == 2.6e9 and cfg["wheel_share"] == 0.5
    assert (cfg["mu"], cfg["G_pa"], cfg["nu"]) == (0.3, 82e9, 0.28)
    assert cfg["grid_step_m"] == 1e-4 and cfg["nx"] == 20 and cfg["ny"] == 20
    assert cfg.wear_map.names == [z["name"] for z in KTH_MAP_CONFIG["zones"]]
    assert set(cfg.as_dict()) == set(DEFAULT_WEAR_CONFIG)


def test_user_values_override_defaults_and_map_replaces():
    user_map = {"zones": [{"name": "one", "k": 3e-4, "v_m_s": "[0, inf)", "p_over_h": "[0, inf)"}]}
    cfg = wear_config({"mu": 0.4, "nx": 10, "map": user_map})
    assert cfg["mu"] == 0.4 and cfg["nx"] == 10 and cfg["ny"] == 20
    assert cfg.wear_map.names == ["one"]
    assert DEFAULT_WEAR_CONFIG["mu"] == 0.3  # defaults untouched


@pytest.mark.parametrize(
    "user, message",
    [
        ({"hardnes_pa": 1e9}, r"unknown key\(s\) \['hardnes_pa'\]"),
        ({"hardness_pa": -1.0}, r"wear.hardness_pa: -1.0 is out of range"),
        ({"hardness_pa": "2.6e9"}, r"wear.hardness_pa: '2.6e9'.*YAML 1.1 reads 2.6e9 as text"),
        ({"wheel_share": 1.5}, r"wear.wheel_share: 1.5 is out of range"),
        ({"nx": 20.5}, r"wear.nx: 20.5; expected an integer"),
        ({"ny": True}, r"wear.ny: True; expected an integer"),
        ({"bound": "square"}, r"wear.bound: 'square'; expected one of \['parabolic', 'elliptic'\]"),
        ({"global_slip": "spin"}, r"wear.global_slip: 'spin'"),
        ({"nu": 0.6}, r"wear.nu: 0.6 is out of range"),
        ({"nu": 0.5}, r"wear.nu: 0.5 is out of range; expected .*in \[0, 0.5\)"),
        ({"rail_grid_min_m": 0.07}, r"wear.rail_grid_max_m: 0.06 must exceed"),
        ({"map": {"zones": [{"name": "a", "k": 1e-4, "v_m_s": "[0, 1)", "p_over_h": "[0, inf)"}]}},
         r"no zone covers v = 1 m/s"),
    ],
)
def test_errors_name_key_and_value(user, message):
    with pytest.raises(WearConfigError, match=message):
        wear_config(user)


def test_not_a_mapping():
    with pytest.raises(WearConfigError, match="expected a mapping"):
        wear_config([1, 2])

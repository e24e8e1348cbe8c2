"""Wear maps: the seed paper's Table 1 zones at every boundary, user maps and their validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wearlib.wear.maps import KTH_MAP_CONFIG, WearMapError, kth_map, parse_interval, wear_map_from_config

EPS = 1e-9


@pytest.fixture(scope="module")
def kth():
    return kth_map()


@pytest.mark.parametrize(
    "v, p_over_h, zone, k",
    [
        (0.0, 0.0, "mild1", 1.43e-4),
        (0.2 - EPS, 0.5, "mild1", 1.43e-4),  # v < 0.2: Mild 1
        (0.2, 0.5, "severe", 1.0e-3),  # 0.2 <= v: Severe
        (0.45, 0.5, "severe", 1.0e-3),
        (0.7, 0.5, "severe", 1.0e-3),  # v <= 0.7: Severe
        (0.7 + EPS, 0.5, "mild2", 1.43e-4),  # v > 0.7: Mild 2
        (30.0, 0.5, "mild2", 1.43e-4),
        (0.45, 0.8 - EPS, "severe", 1.0e-3),  # p < 0.8 H
        (0.45, 0.8, "seizure", 1.0e-2),  # p >= 0.8 H: Seizure
        (0.0, 0.8, "seizure", 1.0e-2),
        (0.1, 0.9, "seizure", 1.0e-2),  # pressure above 0.8 H selects Seizure at any speed
        (5.0, 3.0, "seizure", 1.0e-2),
        (0.2, 0.8, "seizure", 1.0e-2),  # corner
        (0.7, 0.8 - EPS, "severe", 1.0e-3),  # corner
    ],
)
def test_table1_boundaries(kth, v, p_over_h, zone, k):
    assert kth.zone_of(v, p_over_h) == zone
    assert kth.k_of(v, p_over_h) == k


def test_table1_coefficients_as_published(kth):
    assert dict(zip(kth.names, kth.k)) == {"mild1": 1.43e-4, "severe": 1.0e-3, "mild2": 1.43e-4, "seizure": 1.0e-2}


def test_user_map_round_trip_and_use():
    cfg = {
        "name": "two-zone",
        "zones": [
            {"name": "low", "k": 1e-4, "v_m_s": "[0, 0.5)", "p_over_h": "[0, inf)"},
            {"name": "high", "k": 2e-3, "v_m_s": "[0.5, inf)", "p_over_h": "[0, inf)"},
        ],
    }
    m = wear_map_from_config(cfg)
    assert m.zone_of(0.4999, 3.0) == "low" and m.zone_of(0.5, 0.0) == "high"
    again = wear_map_from_config(m.to_config())
    assert again.names == m.names and np.array_equal(again.bounds, m.bounds)
    assert np.array_equal(wear_map_from_config(kth_map().to_config()).closed, kth_map().closed)


def _zones(*specs):
    return {"name": "user", "zones": [{"name": n, "k": 1e-4, "v_m_s": v, "p_over_h": p} for n, v, p in specs]}


def test_overlap_names_both_zones():
    cfg = _zones(("a", "[0, 0.5]", "[0, inf)"), ("b", "[0.5, inf)", "[0, inf)"))
    with pytest.raises(WearMapError, match=r"zones \['a', 'b'\] overlap at v = 0.5"):
        wear_map_from_config(cfg)


def test_gap_is_named():
    cfg = _zones(("a", "[0, 0.5)", "[0, inf)"), ("b", "(0.5, inf)", "[0, inf)"))
    with pytest.raises(WearMapError, match=r"no zone covers v = 0.5 m/s"):
        wear_map_from_config(cfg)


def test_gap_in_pressure_is_named():
    cfg = _zones(("a", "[0, inf)", "[0, 0.8)"), ("b", "[0, inf)", "[0.9, inf)"))
    with pytest.raises(WearMapError, match=r"no zone covers .*p/H = 0.8"):
        wear_map_from_config(cfg)


def test_bounded_map_leaves_gap_at_high_speed():
    cfg = _zones(("a", "[0, 10)", "[0, inf)"))
    with pytest.raises(WearMapError, match="no zone covers v = 10"):
        wear_map_from_config(cfg)


@pytest.mark.parametrize(
    "text, message",
    [
        ("0.2, 0.7", "is not an interval"),
        ("[0.7, 0.2)", "is empty"),
        ("[-1, 2)", "lower bound must be >= 0"),
        ("[0, inf]", "infinite upper bound must be open"),
        (0.5, "is not an interval"),
    ],
)
def test_bad_interval(text, message):
    with pytest.raises(WearMapError, match=message):
        parse_interval(text, "wear.map.zones[0].v_m_s")


def test_bad_zone_fields():
    cfg = _zones(("a", "[0, inf)", "[0, inf)"))
    cfg["zones"][0]["k"] = -1.0
    with pytest.raises(WearMapError, match=r"zones\[0\]\.k .*expected a finite number >= 0"):
        wear_map_from_config(cfg)
    cfg["zones"][0]["k"] = 1e-4
    cfg["zones"][0]["kk"] = 1
    with pytest.raises(WearMapError, match=r"unknown key\(s\) \['kk'\]"):
        wear_map_from_config(cfg)
    dup = _zones(("a", "[0, 1)", "[0, inf)"), ("a", "[1, inf)", "[0, inf)"))
    with pytest.raises(WearMapError, match="used more than once"):
        wear_map_from_config(dup)


def test_kth_config_is_table1_text():
    texts = {z["name"]: (z["v_m_s"], z["p_over_h"]) for z in KTH_MAP_CONFIG["zones"]}
    assert texts["severe"] == ("[0.2, 0.7]", "[0, 0.8)")
    assert texts["seizure"][1] == "[0.8, inf)"
    assert math.isinf(parse_interval(texts["mild2"][0], "x").hi)


def test_lookup_table_agrees_with_rectangles():
    """The kernels' cell-table lookup gives the zone of the rectangle test, on boundaries and at random."""
    from wearlib.wear.maps import zone_index_nb, zone_lookup_nb

    user = wear_map_from_config(_zones(("a", "[0, 0.3]", "[0, 0.5)"), ("b", "(0.3, inf)", "[0, 0.5)"),
                                       ("c", "[0, 1)", "[0.5, inf)"), ("d", "[1, inf)", "[0.5, inf)")))  # fmt: skip
    rng = np.random.default_rng(3)
    single = wear_map_from_config(_zones(("all", "[0, inf)", "[0, inf)")))
    assert single.v_breaks.size == 0 and single.p_breaks.size == 0
    for m in (kth_map(), user, single):
        v = np.concatenate([rng.uniform(0, 2, 2000), np.repeat([0.0, 0.2, 0.3, 0.7, 1.0], 6)])
        p = np.concatenate([rng.uniform(0, 2, 2000), np.tile([0.0, 0.5, 0.8, 1.0, 0.3, 7.0], 5)])
        for vi, pi in zip(v, p):
            assert zone_lookup_nb(vi, pi, m.v_breaks, m.p_breaks, m.table) == zone_index_nb(vi, pi, m.bounds, m.closed)

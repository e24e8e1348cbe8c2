"""Step control (wearlib/update/step.py): driving wheel, scale to max depth, adaptive depth or distance, recorded
distances."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from wearlib.settings import SettingsError, UpdateSettings
from wearlib.update.step import adaptive_depth, select_wheel_wear, step_error, step_scale, wheel_columns


@pytest.fixture
def depth():
    grid = np.linspace(-0.05, 0.05, 11)
    return pd.DataFrame({
        "ws2_left": np.full(11, 3e-7),
        "ws1_right": np.linspace(0, 2e-7, 11),
        "ws1_left": np.linspace(2e-7, 0, 11),
        "ws2_right": np.full(11, 1e-7),
    }, index=grid)


def test_wheel_columns_are_ordered():
    assert wheel_columns({"ws2_left": 0, "ws1_right": 0, "ws1_left": 0, "y": 0}) == ["ws1_left", "ws1_right", "ws2_left"]


def test_leading_wheelset_mean_is_the_pointwise_average(depth):
    d, cols = select_wheel_wear(depth, "ws1-mean")
    assert cols == ["ws1_left", "ws1_right"]
    np.testing.assert_allclose(d, np.full(11, 1e-7))


def test_other_choices(depth):
    d, cols = select_wheel_wear(depth, "max")
    assert cols == ["ws2_left"] and d.max() == pytest.approx(3e-7)
    d, cols = select_wheel_wear(depth, "all-mean")
    assert len(cols) == 4 and d[0] == pytest.approx((2e-7 + 0 + 3e-7 + 1e-7) / 4)
    d, cols = select_wheel_wear(depth, "ws2_right")
    assert cols == ["ws2_right"]
    with pytest.raises(ValueError, match="ws3_left"):
        select_wheel_wear(depth, "ws3_left")
    bad = depth.assign(ws1_left=-depth["ws1_left"] - 1e-9)
    with pytest.raises(ValueError, match="negative"):
        select_wheel_wear(bad, "ws1-mean")


def test_scale_to_max_depth_and_recorded_distances():
    cfg = UpdateSettings.from_config({"step_control": "max-depth", "max_depth_per_step_mm": 0.1})
    st = step_scale(2.5e-6, 20e3, cfg, cumulative_before=1.5e6)
    assert st.scale == pytest.approx(1e-4 / 2.5e-6)  # 40: the step removes 0.1 mm at the peak
    assert st.step_distance == pytest.approx(40 * 20e3)  # the step stands for 40 missions of 20 km
    assert st.cumulative_distance == pytest.approx(1.5e6 + 800e3)
    assert st.mission_distance == 20e3 and st.mode == "max-depth"


def test_scale_to_fixed_distance():
    cfg = UpdateSettings.from_config({"step_control": "distance", "distance_per_step_km": 500.0})
    st = step_scale(2.5e-6, 20e3, cfg)
    assert st.scale == pytest.approx(25.0)
    assert st.step_distance == pytest.approx(500e3)
    assert st.cumulative_distance == pytest.approx(500e3)


def test_step_errors():
    cfg = UpdateSettings.from_config()
    with pytest.raises(ValueError, match="no wear"):
        step_scale(0.0, 20e3, cfg)
    with pytest.raises(ValueError, match="mission distance"):
        step_scale(1e-6, 0.0, cfg)
    # in distance mode zero wear is a valid (empty) step
    assert step_scale(0.0, 20e3, UpdateSettings.from_config({"step_control": "distance"})).scale > 0


def test_max_step_growth_limits_a_long_step_and_scales_its_depth():
    free = UpdateSettings.from_config({"step_control": "max-depth", "max_depth_per_step_mm": 0.1})
    capped = UpdateSettings.from_config({"step_control": "max-depth", "max_depth_per_step_mm": 0.1,
                                         "max_step_growth": 2.0})
    # 1e-6 m over a 20 km mission: the free max-depth step is 100 x 20 km = 2000 km
    assert step_scale(1e-6, 20e3, free, 0.0, 500e3).step_distance == pytest.approx(2000e3)
    s = step_scale(1e-6, 20e3, capped, 1e6, 500e3)  # previous step 500 km: at most 1000 km now
    assert s.limited and s.step_distance == pytest.approx(1000e3) and s.scale == pytest.approx(50.0)
    assert s.scale * 1e-6 == pytest.approx(0.5e-4)  # the depth removed is halved with the distance
    assert s.cumulative_distance == pytest.approx(2000e3)
    # a step within the growth, the first step and the distance control are untouched
    within = step_scale(1e-6, 20e3, capped, 0.0, 1500e3)
    assert not within.limited and within.step_distance == pytest.approx(2000e3)
    assert not step_scale(1e-6, 20e3, capped, 0.0, None).limited
    dist = UpdateSettings.from_config({"step_control": "distance", "distance_per_step_km": 500.0,
                                       "max_step_growth": 1.5})
    assert step_scale(1e-6, 20e3, dist, 0.0, 1e3).step_distance == pytest.approx(500e3)


def test_max_step_growth_must_exceed_one():
    from wearlib.settings import SettingsError

    with pytest.raises(SettingsError, match="update.max_step_growth"):
        UpdateSettings.from_config({"max_step_growth": 1.0})


def test_step_error_is_half_the_rate_change_over_the_previous_peak_rate():
    prev = np.array([0.0, 1.0, 4.0, 1.0, 0.0]) * 1e-9  # depth per metre
    assert step_error(prev, prev) == 0.0
    # the peak wore itself off: its rate halved; the step ignored that change, linear over the step
    now = np.array([0.0, 1.0, 2.0, 1.5, 0.0]) * 1e-9
    assert step_error(now, prev) == pytest.approx(0.5 * 2.0 / 4.0)
    with pytest.raises(ValueError, match="same grid"):
        step_error(now[:3], prev)
    with pytest.raises(ValueError, match="positive maximum"):
        step_error(now, np.zeros(5))


def test_adaptive_depth_starts_small_grows_on_a_steady_rate_and_shrinks_on_a_fast_one():
    cfg = UpdateSettings.from_config({"min_depth_per_step_mm": 0.01, "max_depth_per_step_mm": 0.1,
                                      "step_tolerance": 0.1})
    assert cfg.step_control == "adaptive"  # the default
    assert adaptive_depth(cfg) == pytest.approx(1e-5)  # the first step: the smallest depth
    assert adaptive_depth(cfg, 2e-5, 0.0) == pytest.approx(4e-5)  # a steady rate: doubles (at most)
    assert adaptive_depth(cfg, 8e-5, 0.001) == pytest.approx(1e-4)  # ... up to the largest depth
    # the error is linear in the step: 0.9 x tol / error of the previous depth
    assert adaptive_depth(cfg, 4e-5, 0.06) == pytest.approx(4e-5 * 0.9 * 0.1 / 0.06)
    assert adaptive_depth(cfg, 4e-5, 10.0) == pytest.approx(2e-5)  # halves at most
    assert adaptive_depth(cfg, 1.5e-5, 10.0) == pytest.approx(1e-5)  # ... down to the smallest depth
    st = step_scale(2.5e-6, 20e3, cfg, depth=4e-5)
    assert st.scale == pytest.approx(16.0) and st.mode == "adaptive"
    assert step_scale(2.5e-6, 20e3, cfg).scale == pytest.approx(4.0)  # no depth given: the first step's
    with pytest.raises(SettingsError, match="min_depth_per_step_mm = 0.2 is above"):
        UpdateSettings.from_config({"min_depth_per_step_mm": 0.2})

"""One cascade iteration end to end (wearlib/update/cascade.py): step, smoothing, removal, metrics, stops."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from wearlib.update import IterationMetrics, pass_through, update_iteration
from wearlib.update.metrics import flange_metrics_si

GRID = np.arange(-0.075, 0.065 + 1e-9, 1e-4)
MISSION = 20e3  # m


@pytest.fixture(scope="module")
def wheel():
    from wearlib.profiles import s1002

    return s1002()


def _semi(centre, half_width, peak):
    return peak * np.sqrt(np.clip(1 - ((GRID - centre) / half_width) ** 2, 0, None))


def _wear(scale=1.0):
    left = _semi(0.0, 0.006, 2e-7) + _semi(-0.036, 0.003, 6e-7)
    right = _semi(0.001, 0.006, 2e-7) + _semi(-0.036, 0.003, 5e-7)
    return {"ws1_left": scale * left, "ws1_right": scale * right, "ws2_left": 0.5 * left, "ws2_right": 0.5 * right}


def update(*args, settings=None, **kw):
    """update_iteration's (new profile, metrics), with fixed max-depth steps unless ``settings`` says otherwise
    (the adaptive default has its own tests below)."""
    result = update_iteration(*args, settings={"step_control": "max-depth", **(settings or {})}, **kw)
    return result.profile, result.metrics


def test_max_depth_step_and_cumulative_distance(wheel):
    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3)
    assert m["status"] == "continue" and m["valid"]
    assert m["max_depth_m"] == pytest.approx(1e-4, rel=1e-12)  # the removed depth peaks at 0.1 mm
    assert m["max_depth_y_m"] == pytest.approx(-0.036, abs=0.5e-3)
    assert m["step_distance_m"] == pytest.approx(m["scale"] * MISSION)
    assert m["cumulative_distance_m"] == pytest.approx(m["step_distance_m"])
    assert abs(m["smoothing_area_change"]) < 1e-3  # worn area conserved by the smoothing
    # the profile really lost that much: largest normal change ~ 0.1 mm, nothing added anywhere
    old = shapely.LineString(np.column_stack((wheel.y, wheel.z)))
    normal_change = shapely.distance(shapely.points(np.column_stack((new.y, new.z))), old)
    assert normal_change.max() == pytest.approx(1e-4, rel=0.01)
    assert np.max(wheel.z - new.z) > 1.5e-4  # vertically more: the peak sits on the inclined flange root
    assert np.all(new.z <= wheel.z + 1e-12)
    assert m["Sd_m"] < 32.5e-3 and m["rms_change_m"] > 0
    new2, m2 = update(new, GRID, _wear(2.0), MISSION, iteration=1, max_iterations=3, previous_metrics=m)
    # twice the mission wear: half the distance for the same 0.1 mm step
    assert m2["step_distance_m"] == pytest.approx(0.5 * m["step_distance_m"], rel=0.05)
    assert m2["cumulative_distance_m"] == pytest.approx(m["cumulative_distance_m"] + m2["step_distance_m"])
    assert m2["start_distance_m"] == pytest.approx(m["cumulative_distance_m"])
    _, m3 = update(new2, GRID, _wear(), MISSION, iteration=2, max_iterations=3, previous_metrics=m2)
    assert m3["status"] == "last-iteration"


def test_distance_step(wheel):
    _, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=2,
                            settings={"step_control": "distance", "distance_per_step_km": 100.0})
    assert m["scale"] == pytest.approx(5.0) and m["step_distance_m"] == pytest.approx(100e3)
    assert m["max_depth_m"] < 5 * 6e-7  # smoothed peak of five missions


def _circle_y(centre_y, centre_z, radius, z, side):
    return centre_y + side * math.sqrt(radius**2 - (z - centre_z) ** 2)


def test_uniform_wear_moves_the_flange_metrics_as_the_offset_arcs_predict(wheel):
    d = 1e-4
    # uniform from -58 to 45 mm, fading out (raised cosine) within the worn zone: the Sd and qR points and the
    # flange tip lie > 9 mm (10 sigma of the smoothing kernel) inside the uniform band
    fade = np.clip(np.minimum(GRID + 0.0595, 0.0465 - GRID) / 1.5e-3, 0, 1)
    band = 1e-6 * 0.5 * (1 - np.cos(np.pi * fade))
    uniform = {"ws1_left": band, "ws1_right": band}
    new, m = update(wheel, GRID, uniform, MISSION, iteration=0, max_iterations=2)
    assert m["max_depth_m"] == pytest.approx(d, rel=1e-9)
    # EN 13715 sections (reference/geometry.md, mm): D = concave R13 about (-26.210665, 16.446) holds the Sd
    # point (10 mm above the taping line); F = convex R20 about (-58.558326413, 8.834924130) holds the qR point
    # (2 mm below the flange tip); the tip arc G is R12. A uniform normal wear d offsets each arc concentrically
    # (R13 -> 13 + d, R20 -> 20 - d) and lowers the tip by d and the taping line by d / cos(tread slope).
    dm = d * 1e3
    drop0 = dm * math.sqrt(1 + 3.358537058e-2**2)  # tread slope at y = 0: -BB
    sd_old = _circle_y(-26.210665, 16.446, 13.0, 10.0, -1)
    sd_new = _circle_y(-26.210665, 16.446, 13.0 + dm, 10.0 - drop0, -1)
    q_old = _circle_y(-58.558326413, 8.834924130, 20.0, 26.0, +1)
    q_new = _circle_y(-58.558326413, 8.834924130, 20.0 - dm, 26.0 - dm, +1)
    base = flange_metrics_si(wheel)  # the new S1002's own values (32.5, 28, 10.79 mm)
    assert m["Sd_m"] * 1e3 == pytest.approx(base["Sd_m"] * 1e3 + (sd_new - sd_old), abs=1e-3)
    assert m["qR_m"] * 1e3 == pytest.approx(base["qR_m"] * 1e3 + (sd_new - q_new) - (sd_old - q_old), abs=1e-3)
    assert m["Sh_m"] * 1e3 == pytest.approx(base["Sh_m"] * 1e3 + drop0 - dm, abs=1e-3)
    assert sd_new - sd_old == pytest.approx(-0.0579, abs=1e-4)  # the flange thins: Sd falls by d tan(alpha/2)


def test_an_impossible_step_is_unstable_and_passes_the_profile_on(wheel):
    notch = {"ws1_left": np.where(np.abs(GRID + 0.039) < 0.2e-3, 1e-6, 0.0)}
    notch["ws1_right"] = notch["ws1_left"]
    cfg = {"smoothing_cutoff_mm": 0.05, "max_depth_per_step_mm": 1.0}  # no smoothing, 1 mm: the face folds
    new, m = update(wheel, GRID, notch, MISSION, iteration=0, max_iterations=3, settings=cfg)
    assert m["status"] == "unstable" and not m["valid"]
    assert "folds" in m["reason"] or "self-intersects" in m["reason"]
    assert m["step_distance_m"] == 0.0 and m["cumulative_distance_m"] == 0.0
    assert m["stopped_at_iteration"] == 0
    np.testing.assert_array_equal(new.z, wheel.z)
    # the next iteration passes through, whatever its wear
    same, m1 = update(new, GRID, _wear(), MISSION, iteration=1, max_iterations=3, previous_metrics=m,
                                settings=cfg)
    assert same is new and m1["status"] == "stopped" and m1["stopped_at_iteration"] == 0
    assert "cascade stopped at iteration 0" in m1["reason"]
    m2 = pass_through(same, m1, 2).metrics
    assert m2["status"] == "stopped" and m2["stopped_at_iteration"] == 0 and m2["iteration"] == 2
    assert m2["reason"] == m1["reason"]


def test_the_same_config_gives_the_same_numbers(wheel):
    _, a = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=2)
    _, b = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=2)
    assert a == b


def test_limit_reached_stops_the_cascade(wheel):
    _, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=4,
                            settings={"limits": {"Sd_min_mm": 32.499}})
    assert m["status"] == "limit-reached" and m["limits_reached"] == ("Sd",)
    with pytest.raises(ValueError, match="not a stop"):
        pass_through(wheel, IterationMetrics(iteration=0, max_iterations=4, status="continue"), 1)
    with pytest.raises(ValueError, match="iteration"):
        update(wheel, GRID, _wear(), MISSION, iteration=4, max_iterations=4)


def test_unmeasurable_flange_is_unstable_not_an_exception(wheel, monkeypatch):
    import wearlib.update.cascade as cascade
    from wearlib.profiles import ProfileError

    def broken(_profile):
        raise ProfileError("worn", "", "no flange face 10 mm above the taping line")

    monkeypatch.setattr(cascade, "flange_metrics_si", broken)
    _, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3)
    assert m["status"] == "unstable" and "flange metrics cannot be measured" in m["reason"]
    assert m["Sd_m"] is None


def test_no_wear_cannot_size_a_max_depth_step(wheel):
    zero = {"ws1_left": np.zeros_like(GRID), "ws1_right": np.zeros_like(GRID)}
    new, m = update(wheel, GRID, zero, MISSION, iteration=0, max_iterations=3)
    assert m["status"] == "unstable" and "no wear" in m["reason"]
    assert m["cumulative_distance_m"] == 0.0
    np.testing.assert_array_equal(new.z, wheel.z)
    # a fixed-distance step with no wear is a valid, empty step
    _, m = update(wheel, GRID, zero, MISSION, iteration=0, max_iterations=3,
                            settings={"step_control": "distance"})
    assert m["status"] == "continue" and m["max_depth_m"] == 0.0 and m["step_distance_m"] == pytest.approx(1e6)


def test_conicity_of_the_new_profile_on_request(wheel):
    from wearlib.contact.geometry import contact_table, equivalent_conicity
    from wearlib.profiles import uic60

    rail = uic60()
    shifts = np.round(np.arange(-0.005, 0.00501, 0.0005), 7)

    def table_of(p):
        return contact_table(p, rail, shifts=shifts)

    current = table_of(wheel)
    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3,
                              contact_table=current, new_contact_table=table_of)
    assert m["contact_table_profile"] == "new"
    assert m["conicity_3mm"] == pytest.approx(equivalent_conicity(table_of(new), amplitude=0.003), rel=1e-12)
    assert m["conicity_3mm_current"] == pytest.approx(equivalent_conicity(current, amplitude=0.003), rel=1e-12)
    assert m["conicity_distance_m"] == m["cumulative_distance_m"]
    # the tread hollowed by 0.1 mm at the taping line changes the conicity
    assert m["conicity_3mm"] != pytest.approx(m["conicity_3mm_current"], rel=1e-3)


def test_bad_inputs_fail_before_any_work(wheel):
    with pytest.raises(ValueError, match="mission distance"):
        update(wheel, GRID, _wear(), 0.0, iteration=0, max_iterations=2)
    with pytest.raises(ValueError, match="ws1"):
        update(wheel, GRID, {"ws2_left": _wear()["ws2_left"]}, MISSION, iteration=0, max_iterations=2)
    with pytest.raises(ValueError, match="shape"):
        update(wheel, GRID[:-1], _wear(), MISSION, iteration=0, max_iterations=2)
    from wearlib.settings import SettingsError

    with pytest.raises(SettingsError, match="update.wheel"):
        update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=2, settings={"wheel": "front"})


def test_the_next_iteration_reads_back_the_same_profile_and_metrics(wheel, tmp_path):
    from wearlib.profiles import read_profile, write_profile
    from wearlib.update import read_metrics, write_metrics

    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3)
    write_profile(new, tmp_path / "profile_worn.csv")
    write_metrics(m, tmp_path / "metrics.json")
    back = read_profile(tmp_path / "profile_worn.csv")
    np.testing.assert_array_equal(back.z, new.z)
    assert read_metrics(tmp_path / "metrics.json") == m
    a = update(new, GRID, _wear(), MISSION, iteration=1, max_iterations=3, previous_metrics=m)[1]
    b = update(back, GRID, _wear(), MISSION, iteration=1, max_iterations=3,
               previous_metrics=read_metrics(tmp_path / "metrics.json"))[1]
    assert a == b


def test_iteration_action_decides_compute_carry_or_failed():
    from wearlib.update import CARRY_FAILED, CARRY_STOPPED, COMPUTE, SimulationStatus, iteration_action

    ok, failed = SimulationStatus("ok"), SimulationStatus("failed", "flange climb", 1.0, 20.0, 1, "left")
    going = IterationMetrics(iteration=0, max_iterations=3, status="continue")
    assert iteration_action(None) == COMPUTE and iteration_action(None, ok) == COMPUTE
    assert iteration_action(going, ok) == COMPUTE
    assert iteration_action(going, failed) == CARRY_FAILED
    for stop in ("limit-reached", "unstable", "stopped"):
        assert iteration_action(going.replace(status=stop), failed) == CARRY_STOPPED  # the stop wins
    assert iteration_action(going.replace(status="last-iteration"), ok) == COMPUTE
    with pytest.raises(ValueError, match="simulation status"):
        SimulationStatus("maybe")


def test_simulation_status_round_trip(tmp_path):
    from wearlib.update import SimulationStatus, read_simulation_status, write_simulation_status

    s = SimulationStatus("failed", "Nadal", 12.5, 230.0, 1, "right")
    write_simulation_status(s, tmp_path / "simulation.json")
    assert read_simulation_status(tmp_path / "simulation.json") == s
    (tmp_path / "bad.json").write_text('{"state": "ok"}')
    with pytest.raises(ValueError, match="bad.json"):
        read_simulation_status(tmp_path / "bad.json")


def test_failed_simulation_marks_the_cascade_unstable_and_keeps_the_profile(wheel):
    from wearlib.update import failed_simulation_update

    _, m0 = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3)
    res = failed_simulation_update(wheel, m0, "wheel lost contact at s = 12 m", iteration=1, max_iterations=3)
    assert res.profile is wheel and res.metrics.status == "unstable" and res.metrics.simulation_failed
    assert "simulation failed with this profile: wheel lost contact" in res.metrics.reason
    assert res.metrics.cumulative_distance_m == m0.cumulative_distance_m and res.metrics.step_distance_m == 0.0
    with pytest.raises(ValueError, match="stopped before"):
        failed_simulation_update(wheel, res.metrics, "again", iteration=2, max_iterations=3)


def test_the_update_returns_the_new_profiles_contact_table(wheel):
    from wearlib.contact.geometry import contact_table
    from wearlib.profiles import uic60

    rail = uic60()
    shifts = np.round(np.arange(-0.005, 0.00501, 0.0005), 7)
    built = []

    def table_of(p):
        built.append(p)
        return contact_table(p, rail, shifts=shifts)

    result = update_iteration(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3,
                              contact_table=table_of(wheel), new_contact_table=table_of)
    assert built[-1] is result.profile and result.contact_table is not None
    assert len(built) == 2  # the new profile's table is built once, here, for the next iteration to use
    after = pass_through(result.profile, result.metrics.replace(status="unstable"), 1, result.contact_table)
    assert after.contact_table is result.contact_table and after.profile is result.profile


def test_a_cascade_stops_at_the_maximum_distance(wheel):
    _, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=5)
    limit_km = 0.5 * m.cumulative_distance_m / 1e3
    _, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=5,
                  settings={"max_distance_km": limit_km})
    assert m.status == "max-distance" and m.stopped and m.stopped_at_iteration == 0
    assert "update.max_distance_km" in m.reason and m.valid
    after = pass_through(wheel, m, 1).metrics
    assert after.status == "stopped" and "cascade stopped at iteration 0" in after.reason


def test_a_cascade_on_imported_contacts_stops_after_its_real_step(wheel):
    reason = "iteration 0 ran on imported contacts"
    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3, no_next_simulation=reason)
    _, plain = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3)
    assert m.status == "no-dynamics" and m.reason == reason and m.stopped and m.stopped_at_iteration == 0
    assert m.valid and m.max_depth_m == plain.max_depth_m and m.cumulative_distance_m == plain.cumulative_distance_m
    after = pass_through(new, m, 1).metrics
    assert after.status == "stopped" and reason in after.reason
    # the last iteration ends the cascade anyway; a limit or an instability keeps its own status
    _, last = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=1, no_next_simulation=reason)
    assert last.status == "last-iteration"
    _, limit = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3, no_next_simulation=reason,
                      settings={"limits": {"Sd_min_mm": 40.0}})
    assert limit.status == "limit-reached"


def test_a_step_distance_jump_is_flagged_with_the_zone_that_sized_each_step(wheel):
    """The deepest point moves from the flange root (-36 mm) to the tread and the mission wear there is 5 x
    smaller per km: the next 0.1 mm step covers about 4.6 x the distance, beyond the default factor 3."""
    _, m0 = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=4)
    assert m0["step_zone"] == "flange" and m0["step_distance_ratio"] is None and not m0["step_jump"]
    tread = {k: _semi(0.0, 0.006, 1.2e-7) for k in ("ws1_left", "ws1_right")}
    new1, m1 = update(wheel, GRID, tread, MISSION, iteration=1, max_iterations=4, previous_metrics=m0)
    assert m1["step_zone"] == "tread"
    assert m1["step_distance_ratio"] == pytest.approx(m1["step_distance_m"] / m0["step_distance_m"])
    # ws1-mean drives the step: flange peak (6e-7 + 5e-7) / 2 per mission, tread peak 1.2e-7 (smoothed)
    assert m1["step_distance_ratio"] == pytest.approx((6e-7 + 5e-7) / 2 / 1.2e-7, rel=0.15)
    assert m1["step_jump"]
    _, m2 = update(new1, GRID, {k: 1.3 * v for k, v in tread.items()}, MISSION, iteration=2, max_iterations=4,
                   previous_metrics=m1)
    assert m2["step_zone"] == "tread" and not m2["step_jump"]  # 1 / 1.3: continuous
    assert m2["step_distance_ratio"] == pytest.approx(1 / 1.3, rel=0.05)


# ------------------------------------------------------------------- the new measures through one iteration
def test_new_measures_of_one_iteration(wheel):
    import pandas as pd

    # patches of the leading wheelset at the tread (b = 5 mm) and at the flange root (b = 1 mm); ws2 ignored
    contacts = pd.DataFrame({"wheelset": [1, 1, 1, 2], "side": ["left", "right", "left", "left"],
                             "y_wheel": [0.0, 0.001, -0.036, -0.036], "b": [0.005, 0.005, 0.001, 0.02]})
    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3, contacts=contacts)
    assert m["patch_semi_axis_max_m"] == pytest.approx(0.005)  # ws2's 20 mm patch is not a driving wheel's
    assert 0.0 < m["ripple_index"] < 0.2  # S1002's radii are far above the patches' semi-axes
    assert abs(m["area_balance"]) < 0.005  # the update removes the area it applies
    # the mission band: the ws1 mean spreads over both semi-ellipses, 12 mm + 6 mm wide (+ 1 mm offset)
    assert 0.018 < m["worn_band_width_m"] < 0.024
    assert m["wear_rate_m2_per_m"] == pytest.approx(m["mission_worn_area_m2"] / MISSION)
    assert m["status"] == "continue"
    # a 30 mm patch at the flange root: its semi-axis exceeds the R13 root radius there, a ripple
    wide = contacts.assign(b=[0.005, 0.005, 0.03, 0.02])
    _, m2 = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3, contacts=wide)
    assert m2["ripple_index"] > 1.0 and m2["status"] == "unstable" and "ripple" in m2["reason"]


def test_step_growth_is_limited_in_the_cascade(wheel):
    cfg = {"max_step_growth": 1.5}
    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3, settings=cfg)
    assert not m["step_limited"]
    # a tenth of the wear: the free step would be 10 x longer; limited to 1.5 x, with a 0.015 mm depth
    _, m2 = update(new, GRID, _wear(0.1), MISSION, iteration=1, max_iterations=3, settings=cfg, previous_metrics=m)
    assert m2["step_limited"] and m2["step_distance_m"] == pytest.approx(1.5 * m["step_distance_m"])
    assert m2["max_depth_m"] == pytest.approx(1e-4 * 1.5 / 10, rel=0.05)
    assert not m2["step_jump"]


def test_adaptive_steps_start_small_and_follow_the_change_of_the_wear_rate(wheel):
    cfg = {"step_control": "adaptive", "min_depth_per_step_mm": 0.01, "max_depth_per_step_mm": 0.1,
           "step_tolerance": 0.1}
    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=4, settings=cfg)
    assert m["max_depth_m"] == pytest.approx(1e-5, rel=1e-9) and m["step_depth_m"] == pytest.approx(1e-5)
    assert m["step_error"] is None  # the first step has no previous one to judge
    # the same rate again: the previous step made no error, the depth doubles
    new2, m2 = update(new, GRID, _wear(), MISSION, iteration=1, max_iterations=4, settings=cfg, previous_metrics=m,
                      previous_wear_depth=_wear())
    assert m2["step_error"] == pytest.approx(0.0, abs=1e-12) and m2["max_depth_m"] == pytest.approx(2e-5, rel=1e-9)
    # the flange peak (the deepest point) wore itself off to half its rate: about 0.5 x 0.5 of the peak rate was
    # ignored by the previous step, above the 0.1 tolerance, so the step shrinks by 0.9 x 0.1 / error
    worn_off = dict(_wear())
    for side, peak in (("ws1_left", 6e-7), ("ws1_right", 5e-7)):
        worn_off[side] = worn_off[side] - _semi(-0.036, 0.003, 0.5 * peak)
    _, m3 = update(new2, GRID, worn_off, MISSION, iteration=2, max_iterations=4, settings=cfg, previous_metrics=m2,
                   previous_wear_depth=_wear())
    assert 0.15 < m3["step_error"] < 0.3
    assert m3["max_depth_m"] == pytest.approx(max(1e-5, 2e-5 * max(0.5, 0.9 * 0.1 / m3["step_error"])), rel=1e-6)
    with pytest.raises(ValueError, match="previous iteration's mission wear"):
        update(new, GRID, _wear(), MISSION, iteration=1, max_iterations=4, settings=cfg, previous_metrics=m)


def test_the_carried_update_is_the_library_pass_through(wheel, tmp_path):
    """The stopped cascade's fast path (standard library only) writes what wearlib.update.pass_through gives."""
    import json

    from wearlib.contact.geometry import save_contact_table
    from wearlib.profiles import write_profile
    from wearlib.update import read_metrics, write_metrics
    from wearlib.update.carry import carry_update, stopped_before

    new, m = update(wheel, GRID, _wear(), MISSION, iteration=0, max_iterations=3,
                    settings={"limits": {"Sd_min_mm": 40.0}})
    assert m.status == "limit-reached"
    write_metrics(m, tmp_path / "m0.json")
    write_profile(new, tmp_path / "p0.csv")
    table = pd_table()
    save_contact_table(table, tmp_path / "t0.parquet")
    assert stopped_before(tmp_path / "m0.json") and not stopped_before(None)
    assert carry_update(previous_metrics=tmp_path / "m0.json", wheel=tmp_path / "p0.csv", table=tmp_path / "t0.parquet",
                        iteration=1, out_profile=tmp_path / "p1.csv", out_table=tmp_path / "t1.parquet",
                        out_metrics=tmp_path / "m1.json")
    expected = pass_through(new, read_metrics(tmp_path / "m0.json"), 1).metrics.to_dict()
    assert json.loads((tmp_path / "m1.json").read_text()) == expected
    assert (tmp_path / "p1.csv").read_bytes() == (tmp_path / "p0.csv").read_bytes()
    # and again from the carried record: the original stop is named
    carry_update(previous_metrics=tmp_path / "m1.json", wheel=tmp_path / "p1.csv", table=tmp_path / "t1.parquet",
                 iteration=2, out_profile=tmp_path / "p2.csv", out_table=tmp_path / "t2.parquet",
                 out_metrics=tmp_path / "m2.json")
    m2 = read_metrics(tmp_path / "m2.json")
    assert m2.status == "stopped" and m2.stopped_at_iteration == 0 and "Sd" in m2.reason


def pd_table():
    import pandas as pd

    return pd.DataFrame({"shift": [0.0, 0.0], "side": ["left", "right"], "patch": [0, 0], "y_wheel": [0.0, 0.0],
                         "z_wheel": [0.0, 0.0], "y_rail": [0.0, 0.0], "z_rail": [0.0, 0.0], "y_contact": [0.75, -0.75],
                         "z_contact": [0.0, 0.0], "delta": [0.0, 0.0], "r": [0.46, 0.46], "roll": [0.0, 0.0],
                         "dz": [0.0, 0.0], "kx_wheel": [2.2, 2.2], "ky_wheel": [4.0, 4.0], "kx_rail": [0.0, 0.0],
                         "ky_rail": [3.3, 3.3], "A": [1.1, 1.1], "B": [3.9, 3.9], "gap": [0.0, 0.0],
                         "conformal": [False, False]})

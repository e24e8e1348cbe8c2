"""Physics checks of the vehicle simulation: stability, steady curving, lateral balance, step and
sampling convergence, mirror symmetry, failure handling, outputs. Tracks are short to keep the suite fast."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wearlib.contact.geometry import contact_table
from wearlib.contacts import CONTACT_COLUMNS, validate_contacts
from wearlib.profiles import s1002, uic60
from wearlib.settings import ContactSettings, Materials, SimulationSettings
from wearlib.track import constant_curve, straight
from wearlib.vehicle import (SimulationError, decimate_states, load_vehicle, read_contacts, simulate,
                             write_simulation)
from wearlib.vehicle.analysis import linear_critical_speed

ROOT = Path(__file__).resolve().parents[1]
G = 9.81
FLANGE_DELTA = 0.35  # rad (20 deg): contact on the flange root or face; the S1002 tread stays below 0.2 rad


@pytest.fixture(scope="module")
def setup():
    vehicle = load_vehicle(ROOT / "config" / "vehicles" / "aln663.yaml")
    wheel, rail = s1002(), uic60()
    table = contact_table(wheel, rail, wheel_radius=vehicle.wheel_radius)
    return vehicle, wheel, rail, table


def _curve(radius: float, direction: str = "left"):
    return constant_curve(radius, 120.0, run_in=10.0, transition=60.0, direction=direction)


def _run(setup, track, **kw):
    vehicle, wheel, rail, table = setup
    return simulate(vehicle, track, wheel, rail, contact=table, **kw)


def _steady(res, fraction: float = 0.35):
    """The last ``fraction`` of the run (whole vehicle on the circular arc, transients decayed)."""
    t_end = res.states["t"].iloc[-1]
    t0 = t_end * (1.0 - fraction)
    return res.contacts[res.contacts["t"] >= t0], res.states[res.states["t"] >= t0]


def _flange(c: pd.DataFrame) -> pd.Series:
    return c["delta"] > FLANGE_DELTA


@pytest.fixture(scope="module")
def r300(setup):
    return _run(setup, _curve(300.0), settings=SimulationSettings(output_rate_hz=100.0))


# ------------------------------------------------------------------------------------------ straight track
def test_straight_120_kmh_decays(setup):
    res = _run(setup, straight(250.0, 120 / 3.6), settings=SimulationSettings(output_rate_hz=100.0), initial_lateral=0.002)
    st, c = res.states, res.contacts
    late = st["t"] > 4.0
    for i in range(1, 5):
        assert np.max(np.abs(st.loc[late, f"ws{i}_y"])) < 2e-4  # from 2 mm to < 0.2 mm: the motion decays
    assert not _flange(c[c["t"] > 1.0]).any()
    # settled on tangent track: every wheel carries M g / 8 and rolls without longitudinal creep
    vehicle = setup[0]
    for i in range(1, 5):
        for side in ("left", "right"):
            q = st.loc[late, f"ws{i}_{side}_Q"]
            assert np.allclose(q, vehicle.total_mass * G / 8.0, rtol=2e-3)
    assert np.max(np.abs(c.loc[c["t"] > 4.0, "xi"])) < 2e-5


def test_linear_critical_speed_exceeds_132_kmh(setup):
    vehicle, wheel, rail, table = setup
    assert linear_critical_speed(vehicle, wheel, rail, contact=table, v_max=60.0) > 1.1 * 120 / 3.6


def test_soft_bogie_hunts_at_120_kmh(setup):
    """The same check fails for a vehicle without yaw dampers and with soft axle guidance (its linear
    critical speed is about 90 km/h): the 2 mm offset grows into hunting."""
    vehicle, wheel, rail, table = setup
    soft = vehicle.replace(primary_kx=1.0e6, yaw_damping=0.0)
    assert linear_critical_speed(soft, wheel, rail, contact=table, v_max=60.0) < 120 / 3.6
    res = simulate(soft, straight(250.0, 120 / 3.6), wheel, rail, contact=table, initial_lateral=0.002)
    late = res.states["t"] > 4.0
    y = res.states.loc[late, "ws1_y"].to_numpy()
    assert np.max(np.abs(y)) > 2e-3  # the 2 mm offset grew (measured: a 4.3 mm limit cycle, flange to flange)
    assert np.count_nonzero(np.diff(np.sign(y)) != 0) >= 4  # and it oscillates: hunting, not a drift


def test_linear_critical_speed_with_hertz_patches_exceeds_132_kmh(setup):
    vehicle, wheel, rail, table = setup
    assert linear_critical_speed(vehicle, wheel, rail, contact=table, v_max=60.0,
                                 patch=ContactSettings(patch="hertz")) > 1.1 * 120 / 3.6


# ------------------------------------------------------------------------------------------- patch models
def test_dynamics_patches_are_the_equivalent_ellipses_of_normal_patches(setup, r300):
    """With the default patch model (equivalent-ellipse) the dynamics' N, a, b, p0 of a sample are those of
    wearlib.contact.patches.normal_patches at the sample's shift and wheel load (its look-up of the load laws,
    interpolated between the table's shifts and approach levels). Tread samples (|shift| < 4 mm) of the R300
    run: median error 0.1 %, 90 % of the samples within 1 % (measured 0.08 % and 0.5 %)."""
    from wearlib.contact.patches import normal_patches

    vehicle, wheel, rail, _ = setup
    c = r300.contacts
    assert "shift" in c.columns
    assert np.allclose(c["p0"], 3.0 * c["N"] / (2.0 * np.pi * c["a"] * c["b"]), rtol=1e-9)
    tread = c[np.abs(c["shift"]) < 0.004]
    groups = tread.groupby(["t", "wheelset", "side"])
    keys = list(groups.groups)
    rng = np.random.default_rng(7)
    errors = []
    for i in rng.choice(len(keys), 40, replace=False):
        rows = groups.get_group(keys[i])
        ref = normal_patches(wheel, rail, rows["shift"].iloc[0], rows["N"].sum(), side=rows["side"].iloc[0],
                             wheel_radius=vehicle.wheel_radius)
        assert len(ref) == len(rows)
        for (_, r), p in zip(rows.sort_values("patch").iterrows(), ref):
            assert r["N"] == pytest.approx(p.N, rel=0.01)
            errors.append(max(abs(r["a"] / p.a - 1.0), abs(r["b"] / p.b - 1.0), abs(r["p0"] / p.p0 - 1.0)))
    errors = np.array(errors)
    assert np.median(errors) < 0.003, np.median(errors)
    assert np.quantile(errors, 0.9) < 0.01, np.quantile(errors, 0.9)


def test_hertz_patch_model_gives_the_hertz_ellipses_of_the_table_curvatures(setup):
    """With contact.patch = hertz the dynamics' ellipses are Hertz's of the table's curvatures A, B at the
    sample's shift (linear between the table's shifts) and the patch's N (the closed-form elliptic-integral
    solution, wearlib.contact.hertz.hertz_nb, against the dynamics' tabulated one)."""
    from wearlib.contact.geometry import contact_table_arrays
    from wearlib.contact.hertz import hertz_nb

    vehicle, wheel, rail, table = setup
    res = _run(setup, _curve(300.0), settings=SimulationSettings(output_rate_hz=20.0), patch=ContactSettings(
        patch="hertz"))
    arrays = contact_table_arrays(table, max_patches=2)
    c = res.contacts
    counts = c.groupby(["t", "wheelset", "side"])["patch"].transform("size")
    single = c[(counts == 1) & (np.abs(c["shift"]) < 0.004)].iloc[::7]
    assert len(single) > 50
    estar = Materials().estar
    for _, r in single.iterrows():
        j = 0 if r["side"] == "left" else 1
        t = (r["shift"] - arrays["shift"][0]) / (arrays["shift"][1] - arrays["shift"][0])
        k = int(np.floor(t))
        w = t - k
        assert arrays["valid"][k, j].sum() == 1 and arrays["valid"][k + 1, j].sum() == 1
        pk, pk1 = int(np.argmax(arrays["valid"][k, j])), int(np.argmax(arrays["valid"][k + 1, j]))
        A = (1 - w) * arrays["A"][k, j, pk] + w * arrays["A"][k + 1, j, pk1]
        B = (1 - w) * arrays["B"][k, j, pk] + w * arrays["B"][k + 1, j, pk1]
        a, b, p0 = hertz_nb(A, B, r["N"], estar)
        assert (r["a"], r["b"], r["p0"]) == pytest.approx((a, b, p0), rel=2e-3)


def test_the_patch_model_changes_the_patches_not_the_curving(setup, r300):
    """Hertz and equivalent ellipses on new profiles: the same quasi-static curving (the wheel loads and the
    lateral forces follow from the equilibrium), different patches where the gap is not quadratic."""
    res = _run(setup, _curve(300.0), settings=SimulationSettings(output_rate_hz=100.0),
               patch=ContactSettings(patch="hertz"))
    _, st_h = _steady(res)
    _, st_e = _steady(r300)
    total_h = sum(st_h[f"ws{i}_rail_Fy"].mean() for i in range(1, 5))
    total_e = sum(st_e[f"ws{i}_rail_Fy"].mean() for i in range(1, 5))
    assert total_e == pytest.approx(total_h, rel=0.01)
    b_h = _steady(res)[0].groupby(["wheelset", "side"])["b"].median()
    b_e = _steady(r300)[0].groupby(["wheelset", "side"])["b"].median()
    assert not np.allclose(b_h, b_e, rtol=0.01)


# ----------------------------------------------------------------------------------------- steady curving
def test_r300_leading_wheelset_flanges_trailing_does_not(r300):
    c, st = _steady(r300)
    lead_outer = c[(c["wheelset"] == 1) & (c["side"] == "right")]
    assert _flange(lead_outer).all()
    for ws in (1, 3):  # leading wheelset of each bogie: positive angle of attack of a few mrad
        aoa = st[f"ws{ws}_aoa"].mean()
        assert 2e-3 < aoa < 15e-3, aoa
    for ws in (2, 4):  # trailing wheelset of each bogie
        assert not _flange(c[c["wheelset"] == ws]).any()


def test_r300_quasi_static_lateral_balance(r300):
    track = _curve(300.0)
    _, st = _steady(r300)
    vehicle = load_vehicle(ROOT / "config" / "vehicles" / "aln663.yaml")
    k, h, v = track.at(track.end)
    total = sum(st[f"ws{i}_rail_Fy"].mean() for i in range(1, 5))
    s0 = track.rail_distance
    expected = vehicle.total_mass * (v**2 * abs(k) - G * h / s0)  # quasi-static curving: centrifugal minus cant force
    assert total == pytest.approx(expected, rel=0.02)
    phi_t = np.arcsin(h / s0)  # exact in the canted frame: V^2 / R cos(phi_t) - g sin(phi_t)
    assert total == pytest.approx(vehicle.total_mass * (v**2 * abs(k) * np.cos(phi_t) - G * np.sin(phi_t)),
                                  rel=0.005)


def test_r2000_no_flange_contact(setup):
    res = _run(setup, _curve(2000.0), settings=SimulationSettings(output_rate_hz=50.0))
    assert not _flange(res.contacts).any()


def _averages(res, fraction: float = 0.35) -> pd.DataFrame:
    """Per wheel: mean N and the N-weighted means of the creepages and the contact position over the last
    ``fraction`` of the run (1.0: the whole run, entry transition included)."""
    c, _ = _steady(res, fraction)
    c = c.assign(wN=c["N"])
    g = c.groupby(["wheelset", "side"])
    out = pd.DataFrame({"N": g["N"].mean()})
    for q in ("xi", "eta", "phi", "y_wheel"):
        out[q] = g.apply(lambda d, q=q: float(np.sum(d[q] * d["N"]) / np.sum(d["N"])), include_groups=False)
    return out


def _relative_change(a: pd.DataFrame, b: pd.DataFrame) -> pd.DataFrame:
    """|a - b| relative to |b|, or to 5 % of the largest |b| of that quantity where b is close to zero."""
    scale = b.abs().clip(lower=0.05 * b.abs().max(), axis=1)
    return (a - b).abs() / scale


@pytest.fixture(scope="module")
def r300_half(setup):
    """r300 with the step halved: the longest step (10 ms) halved and the error weights quartered (the ROS2
    error estimate is of second order in the step, so the error-controlled steps halve too)."""
    return _run(setup, _curve(300.0), settings=SimulationSettings(output_rate_hz=100.0), max_dt=5e-3,
                tolerance=0.25)


def test_step_halving_changes_curve_averages_below_1_percent(r300, r300_half):
    # the step did shrink (the longest one halves; where the contact limits it, somewhat less)
    assert r300_half.info["mean_dt_s"] < 0.7 * r300.info["mean_dt_s"]
    rel = _relative_change(_averages(r300, 1.0), _averages(r300_half, 1.0))
    assert rel.to_numpy().max() < 0.01, rel


def test_step_halving_changes_the_r300_angle_of_attack_below_half_a_percent(r300, r300_half):
    _, st = _steady(r300)
    _, st_half = _steady(r300_half)
    for ws in (1, 2, 3, 4):
        a, b = st[f"ws{ws}_aoa"].mean(), st_half[f"ws{ws}_aoa"].mean()
        assert abs(a - b) <= 0.005 * abs(b), (ws, a, b)


def test_step_halving_changes_the_wear_volume_per_wheel_below_a_tenth_of_a_percent(setup, r300, r300_half):
    """The mission's wear (global strategy) over the R 300 m curve with its transition, per wheel."""
    from wearlib.wear import compute_wear

    wheel = setup[1]
    v = compute_wear(r300.contacts, "global", wheel).volume
    v_half = compute_wear(r300_half.contacts, "global", wheel).volume
    assert (v > 0).all() and len(v) == 8
    rel = ((v - v_half).abs() / v_half).to_numpy()
    assert rel.max() <= 1e-3, rel


def test_mirrored_curve_gives_mirrored_results(setup, r300):
    right = _run(setup, _curve(300.0, "right"), settings=SimulationSettings(output_rate_hz=100.0))
    a = _averages(r300).reset_index()
    b = _averages(right).reset_index()
    b["side"] = b["side"].map({"left": "right", "right": "left"})
    a = a.set_index(["wheelset", "side"]).sort_index()
    b = b.set_index(["wheelset", "side"]).sort_index()
    # the left and right halves of the contact table agree to ~1e-8 m, hence a tolerance of 1e-4 of the range
    assert np.all(np.abs(a.to_numpy() - b.to_numpy()) <= 1e-4 * np.abs(a.to_numpy()).max(axis=0))
    # the time series: 1e-3 of the range, since the patches' load laws of the two wheels, computed from these
    # gaps, agree to 3e-10 (median) but to 6e-4 at worst (1e-8 m of gap against approaches down to 0.5 um)
    for col in ("ws1_y", "ws1_yaw", "bogie1_y", "carbody_y", "carbody_roll"):
        x, y = r300.states[col].to_numpy(), right.states[col].to_numpy()
        assert np.max(np.abs(x + y)) <= 1e-3 * np.max(np.abs(x))
        assert np.max(np.abs(x)) > 1e-4  # the curve does move the bodies


def test_sampling_rate_converges_the_wear_integral(setup, r300):
    fine = _run(setup, _curve(300.0), settings=SimulationSettings(output_rate_hz=200.0))

    def wear_measure(c):  # sum of N times slip distance (V dt |creepage|)
        return float(np.sum(c["N"] * c["V"] * c["dt"] * np.hypot(c["xi"], c["eta"])))

    w1, w2 = wear_measure(r300.contacts), wear_measure(fine.contacts)
    assert w1 > 0
    assert abs(w1 - w2) / w2 < 0.01


# ---------------------------------------------------------------------------------------- failures, output
def test_derailment_stops_with_time_position_and_wheel(setup):
    track = constant_curve(150.0, 150.0, speed=120 / 3.6, cant=0.0, run_in=10.0, transition=40.0)
    with pytest.raises(SimulationError, match=r"t = .* s, s = .* m, wheelset \d") as exc:
        _run(setup, track)
    assert exc.value.wheelset in (1, 2, 3, 4) and exc.value.s > 0.0


def test_nadal_limit_formula():
    from wearlib.vehicle.prepared import nadal_limit

    # EN 14363 / UIC 518 flange-climbing limit Y/Q = 1.2 corresponds to a 70 deg flange and mu = 0.36
    assert nadal_limit(np.radians(70.0), 0.36) == pytest.approx(1.20, abs=0.005)
    assert nadal_limit(np.radians(70.0), 0.0) == pytest.approx(np.tan(np.radians(70.0)))


def test_nadal_exceedance_stops_the_run(setup):
    """With mu = 1 the Nadal limit of the S1002 flange drops to 0.47; a sharp curve at speed exceeds it on the
    leading outer wheel (Y/Q ~ 0.55 at mu = 0.3 already)."""
    vehicle, wheel, rail, table = setup
    track = constant_curve(150.0, 100.0, speed=90 / 3.6, cant=0.0, run_in=10.0, transition=40.0)
    with pytest.raises(SimulationError, match="Nadal") as exc:
        simulate(vehicle, track, wheel, rail, contact=table, materials=Materials(friction=1.0))
    assert exc.value.wheelset == 1 and exc.value.side == "right"


def test_too_large_step_is_refused(setup):
    """A step whose ROS2 amplification of the linearised model exceeds 1 (20 ms: the explicitly treated
    suspension modes) is refused before the run."""
    with pytest.raises(ValueError, match="unstable"):
        _run(setup, straight(60.0, 20.0), settings=SimulationSettings(output_rate_hz=50.0), dt=2e-2, initial_lateral=0.002)


def test_outputs_follow_the_contacts_schema_and_round_trip(setup, r300, tmp_path):
    c = r300.contacts
    assert list(c.columns) == [*CONTACT_COLUMNS, "shift"]  # shift: the wheelset's u of the table look-up
    st = r300.states.set_index("t")
    rows = c.iloc[::37]
    assert np.array_equal(rows["shift"], [st.at[t, f"ws{w}_y"] for t, w in zip(rows["t"], rows["wheelset"])])
    validate_contacts(c, "test")
    assert np.isfinite(c.select_dtypes("number").to_numpy()).all()
    assert set(c["wheelset"]) == {1, 2, 3, 4} and set(c["side"]) == {"left", "right"}
    assert np.allclose(c["dt"], 0.01)
    write_simulation(r300, tmp_path / "contacts.parquet", tmp_path / "states.parquet")
    back = read_contacts(tmp_path / "contacts.parquet")
    assert len(back) == len(c) and np.allclose(back["N"], c["N"]) and np.allclose(back["shift"], c["shift"])
    states = pd.read_parquet(tmp_path / "states.parquet")
    assert {"t", "s", "ws1_y", "ws1_aoa", "carbody_roll"} <= set(states.columns)


def test_states_decimation_keeps_exact_samples_and_every_contact(r300, tmp_path):
    thin = decimate_states(r300, 2)
    assert thin.contacts is r300.contacts  # the wear's input is never thinned
    assert len(thin.states) == (len(r300.states) + 1) // 2
    assert thin.states.equals(r300.states.iloc[::2].reset_index(drop=True))  # exact rows, no filtering
    assert np.allclose(np.diff(thin.states["t"]), 0.02)
    assert decimate_states(r300, 1) is r300
    with pytest.raises(ValueError, match="decimation"):
        decimate_states(r300, 0)
    write_simulation(thin, tmp_path / "contacts.parquet", tmp_path / "states.parquet", precision="float32")
    assert len(pd.read_parquet(tmp_path / "states.parquet")) == len(thin.states)


def test_contact_options_instead_of_a_table(setup):
    vehicle, wheel, rail, _ = setup
    res = simulate(vehicle, straight(40.0, 20.0), wheel, rail, settings=SimulationSettings(output_rate_hz=20.0),
                   contact=ContactSettings(shift_step=1e-4))
    assert len(res.contacts) > 0 and res.info["simulated_s"] == pytest.approx(2.0)


def test_contact_table_of_another_wheel_radius_is_refused(setup):
    vehicle, wheel, rail, table = setup
    other = contact_table(wheel, rail, wheel_radius=0.46, shifts=np.linspace(-0.01, 0.01, 201))
    with pytest.raises(ValueError, match="wheel radius"):
        simulate(vehicle, straight(50.0, 20.0), wheel, rail, contact=other)


def test_bad_arguments(setup):
    with pytest.raises(ValueError, match="output_rate_hz"):
        _run(setup, straight(50.0, 20.0), settings=SimulationSettings(output_rate_hz=0.0))
    vehicle, wheel, rail, _ = setup
    with pytest.raises(TypeError, match="ContactSettings"):
        simulate(vehicle, straight(50.0, 20.0), wheel, rail, contact={"shifts": [0.0]})
    with pytest.raises(ValueError, match="divide"):
        _run(setup, straight(50.0, 20.0), settings=SimulationSettings(output_rate_hz=100.0), dt=3e-4)


# ------------------------------------------------------------------------------ campaign materials and friction
@pytest.mark.parametrize("mu", [0.2, 0.4])
def test_friction_of_the_campaign_drives_creep_forces_and_fastsim(setup, mu):
    """The campaign's Materials set the friction of the dynamics' creep forces (|F| <= mu N, saturated flange
    patches at ~mu N) and the same Materials and FastsimSettings give the wear's FASTSIM the same forces."""
    from wearlib.contact.fastsim import fastsim
    from wearlib.settings import FastsimSettings

    vehicle, wheel, rail, table = setup
    materials, grid = Materials(friction=mu), FastsimSettings()
    track = constant_curve(300.0, 60.0, run_in=10.0, transition=40.0)
    c = simulate(vehicle, track, wheel, rail, contact=table, materials=materials, fastsim=grid).contacts
    force = np.hypot(c["Fx"], c["Fy"])
    assert np.all(force <= mu * c["N"] * (1.0 + 1e-3))
    flange = c[_flange(c)]
    assert len(flange) > 100
    use = np.hypot(flange["Fx"], flange["Fy"]) / (mu * flange["N"])
    # the flange patches slide: |F| ~ mu N, whatever mu is (median 0.87 at mu = 0.4 with the default equivalent
    # ellipses, above 0.9 with the Hertz ellipses of the point curvatures)
    assert np.median(use) > 0.85
    for _, row in flange.iloc[:: max(1, len(flange) // 20)].iterrows():
        r = fastsim(row.a, row.b, row.xi, row.eta, row.phi, row.N, materials.friction, materials.shear_modulus,
                    materials.poisson_ratio, nx=grid.nx, ny=grid.ny, bound=grid.bound)
        assert np.hypot(r.Fx, r.Fy) <= mu * row.N * (1.0 + 1e-9)
        assert np.hypot(r.Fx - row.Fx, r.Fy - row.Fy) < 0.03 * mu * row.N  # the table is FASTSIM


# ------------------------------------------------------------------------------------------ spans and progress
def test_run_in_spans_is_bit_identical_to_one_span(setup, r300, caplog, monkeypatch):
    """The run in spans of 37 m of track (progress lines between them) is the one-span run bit for bit."""
    import importlib
    import logging

    monkeypatch.setattr(importlib.import_module("wearlib.vehicle.simulate"), "PROGRESS_S", 0.0)  # every span
    with caplog.at_level(logging.INFO, logger="wearlib.vehicle.simulate"):
        one = _run(setup, _curve(300.0), settings=SimulationSettings(output_rate_hz=100.0), chunk_m=None)
        spans = _run(setup, _curve(300.0), settings=SimulationSettings(output_rate_hz=100.0), chunk_m=37.0)
    pd.testing.assert_frame_equal(one.states, spans.states, check_exact=True)
    pd.testing.assert_frame_equal(one.contacts, spans.contacts, check_exact=True)
    pd.testing.assert_frame_equal(one.states, r300.states, check_exact=True)  # the default spans too
    assert one.info["n_steps"] == spans.info["n_steps"]
    lines = [r.getMessage() for r in caplog.records if " km (" in r.getMessage() and "ETA" in r.getMessage()]
    assert len(lines) == 5 and "real-time factor" in lines[0]  # 190 m in spans of 37 m: a line between spans
    with pytest.raises(ValueError, match=r"chunk_m = -1\.0; expected a positive distance in m or None"):
        _run(setup, _curve(300.0), chunk_m=-1.0)


# ------------------------------------------------------------------------------------------ irregularities
def _irregular(track, lateral=None, roll=None, gauge=None, spectrum="german_low"):
    """``track`` with the given irregularity functions of s (m; None = 0) on a 0.25 m grid."""
    from wearlib.settings import IrregularitySettings
    from wearlib.track.irregularities import Irregularities

    s = np.arange(track.start - 40.0, track.end + 40.0 + 1e-9, 0.25)
    zero = (lambda x: 0.0 * x, lambda x: 0.0 * x)
    (fa, da), (fr, dr), (fg, dg) = (f if f is not None else zero for f in (lateral, roll, gauge))
    irr = Irregularities(s=s, lateral_m=fa(s), cross_level_m=1.5 * fr(s), gauge_m=fg(s), d_lateral=da(s),
                         d_cross_level=1.5 * dr(s), d_gauge=dg(s),
                         settings=IrregularitySettings(spectrum=spectrum, gauge=gauge is not None))
    return track.with_irregularities(irr)


def _relative(res, track, vehicle):
    """(absolute, relative to the rails) lateral displacement of every wheelset, (n, 4) each (m)."""
    st = res.states
    y = np.column_stack([st[f"ws{i}_y"] for i in range(1, 5)])
    align = np.column_stack([track.irregularities_at(st["s"].to_numpy() + x)[:, 0]
                             for x in vehicle.wheelset_positions])
    return y, y - align


def test_zero_irregularities_run_the_smooth_track_bit_for_bit(setup, r300):
    """Irregularities that are all zero go through the irregular-track code and change nothing."""
    res = _run(setup, _irregular(_curve(300.0)), settings=SimulationSettings(output_rate_hz=100.0))
    pd.testing.assert_frame_equal(res.states, r300.states, check_exact=True)
    pd.testing.assert_frame_equal(res.contacts, r300.contacts, check_exact=True)


def test_long_wave_alignment_is_followed_by_the_wheelsets(setup):
    """A 4 mm alignment wave of 150 m (10 x the bogie's kinematic wavelength) at 120 km/h: the wheelsets follow
    it quasi-statically: the displacement relative to the rails (absolute minus alignment) stays below 3 % of the
    amplitude (at 5 m the wheelsets do not follow at all: relative = 100 %, tested below for random waves)."""
    vehicle = setup[0]
    amp, lam = 0.004, 150.0
    k = 2.0 * np.pi / lam
    track = _irregular(straight(500.0, 120 / 3.6), lateral=(lambda s: amp * np.sin(k * s),
                                                             lambda s: amp * k * np.cos(k * s)))
    res = _run(setup, track, settings=SimulationSettings(output_rate_hz=50.0))
    y, rel = _relative(res, track, vehicle)
    late = res.states["t"].to_numpy() > 3.0  # after the start transient (the run starts centred on y = 0)
    assert np.max(np.abs(y[late])) > 0.97 * amp
    assert np.max(np.abs(rel[late])) < 0.03 * amp  # absolute = alignment within 3 % (measured: 1.9 %)
    assert np.max(np.abs(rel[late])) > 1e-6  # it does respond (not locked to the rails)


def test_random_alignment_gives_relative_motion_of_the_short_waves(setup):
    """ERRI B176 low level on 500 m of tangent at 120 km/h. Quasi-statically the wheelsets follow the waves much
    longer than the bogie's kinematic wavelength (about 15-20 m here) and not the short ones, so the displacement
    relative to the rails is of the order of the alignment's RMS in the 3-20 m band (measured: 1.7 x, the waves
    near the kinematic wavelength being amplified), well below the alignment's own RMS (0.43 x), and the absolute
    displacement has about the alignment's RMS (1.1 x)."""
    from wearlib.settings import IrregularitySettings
    from wearlib.track import generate_irregularities, irregularity_std

    vehicle = setup[0]
    settings = IrregularitySettings(spectrum="erri_b176_low", seed=11)
    base = straight(500.0, 120 / 3.6)
    track = base.with_irregularities(generate_irregularities(580.0, settings, start=-40.0))
    res = _run(setup, track, settings=SimulationSettings(output_rate_hz=50.0))
    y, rel = _relative(res, track, vehicle)
    late = res.states["t"].to_numpy() > 3.0
    align = y[late] - rel[late]
    rms = lambda a: float(np.sqrt(np.mean(np.square(a - a.mean(axis=0)), axis=0)).mean())  # noqa: E731
    short = irregularity_std("erri_b176_low", "lateral", 3.0, 20.0)
    assert 0.5 * short < rms(rel[late]) < 3.0 * short
    assert rms(rel[late]) < 0.7 * rms(align)
    assert 0.8 * rms(align) < rms(y[late]) < 1.4 * rms(align)
    again = _run(setup, base.with_irregularities(generate_irregularities(580.0, settings, start=-40.0)),
                 settings=SimulationSettings(output_rate_hz=50.0))
    pd.testing.assert_frame_equal(res.states, again.states, check_exact=True)  # same seed, same run


def test_constant_gauge_widening_equals_the_table_of_the_wider_gauge(setup):
    """A gauge irregularity of +5 mm everywhere, with the nominal 1435 mm table, gives the contacts of a
    straight run on the table of a 1440 mm gauge: each wheel sees its rail 2.5 mm further out. The contact
    points move by 6.2 mm on the wheel; the per-wheel shift takes the wheelset roll of the nominal table at that
    shift (docs/vehicle_model.md), which leaves 3 % of that movement (measured: 0.19 mm)."""
    vehicle, wheel, rail, _ = setup
    wide = contact_table(wheel, rail, **ContactSettings(gauge=1.440).table_options(),
                         wheel_radius=vehicle.wheel_radius)
    track = straight(120.0, 100 / 3.6)
    ref = simulate(vehicle, track, wheel, rail, contact=wide, settings=SimulationSettings(output_rate_hz=50.0))
    res = _run(setup, _irregular(track, gauge=(lambda s: 0.005 + 0.0 * s, lambda s: 0.0 * s)),
               settings=SimulationSettings(output_rate_hz=50.0))
    smooth = _run(setup, track, settings=SimulationSettings(output_rate_hz=50.0))
    cols = ["y_wheel", "y_rail", "delta", "N"]

    def mean(r):
        c = r.contacts[r.contacts["t"] > 1.0]
        return c.groupby(["wheelset", "side"])[cols].mean()

    got, want, base = mean(res), mean(ref), mean(smooth)
    for col in ("y_wheel", "y_rail", "delta"):
        moved = np.abs(want[col] - base[col])
        assert np.all(moved > (4e-3 if col == "y_wheel" else 2e-3 if col == "y_rail" else 0.01)), col
        assert np.all(np.abs(got[col] - want[col]) < 0.05 * moved), col
    assert np.max(np.abs(got["N"] / want["N"] - 1.0)) < 1e-4


def test_implausible_patches_of_a_profile_stop_the_run_as_a_physical_failure(setup, monkeypatch):
    """Patches no wheel-rail contact has (the contacts format's plausibility check, here made to reject every
    loaded patch by raising its semi-axis floor to 1 m) are a physical failure of the profile (SimulationError:
    a cascade records it and stops), not a crash of the campaign."""
    import wearlib.contacts

    monkeypatch.setattr(wearlib.contacts, "MIN_LOADED_SEMI_AXIS", 1.0)
    with pytest.raises(SimulationError, match=r"implausible contact patches with this profile: simulate: column"):
        _run(setup, straight(30.0, 120.0 / 3.6))

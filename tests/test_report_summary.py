"""Campaign summary (wearlib/report/summary.py): tables, distance to the first limit, timings, figures."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from wearlib.report.summary import (
    disk_table,
    distance_to_limit,
    distance_to_limit_table,
    group_metrics_paths,
    metrics_table,
    equal_distance_table,
    rail_wear_table,
    read_benchmark,
    stability_table,
    timing_table,
    write_summary,
)
from wearlib.update.metrics import write_metrics

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
BENCH_HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def _series(sd_per_km=-0.01, n=4, step_km=100.0, status_last="last-iteration", conicity=(0.1, 0.15, 0.2, 0.25)):
    """Metrics of n steps of step_km with Sd falling linearly from 32.5 mm."""
    out = []
    for k in range(n):
        dist = (k + 1) * step_km * 1e3
        out.append({"iteration": k, "max_iterations": n, "status": "continue" if k < n - 1 else status_last,
                    "start_distance_m": k * step_km * 1e3, "step_distance_m": step_km * 1e3,
                    "cumulative_distance_m": dist, "max_depth_m": 1e-4, "Sd_m": (32.5 + sd_per_km * dist / 1e3) / 1e3,
                    "Sh_m": 0.028, "qR_m": 0.0108, "conicity_3mm": conicity[k], "conicity_distance_m": k * step_km * 1e3,
                    "limits_reached": [], "reason": ""})
    return out


def test_a_limit_not_reached_is_never_extrapolated():
    rows = metrics_table({"global": _series()})  # Sd falls 0.01 mm/km to 28.5 mm at 400 km: far from 22 mm
    d = distance_to_limit(rows, initial={"Sd_m": 0.0325, "Sh_m": 0.028, "qR_m": 0.0108}).set_index("quantity")
    for q in ("Sd", "Sh", "qR", "conicity"):
        assert d.loc[q, "method"] == "not reached" and np.isnan(d.loc[q, "distance_m"])
    assert d.loc["Sd", "simulated_m"] == pytest.approx(400e3)  # "not reached within 400 km"
    assert d.loc["conicity", "simulated_m"] == pytest.approx(300e3)  # the last table describes the 300 km profile


def test_observed_crossing_is_interpolated_and_first_limit_marked():
    series = _series(sd_per_km=-0.04, n=4, step_km=100.0)  # 28.5, 24.5, 20.5 (crossed), 16.5 mm
    for m in series[2:]:
        m["status"] = "limit-reached" if m is series[2] else "stopped"
    table = distance_to_limit_table({"local-three": series, "global": _series()})
    lt = table[table["strategy"] == "local-three"].set_index("quantity")
    assert lt.loc["Sd", "method"] == "interpolated"
    assert lt.loc["Sd", "distance_m"] == pytest.approx(262.5e3, rel=1e-9)  # 24.5 -> 20.5 mm between 200, 300 km
    assert lt.loc["Sd", "first"] and not lt.loc["conicity", "first"]
    g = table[table["strategy"] == "global"].set_index("quantity")
    assert not g["first"].any()  # nothing reached within the simulated distance: no first limit


def test_benchmark_files_and_timing_table(tmp_path):
    root = tmp_path / "benchmarks"
    files = []
    for rule, secs in (("simulate", [10.0, 12.0]), ("wear", [1.5])):
        for k, s in enumerate(secs):
            p = root / rule / "global" / f"iter_{k:03d}.tsv"
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(BENCH_HEADER + f"{s:.4f}\t0:00:{int(s):02d}\t{100 + k:.2f}\t1\t1\t1\t0\t0\t50\t{s}\n")
            files.append(p)
    t = timing_table(files, root=root).set_index("rule")
    assert t.loc["simulate", "jobs"] == 2 and t.loc["simulate", "total_s"] == pytest.approx(22.0)
    assert t.loc["simulate", "max_s"] == pytest.approx(12.0) and t.loc["simulate", "max_rss_mb"] == pytest.approx(101.0)
    assert t.loc["wear", "mean_s"] == pytest.approx(1.5)
    bad = tmp_path / "bad.tsv"
    bad.write_text("time\n1\n")
    with pytest.raises(ValueError, match="bad.tsv"):
        read_benchmark(bad)


def test_group_paths_by_strategy_and_iteration(tmp_path):
    paths = [tmp_path / "c" / s / f"iter_{i:03d}" / "metrics.json" for s in ("b", "a") for i in (10, 2)]
    g = group_metrics_paths(paths)
    assert list(g["a"]) == [tmp_path / "c" / "a" / "iter_002" / "metrics.json",
                            tmp_path / "c" / "a" / "iter_010" / "metrics.json"]
    with pytest.raises(ValueError, match="iter_"):
        group_metrics_paths([tmp_path / "x" / "metrics.json"])


def test_write_summary_files(tmp_path):
    from wearlib.profiles import s1002, write_profile

    wheel = s1002()
    write_profile(wheel, tmp_path / "initial" / "wheel.csv")
    metrics, profiles = [], []
    for strategy in ("global", "local-three"):
        for m in _series():
            d = tmp_path / strategy / f"iter_{m['iteration']:03d}"
            write_metrics(m, d / "metrics.json")
            z = wheel.z - 1e-5 * (m["iteration"] + 1) * np.exp(-(((wheel.y + 0.036) / 0.003) ** 2))
            write_profile(wheel.with_points(wheel.y, z), d / "profile_worn.csv")
            metrics.append(d / "metrics.json")
            profiles.append(d / "profile_worn.csv")
    bench = tmp_path / "benchmarks" / "update" / "global" / "iter_000.tsv"
    bench.parent.mkdir(parents=True)
    bench.write_text(BENCH_HEADER + "0.5\t0:00:00\t80\t1\t1\t1\t0\t0\t50\t0.4\n")
    out = tmp_path / "summary"
    names = {"metrics": "metrics.csv", "limits": "distance_to_limit.csv", "stability": "stability.csv",
             "timings": "timings.csv", "disk": "disk.csv",
             "evolution": "profile_evolution.png", "metrics_figure": "metrics.svg",
             "limits_figure": "distance_to_limit.png", "timings_figure": "timings.png"}
    res = write_summary({k: out / v for k, v in names.items()}, metrics_paths=metrics, profile_paths=profiles,
                        initial_profile=tmp_path / "initial" / "wheel.csv", benchmark_paths=[bench],
                        benchmark_root=tmp_path / "benchmarks", dpi=40)
    for name in names.values():
        p = out / name
        assert p.stat().st_size > 40, name
        if name.endswith(".png"):
            assert p.read_bytes()[:8] == PNG_MAGIC
    assert "</svg>" in (out / "metrics.svg").read_text()
    table = pd.read_csv(out / "metrics.csv")
    assert len(table) == 8 and set(table["strategy"]) == {"global", "local-three"}
    limits = pd.read_csv(out / "distance_to_limit.csv")
    sd = limits[(limits["strategy"] == "global") & (limits["quantity"] == "Sd")].iloc[0]
    # the initial S1002 (Sd 32.5 mm at 0 km) joins the series, which ends at 400 km without reaching 22 mm
    assert sd["method"] == "not reached" and sd["simulated_m"] == pytest.approx(400e3) and sd["n_points"] == 5
    assert res["timings"].iloc[0]["rule"] == "update"
    assert list(pd.read_csv(out / "stability.csv")["verdict"]) == ["stable", "stable"]
    assert sorted(p.name for p in out.iterdir()) == sorted(names.values())  # no temporary files left


def test_disk_table_counts_every_file_per_simulated_km(tmp_path):
    def folder(name, status, nbytes, mission_m=None):
        d = tmp_path / name
        (d / "figures").mkdir(parents=True)
        if status:
            (d / "simulation.json").write_text(json.dumps({"status": status}))
        if mission_m is not None:
            (d / "metrics.json").write_text(json.dumps({"mission_distance_m": mission_m}))
        (d / "figures" / "blob.bin").write_bytes(b"x" * nbytes)  # files below sub-folders count too
        return d

    initial = folder("initial", "ok", 2_000_000)
    iters = [folder("global/iter_000", "", 100_000, 20_000.0), folder("global/iter_001", "ok", 3_000_000, 20_000.0),
             folder("global/iter_002", "carried", 3_000_000, 20_000.0)]
    table = disk_table(iters, initial).set_index("folder")
    size = {k: sum(f.stat().st_size for f in (tmp_path / k).rglob("*") if f.is_file()) / 1e6
            for k in ("initial", "global/iter_000", "global/iter_001", "global/iter_002")}
    assert table.loc["initial", "simulated_km"] == 20.0 and table.loc["initial", "mb"] == pytest.approx(size["initial"])
    assert table.loc["global/iter_001", "mb_per_simulated_km"] == pytest.approx(size["global/iter_001"] / 20.0)
    # the stopped iteration's copies and iteration 0's wear files simulate nothing: no MB per km
    assert table.loc["global/iter_002", "simulated_km"] == 0 and np.isnan(table.loc["global/iter_002",
                                                                                     "mb_per_simulated_km"])
    assert np.isnan(table.loc["global/iter_000", "mb_per_simulated_km"])
    assert table.loc["total", "mb"] == pytest.approx(sum(size.values()))
    assert table.loc["total", "mb_per_simulated_km"] == pytest.approx(sum(size.values()) / 40.0)


def test_conicity_of_new_profiles_starts_from_the_initial_value():
    series = _series(conicity=(0.15, 0.2, 0.3, 0.5))
    for m in series:  # tables of the new profiles: conicity at the end of each step
        m["contact_table_profile"] = "new"
        m["conicity_distance_m"] = m["cumulative_distance_m"]
    series[0]["conicity_3mm_current"] = 0.1  # the initial profile, at 0 km
    d = distance_to_limit(metrics_table({"g": series})).set_index("quantity")
    assert d.loc["conicity", "n_points"] == 5  # 0, 100, ..., 400 km
    # 0.3 at 300 km, 0.5 at 400 km: 0.4 is crossed half way, at 350 km
    assert d.loc["conicity", "method"] == "interpolated"
    assert d.loc["conicity", "distance_m"] == pytest.approx(350e3, rel=1e-9)
    series[0]["conicity_3mm_current"] = 0.45  # above the limit at the start: reached at 0 km
    d = distance_to_limit(metrics_table({"g": series})).set_index("quantity")
    assert d.loc["conicity", "method"] == "interpolated" and d.loc["conicity", "distance_m"] == 0.0


def test_figure_files_are_deterministic(tmp_path):
    from wearlib.report.style import save_figure
    from wearlib.report.summary import timings_figure

    table = pd.DataFrame({"rule": ["simulate", "wear"], "jobs": [2, 4], "total_s": [20.0, 4.0],
                          "mean_s": [10.0, 1.0], "max_s": [12.0, 1.5], "max_rss_mb": [300.0, 120.0]})
    a = save_figure(timings_figure(table), tmp_path / "a", dpi=40)
    b = save_figure(timings_figure(table), tmp_path / "b", dpi=40)
    assert [p.suffix for p in a] == [".png", ".svg"]
    for pa, pb in zip(a, b):
        assert pa.read_bytes() == pb.read_bytes()
    with pytest.raises(ValueError, match="format"):
        save_figure(timings_figure(table), [tmp_path / "c.jpg"])


def test_stability_verdict_names_the_unstable_iteration_and_the_step_jumps():
    stable = _series(n=5, conicity=(0.1, 0.15, 0.2, 0.22, 0.25))
    stable[2].update(step_jump=True, step_zone="tread", step_distance_ratio=4.0, wear_peak_to_mean=12.0)
    for m, zone in zip(stable, ("flange", "flange", "tread", "flange", "flange")):
        m.setdefault("step_zone", zone)
    bad = _series(n=5, conicity=(0.1, 0.15, 0.2, 0.22, 0.25))
    bad[3].update(status="unstable", reason="max curvature 0.31 1/mm at y = -35.2 mm", valid=False)
    bad[4].update(status="stopped")
    table = stability_table(metrics_table({"global": stable, "local-three": bad})).set_index("strategy")
    g, loc = table.loc["global"], table.loc["local-three"]
    assert g["verdict"] == "stable" and g["steps"] == 5 and g["step_jumps"] == 1
    assert g["step_jump_iterations"] == "2" and g["step_zones"] == "flange:4;tread:1"
    assert g["max_wear_peak_to_mean"] == pytest.approx(12.0)
    assert g["conicity_3mm_first"] == pytest.approx(0.1) and g["conicity_3mm_last"] == pytest.approx(0.25)
    assert loc["verdict"] == "unstable" and loc["unstable_at_iteration"] == 3
    assert "max curvature" in loc["reason"] and loc["steps"] == 3


def test_strategies_compared_at_equal_distance_by_interpolation_never_beyond_a_cascade():
    """Sd falls 0.01 mm/km (global, 100 km steps to 400 km) and 0.02 mm/km (local-three, 60 km steps to
    300 km): at 75, 150, 225, 300 km the table holds the exact linear values and their difference in um; the
    worn profiles (a Gaussian groove growing linearly with distance, twice as fast for local) likewise."""
    from wearlib.profiles import s1002

    wheel = s1002()
    initial = {"Sd_m": 0.0325, "Sh_m": 0.028, "qR_m": 0.0108}
    g, loc = _series(sd_per_km=-0.01, n=4, step_km=100.0), _series(sd_per_km=-0.02, n=5, step_km=60.0,
                                                                    conicity=(0.1, 0.15, 0.2, 0.22, 0.25))

    def groove(per_km, series):
        return [wheel.with_points(wheel.y, wheel.z - per_km * m["cumulative_distance_m"] / 1e3
                                  * np.exp(-(((wheel.y + 0.03) / 0.003) ** 2))) for m in series]

    profiles = {"global": groove(1e-7, g), "local-three": groove(2e-7, loc)}
    t = equal_distance_table(metrics_table({"global": g, "local-three": loc}), profiles, wheel,
                             initial_metrics=initial)
    assert sorted(set(t["distance_m"])) == pytest.approx([75e3, 150e3, 225e3, 300e3])
    for _, row in t.iterrows():
        km = row["distance_m"] / 1e3
        rate = 0.01 if row["strategy"] == "global" else 0.02
        assert row["Sd_m"] == pytest.approx((32.5 - rate * km) / 1e3, rel=1e-12)
        assert row["Sd_vs_reference_um"] == pytest.approx(-(rate - 0.01) * km * 1e3, abs=1e-6)
        # the groove depth differs by 1e-7 m per km at its centre (y = -30 mm)
        assert row["profile_vs_reference_max_um"] == pytest.approx((rate - 0.01) / 0.01 * 0.1 * km, abs=1e-3)
        if row["strategy"] == "local-three":
            assert row["profile_vs_reference_y_m"] == pytest.approx(-0.03, abs=1e-4)
    # a cascade shorter than the others bounds the comparison: nothing past local-three's 300 km
    assert t["distance_m"].max() == pytest.approx(300e3)


def test_rail_wear_per_iteration_from_wear_stats(tmp_path):
    import json

    paths = []
    for it, scale in enumerate((1.0, 2.0)):
        p = tmp_path / "global" / f"iter_{it:03d}" / "wear_stats.json"
        p.parent.mkdir(parents=True)
        p.write_text(json.dumps({"track_length_m": 20e3, "rail_volume_m3": {"left": scale * 4e-7, "right": 2e-7},
                                 "wheels": {"ws1_left": {"volume_m3": 3e-7}, "ws1_right": {"volume_m3": 1e-7}}}))
        paths.append(p)
    t = rail_wear_table(paths)
    assert list(t["iteration"]) == [0, 1]
    assert t["rail_left_area_per_pass_m2"].tolist() == pytest.approx([2e-11, 4e-11])
    assert t["wheel_volume_per_km_m3"].iloc[0] == pytest.approx(4e-7 / 20)
    assert t["rail_over_wheel_volume"].tolist() == pytest.approx([1.5, 2.5])


def test_stability_table_measures_ripples_balance_and_the_peaks_at_patch_count_changes():
    """Global: wear peak / mean 20 on every step, its peak 0.3 mm from a patch-count change on 3 of 4 steps, a
    ripple (index 1.3) at its last step, which the update judged unstable; local: peak / mean 5, never at a
    change, every step within the thresholds, its third step cut by max_step_growth."""
    g = _series(n=4)
    for k, m in enumerate(g):
        m.update(wear_peak_to_mean=20.0, peak_to_count_change_m=0.3e-3 if k != 1 else 4e-3, ripple_index=0.5,
                 area_balance=0.001 * (k + 1), worn_band_width_m=0.01 + 0.002 * k,
                 wear_rate_m2_per_m=(1.0 + k) * 1e-12, rolling_radius_difference_3mm_m=1e-3 + 1e-4 * k)
    g[3].update(ripple_index=1.3, status="unstable", reason="ripple: ...")
    loc = _series(n=4)
    for k, m in enumerate(loc):
        m.update(wear_peak_to_mean=5.0, peak_to_count_change_m=5e-3, ripple_index=0.2, area_balance=-0.002,
                 worn_band_width_m=0.02, wear_rate_m2_per_m=7e-12, step_limited=(k == 2))
    t = stability_table(metrics_table({"global": g, "local-three": loc})).set_index("strategy")
    gl, lo = t.loc["global"], t.loc["local-three"]
    assert gl["verdict"] == "unstable" and gl["unstable_at_iteration"] == 3 and gl["ripple_iteration"] == 3
    assert gl["max_ripple_index"] == pytest.approx(1.3) and gl["max_abs_area_balance"] == pytest.approx(0.004)
    assert gl["peaks_at_count_change"] == 3 and gl["peaks_measured"] == 4
    assert gl["worn_band_width_first_m"] == pytest.approx(0.01) and gl["worn_band_width_last_m"] == pytest.approx(0.016)
    assert gl["wear_rate_last_m2_per_m"] == pytest.approx(4e-12)
    assert gl["rolling_radius_difference_last_m"] == pytest.approx(1.3e-3)
    assert gl["wear_peak_to_mean_vs_global"] == pytest.approx(1.0)
    assert lo["verdict"] == "stable" and lo["max_ripple_index"] == pytest.approx(0.2)
    assert lo["max_abs_area_balance"] == pytest.approx(0.002) and lo["step_limited_iterations"] == "2"
    assert lo["peaks_at_count_change"] == 0 and lo["wear_peak_to_mean_vs_global"] == pytest.approx(0.25)

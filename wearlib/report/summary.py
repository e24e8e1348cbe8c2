"""Campaign summary: metrics of every iteration of every strategy, profile evolution, metrics against the
cumulative distance with the maintenance limits, the predicted distance to the first limit, and the timing
of each rule from Snakemake benchmark files.

Distance to a limit (:func:`distance_to_limit`): each limited quantity (Sd, Sh, qR, conicity) is a series
over the cumulative running distance, starting with the initial profile's value at distance 0 when given.
Where the series crosses the limit, the distance is interpolated linearly between the two simulated
iterations that bracket the crossing ("interpolated"). Where it does not, the answer is "not reached" within
the simulated distance, which the table gives: never an extrapolation beyond what was simulated. The first
limit of a strategy is the reached one with the smallest distance.

No Snakemake here: functions take data or paths and return tables/Figures, or write files atomically.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from wearlib._io import atomic_output
from wearlib.settings import UpdateSettings
from wearlib.report.style import KM, LIMIT_STYLE, MM, new_figure, save_figure, strategy_color, style_context

__all__ = [
    "METRIC_COLUMNS",
    "LIMITED",
    "group_metrics_paths",
    "load_metrics",
    "metrics_table",
    "distance_to_limit",
    "distance_to_limit_table",
    "profile_evolution_figure",
    "metrics_figure",
    "distance_to_limit_figure",
    "read_benchmark",
    "timing_table",
    "timings_figure",
    "disk_table",
    "stability_table",
    "equal_distance_table",
    "rail_wear_table",
    "write_table",
    "write_summary",
]

#: Columns of the summary metrics table (SI, as in metrics.json), after strategy and iteration.
METRIC_COLUMNS = (
    "status", "start_distance_m", "step_distance_m", "cumulative_distance_m", "scale", "max_depth_m",
    "max_depth_y_m", "step_zone", "step_distance_ratio", "step_jump", "worn_area_m2", "Sd_m", "Sh_m", "qR_m", "conicity_3mm", "conicity_distance_m",
    "contact_table_profile", "conicity_3mm_current",
    "max_curvature_per_m", "curvature_growth_per_m", "rms_change_m", "contact_point_jumps", "wear_peak_to_mean",
    "step_limited", "step_depth_m", "step_error", "worn_band_width_m", "wear_rate_m2_per_m", "area_balance", "ripple_index", "ripple_y_m",
    "peak_to_count_change_m", "contact_count_changes", "rolling_radius_difference_3mm_m",
    "limits_reached", "reason",
)

#: quantity -> (metrics key, limit field of update.limits, "min" if the quantity must stay above the limit,
#: factor to the unit shown)
LIMITED = {
    "Sd": ("Sd_m", "Sd_min", "min", MM),
    "Sh": ("Sh_m", "Sh_max", "max", MM),
    "qR": ("qR_m", "qR_min", "min", MM),
    "conicity": ("conicity_3mm", "conicity_max", "max", 1.0),
}
_ITER_RE = re.compile(r"^iter_(\d+)$")
_REAL_STEPS = ("continue", "last-iteration", "limit-reached", "max-distance", "no-dynamics")


# ----------------------------------------------------------------------------------------------- tables
def group_metrics_paths(paths: Iterable[str | os.PathLike[str]]) -> dict[str, list[Path]]:
    """Group ``.../{strategy}/iter_{NNN}/<file>`` paths by strategy, each list ordered by iteration."""
    groups: dict[str, list[tuple[int, Path]]] = {}
    for p in map(Path, paths):
        m = _ITER_RE.match(p.parent.name)
        if m is None:
            raise ValueError(f"{p}: expected a path .../<strategy>/iter_<NNN>/{p.name}")
        groups.setdefault(p.parent.parent.name, []).append((int(m.group(1)), p))
    return {s: [p for _, p in sorted(v)] for s, v in groups.items()}


def load_metrics(paths: Iterable[str | os.PathLike[str]]) -> dict[str, list[dict[str, Any]]]:
    """Read every metrics.json, grouped by strategy (from the path) and ordered by iteration."""
    from wearlib.update.metrics import read_metrics

    return {s: [read_metrics(p) for p in ps] for s, ps in group_metrics_paths(paths).items()}


def metrics_table(metrics_by_strategy: Mapping[str, Sequence[Mapping[str, Any]]]) -> pd.DataFrame:
    """One row per (strategy, iteration) with :data:`METRIC_COLUMNS` (missing values as NaN / empty)."""
    rows = []
    for strategy, series in metrics_by_strategy.items():
        for k, m in enumerate(series):
            row: dict[str, Any] = {"strategy": strategy, "iteration": int(m.get("iteration", k))}
            for col in METRIC_COLUMNS:
                v = m.get(col)
                if col == "limits_reached":
                    v = ";".join(v or [])
                row[col] = v
            rows.append(row)
    table = pd.DataFrame(rows, columns=["strategy", "iteration", *METRIC_COLUMNS])
    for col in METRIC_COLUMNS:
        if col not in ("status", "limits_reached", "reason", "contact_table_profile", "step_zone"):
            table[col] = pd.to_numeric(table[col], errors="coerce").astype(float)
    return table.sort_values(["strategy", "iteration"], kind="stable").reset_index(drop=True)


def _series(rows: pd.DataFrame, quantity: str, initial: Mapping[str, Any] | None) -> tuple[np.ndarray, np.ndarray]:
    """(distance, value) of a limited quantity over the real steps of one strategy's rows."""
    key = LIMITED[quantity][0]
    real = rows[rows["status"].isin(_REAL_STEPS)]
    if quantity == "conicity":  # the conicity describes the profile its contact table was built for
        dist = real["conicity_distance_m"].to_numpy(dtype=float)
        val = real[key].to_numpy(dtype=float)
        first = rows.iloc[:1]
        if len(first) and first["contact_table_profile"].iloc[0] == "new" and pd.notna(
                first["conicity_3mm_current"].iloc[0]):  # the initial profile's value, at the start
            dist = np.concatenate((first["start_distance_m"].to_numpy(dtype=float), dist))
            val = np.concatenate((first["conicity_3mm_current"].to_numpy(dtype=float), val))
    else:
        dist = real["cumulative_distance_m"].to_numpy(dtype=float)
        val = real[key].to_numpy(dtype=float)
    if initial is not None and initial.get(key) is not None and quantity != "conicity":
        dist = np.concatenate(([0.0], dist))
        val = np.concatenate(([float(initial[key])], val))
    ok = np.isfinite(dist) & np.isfinite(val)
    dist, val = dist[ok], val[ok]
    order = np.argsort(dist, kind="stable")
    return dist[order], val[order]


def distance_to_limit(rows: pd.DataFrame, update_settings: UpdateSettings | Mapping[str, Any] | None = None, *,
                      initial: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """Distance (m) at which each limited quantity of one strategy reaches its limit (module docstring).

    ``rows``: that strategy's rows of :func:`metrics_table`; ``initial``: metrics of the initial profile
    (``Sd_m``, ``Sh_m``, ``qR_m``) placed at distance 0. Returns one row per quantity: ``quantity``, ``limit``
    (SI), ``distance_m`` (NaN where not reached), ``method`` ("interpolated" or "not reached"),
    ``simulated_m`` (the distance the series covers: a limit not reached is not reached within it), ``n_points``.
    """
    lim = UpdateSettings.coerce(update_settings).limits
    limit_si = {"Sd": lim.Sd_min, "Sh": lim.Sh_max, "qR": lim.qR_min, "conicity": lim.conicity_max}
    out = []
    for quantity, (_key, _lk, sense, _f) in LIMITED.items():
        limit = limit_si[quantity]
        dist, val = _series(rows, quantity, initial)
        margin = (val - limit) if sense == "min" else (limit - val)  # > 0: within the limit
        result = {"quantity": quantity, "limit": limit, "distance_m": np.nan, "method": "not reached",
                  "simulated_m": float(dist[-1]) if dist.size else 0.0, "n_points": int(dist.size)}
        crossed = np.flatnonzero(margin <= 0)
        if crossed.size:
            k = int(crossed[0])
            if k == 0:
                result.update(distance_m=float(dist[0]), method="interpolated")
            else:  # linear between the two iterations that bracket the crossing
                f = margin[k - 1] / (margin[k - 1] - margin[k])
                result.update(distance_m=float(dist[k - 1] + f * (dist[k] - dist[k - 1])), method="interpolated")
        out.append(result)
    return pd.DataFrame(out)


def distance_to_limit_table(metrics_by_strategy: Mapping[str, Sequence[Mapping[str, Any]]] | pd.DataFrame,
                            update_settings: UpdateSettings | Mapping[str, Any] | None = None, *,
                            initial: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """:func:`distance_to_limit` for every strategy; ``first`` marks each strategy's first reached limit."""
    table = metrics_by_strategy if isinstance(metrics_by_strategy, pd.DataFrame) else metrics_table(
        metrics_by_strategy)
    parts = []
    for strategy, rows in table.groupby("strategy", sort=False):
        d = distance_to_limit(rows, update_settings, initial=initial)
        d.insert(0, "strategy", strategy)
        finite = d["distance_m"].notna()
        d["first"] = False
        if finite.any():
            d.loc[d.loc[finite, "distance_m"].idxmin(), "first"] = True
        parts.append(d)
    cols = ["strategy", "quantity", "limit", "distance_m", "method", "simulated_m", "n_points", "first"]
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=cols)


# ----------------------------------------------------------------------------------------------- figures
def _as_profile(p):
    if isinstance(p, (str, os.PathLike)):
        from wearlib.profiles import read_profile

        return read_profile(p)
    return p


def profile_evolution_figure(profiles_by_strategy: Mapping[str, Sequence[Any]], initial=None,
                             y_range: tuple[float, float] = (-0.050, 0.035)) -> Figure:
    """Per strategy (columns): the profiles of every iteration (zoom on flange and tread, mm) and the total
    depth removed since the initial profile (normal, mm) against y."""
    from wearlib.report.iteration import removed_normal_depth

    strategies = list(profiles_by_strategy)
    n = max(len(strategies), 1)
    with style_context():
        width = 3.6 * n + 1.0
        fig = new_figure(width, 7.0)
        axes = fig.subplots(2, n, squeeze=False, sharex=True)
        fig.subplots_adjust(left=0.75 / width, right=1 - 0.15 / width, bottom=0.08, top=0.95, wspace=0.3,
                            hspace=0.08)
        import matplotlib

        cmap = matplotlib.colormaps["viridis"]
        for j, strategy in enumerate(strategies):
            profiles = [_as_profile(p) for p in profiles_by_strategy[strategy]]
            base = _as_profile(initial) if initial is not None else (profiles[0] if profiles else None)
            top, bottom = axes[0, j], axes[1, j]
            series = ([("initial", base)] if initial is not None else []) + [
                (f"iter {k}", p) for k, p in enumerate(profiles)]
            for k, (label, p) in enumerate(series):
                c = cmap(k / max(len(series) - 1, 1))
                sel = (np.asarray(p.y) >= y_range[0]) & (np.asarray(p.y) <= y_range[1])
                top.plot(np.asarray(p.y)[sel] * MM, np.asarray(p.z)[sel] * MM, color=c, lw=0.9, label=label)
                if base is not None and p is not base:
                    bottom.plot(np.asarray(p.y) * MM, removed_normal_depth(base, p) * MM, color=c, lw=0.9,
                                label=label)
            top.set_title(strategy, color=strategy_color(strategy, strategies))
            top.set_ylabel("z (mm)")
            bottom.set_xlabel("y (mm)")
            bottom.set_ylabel("removed since initial (mm)")
            bottom.set_xlim(y_range[0] * MM, y_range[1] * MM)
            bottom.set_ylim(bottom=0)
            if len(series) <= 12:
                top.legend(loc="upper right", fontsize=6.5)
    return fig


def metrics_figure(table: pd.DataFrame, update_settings: UpdateSettings | Mapping[str, Any] | None = None, *,
                   initial: Mapping[str, Any] | None = None) -> Figure:
    """Sd, qR, Sh, conicity, max depth per step and peak wear rate against cumulative distance (km), one
    line per strategy, with the maintenance limits drawn."""
    lim = UpdateSettings.coerce(update_settings).limits
    panels = [
        ("Sd", "Sd_m", MM, "Sd (mm)", lim.Sd_min * MM),
        ("qR", "qR_m", MM, "qR (mm)", lim.qR_min * MM),
        ("Sh", "Sh_m", MM, "Sh (mm)", lim.Sh_max * MM),
        ("conicity", "conicity_3mm", 1.0, "equivalent conicity at 3 mm (-)", lim.conicity_max),
        ("max depth", "max_depth_m", MM, "max depth removed per step (mm)", None),
        ("rate", None, None, "peak wear rate (mm per 1000 km)", None),
    ]
    strategies = list(dict.fromkeys(table["strategy"]))
    with style_context():
        fig = new_figure(12.0, 7.5)
        axes = fig.subplots(2, 3).ravel()
        fig.subplots_adjust(left=0.06, right=0.98, bottom=0.08, top=0.95, wspace=0.3, hspace=0.32)
        for ax, (name, key, factor, label, limit) in zip(axes, panels):
            for s in strategies:
                every = table[table["strategy"] == s]
                rows = every[every["status"].isin(_REAL_STEPS)]
                if name == "rate":
                    step = rows["step_distance_m"].to_numpy(dtype=float)
                    with np.errstate(divide="ignore", invalid="ignore"):
                        y = np.where(step > 0, rows["max_depth_m"].to_numpy(dtype=float) / step, np.nan) * MM * 1e6
                    x = rows["cumulative_distance_m"].to_numpy(dtype=float)
                elif name in LIMITED:  # the same series the distance to the limit is computed on
                    x, y = _series(every, name, initial)
                    y = y * factor
                else:
                    x = rows["cumulative_distance_m"].to_numpy(dtype=float)
                    y = rows[key].to_numpy(dtype=float) * factor
                ax.plot(x * KM, y, "o-", ms=3, lw=1.0, color=strategy_color(s, strategies), label=s)
            if limit is not None:
                ax.axhline(limit, **LIMIT_STYLE, label="limit")
            ax.set_xlabel("cumulative distance (km)")
            ax.set_ylabel(label)
            ax.set_title(name)
        axes[0].legend(loc="best")
    return fig


def distance_to_limit_figure(limit_table: pd.DataFrame) -> Figure:
    """The distance at which each strategy reached its first limit (km), or the simulated distance if none."""
    with style_context():
        height = 0.5 * max(limit_table["strategy"].nunique(), 1) + 1.8
        fig = new_figure(8.0, height)
        ax = fig.subplots()
        fig.subplots_adjust(left=1.3 / 8.0, right=0.97, bottom=0.75 / height, top=1 - 0.4 / height)
        strategies = list(dict.fromkeys(limit_table["strategy"]))
        for k, s in enumerate(strategies):
            rows = limit_table[(limit_table["strategy"] == s) & limit_table["first"]]
            if len(rows) == 0:
                simulated = float(limit_table.loc[limit_table["strategy"] == s, "simulated_m"].max()) * KM
                ax.barh(k, simulated, color="none", edgecolor=strategy_color(s, strategies), lw=0.8, ls="--")
                ax.text(simulated, k, f"  no limit reached within {simulated:,.0f} km", va="center", fontsize=7.5)
                continue
            r = rows.iloc[0]
            km = float(r["distance_m"]) * KM
            ax.barh(k, km, color=strategy_color(s, strategies), edgecolor="k", lw=0.5)
            ax.text(km, k, f"  {r['quantity']} at {km:,.0f} km", va="center", fontsize=7.5)
        ax.set_yticks(range(len(strategies)), strategies)
        ax.invert_yaxis()
        ax.set_xlabel("running distance (km)")
        ax.set_title("first maintenance limit reached (interpolated between iterations; dashed: none reached)")
        span = limit_table["simulated_m"].max() if len(limit_table) else 0.0
        ax.set_xlim(0, 1.6 * float(span) * KM if span > 0 else 1.0)
    return fig


# ----------------------------------------------------------------------------------------------- timings
def read_benchmark(path: str | os.PathLike[str]) -> pd.DataFrame:
    """A Snakemake benchmark file (tab-separated, header ``s h:m:s max_rss ...``); a clear error if not."""
    p = Path(path)
    try:
        frame = pd.read_csv(p, sep="\t")
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise ValueError(f"{p}: not a readable Snakemake benchmark file ({exc})") from None
    if "s" not in frame.columns or len(frame) == 0:
        raise ValueError(f"{p}: expected a tab-separated header starting 's\\th:m:s\\tmax_rss' and >= 1 row; "
                         f"got columns {list(frame.columns)}")
    return frame


def timing_table(benchmarks: Mapping[str, Sequence[str | os.PathLike[str]]] | Sequence[str | os.PathLike[str]],
                 root: str | os.PathLike[str] | None = None) -> pd.DataFrame:
    """Wall time per rule: ``rule``, ``jobs``, ``total_s``, ``mean_s``, ``max_s``, ``max_rss_mb``.

    ``benchmarks`` maps rule -> files, or is a list of files whose rule is the first folder below ``root``
    (``<root>/<rule>/...tsv``, the workflow's layout) or, without ``root``, the file stem. Repeated
    measurements in one file (``benchmark: repeat(...)``) are averaged.
    """
    if isinstance(benchmarks, Mapping):
        groups = {str(r): list(map(Path, ps)) for r, ps in benchmarks.items()}
    else:
        groups = {}
        for p in map(Path, benchmarks):
            if root is not None:
                rel = p.resolve().relative_to(Path(root).resolve())
                rule = rel.parts[0] if len(rel.parts) > 1 else p.stem
            else:
                rule = p.stem
            groups.setdefault(rule, []).append(p)
    rows = []
    for rule, paths in groups.items():
        secs, rss = [], []
        for p in paths:
            b = read_benchmark(p)
            secs.append(float(pd.to_numeric(b["s"], errors="coerce").mean()))
            if "max_rss" in b.columns:
                r = pd.to_numeric(b["max_rss"], errors="coerce").max()
                rss.append(float(r) if pd.notna(r) else np.nan)
        s = np.array(secs)
        rows.append({"rule": rule, "jobs": len(paths), "total_s": float(np.nansum(s)), "mean_s": float(np.nanmean(s)),
                     "max_s": float(np.nanmax(s)),
                     "max_rss_mb": float(np.nanmax(rss)) if rss and np.isfinite(rss).any() else np.nan})
    table = pd.DataFrame(rows, columns=["rule", "jobs", "total_s", "mean_s", "max_s", "max_rss_mb"])
    return table.sort_values("total_s", ascending=False, kind="stable").reset_index(drop=True)


def timings_figure(table: pd.DataFrame) -> Figure:
    """Total wall time per rule (s), with the number of jobs and the mean per job."""
    with style_context():
        height = 0.4 * max(len(table), 1) + 1.6
        fig = new_figure(8.0, height)
        ax = fig.subplots()
        fig.subplots_adjust(left=1.5 / 8.0, right=0.97, bottom=0.75 / height, top=1 - 0.4 / height)
        k = np.arange(len(table))
        ax.barh(k, table["total_s"], color="#1f77b4")
        for i, r in table.iterrows():
            ax.text(r["total_s"], i, f"  {r['total_s']:.1f} s ({r['jobs']} jobs, {r['mean_s']:.1f} s each)",
                    va="center", fontsize=7.5)
        ax.set_yticks(k, table["rule"])
        ax.invert_yaxis()
        ax.set_xlabel("total wall time (s)")
        ax.set_title("time per rule (Snakemake benchmark files)")
        ax.margins(x=0.4)
    return fig


# ----------------------------------------------------------------------------------------------- writing
#: Columns of the strategies-at-equal-distance table (``equal_distance_table``).
EQUAL_DISTANCE_COLUMNS = (
    "distance_m", "strategy", "Sd_m", "Sh_m", "qR_m", "conicity_3mm", "Sd_vs_reference_um", "qR_vs_reference_um",
    "profile_vs_reference_max_um", "profile_vs_reference_y_m", "worn_area_m2",
)


def _worn_depth_series(profiles: Sequence[Any], distances: np.ndarray, initial, y: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray]:
    """(distances, vertical depth below the initial profile on ``y``) of one cascade, the initial at 0."""
    depth = [np.zeros_like(y)]
    for p in profiles:
        depth.append(initial.z_at(y) - _as_profile(p).z_at(y))
    return np.concatenate(([0.0], distances)), np.array(depth)


def equal_distance_table(table: pd.DataFrame, profiles_by_strategy: Mapping[str, Sequence[Any]] | None = None,
                         initial=None, *, reference: str = "global", n_points: int = 4,
                         initial_metrics: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """The strategies compared across their cascades at equal running distances: Sd, Sh, qR, conicity and
    the worn profile of each strategy interpolated (linearly in distance between the iterations that bracket
    the distance; never beyond a cascade's last step) at ``n_points`` distances up to the shortest cascade's
    distance, and their differences to the ``reference`` strategy in um (the worn profile: the largest
    vertical difference of the worn depths over the tread and flange, and where). ``profiles_by_strategy``:
    the worn profile of every iteration (files or Profiles), as ``group_metrics_paths`` groups them."""
    strategies = list(dict.fromkeys(table["strategy"]))
    finals = []
    for s in strategies:
        rows = table[(table["strategy"] == s) & table["status"].isin(_REAL_STEPS)]
        finals.append(float(rows["cumulative_distance_m"].max()) if len(rows) else 0.0)
    common = min(finals) if finals else 0.0
    if not common > 0.0:
        return pd.DataFrame(columns=list(EQUAL_DISTANCE_COLUMNS))
    distances = common * np.arange(1, n_points + 1) / n_points
    y = np.arange(-0.045, 0.040 + 1e-12, 1e-4)  # flange root to field-side tread (EN 13715 coordinates)
    values: dict[str, dict[str, np.ndarray]] = {}
    for s in strategies:
        every = table[table["strategy"] == s]
        out: dict[str, np.ndarray] = {}
        for q, (key, *_rest) in LIMITED.items():
            x, v = _series(every, q, initial_metrics)
            out[key] = np.interp(distances, x, v, left=np.nan, right=np.nan) if len(x) >= 2 else np.full(
                n_points, np.nan)
        real = every[every["status"].isin(_REAL_STEPS)]
        paths = (profiles_by_strategy or {}).get(s)
        if initial is not None and paths is not None and len(paths) >= len(every):
            keep = [paths[int(i)] for i in real["iteration"]]
            dx, depth = _worn_depth_series(keep, real["cumulative_distance_m"].to_numpy(dtype=float), initial, y)
            out["depth"] = np.array([[np.interp(d, dx, depth[:, j]) for j in range(y.size)] for d in distances])
        values[s] = out
    ref = values.get(reference)
    rows = []
    for k, d in enumerate(distances):
        for s in strategies:
            v = values[s]
            row: dict[str, Any] = {"distance_m": float(d), "strategy": s}
            for key in ("Sd_m", "Sh_m", "qR_m", "conicity_3mm"):
                row[key] = float(v[key][k])
            for key in ("Sd_m", "qR_m"):
                row[f"{key[:-2]}_vs_reference_um"] = (float(v[key][k] - ref[key][k]) * 1e6 if ref is not None
                                                      else math.nan)
            if "depth" in v:
                row["worn_area_m2"] = float(np.sum(v["depth"][k]) * 1e-4)
            if "depth" in v and ref is not None and "depth" in ref:
                diff = v["depth"][k] - ref["depth"][k]
                j = int(np.argmax(np.abs(diff)))
                row["profile_vs_reference_max_um"] = float(diff[j] * 1e6)
                row["profile_vs_reference_y_m"] = float(y[j])
            rows.append(row)
    return pd.DataFrame(rows, columns=list(EQUAL_DISTANCE_COLUMNS))


#: Columns of the wear-per-iteration table (``rail_wear_table``).
RAIL_WEAR_COLUMNS = ("strategy", "iteration", "rail_left_area_per_pass_m2", "rail_right_area_per_pass_m2",
                     "wheel_volume_per_km_m3", "rail_over_wheel_volume")


def rail_wear_table(wear_stats_paths: Iterable[str | os.PathLike[str]]) -> pd.DataFrame:
    """The rail wear of every iteration from its ``wear_stats.json``: each rail's worn cross-section per
    passage of the vehicle (the mission's rail volume over the track length, m^2), the wheels' volume per km
    of running (m^3) and the rail-to-wheel volume ratio (the Archard volume is split by wear.wheel_share)."""
    import json

    rows = []
    for strategy, paths in group_metrics_paths(wear_stats_paths).items():
        for p in paths:
            stats = json.loads(Path(p).read_text())
            length = float(stats["track_length_m"])
            rail = stats.get("rail_volume_m3", {})
            wheel = sum(float(w["volume_m3"]) for w in stats["wheels"].values())
            rail_total = sum(float(v) for v in rail.values())
            rows.append({"strategy": strategy, "iteration": int(_ITER_RE.match(Path(p).parent.name).group(1)),
                         "rail_left_area_per_pass_m2": float(rail.get("left", math.nan)) / length,
                         "rail_right_area_per_pass_m2": float(rail.get("right", math.nan)) / length,
                         "wheel_volume_per_km_m3": wheel / length * 1e3,
                         "rail_over_wheel_volume": rail_total / wheel if wheel > 0 else math.nan})
    return pd.DataFrame(rows, columns=list(RAIL_WEAR_COLUMNS))


#: Columns of the per-cascade stability table (``stability_table``).
STABILITY_COLUMNS = (
    "strategy", "verdict", "unstable_at_iteration", "reason", "steps", "cumulative_distance_m", "step_jumps",
    "step_jump_iterations", "step_zones", "max_wear_peak_to_mean", "max_curvature_per_m",
    "max_curvature_growth_per_m", "contact_point_jumps_first", "contact_point_jumps_last",
    "conicity_3mm_first", "conicity_3mm_last",
    "max_ripple_index", "ripple_iteration", "max_abs_area_balance", "step_limited_iterations",
    "worn_band_width_first_m", "worn_band_width_last_m", "wear_rate_first_m2_per_m", "wear_rate_last_m2_per_m",
    "rolling_radius_difference_first_m", "rolling_radius_difference_last_m", "mean_wear_peak_to_mean",
    "wear_peak_to_mean_vs_global", "peaks_at_count_change", "peaks_measured",
)
#: A wear peak "at" a patch-count change: within this distance (m) of the position where the count changes.
PEAK_AT_CHANGE = 1e-3


def _nanmean(values) -> float:
    v = np.asarray(values, dtype=float)
    return float(np.mean(v[np.isfinite(v)])) if np.any(np.isfinite(v)) else math.nan


def stability_table(table: pd.DataFrame) -> pd.DataFrame:
    """The verdict on each cascade's updated profiles, from its iterations (``metrics_table``): ``unstable``
    at the first iteration the update recorded as unstable (its reason: a refused step, a curvature spike, a
    failed simulation of the worn profile), else ``stable``; beside it what the verdict rests on, across the
    cascade: the step-distance jumps (update.stability.step_distance_jump) and the zones that sized the steps,
    the largest wear peak / mean and curvature, and the contact-point jumps and conicity at the first and the
    last computed step. Over every applied step (an unstable one included, it is where a threshold was crossed):
    the largest ripple index and where it first exceeds 1, the largest |area balance|, the steps cut by
    update.max_step_growth, the worn band width, wear rate (worn area per distance) and rolling radius
    difference at the first and the last step, and the paper's claim (section 3) that the global method's
    wear peaks at patch-count changes threaten stability, measured: the mean wear peak / mean over the steps,
    its ratio to the global cascade's, and how many steps' wear peak lies within ``PEAK_AT_CHANGE`` of a
    position where the patch count of the contact table changes (out of ``peaks_measured``)."""
    rows = []
    global_ptm = math.nan
    if "global" in set(table["strategy"]):
        g = table[(table["strategy"] == "global") & table["status"].isin(_REAL_STEPS + ("unstable",))
                  & (table["step_distance_m"] > 0)]
        global_ptm = _nanmean(g["wear_peak_to_mean"])
    for strategy in dict.fromkeys(table["strategy"]):
        every = table[table["strategy"] == strategy]
        steps = every[every["status"].isin(_REAL_STEPS)]
        applied = every[every["status"].isin(_REAL_STEPS + ("unstable",)) & (every["step_distance_m"] > 0)]
        bad = every[every["status"] == "unstable"]
        jumps = steps[steps["step_jump"] > 0]
        zones = [z for z in steps["step_zone"] if isinstance(z, str) and z]
        first = steps.iloc[0] if len(steps) else None
        last = steps.iloc[-1] if len(steps) else None

        def _max(col: str, rows: pd.DataFrame = steps) -> float:
            values = rows[col].to_numpy(dtype=float)
            return float(np.nanmax(values)) if np.any(np.isfinite(values)) else math.nan

        def _end(col: str, k: int) -> float:
            return float(applied[col].iloc[k]) if len(applied) else math.nan

        ripple = applied[applied["ripple_index"] > 1.0]
        ptm = _nanmean(applied["wear_peak_to_mean"])
        dist = applied["peak_to_count_change_m"].to_numpy(dtype=float)

        rows.append({
            "strategy": strategy,
            "verdict": "unstable" if len(bad) else "stable",
            "unstable_at_iteration": int(bad["iteration"].iloc[0]) if len(bad) else None,
            "reason": str(bad["reason"].iloc[0]) if len(bad) else "",
            "steps": int(len(steps)),
            "cumulative_distance_m": float(every["cumulative_distance_m"].max()) if len(every) else math.nan,
            "step_jumps": int(len(jumps)),
            "step_jump_iterations": ";".join(str(int(i)) for i in jumps["iteration"]),
            "step_zones": ";".join(f"{z}:{zones.count(z)}" for z in dict.fromkeys(zones)),
            "max_wear_peak_to_mean": _max("wear_peak_to_mean"),
            "max_curvature_per_m": _max("max_curvature_per_m"),
            "max_curvature_growth_per_m": _max("curvature_growth_per_m"),
            "contact_point_jumps_first": None if first is None else first["contact_point_jumps"],
            "contact_point_jumps_last": None if last is None else last["contact_point_jumps"],
            "conicity_3mm_first": None if first is None else first["conicity_3mm"],
            "conicity_3mm_last": None if last is None else last["conicity_3mm"],
            "max_ripple_index": _max("ripple_index", applied),
            "ripple_iteration": int(ripple["iteration"].iloc[0]) if len(ripple) else None,
            "max_abs_area_balance": _max("area_balance", applied.assign(area_balance=applied["area_balance"].abs())),
            "step_limited_iterations": ";".join(str(int(i)) for i in applied[applied["step_limited"] > 0]["iteration"]),
            "worn_band_width_first_m": _end("worn_band_width_m", 0),
            "worn_band_width_last_m": _end("worn_band_width_m", -1),
            "wear_rate_first_m2_per_m": _end("wear_rate_m2_per_m", 0),
            "wear_rate_last_m2_per_m": _end("wear_rate_m2_per_m", -1),
            "rolling_radius_difference_first_m": _end("rolling_radius_difference_3mm_m", 0),
            "rolling_radius_difference_last_m": _end("rolling_radius_difference_3mm_m", -1),
            "mean_wear_peak_to_mean": ptm,
            "wear_peak_to_mean_vs_global": ptm / global_ptm if global_ptm > 0 else math.nan,
            "peaks_at_count_change": int(np.sum(dist[np.isfinite(dist)] <= PEAK_AT_CHANGE)),
            "peaks_measured": int(np.sum(np.isfinite(dist))),
        })
    return pd.DataFrame(rows, columns=list(STABILITY_COLUMNS))


# -------------------------------------------------------------------------------------------------- disk
#: simulation.json statuses whose folder holds a simulation of the mission (carried and failed ones hold copies)
_SIMULATED = ("ok", "imported")


def _folder_bytes(folder: Path) -> int:
    return sum(f.stat().st_size for f in folder.rglob("*") if f.is_file())


def disk_table(iteration_dirs: Sequence[str | os.PathLike[str]],
               initial_dir: str | os.PathLike[str] | None = None) -> pd.DataFrame:
    """Disk used per results folder: ``folder``, ``strategy``, ``iteration``, ``simulation`` (the folder's
    simulation status, "" where it holds none), ``simulated_km`` (the mission distance where the folder holds
    a simulation of its own, else 0; with several load cases the mission's distance once, not per case), ``mb`` (every file below it, 10^6 bytes) and ``mb_per_simulated_km``
    (empty where nothing was simulated: a stopped iteration's copies) and a last row ``total``.

    ``iteration_dirs`` follow the layout ``.../{strategy}/iter_{NNN}``; the simulation of iteration 0 lives in
    ``initial_dir``, whose mission distance is taken from the iteration-0 metrics.
    """
    rows = []
    mission_km = np.nan
    for d in map(Path, iteration_dirs):
        metrics = json.loads((d / "metrics.json").read_text()) if (d / "metrics.json").is_file() else {}
        status_file = d / "simulation.json"
        status = json.loads(status_file.read_text()).get("status", "") if status_file.is_file() else ""
        km = float(metrics.get("mission_distance_m") or 0.0) * KM
        if np.isfinite(km) and km > 0 and not np.isfinite(mission_km):
            mission_km = km
        rows.append({"folder": f"{d.parent.name}/{d.name}", "strategy": d.parent.name,
                     "iteration": int(d.name.removeprefix("iter_")) if d.name.startswith("iter_") else -1,
                     "simulation": status, "simulated_km": km if status in _SIMULATED else 0.0,
                     "mb": _folder_bytes(d) / 1e6})
    if initial_dir is not None and Path(initial_dir).is_dir():
        d = Path(initial_dir)
        status_file = d / "simulation.json"
        status = json.loads(status_file.read_text()).get("status", "") if status_file.is_file() else ""
        rows.insert(0, {"folder": d.name, "strategy": "", "iteration": 0, "simulation": status,
                        "simulated_km": mission_km if status in _SIMULATED and np.isfinite(mission_km) else 0.0,
                        "mb": _folder_bytes(d) / 1e6})
    table = pd.DataFrame(rows, columns=["folder", "strategy", "iteration", "simulation", "simulated_km", "mb"])
    if len(table):
        table = pd.concat([table, pd.DataFrame([{"folder": "total", "strategy": "", "iteration": -1,
                                                  "simulation": "", "simulated_km": table["simulated_km"].sum(),
                                                  "mb": table["mb"].sum()}])], ignore_index=True)
    km = table["simulated_km"].to_numpy(dtype=float)
    table["mb_per_simulated_km"] = np.where(km > 0, table["mb"].to_numpy(dtype=float) / np.where(km > 0, km, 1.0),
                                            np.nan)
    return table


def write_table(table: pd.DataFrame, path: str | os.PathLike[str]) -> None:
    """Write a table as CSV atomically (floats with 10 significant digits: deterministic bytes)."""
    with atomic_output(path) as tmp:
        table.to_csv(tmp, index=False, float_format="%.10g", lineterminator="\n")


def write_summary(
    outputs: Mapping[str, str | os.PathLike[str]],
    *,
    metrics_paths: Sequence[str | os.PathLike[str]],
    profile_paths: Sequence[str | os.PathLike[str]] = (),
    initial_profile=None,
    benchmark_paths: Sequence[str | os.PathLike[str]] = (),
    benchmark_root: str | os.PathLike[str] | None = None,
    update_settings: UpdateSettings | Mapping[str, Any] | None = None,
    wear_stats_paths: Sequence[str | os.PathLike[str]] = (),
    initial_dir: str | os.PathLike[str] | None = None,
    dpi: int = 130,
) -> dict[str, Any]:
    """Build the whole summary and write the requested ``outputs`` (each optional), atomically:

    ``metrics`` (CSV), ``limits`` (distance_to_limit CSV), ``stability`` (the verdict per cascade, CSV),
    ``equal_distance`` (the strategies at equal distances, CSV), ``rail_wear`` (wheel and rail wear of every
    iteration from ``wear_stats_paths``, CSV),
    ``timings`` (CSV), ``disk`` (the disk used per iteration folder, :func:`disk_table`, CSV), ``evolution``,
    ``metrics_figure``, ``limits_figure``, ``timings_figure`` (PNG/SVG by suffix). ``profile_paths`` follow
    the layout ``.../{strategy}/iter_{NNN}/<file>`` (the worn profile of each iteration). Returns the tables.
    """
    by_strategy = load_metrics(metrics_paths)
    table = metrics_table(by_strategy)
    initial = _as_profile(initial_profile) if initial_profile is not None else None
    initial_metrics = None
    if initial is not None:
        from wearlib.update.metrics import flange_metrics_si

        initial_metrics = flange_metrics_si(initial)
    limits = distance_to_limit_table(table, update_settings, initial=initial_metrics)
    timings = timing_table(list(benchmark_paths), root=benchmark_root) if benchmark_paths else timing_table({})
    stability = stability_table(table)
    grouped = group_metrics_paths(profile_paths) if profile_paths else {}
    equal = equal_distance_table(table, {k: [str(p) for p in v] for k, v in grouped.items()}, initial,
                                 initial_metrics=initial_metrics)
    if "equal_distance" in outputs:
        write_table(equal, outputs["equal_distance"])
    rail = rail_wear_table(wear_stats_paths)
    if "rail_wear" in outputs:
        write_table(rail, outputs["rail_wear"])
    if "stability" in outputs:
        write_table(stability, outputs["stability"])
    if "metrics" in outputs:
        write_table(table, outputs["metrics"])
    if "limits" in outputs:
        write_table(limits, outputs["limits"])
    if "timings" in outputs:
        write_table(timings, outputs["timings"])
    disk = disk_table(sorted({Path(p).parent for p in metrics_paths}), initial_dir)
    if "disk" in outputs:
        write_table(disk, outputs["disk"])
    if "evolution" in outputs:
        fig = profile_evolution_figure({s: [str(p) for p in ps] for s, ps in grouped.items()}, initial=initial)
        save_figure(fig, [outputs["evolution"]], dpi=dpi)
    if "metrics_figure" in outputs:
        save_figure(metrics_figure(table, update_settings, initial=initial_metrics), [outputs["metrics_figure"]],
                    dpi=dpi)
    if "limits_figure" in outputs:
        save_figure(distance_to_limit_figure(limits), [outputs["limits_figure"]], dpi=dpi)
    if "timings_figure" in outputs:
        save_figure(timings_figure(timings), [outputs["timings_figure"]], dpi=dpi)
    return {"metrics": table, "limits": limits, "stability": stability, "equal_distance": equal,
            "rail_wear": rail, "timings": timings, "disk": disk}

"""Per-iteration report figure: profile overlay with flange and tread zooms, wear of the leading wheelset,
contact points against the wheelset shift, rolling radius difference, and the iteration's metrics.

Each panel is a function drawing on a given matplotlib Axes (``plot_*``), so the panels can be reused;
:func:`iteration_figure` composes them into one Figure and :func:`write_iteration_report` writes it (PNG and
SVG, atomically). Inputs are SI (profiles, wear grid/depth in m, a contact table as from
``wearlib.contact.geometry.contact_table``, a metrics dict as from ``wearlib.update.update_iteration``).
"""

from __future__ import annotations

import os
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from wearlib.settings import UpdateSettings
from wearlib.report.style import KM, MM, new_figure, save_figure, style_context

__all__ = [
    "removed_normal_depth",
    "plot_profile_overlay",
    "plot_wear_distribution",
    "plot_contact_points",
    "plot_rolling_radius_difference",
    "plot_metrics_table",
    "profile_overlay_figure",
    "iteration_figure",
    "write_iteration_report",
]

FLANGE_ZOOM = (-0.052, -0.024)  # m, profile y: flange face and root (the Sd and qR points)
TREAD_ZOOM = (-0.020, 0.035)  # m: the tread around the taping line


def removed_normal_depth(current, new) -> np.ndarray:
    """Depth (m) removed at each node of ``new``: its distance to the ``current`` curve, 0 where unchanged."""
    old = shapely.LineString(np.column_stack((current.y, current.z)))
    pts = shapely.points(np.column_stack((new.y, new.z)))
    d = shapely.distance(pts, old)
    same = np.asarray(new.z) == np.interp(new.y, current.y, current.z)
    return np.where(same, 0.0, d)


def _zoom_limits(ax: Axes, profiles, y_range) -> None:
    lo, hi = y_range
    zs = [np.asarray(p.z)[(np.asarray(p.y) >= lo) & (np.asarray(p.y) <= hi)] for p in profiles]
    zs = [z for z in zs if z.size]
    if not zs:
        return
    zmin = min(z.min() for z in zs) * MM
    zmax = max(z.max() for z in zs) * MM
    pad = 0.05 * max(zmax - zmin, 0.5)
    ax.set_xlim(lo * MM, hi * MM)
    ax.set_ylim(zmin - pad, zmax + pad)


def plot_profile_overlay(ax: Axes, current, new, *, y_range: tuple[float, float] | None = None,
                         title: str = "", legend: bool = True) -> None:
    """Current and new wheel profile (mm); ``y_range`` (m) zooms, with the removed depth exaggerated nowhere:
    what is drawn is the geometry itself."""
    ax.plot(np.asarray(current.y) * MM, np.asarray(current.z) * MM, color="0.35", lw=1.2, label="current")
    ax.plot(np.asarray(new.y) * MM, np.asarray(new.z) * MM, color="#d62728", lw=1.0, ls="-", label="new")
    if y_range is not None:
        _zoom_limits(ax, (current, new), y_range)
    ax.set_xlabel("y (mm, from the taping line, + field side)")
    ax.set_ylabel("z (mm, radius increase)")
    ax.set_title(title or "wheel profile")
    if legend:
        ax.legend(loc="best")


def plot_wear_distribution(ax: Axes, grid: np.ndarray, depth: Mapping[str, Any], *, wheelset: int = 1,
                           removed: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Mission wear depth (µm) of each wheel of ``wheelset`` against profile y (mm); ``removed`` = (y, depth)
    (m) of the applied step, on a second axis (mm)."""
    grid = np.asarray(grid, dtype=float)
    colors = {"left": "#1f77b4", "right": "#ff7f0e"}
    found = False
    for side in ("left", "right"):
        name = f"ws{wheelset}_{side}"
        if name in depth:
            ax.plot(grid * MM, np.asarray(depth[name], dtype=float) * 1e6, color=colors[side], lw=1.0,
                    label=f"{name} (mission)")
            found = True
    if not found:
        ax.text(0.5, 0.5, f"no wheels of wheelset {wheelset} in the wear table", transform=ax.transAxes,
                ha="center", va="center")
    worn = [np.asarray(depth[f"ws{wheelset}_{side}"], dtype=float) > 0 for side in ("left", "right")
            if f"ws{wheelset}_{side}" in depth]
    if worn and np.any(np.logical_or.reduce(worn)):
        idx = np.flatnonzero(np.logical_or.reduce(worn))
        ax.set_xlim((grid[idx[0]] - 0.008) * MM, (grid[idx[-1]] + 0.008) * MM)  # the worn width + 8 mm
    ax.set_xlabel("y (mm)")
    ax.set_ylabel("mission wear depth (µm)")
    ax.set_title(f"wear distribution, wheelset {wheelset}")
    handles, labels = ax.get_legend_handles_labels()
    if removed is not None:
        ax2 = ax.twinx()
        ax2.grid(False)
        ax2.plot(np.asarray(removed[0]) * MM, np.asarray(removed[1]) * MM, color="#d62728", lw=1.0, ls="--",
                 label="step removed (normal)")
        ax2.set_ylabel("removed in this step (mm)", color="#d62728")
        ax2.set_ylim(bottom=0)
        h2, l2 = ax2.get_legend_handles_labels()
        handles, labels = handles + h2, labels + l2
    if handles:
        ax.legend(handles, labels, loc="upper right")
    ax.set_ylim(bottom=0)


def plot_contact_points(ax: Axes, table) -> None:
    """Contact-point position on the wheel (mm) against the wheelset shift (mm), per side; the jumps of the
    touching point (``contact_point_jumps``) marked."""
    from wearlib.contact.geometry import contact_point_jumps

    colors = {"left": "#1f77b4", "right": "#ff7f0e"}
    for side in ("left", "right"):
        t = table[table["side"] == side]
        touch = t[t["gap"] <= 0.0]
        other = t[t["gap"] > 0.0]
        ax.plot(touch["shift"].to_numpy() * MM, touch["y_wheel"].to_numpy() * MM, ".", ms=2.0,
                color=colors[side], label=f"{side} wheel")
        if len(other):
            ax.plot(other["shift"].to_numpy() * MM, other["y_wheel"].to_numpy() * MM, ".", ms=1.0,
                    color=colors[side], alpha=0.3, label=f"{side}, second patch (gap > 0)")
    jumps = contact_point_jumps(table)
    for _, row in jumps.where.iterrows():
        ax.axvline(0.5 * (row["shift_before"] + row["shift_after"]) * MM, color="0.6", lw=0.6, ls=":")
    ax.set_xlabel("wheelset shift u (mm, + to the left)")
    ax.set_ylabel("contact point on the wheel y (mm)")
    ax.set_title(f"contact points of this iteration's profile ({jumps.count} jumps)")
    ax.legend(loc="best", markerscale=3)


def plot_rolling_radius_difference(ax: Axes, table, conicity: float | None = None) -> None:
    """Rolling radius difference r_left - r_right (mm) against shift (mm); the cone of the equivalent
    conicity (delta_r = 2 gamma_e u) for comparison when ``conicity`` is given."""
    from wearlib.contact.geometry import rolling_radius_difference

    rrd = rolling_radius_difference(table)
    u = rrd["shift"].to_numpy()
    ax.plot(u * MM, rrd["delta_r"].to_numpy() * MM, color="k", lw=1.0, label="r_left - r_right")
    if conicity is not None:
        ax.plot(u * MM, 2 * conicity * u * MM, color="#2ca02c", lw=0.8, ls="--",
                label=f"2 gamma_e u, gamma_e(3 mm) = {conicity:.3f}")
    ax.set_xlabel("wheelset shift u (mm)")
    ax.set_ylabel("rolling radius difference (mm)")
    ax.set_title("rolling radius difference")
    ax.legend(loc="best")


def _fmt(value: Any, factor: float = 1.0, digits: int = 3, unit: str = "") -> str:
    if value is None:
        return "-"
    if isinstance(value, (bool, int)):
        return str(value)
    if isinstance(value, float):
        return f"{value * factor:.{digits}f}{(' ' + unit) if unit else ''}"
    return str(value)


def metrics_rows(metrics: Mapping[str, Any], update_settings: UpdateSettings | Mapping[str, Any] | None = None
                 ) -> list[list[str]]:
    """The (quantity, value, limit) rows shown in the metrics panel."""
    lim = UpdateSettings.coerce(update_settings).limits
    m = metrics
    where = m.get("max_depth_y_m")
    return [
        ["status", str(m.get("status", "-")), ", ".join(m.get("limits_reached") or []) or ""],
        ["cumulative distance", _fmt(m.get("cumulative_distance_m"), KM, 1, "km"), ""],
        ["step distance", _fmt(m.get("step_distance_m"), KM, 1, "km"),
         f"scale {_fmt(m.get('scale'), 1, 2)}" + (", limited by max_step_growth" if m.get("step_limited") else "")],
        ["max depth (at y)", f"{_fmt(m.get('max_depth_m'), MM, 4, 'mm')} ({_fmt(where, MM, 2, 'mm')})",
         f"previous step's error {_fmt(m.get('step_error'), 100, 1, '%')}" if m.get("step_error") is not None
         else ""],
        ["worn area", _fmt(m.get("worn_area_m2"), 1e6, 4, "mm²"),
         f"balance {_fmt(m.get('area_balance'), 100, 2, '%')}; mission: band "
         f"{_fmt(m.get('worn_band_width_m'), MM, 1, 'mm')}, "
         f"{_fmt(m.get('wear_rate_m2_per_m'), 1e12, 2, 'mm²/1000 km')}"],
        ["Sd", _fmt(m.get("Sd_m"), MM, 3, "mm"), f">= {lim.Sd_min * MM:g} mm"],
        ["Sh", _fmt(m.get("Sh_m"), MM, 3, "mm"), f"<= {lim.Sh_max * MM:g} mm"],
        ["qR", _fmt(m.get("qR_m"), MM, 3, "mm"), f">= {lim.qR_min * MM:g} mm"],
        ["equivalent conicity (3 mm)", _fmt(m.get("conicity_3mm"), 1, 4),
         f"< {lim.conicity_max:g} ({m.get('contact_table_profile') or '-'} profile)"],
        ["max curvature", _fmt(m.get("max_curvature_per_m"), 1e-3, 4, "1/mm"),
         f"ripple index {_fmt(m.get('ripple_index'), 1, 2)} (patch semi-axis x curvature)"],
        ["curvature growth", _fmt(m.get("curvature_growth_per_m"), 1e-3, 4, "1/mm"), ""],
        ["RMS change", _fmt(m.get("rms_change_m"), 1e6, 2, "µm"), ""],
        ["contact-point jumps", _fmt(m.get("contact_point_jumps")),
         f"{m.get('contact_table_profile') or '-'} profile"],
        ["contact-point jumps, plotted", _fmt(m.get("contact_point_jumps_current")), "this iteration's profile"],
        ["wear peak / mean", _fmt(m.get("wear_peak_to_mean"), 1, 3),
         f"peak {_fmt(m.get('peak_to_count_change_m'), MM, 1, 'mm')} from a patch-count change"],
        ["rolling radius difference (3 mm)", _fmt(m.get("rolling_radius_difference_3mm_m"), MM, 3, "mm"),
         f"patch-count changes {_fmt(m.get('contact_count_changes'))}"],
    ]


def load_case_rows(load_cases: Sequence[Mapping[str, Any]] | None) -> list[list[str]]:
    """One (load case, weight and overrides, share of the worn area) row per load case of the mission wear; none
    for the default mission of one case without overrides."""
    rows: list[list[str]] = []
    cases = list(load_cases or ())
    if len(cases) == 1 and not cases[0].get("overrides"):
        return rows
    for case in cases:
        overrides = ", ".join(f"{k} = {v}" for k, v in (case.get("overrides") or {}).items())
        share = case.get("worn_area_share")
        rows.append([f"load case {case.get('name', '?')}",
                     f"weight {float(case.get('weight', float('nan'))):.4g}" + (f"; {overrides}" if overrides else ""),
                     "-" if share is None else f"{100.0 * float(share):.1f} % of the worn area"])
    return rows


def plot_metrics_table(ax: Axes, metrics: Mapping[str, Any],
                       update_settings: UpdateSettings | Mapping[str, Any] | None = None,
                       load_cases: Sequence[Mapping[str, Any]] | None = None) -> None:
    """The iteration's metrics as a table (mm, km), with the limits beside them and the status reason; then the
    mission's load cases (wear_stats.json ``load_cases``): weight, overrides and share of the worn area."""
    ax.axis("off")
    rows = metrics_rows(metrics, update_settings)
    n_metrics = len(rows)
    rows += load_case_rows(load_cases)
    table = ax.table(cellText=rows, colLabels=["quantity", "value", "limit / note"], loc="upper center",
                     cellLoc="left", colWidths=[0.3, 0.35, 0.35])
    table.auto_set_font_size(False)
    table.set_fontsize(7.5)
    table.scale(1.0, 1.15 * (n_metrics + 1) / (len(rows) + 1))  # the load cases' rows fit in the same height
    status = str(metrics.get("status", ""))
    colour = {"continue": "#dff0d8", "last-iteration": "#d9edf7", "limit-reached": "#fcf8e3", "max-distance": "#fcf8e3",
              "no-dynamics": "#fcf8e3", "unstable": "#f2dede", "stopped": "#eeeeee"}.get(status, "white")
    table[1, 1].set_facecolor(colour)
    reason = str(metrics.get("reason") or "")
    if reason:
        ax.text(0.0, 0.0, "\n".join(textwrap.wrap(reason, 110)), transform=ax.transAxes, fontsize=7.5,
                va="top", ha="left")
    ax.set_title(f"iteration {metrics.get('iteration', '?')}: metrics")


def profile_overlay_figure(current, new) -> Figure:
    """The profile overlay alone: whole profile, flange zoom, tread zoom."""
    with style_context():
        fig = new_figure(12.0, 4.0)
        axes = fig.subplots(1, 3)
        fig.subplots_adjust(left=0.06, right=0.98, bottom=0.14, top=0.9, wspace=0.28)
        plot_profile_overlay(axes[0], current, new, title="wheel profile")
        plot_profile_overlay(axes[1], current, new, y_range=FLANGE_ZOOM, title="flange (zoom)", legend=False)
        plot_profile_overlay(axes[2], current, new, y_range=TREAD_ZOOM, title="tread (zoom)", legend=False)
    return fig


def iteration_figure(*, current, new, wear_grid: np.ndarray, wear_depth: Mapping[str, Any], contact_table,
                     metrics: Mapping[str, Any], update_settings: UpdateSettings | Mapping[str, Any] | None = None,
                     title: str = "", load_cases: Sequence[Mapping[str, Any]] | None = None) -> Figure:
    """The whole per-iteration report as one Figure (3 x 3 panels + the metrics table)."""
    with style_context():
        fig = new_figure(13.0, 12.0)
        grid = fig.add_gridspec(3, 3, height_ratios=[1.0, 1.0, 1.15], left=0.06, right=0.95, bottom=0.02,
                                top=0.95, hspace=0.3, wspace=0.45)
        a = [fig.add_subplot(grid[0, k]) for k in range(3)]
        plot_profile_overlay(a[0], current, new, title="wheel profile")
        plot_profile_overlay(a[1], current, new, y_range=FLANGE_ZOOM, title="flange (zoom)", legend=False)
        plot_profile_overlay(a[2], current, new, y_range=TREAD_ZOOM, title="tread (zoom)", legend=False)
        b = [fig.add_subplot(grid[1, k]) for k in range(3)]
        removed = (np.asarray(new.y), removed_normal_depth(current, new))
        plot_wear_distribution(b[0], wear_grid, wear_depth, wheelset=1, removed=removed)
        plot_contact_points(b[1], contact_table)
        # the contact table drawn here is the current profile's: label it with that profile's conicity
        plot_rolling_radius_difference(b[2], contact_table,
                                       metrics.get("conicity_3mm_current", metrics.get("conicity_3mm")))
        plot_metrics_table(fig.add_subplot(grid[2, :]), metrics, update_settings, load_cases)
        if title:
            fig.suptitle(title)
    return fig


def write_iteration_report(paths: str | os.PathLike[str] | list[str | os.PathLike[str]], *, dpi: int = 130,
                           **inputs: Any) -> list[Path]:
    """Build :func:`iteration_figure` from ``inputs`` and write it to ``paths`` (e.g. [png, svg]) atomically."""
    fig = iteration_figure(**inputs)
    return save_figure(fig, paths, dpi=dpi)

"""One cascade iteration's update: the function the workflow's ``update`` script calls.

``update_iteration`` chains: choose the driving wheel's wear -> smooth it (ISO Gaussian, arc length) -> size
the step on the smoothed distribution inside the worn zone -> remove it along the normal -> metrics and
status. ``pass_through`` is what a stopped cascade does instead. Neither raises on a physically invalid
result: an invalid profile is reported in the metrics with status ``unstable`` and the profile is copied.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from wearlib.update.config import validate_update_config
from wearlib.update.metrics import (
    count_contact_jumps,
    curvature_growth,
    decide_status,
    flange_metrics_si,
    is_stopped,
    profile_curvature,
    wear_peak_to_mean,
)
from wearlib.update.profile_update import arc_length, inward_normal, remove_wear
from wearlib.update.smoothing import smooth_distribution, worn_area
from wearlib.update.step import select_wheel_wear, step_scale

__all__ = ["grid_arc_length", "update_iteration", "pass_through", "conicity_metrics", "stability_metrics"]

_CONICITY_AMPLITUDE = 0.003  # EN 15302 equivalent conicity at 3 mm amplitude (DESIGN.md 4.2)


def grid_arc_length(profile, grid: np.ndarray) -> np.ndarray:
    """Arc length (m) of the profile at the lateral positions ``grid`` (linear beyond the profile's ends)."""
    y, z = np.asarray(profile.y, dtype=float), np.asarray(profile.z, dtype=float)
    s = arc_length(y, z)
    out = np.interp(grid, y, s)
    out = np.where(grid < y[0], s[0] + (grid - y[0]), out)
    return np.where(grid > y[-1], s[-1] + (grid - y[-1]), out)


def conicity_metrics(contact_table) -> dict[str, Any]:
    """Equivalent conicity at 3 mm and the number of contact-point jumps of a contact table (None if absent).

    A table whose shifts do not cover +-3 mm gives ``conicity_3mm = None`` and says why in ``conicity_note``.
    """
    if contact_table is None:
        return {"conicity_3mm": None, "contact_point_jumps": None, "conicity_note": "no contact table given"}
    from wearlib.contact.geometry import ContactGeometryError, equivalent_conicity

    note = ""
    try:
        con: float | None = float(equivalent_conicity(contact_table, amplitude=_CONICITY_AMPLITUDE))
    except ContactGeometryError as exc:
        con, note = None, str(exc)
    if con is not None and not np.isfinite(con):
        con, note = None, "equivalent conicity is not finite"
    return {"conicity_3mm": con, "contact_point_jumps": count_contact_jumps(contact_table), "conicity_note": note}


def _zone(y: np.ndarray, si: Mapping[str, float]) -> np.ndarray:
    return (y >= si["flange_back_limit"]) & (y <= si["field_side_limit"])


def stability_metrics(new, current, config: Mapping[str, Any] | None = None, contact_table=None) -> dict[str, Any]:
    """The profile-side stability metrics of ``new`` against ``current`` as a JSON-able dict (SI keys):
    Sd, Sh, qR, max curvature and curvature growth in the worn zone, RMS change, and, with a contact table
    (of ``new``), the equivalent conicity at 3 mm and the contact-point jumps. ``update_iteration`` adds the
    wear, step and status entries."""
    out = _profile_metrics(new, current, validate_update_config(config)["si"])
    if contact_table is not None:
        out.update(conicity_metrics(contact_table))
    return out


def _profile_metrics(new, current, si: Mapping[str, float]) -> dict[str, Any]:
    """Flange metrics, curvature and RMS change of ``new`` against ``current`` (same lateral grid)."""
    y = np.asarray(new.y, dtype=float)
    z_new = np.asarray(new.z, dtype=float)
    z_old = np.asarray(current.z, dtype=float)
    out: dict[str, Any] = {"flange_metrics_error": None}
    try:
        out.update(flange_metrics_si(new))
    except ValueError as exc:  # ProfileError: e.g. no flange face at 10 mm above the taping line any more
        out.update(Sd_m=None, Sh_m=None, qR_m=None, flange_metrics_error=str(exc))
    zone = _zone(y, si)
    k_new = profile_curvature(y, z_new)
    k_old = profile_curvature(y, z_old)
    i = int(np.argmax(np.where(zone, np.abs(k_new), -1.0)))
    out["max_curvature_per_m"] = float(abs(k_new[i]))
    out["max_curvature_y_m"] = float(y[i])
    if y.shape == np.asarray(current.y).shape and np.array_equal(y, current.y):
        out["curvature_growth_per_m"], out["curvature_growth_y_m"] = curvature_growth(y, k_new, k_old, zone)
        # RMS of the normal distance between the profiles over the worn zone, weighted by arc length:
        # normal distance = vertical change x |cos(slope)| = dz x |n_z|
        nz = np.abs(inward_normal(y, z_old)[:, 1])
        s = arc_length(y, z_old)
        w = np.zeros_like(s)
        w[:-1] += 0.5 * np.diff(s)
        w[1:] += 0.5 * np.diff(s)
        w = np.where(zone, w, 0.0)
        out["rms_change_m"] = float(np.sqrt(np.dot(w, ((z_new - z_old) * nz) ** 2) / w.sum())) if w.sum() > 0 else 0.0
    else:
        out["curvature_growth_per_m"] = None
        out["curvature_growth_y_m"] = None
        out["rms_change_m"] = None
    return out


def update_iteration(
    profile,
    wear_grid: np.ndarray,
    wear_depth: Mapping[str, Any],
    mission_distance: float,
    *,
    iteration: int,
    max_iterations: int,
    config: Mapping[str, Any] | None = None,
    previous_metrics: Mapping[str, Any] | None = None,
    contact_table=None,
    contact_table_profile: str = "current",
    new_contact_table: Callable[[Any], Any] | None = None,
) -> tuple[Any, dict[str, Any]]:
    """Update the wheel ``profile`` with one iteration's mission wear; return (new profile, metrics dict).

    ``wear_grid`` (m) and ``wear_depth`` (wheel name -> depth in m over the mission, e.g. ``WearResult.grid``
    and ``WearResult.depth``); ``mission_distance`` (m) the distance the mission covers; ``iteration`` counted
    from 0, the last being ``max_iterations - 1``; ``previous_metrics`` the metrics of the previous iteration
    (None for iteration 0): its cumulative distance is carried on, and if it says the cascade stopped this
    call is :func:`pass_through`. ``contact_table`` (optional) gives the equivalent conicity and contact-point
    jumps; ``contact_table_profile`` records which profile it describes ("current" or "new").
    ``new_contact_table`` (optional): a function building the contact table of a profile with the campaign's
    geometry settings; given, the conicity and jumps are those of the *new* profile (at the cumulative
    distance), and the current table's values are kept as ``conicity_3mm_current`` /
    ``contact_point_jumps_current``. A new profile the contact geometry rejects makes the step unstable.
    Invalid results are recorded (status ``unstable``), never raised; bad inputs raise ``ValueError``.
    """
    cfg = validate_update_config(config)
    si = cfg["si"]
    if iteration < 0 or max_iterations < 1 or iteration >= max_iterations:
        raise ValueError(f"iteration = {iteration} with max_iterations = {max_iterations}: expected 0 <= "
                         "iteration < max_iterations")
    if contact_table_profile not in ("current", "new"):
        raise ValueError(f"contact_table_profile = {contact_table_profile!r}: expected 'current' or 'new'")
    if not np.isfinite(mission_distance) or mission_distance <= 0:
        raise ValueError(f"mission distance = {mission_distance!r} m: expected a positive distance (the length "
                         "of the simulated mission, e.g. wear_stats.json track_length_m)")
    if getattr(profile, "kind", None) != "wheel":
        raise ValueError(f"update_iteration: expected a wheel Profile, got {profile!r}")
    if previous_metrics is not None and previous_metrics.get("iteration") not in (None, iteration - 1):
        raise ValueError(f"previous_metrics are of iteration {previous_metrics.get('iteration')}, expected "
                         f"{iteration - 1} for iteration {iteration}")
    if is_stopped(previous_metrics):
        return pass_through(profile, previous_metrics, iteration)
    cumulative_before = float(previous_metrics["cumulative_distance_m"]) if previous_metrics else 0.0

    grid = np.asarray(wear_grid, dtype=float)
    raw, columns = select_wheel_wear(wear_depth, cfg["wheel"])
    if grid.ndim != 1 or grid.shape != raw.shape:
        raise ValueError(f"wear grid shape {grid.shape} does not match the depth columns' shape {raw.shape}")
    if grid.size < 3 or not np.all(np.diff(grid) > 0):
        raise ValueError("wear grid must hold >= 3 strictly increasing lateral positions (m)")

    s_grid = grid_arc_length(profile, grid)
    # smooth inside the worn zone only: the conservative filter keeps the zone's worn area in the zone, so
    # nothing leaks onto the protected flange back / field side (wear outside the zone is dropped, recorded)
    in_zone = _zone(grid, si)
    if np.count_nonzero(in_zone) < 3:
        raise ValueError(f"the wear grid {grid[0] * 1e3:.2f} ... {grid[-1] * 1e3:.2f} mm has fewer than 3 points "
                         "between update.flange_back_limit_mm and update.field_side_limit_mm")
    smoothed = np.zeros_like(raw)
    smoothed[in_zone] = smooth_distribution(s_grid[in_zone], raw[in_zone], si["smoothing_cutoff"])
    sized_on = smoothed
    zone_area = worn_area(s_grid[in_zone], raw[in_zone])

    metrics: dict[str, Any] = {
        "iteration": int(iteration),
        "max_iterations": int(max_iterations),
        "wheel": cfg["wheel"],
        "wheel_columns": columns,
        "step_control": cfg["step_control"],
        "smoothing_cutoff_m": si["smoothing_cutoff"],
        "mission_distance_m": float(mission_distance),
        "mission_max_depth_m": float(raw.max()),
        "mission_max_depth_y_m": float(grid[int(np.argmax(raw))]),
        "mission_worn_area_m2": worn_area(s_grid, raw),
        "wear_peak_to_mean": wear_peak_to_mean(raw),
        "wear_peak_to_mean_smoothed": wear_peak_to_mean(sized_on),
        "contact_table_profile": contact_table_profile if contact_table is not None else None,
        # the distance at which the contact table's profile ran: before this step for the current profile
        "start_distance_m": cumulative_before,
        "conicity_distance_m": (cumulative_before if contact_table_profile == "current" else None),
        "unstable_at_y_m": None,
        "attempted_step_distance_m": None,
    }
    area_raw = metrics["mission_worn_area_m2"]
    metrics["smoothing_area_change"] = (
        worn_area(s_grid[in_zone], smoothed[in_zone]) / zone_area - 1.0 if zone_area > 0 else 0.0)
    metrics["mission_area_outside_zone_m2"] = max(area_raw - zone_area, 0.0)
    metrics.update(conicity_metrics(contact_table))
    metrics["conicity_3mm_current"] = metrics["conicity_3mm"] if contact_table_profile == "current" else None
    metrics["contact_point_jumps_current"] = (
        metrics["contact_point_jumps"] if contact_table_profile == "current" else None)

    try:
        step = step_scale(float(sized_on.max()), float(mission_distance), cfg, cumulative_before)
    except ValueError as exc:  # no wear to size a max-depth step on
        return _refused(profile, metrics, cumulative_before, f"no step: {exc}", si, iteration, max_iterations, cfg)

    applied = smoothed * step.scale
    upd = remove_wear(profile, grid, applied, flange_back_limit=si["flange_back_limit"],
                      field_side_limit=si["field_side_limit"],
                      profile_smoothing_cutoff=si["profile_smoothing_cutoff"] if cfg["smooth_profile"] else 0.0)
    applied_zone = np.where(in_zone, applied, 0.0)
    k = int(np.argmax(applied_zone))
    metrics.update({
        "scale": step.scale,
        "step_distance_m": step.step_distance,
        "cumulative_distance_m": step.cumulative_distance,
        "max_depth_m": float(applied_zone[k]),
        "max_depth_y_m": float(grid[k]),
        "worn_area_m2": worn_area(s_grid, applied_zone),
        "masked_area_m2": step.scale * metrics["mission_area_outside_zone_m2"],
        "valid": bool(upd.valid),
        "reason": upd.reason,
    })
    if contact_table_profile == "new" and contact_table is not None:
        metrics["conicity_distance_m"] = step.cumulative_distance
    if not upd.valid:  # the step is not applied: the profile and the distance stay where they were
        metrics.update({"unstable_at_y_m": upd.where, "attempted_step_distance_m": step.step_distance,
                        "step_distance_m": 0.0, "cumulative_distance_m": cumulative_before})
        return _finish(profile, profile, metrics, si, iteration, max_iterations, cfg)
    if new_contact_table is not None:
        try:
            table_new = new_contact_table(upd.profile)
        except ValueError as exc:  # ContactGeometryError / ProfileError on the worn profile
            metrics.update(valid=False, reason=f"the contact geometry of the new profile failed: {exc}")
            return _finish(upd.profile, profile, metrics, si, iteration, max_iterations, cfg)
        metrics.update(conicity_metrics(table_new))
        metrics.update(contact_table_profile="new", conicity_distance_m=step.cumulative_distance)
    return _finish(upd.profile, profile, metrics, si, iteration, max_iterations, cfg)


def _refused(profile, metrics, cumulative_before, reason, si, iteration, max_iterations, cfg):
    metrics.update({
        "scale": 0.0, "step_distance_m": 0.0, "cumulative_distance_m": cumulative_before,
        "max_depth_m": 0.0, "max_depth_y_m": None, "worn_area_m2": 0.0, "masked_area_m2": 0.0,
        "valid": False, "reason": reason,
    })
    return _finish(profile, profile, metrics, si, iteration, max_iterations, cfg)


def _finish(new, current, metrics, si, iteration, max_iterations, cfg):
    metrics.update(_profile_metrics(new, current, si))
    status, reason, reached = decide_status(metrics, cfg, iteration, max_iterations)
    metrics["status"] = status
    metrics["reason"] = reason if status != "continue" else metrics.get("reason", "")
    metrics["limits_reached"] = reached
    metrics["stopped_at_iteration"] = iteration if status in ("unstable", "limit-reached") else None
    return new, metrics


def pass_through(profile, previous_metrics: Mapping[str, Any], iteration: int) -> tuple[Any, dict[str, Any]]:
    """The update of an iteration after the cascade stopped: the profile unchanged, metrics ``stopped``.

    The profile metrics (Sd, Sh, qR, conicity, ...) and cumulative distance are carried over from
    ``previous_metrics``; the step is zero; ``stopped_at_iteration`` and the reason name the original stop.
    """
    if previous_metrics is None or previous_metrics.get("status") not in ("limit-reached", "unstable", "stopped"):
        raise ValueError(f"pass_through: previous status {previous_metrics and previous_metrics.get('status')!r} "
                         "is not a stop")
    m = dict(previous_metrics)
    first = m.get("stopped_at_iteration")
    first = int(first) if first is not None else int(m.get("iteration", iteration - 1))
    original = m.get("stop_reason") or m.get("reason", "")
    m.update({
        "iteration": int(iteration),
        "status": "stopped",
        "stopped_at_iteration": first,
        "stop_reason": original,
        "reason": f"cascade stopped at iteration {first}: {original}",
        "scale": 0.0,
        "step_distance_m": 0.0,
        "max_depth_m": 0.0,
        "worn_area_m2": 0.0,
        "rms_change_m": 0.0,
        "curvature_growth_per_m": 0.0,
        "limits_reached": list(m.get("limits_reached") or []),
    })
    return profile, m

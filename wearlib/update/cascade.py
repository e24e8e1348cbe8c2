"""One cascade iteration's update, and the cascade's decisions: what an iteration computes, carries or stops.

``update_iteration`` chains: choose the driving wheel's wear -> smooth it (ISO Gaussian, arc length) -> size the
step on the smoothed distribution inside the worn zone -> remove it along the normal -> build the new profile's
contact table (the next iteration runs with it) -> metrics and status. ``pass_through`` is what a stopped
cascade does instead, ``failed_simulation_update`` what an iteration does whose simulation failed physically.
None of them raises on a physically invalid result: an invalid profile is reported in the metrics with status
``unstable`` and the profile is kept.

``iteration_action`` is the one place that decides, from the previous iteration's metrics and this iteration's
simulation status, whether a step computes, carries the previous results forward (the cascade stopped), or
records a failed simulation.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from wearlib._io import write_json_atomic
from wearlib.settings import UpdateSettings
from wearlib.update.carry import pass_through_record
from wearlib.update.metrics import (
    CURVATURE_WINDOW,
    STOP_HERE,
    IterationMetrics,
    area_balance,
    count_change_positions,
    count_contact_jumps,
    curvature_growth,
    decide_status,
    flange_metrics_si,
    is_stopped,
    patch_cover,
    profile_curvature,
    ripple_index,
    wear_peak_to_mean,
    worn_band_width,
)
from wearlib.update.profile_update import arc_length, inward_normal, remove_wear
from wearlib.update.smoothing import smooth_distribution, worn_area
from wearlib.update.step import adaptive_depth, select_wheel_wear, step_error, step_scale

__all__ = [
    "COMPUTE",
    "CARRY_STOPPED",
    "CARRY_FAILED",
    "SIMULATION_STATUSES",
    "SimulationStatus",
    "UpdateResult",
    "conicity_metrics",
    "driving_patches",
    "failed_simulation_update",
    "grid_arc_length",
    "iteration_action",
    "pass_through",
    "read_simulation_status",
    "stability_metrics",
    "update_iteration",
    "write_simulation_status",
]

_CONICITY_AMPLITUDE = 0.003  # EN 15302 equivalent conicity at 3 mm amplitude

#: What an iteration's contact table, simulation, wear and update do (``iteration_action``).
COMPUTE, CARRY_STOPPED, CARRY_FAILED = "compute", "carry-stopped", "carry-failed"
#: ``simulation.json`` statuses: simulated, imported from a contacts file (``simulation.source``), carried
#: forward after a stop, failed physically.
SIMULATION_STATUSES = ("ok", "imported", "carried", "failed")


# --------------------------------------------------------------------------------------------- decisions
@dataclass(frozen=True)
class SimulationStatus:
    """Outcome of one iteration's simulation (``simulation.json``): ``ok``, ``imported`` (iteration 0's
    contacts read from the file ``simulation.source`` names; the reason names it), ``carried`` (the cascade
    stopped before; the previous files were copied) or ``failed`` (a physical failure with this profile: the message,
    and where: time, position, wheelset and side)."""

    status: str
    reason: str = ""
    t_s: float | None = None
    s_m: float | None = None
    wheelset: int | None = None
    side: str | None = None

    def __post_init__(self) -> None:
        if self.status not in SIMULATION_STATUSES:
            raise ValueError(f"simulation status {self.status!r}: expected one of {list(SIMULATION_STATUSES)}")


def write_simulation_status(status: SimulationStatus, path: str | os.PathLike[str]) -> None:
    """Write ``simulation.json`` atomically."""
    write_json_atomic(path, {k: v for k, v in status.__dict__.items()})


def read_simulation_status(path: str | os.PathLike[str]) -> SimulationStatus:
    """Read a ``simulation.json``; a clear error names the file when it is not one."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
        return SimulationStatus(**data)
    except (OSError, json.JSONDecodeError, TypeError, ValueError) as exc:
        raise ValueError(f"{p}: not a wearlib simulation status file: {exc}") from None


def iteration_action(previous: IterationMetrics | None, simulation: SimulationStatus | None = None) -> str:
    """What this iteration does: ``COMPUTE``; ``CARRY_STOPPED`` when the cascade stopped before (the previous
    iteration's files are copied, the profile passes through); ``CARRY_FAILED`` when this iteration's
    simulation failed physically (the wear is carried, the update marks the cascade unstable)."""
    if is_stopped(previous):
        return CARRY_STOPPED
    if simulation is not None and simulation.status == "failed":
        return CARRY_FAILED
    return COMPUTE


# ----------------------------------------------------------------------------------------------- metrics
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
    from wearlib.contact.geometry import ContactGeometryError, equivalent_conicity, rolling_radius_difference

    note = ""
    try:
        con: float | None = float(equivalent_conicity(contact_table, amplitude=_CONICITY_AMPLITUDE))
    except ContactGeometryError as exc:
        con, note = None, str(exc)
    if con is not None and not np.isfinite(con):
        con, note = None, "equivalent conicity is not finite"
    rr = rolling_radius_difference(contact_table)
    dr = (float(np.interp(_CONICITY_AMPLITUDE, rr["shift"].to_numpy(), rr["delta_r"].to_numpy()))
          if len(rr) and rr["shift"].min() <= _CONICITY_AMPLITUDE <= rr["shift"].max() else None)
    return {"conicity_3mm": con, "contact_point_jumps": count_contact_jumps(contact_table), "conicity_note": note,
            "contact_count_changes": int(count_change_positions(contact_table).size),
            "rolling_radius_difference_3mm_m": dr}


def driving_patches(contacts, columns) -> tuple[np.ndarray, np.ndarray]:
    """Lateral positions on the wheel and lateral semi-axes (m) of the mission's contact patches on the wheels
    whose wear drives the update (``columns`` such as ``ws1_left``), from a contacts table (wheelset, side,
    y_wheel, b columns, e.g. contacts.parquet); empty arrays for None."""
    if contacts is None:
        return np.zeros(0), np.zeros(0)
    missing = [c for c in ("wheelset", "side", "y_wheel", "b") if c not in contacts]
    if missing:
        raise ValueError(f"contacts table lacks the columns {missing} (expected a wearlib contacts file)")
    keep = np.zeros(len(contacts), dtype=bool)
    ws = np.asarray(contacts["wheelset"])
    side = np.asarray(contacts["side"]).astype(str)
    for c in columns:
        head, _, sd = c.partition("_")
        keep |= (ws == int(head[2:])) & (side == sd)
    return (np.asarray(contacts["y_wheel"], dtype=float)[keep], np.asarray(contacts["b"], dtype=float)[keep])


def _zone(y: np.ndarray, settings: UpdateSettings) -> np.ndarray:
    return (y >= settings.flange_back_limit) & (y <= settings.field_side_limit)


def stability_metrics(new, current, settings: UpdateSettings | Mapping[str, Any] | None = None,
                      contact_table=None) -> dict[str, Any]:
    """The profile-side stability metrics of ``new`` against ``current`` (SI keys): Sd, Sh, qR, max curvature
    and curvature growth in the worn zone, RMS change, and, with a contact table (of ``new``), the equivalent
    conicity at 3 mm and the contact-point jumps. ``update_iteration`` adds the wear, step and status."""
    out = _profile_metrics(new, current, UpdateSettings.coerce(settings))
    if contact_table is not None:
        out.update(conicity_metrics(contact_table))
    return out


def _profile_metrics(new, current, settings: UpdateSettings, patches=None) -> dict[str, Any]:
    """Flange metrics, curvature and RMS change of ``new`` against ``current`` (same lateral grid); with
    ``patches`` (positions, lateral semi-axes of the mission's patches) the ripple index of ``new``."""
    y = np.asarray(new.y, dtype=float)
    z_new = np.asarray(new.z, dtype=float)
    z_old = np.asarray(current.z, dtype=float)
    out: dict[str, Any] = {"flange_metrics_error": None}
    try:
        out.update(flange_metrics_si(new))
    except ValueError as exc:  # ProfileError: e.g. no flange face at 10 mm above the taping line any more
        out.update(Sd_m=None, Sh_m=None, qR_m=None, flange_metrics_error=str(exc))
    zone = _zone(y, settings)
    k_new = profile_curvature(y, z_new)
    k_old = profile_curvature(y, z_old)
    i = int(np.argmax(np.where(zone, np.abs(k_new), -1.0)))
    out["max_curvature_per_m"] = float(abs(k_new[i]))
    out["max_curvature_y_m"] = float(y[i])
    if patches is not None and patches[0].size:
        cover = patch_cover(y, *patches, reach=CURVATURE_WINDOW)  # the patches centred within 0.5 mm
        out["ripple_index"], out["ripple_y_m"] = ripple_index(y, k_new, zone, cover)
        out["patch_semi_axis_max_m"] = float(np.max(patches[1]))
    if y.shape == np.asarray(current.y).shape and np.array_equal(y, current.y):
        out["curvature_growth_per_m"], out["curvature_growth_y_m"] = curvature_growth(y, k_new, k_old, zone)
        out["rms_change_m"] = _rms_normal_change(y, z_old, z_new, zone)
    else:
        out["curvature_growth_per_m"] = None
        out["curvature_growth_y_m"] = None
        out["rms_change_m"] = None
    return out


def _rms_normal_change(y: np.ndarray, z_old: np.ndarray, z_new: np.ndarray, zone: np.ndarray) -> float:
    """RMS of the normal distance between two profiles over the worn zone, weighted by arc length (normal
    distance = vertical change x |n_z|)."""
    nz = np.abs(inward_normal(y, z_old)[:, 1])
    s = arc_length(y, z_old)
    w = np.zeros_like(s)
    w[:-1] += 0.5 * np.diff(s)
    w[1:] += 0.5 * np.diff(s)
    w = np.where(zone, w, 0.0)
    return float(np.sqrt(np.dot(w, ((z_new - z_old) * nz) ** 2) / w.sum())) if w.sum() > 0 else 0.0


# ------------------------------------------------------------------------------------------------ update
@dataclass(frozen=True)
class UpdateResult:
    """One iteration's update: the profile the next iteration runs with, its contact table (None where it
    could not be built) and the iteration's metrics."""

    profile: Any
    metrics: IterationMetrics
    contact_table: Any = None


def _check_update_inputs(profile, mission_distance: float, iteration: int, max_iterations: int,
                         previous: IterationMetrics | None) -> None:
    if iteration < 0 or max_iterations < 1 or iteration >= max_iterations:
        raise ValueError(f"iteration = {iteration} with max_iterations = {max_iterations}: expected 0 <= "
                         "iteration < max_iterations")
    if not np.isfinite(mission_distance) or mission_distance <= 0:
        raise ValueError(f"mission distance = {mission_distance!r} m: expected a positive distance (the length "
                         "of the simulated mission, e.g. wear_stats.json track_length_m)")
    if getattr(profile, "kind", None) != "wheel":
        raise ValueError(f"update_iteration: expected a wheel Profile, got {profile!r}")
    if previous is not None and previous.iteration != iteration - 1:
        raise ValueError(f"previous metrics are of iteration {previous.iteration}, expected {iteration - 1} for "
                         f"iteration {iteration}")


def _driving_wear(wear_grid, wear_depth, settings: UpdateSettings) -> tuple[np.ndarray, np.ndarray, list[str]]:
    grid = np.asarray(wear_grid, dtype=float)
    raw, columns = select_wheel_wear(wear_depth, settings.wheel)
    if grid.ndim != 1 or grid.shape != raw.shape:
        raise ValueError(f"wear grid shape {grid.shape} does not match the depth columns' shape {raw.shape}")
    if grid.size < 3 or not np.all(np.diff(grid) > 0):
        raise ValueError("wear grid must hold >= 3 strictly increasing lateral positions (m)")
    if np.count_nonzero(_zone(grid, settings)) < 3:
        raise ValueError(f"the wear grid {grid[0] * 1e3:.2f} ... {grid[-1] * 1e3:.2f} mm has fewer than 3 points "
                         "between update.flange_back_limit_mm and update.field_side_limit_mm")
    return grid, raw, columns


def _mission_metrics(grid, raw, smoothed, s_grid, in_zone, columns, mission_distance, settings,
                     contact_table=None) -> dict[str, Any]:
    zone_area = worn_area(s_grid[in_zone], raw[in_zone])
    area_raw = worn_area(s_grid, raw)
    peak_y = float(grid[int(np.argmax(raw))])
    changes = count_change_positions(contact_table) if contact_table is not None else np.zeros(0)
    return {
        "worn_band_width_m": worn_band_width(s_grid, raw),
        "wear_rate_m2_per_m": area_raw / float(mission_distance),
        "peak_to_count_change_m": float(np.min(np.abs(changes - peak_y))) if changes.size else None,
        "wheel": settings.wheel,
        "wheel_columns": tuple(columns),
        "step_control": settings.step_control,
        "smoothing_cutoff_m": settings.smoothing_cutoff,
        "mission_distance_m": float(mission_distance),
        "mission_max_depth_m": float(raw.max()),
        "mission_max_depth_y_m": float(grid[int(np.argmax(raw))]),
        "mission_worn_area_m2": area_raw,
        "wear_peak_to_mean": wear_peak_to_mean(raw),
        "wear_peak_to_mean_smoothed": wear_peak_to_mean(smoothed),
        "smoothing_area_change": (worn_area(s_grid[in_zone], smoothed[in_zone]) / zone_area - 1.0
                                  if zone_area > 0 else 0.0),
        "mission_area_outside_zone_m2": max(area_raw - zone_area, 0.0),
    }


def update_iteration(
    profile,
    wear_grid: np.ndarray,
    wear_depth: Mapping[str, Any],
    mission_distance: float,
    *,
    iteration: int,
    max_iterations: int,
    settings: UpdateSettings | Mapping[str, Any] | None = None,
    previous_metrics: IterationMetrics | None = None,
    contact_table=None,
    new_contact_table: Callable[[Any], Any] | None = None,
    no_next_simulation: str = "",
    contacts=None,
    previous_wear_depth: Mapping[str, Any] | None = None,
) -> UpdateResult:
    """Update the wheel ``profile`` with one iteration's mission wear.

    ``wear_grid`` (m) and ``wear_depth`` (wheel name -> depth in m over the mission, e.g. ``WearResult.grid``
    and ``.depth``); ``mission_distance`` (m) the distance the mission covers; ``iteration`` counted from 0, the
    last being ``max_iterations - 1``; ``previous_metrics`` those of the previous iteration (None for iteration
    0): its cumulative distance is carried on, and if the cascade stopped this call is :func:`pass_through`.
    ``contact_table``: the current profile's table (its conicity and jumps are kept as ``*_current``).
    ``new_contact_table``: builds the contact table of a profile with the campaign's geometry; given, the
    conicity and jumps are those of the *new* profile and its table is returned for the next iteration. A new
    profile the contact geometry rejects makes the step unstable. ``no_next_simulation``: why the next
    iteration cannot be simulated (e.g. iteration 0 ran on imported contacts); a valid step that would continue
    then stops the cascade with status ``no-dynamics`` and this reason. ``contacts``: the mission's contacts
    table (wheelset, side, y_wheel, b; e.g. contacts.parquet): with it the ripple index of the new profile is
    measured against the patches of the driving wheels. ``previous_wear_depth``: the previous iteration's
    mission wear on the same grid (as ``wear_depth``), which the ``adaptive`` step control needs from iteration 1
    on: the change of the wear rate over the previous step sizes this one (wearlib.update.step). Invalid results
    are recorded (status ``unstable``), never raised; bad inputs raise ``ValueError``.
    """
    cfg = UpdateSettings.coerce(settings)
    _check_update_inputs(profile, mission_distance, iteration, max_iterations, previous_metrics)
    if is_stopped(previous_metrics):
        return pass_through(profile, previous_metrics, iteration, contact_table)
    before = previous_metrics.cumulative_distance_m if previous_metrics else 0.0
    grid, raw, columns = _driving_wear(wear_grid, wear_depth, cfg)
    s_grid = grid_arc_length(profile, grid)
    # smooth inside the worn zone only: the conservative filter keeps the zone's worn area in the zone, so
    # nothing leaks onto the protected flange back / field side (wear outside the zone is dropped, recorded)
    in_zone = _zone(grid, cfg)
    smoothed = np.zeros_like(raw)
    smoothed[in_zone] = smooth_distribution(s_grid[in_zone], raw[in_zone], cfg.smoothing_cutoff)
    m: dict[str, Any] = _mission_metrics(grid, raw, smoothed, s_grid, in_zone, columns, mission_distance, cfg,
                                         contact_table)
    patches = driving_patches(contacts, columns) if contacts is not None else None
    current = conicity_metrics(contact_table)
    m.update(start_distance_m=before, cumulative_distance_m=before,
             conicity_3mm_current=current["conicity_3mm"], contact_point_jumps_current=current["contact_point_jumps"])
    previous_step = (previous_metrics.step_distance_m if previous_metrics is not None and previous_metrics.valid
                     else None)
    depth, error = None, None
    if smoothed.max() > 0:  # (no wear: refused below, as in every mode that sizes on the depth)
        depth, error = _adaptive_step(cfg, smoothed, mission_distance, grid, s_grid, in_zone, previous_metrics,
                                      previous_wear_depth, wear_grid)
    m.update(step_error=error)
    try:
        step = step_scale(float(smoothed.max()), float(mission_distance), cfg, before, previous_step, depth)
    except ValueError as exc:  # no wear to size a max-depth step on
        m.update(valid=False, reason=f"no step: {exc}")
        return _finish(profile, profile, m, cfg, iteration, max_iterations, contact_table)
    applied = smoothed * step.scale
    upd = remove_wear(profile, grid, applied, flange_back_limit=cfg.flange_back_limit,
                      field_side_limit=cfg.field_side_limit,
                      profile_smoothing_cutoff=cfg.profile_smoothing_cutoff if cfg.smooth_profile else 0.0)
    applied_zone = np.where(in_zone, applied, 0.0)
    k = int(np.argmax(applied_zone))
    m.update(_step_continuity(step.step_distance, float(grid[k]), previous_metrics, cfg))
    m.update(scale=step.scale, step_distance_m=step.step_distance, cumulative_distance_m=step.cumulative_distance,
             max_depth_m=float(applied_zone[k]), max_depth_y_m=float(grid[k]),
             worn_area_m2=worn_area(s_grid, applied_zone),
             masked_area_m2=step.scale * m["mission_area_outside_zone_m2"], valid=bool(upd.valid), reason=upd.reason,
             step_limited=step.limited, step_depth_m=depth if depth is not None else (
                 cfg.max_depth_per_step if cfg.step_control == "max-depth" else None))
    if not upd.valid:  # the step is not applied: the profile and the distance stay where they were
        m.update(unstable_at_y_m=upd.where, attempted_step_distance_m=step.step_distance, step_distance_m=0.0,
                 cumulative_distance_m=before)
        return _finish(profile, profile, m, cfg, iteration, max_iterations, contact_table)
    m["area_balance"] = _area_balance(profile, upd.profile, m["worn_area_m2"])
    if new_contact_table is None:
        return _finish(upd.profile, profile, m, cfg, iteration, max_iterations, None,
                       no_next_simulation=no_next_simulation, patches=patches)
    try:
        table_new = new_contact_table(upd.profile)
    except ValueError as exc:  # ContactGeometryError / ProfileError on the worn profile: the step is refused
        m.update(valid=False, reason=f"the contact geometry of the new profile failed: {exc}",
                 attempted_step_distance_m=step.step_distance, step_distance_m=0.0, cumulative_distance_m=before)
        return _finish(profile, profile, m, cfg, iteration, max_iterations, contact_table)
    return _finish(upd.profile, profile, m, cfg, iteration, max_iterations, table_new, new_table=True,
                   no_next_simulation=no_next_simulation, patches=patches)


def _adaptive_step(cfg: UpdateSettings, smoothed: np.ndarray, mission_distance: float, grid, s_grid, in_zone,
                   previous_metrics: IterationMetrics | None, previous_wear_depth, wear_grid
                   ) -> tuple[float | None, float | None]:
    """(depth, step_error) of an ``adaptive`` step (None, None in the other modes): the first step's depth, or
    the one the previous step's error estimate gives (the previous mission wear smoothed as this one, on this
    profile's arc length: the profiles differ by one step's wear)."""
    if cfg.step_control != "adaptive":
        return None, None
    if previous_metrics is None or previous_metrics.max_depth_m is None or previous_metrics.max_depth_m <= 0:
        return adaptive_depth(cfg), None
    if previous_wear_depth is None:
        raise ValueError("update.step_control = adaptive needs the previous iteration's mission wear "
                         "(previous_wear_depth) from iteration 1 on: it sizes the step on the rate's change")
    _, prev_raw, _ = _driving_wear(wear_grid, previous_wear_depth, cfg)
    prev = np.zeros_like(prev_raw)
    prev[in_zone] = smooth_distribution(s_grid[in_zone], prev_raw[in_zone], cfg.smoothing_cutoff)
    error = step_error(smoothed / float(mission_distance), prev / float(previous_metrics.mission_distance_m))
    return adaptive_depth(cfg, previous_metrics.max_depth_m, error), error


def _area_balance(current, new, applied_area: float) -> float | None:
    """:func:`wearlib.update.metrics.area_balance` of the step from ``current`` to ``new``."""
    y = np.asarray(current.y, dtype=float)
    return area_balance(y, np.asarray(current.z, dtype=float), new.z_at(y), applied_area)


def _step_continuity(step_distance: float, y_deepest: float, previous: IterationMetrics | None,
                     cfg: UpdateSettings) -> dict[str, Any]:
    """Zone of the deepest point that sized the step (flange towards the flange from
    wearlib.contacts.FLANGE_SIDE_Y, else tread) and the ratio to the previous step's distance, flagged beyond
    update.stability.step_distance_jump either way."""
    from wearlib.contacts import FLANGE_SIDE_Y

    out: dict[str, Any] = {"step_zone": "flange" if y_deepest < FLANGE_SIDE_Y else "tread"}
    if previous is not None and previous.valid and previous.step_distance_m > 0.0 and step_distance > 0.0:
        ratio = step_distance / previous.step_distance_m
        limit = cfg.stability.step_distance_jump
        out.update(step_distance_ratio=ratio, step_jump=bool(ratio > limit or ratio < 1.0 / limit))
    return out


def _finish(new, current, m: dict[str, Any], cfg: UpdateSettings, iteration: int, max_iterations: int,
            table, new_table: bool = False, no_next_simulation: str = "", patches=None) -> UpdateResult:
    """Add the profile and contact-geometry metrics of ``new``, decide the status, build the record."""
    m.update(_profile_metrics(new, current, cfg, patches))
    if new_table:
        m.update(conicity_metrics(table))
        m.update(contact_table_profile="new", conicity_distance_m=m["cumulative_distance_m"])
    elif table is not None:  # the current profile's table (the profile did not change)
        m.update(conicity_metrics(table))
        m.update(contact_table_profile="current", conicity_distance_m=m["start_distance_m"])
    status, reason, reached = decide_status(m, cfg, iteration, max_iterations, no_next_simulation)
    m.update(status=status, reason=reason if status != "continue" else m.get("reason", ""),
             limits_reached=tuple(reached),
             stopped_at_iteration=iteration if status in STOP_HERE else None)
    metrics = IterationMetrics(iteration=int(iteration), max_iterations=int(max_iterations), **m)
    return UpdateResult(profile=new, metrics=metrics, contact_table=table)


def pass_through(profile, previous_metrics: IterationMetrics, iteration: int, contact_table=None) -> UpdateResult:
    """The update of an iteration after the cascade stopped: the profile (and its contact table) unchanged,
    metrics ``stopped``, the profile metrics and cumulative distance carried over from ``previous_metrics``,
    the step zero; ``stopped_at_iteration`` and the reason name the original stop."""
    if previous_metrics is None or not previous_metrics.stopped:
        status = None if previous_metrics is None else previous_metrics.status
        raise ValueError(f"pass_through: previous status {status!r} is not a stop")
    metrics = IterationMetrics.from_dict(pass_through_record(previous_metrics.to_dict(), iteration))
    return UpdateResult(profile=profile, metrics=metrics, contact_table=contact_table)


def failed_simulation_update(profile, previous_metrics: IterationMetrics | None, reason: str, *, iteration: int,
                             max_iterations: int, settings: UpdateSettings | Mapping[str, Any] | None = None,
                             contact_table=None) -> UpdateResult:
    """The update of an iteration whose simulation failed physically: no step, the profile unchanged, the
    cascade ``unstable`` with the simulation's message (the metrics of the unchanged profile recorded)."""
    cfg = UpdateSettings.coerce(settings)
    if is_stopped(previous_metrics):
        raise ValueError("failed_simulation_update: the cascade stopped before; a stopped cascade does not "
                         "simulate")
    before = previous_metrics.cumulative_distance_m if previous_metrics else 0.0
    m: dict[str, Any] = {"valid": False, "reason": f"simulation failed with this profile: {reason}",
                         "start_distance_m": before, "cumulative_distance_m": before, "simulation_failed": True}
    return _finish(profile, profile, m, cfg, iteration, max_iterations, contact_table)

"""Stability metrics of one cascade iteration, the stop decision, and ``metrics.json`` I/O.

Every value is SI and its key names its unit (``_m``, ``_m2``, ``_per_m``); the figures convert to mm/km.
Status, in order of precedence:

- ``unstable``: the update was refused (fold, self-intersection, a profile the Profile class or the contact
  geometry rejects, no wear to size the step on), the flange metrics cannot be measured on the new profile,
  or its curvature spikes (maximum curvature in the worn zone above ``stability.max_curvature_per_mm``, or a
  curvature growth in one step above ``curvature_jump_per_mm``: see :func:`curvature_growth`);
- ``limit-reached``: a maintenance limit is reached (Sd <= Sd_min, Sh >= Sh_max, qR <= qR_min,
  conicity >= conicity_max); ``limits_reached`` lists which;
- ``last-iteration``: the iteration is the last of the static DAG (iterations are 0 ... max_iterations - 1);
- ``continue``.

After ``unstable`` or ``limit-reached`` the cascade stops: later iterations call :func:`pass_through`, which
copies the profile and records ``stopped`` (with the iteration and reason of the stop).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from wearlib._io import write_json_atomic

__all__ = [
    "STATUSES",
    "STOPPING_STATUSES",
    "profile_curvature",
    "wear_peak_to_mean",
    "curvature_growth",
    "CURVATURE_WINDOW",
    "count_contact_jumps",
    "flange_metrics_si",
    "decide_status",
    "is_stopped",
    "write_metrics",
    "read_metrics",
]

STATUSES = ("continue", "limit-reached", "unstable", "last-iteration", "stopped")
#: Statuses after which the next iterations pass the profile through.
STOPPING_STATUSES = ("limit-reached", "unstable", "stopped")
_PEAK_SUPPORT = 1e-3  # the worn width for the peak-to-mean ratio: where depth > 0.1 % of its maximum
#: half-width (m) of the neighbourhood of the previous profile a new curvature is compared with
CURVATURE_WINDOW = 0.5e-3
_JUMP_THRESHOLD = 1e-3  # a contact-point jump: the wheel contact point moves > 1 mm between adjacent shifts


def profile_curvature(y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Signed curvature (1/m) of the polyline (y, z) at its nodes, > 0 where the wheel is convex.

    Parametric second-order finite differences over arc length s: kappa = y_s z_ss - z_s y_ss, with the
    sign chosen so that a bump (the flange tip) is positive; exact for a circle up to O(h^2).
    """
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    s = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))))
    ys = np.gradient(y, s)
    zs = np.gradient(z, s)
    yss = np.gradient(ys, s)
    zss = np.gradient(zs, s)
    # curvature of a parametric curve: (x' y'' - y' x'') / (x'^2 + y'^2)^1.5; convex (material below) > 0
    return -(ys * zss - zs * yss) / np.power(ys * ys + zs * zs, 1.5)


def curvature_growth(y: np.ndarray, k_new: np.ndarray, k_old: np.ndarray, zone: np.ndarray,
                     window: float = CURVATURE_WINDOW) -> tuple[float, float]:
    """Largest growth of |curvature| in one step, and where (m): max over the zone of
    |k_new(y)| - max |k_old| within +-``window`` of y, clipped at 0.

    Comparing with a neighbourhood rather than the same y keeps the (real) curvature discontinuities of a
    profile made of sections (S1002's arc-to-line joins) from counting as spikes when wear moves them by a
    fraction of a millimetre; a new sharp ridge or groove still counts in full.
    """
    a_old = np.abs(k_old)
    lo = np.searchsorted(y, y - window, side="left")
    hi = np.searchsorted(y, y + window, side="right")
    best, where = 0.0, float(y[0])
    for i in np.flatnonzero(zone):
        g = abs(k_new[i]) - float(a_old[lo[i] : hi[i]].max())
        if g > best:
            best, where = float(g), float(y[i])
    return best, where


def wear_peak_to_mean(depth: np.ndarray) -> float | None:
    """Maximum over mean of a wear distribution, the mean taken over its worn width (depth > 0.1 % of max).

    1 for a uniform band, 4/pi = 1.27 for a semi-ellipse; ``None`` for no wear at all.
    """
    d = np.asarray(depth, dtype=float)
    peak = float(d.max(initial=0.0))
    if peak <= 0:
        return None
    worn = d > _PEAK_SUPPORT * peak
    return peak / float(d[worn].mean())


def count_contact_jumps(table, threshold: float = _JUMP_THRESHOLD) -> int:
    """Number of jumps (> ``threshold``, m, between neighbouring shifts) of the touching contact point on
    the wheel in a contact table, both wheels: ``wearlib.contact.geometry.contact_point_jumps``."""
    from wearlib.contact.geometry import contact_point_jumps

    return int(contact_point_jumps(table, threshold=threshold).count)


def flange_metrics_si(profile) -> dict[str, float]:
    """Sd, Sh, qR (m) of a wheel profile through ``wearlib.profiles.flange_metrics``."""
    from wearlib.profiles import flange_metrics

    fm = flange_metrics(profile)
    return {"Sd_m": float(fm.Sd), "Sh_m": float(fm.Sh), "qR_m": float(fm.qR)}


def decide_status(
    metrics: Mapping[str, Any], config: Mapping[str, Any], iteration: int, max_iterations: int
) -> tuple[str, str, list[str]]:
    """(status, reason, limits_reached) from the metrics of an update and a validated update config."""
    si = config["si"]
    if not metrics.get("valid", True):
        return "unstable", str(metrics.get("reason") or "the update was refused"), []
    if metrics.get("flange_metrics_error"):
        return "unstable", f"the flange metrics cannot be measured: {metrics['flange_metrics_error']}", []
    kmax = metrics.get("max_curvature_per_m")
    if kmax is not None and kmax > si["max_curvature"]:
        return (
            "unstable",
            f"curvature spike: {kmax / 1e3:.3f} 1/mm at y = {metrics['max_curvature_y_m'] * 1e3:.2f} mm exceeds "
            f"stability.max_curvature_per_mm = {si['max_curvature'] / 1e3:g}",
            [],
        )
    kjump = metrics.get("curvature_growth_per_m")
    if kjump is not None and kjump > si["curvature_jump"]:
        return (
            "unstable",
            f"curvature spike: the curvature grew by {kjump / 1e3:.3f} 1/mm in one step at y = "
            f"{metrics['curvature_growth_y_m'] * 1e3:.2f} mm, above stability.curvature_jump_per_mm = "
            f"{si['curvature_jump'] / 1e3:g}",
            [],
        )
    reached = []
    checks = (
        ("Sd", "Sd_m", lambda v: v <= si["Sd_min"], f"Sd <= {si['Sd_min'] * 1e3:g} mm", 1e3, "mm"),
        ("Sh", "Sh_m", lambda v: v >= si["Sh_max"], f"Sh >= {si['Sh_max'] * 1e3:g} mm", 1e3, "mm"),
        ("qR", "qR_m", lambda v: v <= si["qR_min"], f"qR <= {si['qR_min'] * 1e3:g} mm", 1e3, "mm"),
        ("conicity", "conicity_3mm", lambda v: v >= si["conicity_max"], f"conicity >= {si['conicity_max']:g}",
         1.0, ""),
    )
    texts = []
    for name, key, hit, text, factor, unit in checks:
        value = metrics.get(key)
        if value is not None and hit(value):
            reached.append(name)
            texts.append(f"{name} = {value * factor:.3f}{(' ' + unit) if unit else ''} ({text})")
    if reached:
        return "limit-reached", "maintenance limit reached: " + "; ".join(texts), reached
    if iteration >= max_iterations - 1:
        return "last-iteration", f"iteration {iteration} is the last of max_iterations = {max_iterations}", []
    return "continue", "", []


def is_stopped(metrics: Mapping[str, Any] | None) -> bool:
    """True when a cascade must not update any more after an iteration with these metrics."""
    return metrics is not None and metrics.get("status") in STOPPING_STATUSES


def _jsonable(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (np.floating, float)):
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"metrics value {v!r} is not finite (metrics.json holds no NaN/inf)")
        return v
    return value


def write_metrics(metrics: Mapping[str, Any], path: str | os.PathLike[str]) -> None:
    """Write the metrics dict to ``path`` as key-sorted JSON, atomically; non-finite numbers are an error."""
    write_json_atomic(path, _jsonable(metrics))


def read_metrics(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a ``metrics.json``; a clear error names the file when it is not a metrics object."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{p}: cannot read metrics JSON: {exc}") from exc
    if not isinstance(data, dict) or data.get("status") not in STATUSES:
        raise ValueError(f"{p}: not a wearlib metrics file (expected an object with status in {list(STATUSES)})")
    return data

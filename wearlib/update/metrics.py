"""Stability metrics of one cascade iteration, the stop decision, and ``metrics.json`` I/O.

Every value is SI and its key names its unit (``_m``, ``_m2``, ``_per_m``); the figures convert to mm/km.
Status, in order of precedence:

- ``unstable``: the update was refused (fold, self-intersection, a profile the Profile class or the contact
  geometry rejects, no wear to size the step on), the flange metrics cannot be measured on the new profile,
  or its curvature spikes (maximum curvature in the worn zone above ``stability.max_curvature_per_mm``, or a
  curvature growth in one step above ``curvature_jump_per_mm``: see :func:`curvature_growth`), or it carries
  a ripple finer than the contact patches on it (:func:`ripple_index` above ``stability.ripple_index``), or
  the update did not remove the area it applied (``area_balance`` beyond ``stability.area_balance``);
- ``limit-reached``: a maintenance limit is reached (Sd <= Sd_min, Sh >= Sh_max, qR <= qR_min,
  conicity >= conicity_max); ``limits_reached`` lists which;
- ``max-distance``: the cumulative running distance reached ``update.max_distance_km`` with no limit reached;
- ``last-iteration``: the iteration is the last of the static DAG (iterations are 0 ... max_iterations - 1);
- ``no-dynamics``: the step is real, but the next iteration cannot be simulated (iteration 0 ran on contacts
  imported from another code, ``simulation.source``, and a worn profile needs the in-house dynamics);
- ``continue``.

After ``unstable``, ``limit-reached``, ``max-distance`` or ``no-dynamics`` the cascade stops: later iterations call :func:`pass_through`, which
copies the profile and records ``stopped`` (with the iteration and reason of the stop).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from wearlib._io import write_json_atomic
from wearlib.settings import UpdateSettings
from wearlib.update.carry import STOP_HERE, STOPPING_STATUSES

__all__ = [
    "STATUSES",
    "STOPPING_STATUSES",
    "STOP_HERE",
    "profile_curvature",
    "wear_peak_to_mean",
    "curvature_growth",
    "CURVATURE_WINDOW",
    "count_contact_jumps",
    "area_balance",
    "count_change_positions",
    "patch_cover",
    "ripple_index",
    "worn_band_width",
    "flange_metrics_si",
    "decide_status",
    "is_stopped",
    "IterationMetrics",
    "write_metrics",
    "read_metrics",
]

STATUSES = ("continue", "limit-reached", "max-distance", "no-dynamics", "unstable", "last-iteration", "stopped")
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


def worn_band_width(s: np.ndarray, depth: np.ndarray) -> float:
    """Arc length (m) of the worn band: the intervals between neighbouring nodes that both carry more than
    0.1 % of the peak depth (the support the peak-to-mean ratio averages over, so mean x width = worn area for a
    band). Exact for a band whose edges are nodes; 0 for no wear."""
    s = np.asarray(s, dtype=float)
    d = np.asarray(depth, dtype=float)
    peak = float(d.max(initial=0.0))
    if peak <= 0:
        return 0.0
    worn = d > _PEAK_SUPPORT * peak
    both = worn[:-1] & worn[1:]
    return float(np.sum(np.diff(s)[both]))


def patch_cover(y: np.ndarray, patch_y: np.ndarray, patch_b: np.ndarray, reach: float | None = None) -> np.ndarray:
    """Largest lateral semi-axis (m) of the contact patches near each lateral position of ``y``: a patch
    centred at ``patch_y`` counts within ``patch_y +- reach`` (None: its whole width, ``+- patch_b``); 0 where
    no patch counts. The patches are binned on ``y`` first (the largest semi-axis per node), then each node's
    semi-axis is spread over its reach."""
    y = np.asarray(y, dtype=float)
    py = np.asarray(patch_y, dtype=float)
    pb = np.asarray(patch_b, dtype=float)
    out = np.zeros_like(y)
    ok = np.isfinite(py) & np.isfinite(pb) & (pb > 0)
    if y.size == 0 or not np.any(ok):
        return out
    py, pb = py[ok], pb[ok]
    edges = np.concatenate(([-np.inf], 0.5 * (y[1:] + y[:-1]), [np.inf]))
    node = np.searchsorted(edges, py, side="right") - 1
    widest = np.zeros_like(y)
    np.maximum.at(widest, node, pb)
    first = np.full_like(y, np.inf)
    last = np.full_like(y, -np.inf)
    np.minimum.at(first, node, py)
    np.maximum.at(last, node, py)
    for j in np.flatnonzero(widest > 0):
        half = widest[j] if reach is None else reach
        lo = np.searchsorted(y, first[j] - half, side="left")
        hi = np.searchsorted(y, last[j] + half, side="right")
        out[lo:hi] = np.maximum(out[lo:hi], widest[j])
    return out


def ripple_index(y: np.ndarray, curvature: np.ndarray, zone: np.ndarray, cover: np.ndarray) -> tuple[float, float]:
    """Largest ratio of the covering patch semi-axis to the radius of curvature, b(y) |kappa(y)|, in the zone,
    and where (m). Hertz theory takes the surfaces as quadrics over the patch, i.e. radii of curvature well
    above the patch size; a radius below the semi-axis (index > 1) is a ripple the contact model cannot
    resolve, the signature of a non-physical profile update."""
    idx = np.where(zone, np.asarray(cover, dtype=float) * np.abs(np.asarray(curvature, dtype=float)), -1.0)
    i = int(np.argmax(idx))
    return max(float(idx[i]), 0.0), float(np.asarray(y)[i])


def area_balance(y: np.ndarray, z_current: np.ndarray, z_new: np.ndarray, applied_area: float) -> float | None:
    """Area between two profiles on the lateral grid ``y`` (integral over y of the drop ``z_current - z_new``:
    the cross-section removed) over ``applied_area`` (the integral of the normal depth over the arc length),
    minus 1; None without applied area. Removal along the normal of a curve of curvature kappa removes
    d (1 - kappa d / 2) per unit arc length, so for a correct update the balance is O(kappa d): below 1 % for a
    0.1 mm step on radii above 5 mm. A vertical instead of a normal removal on a face of slope alpha would
    show cos(alpha) - 1."""
    if not applied_area > 0:
        return None
    y = np.asarray(y, dtype=float)
    removed = float(np.trapezoid(np.asarray(z_current, dtype=float) - np.asarray(z_new, dtype=float), y))
    return removed / float(applied_area) - 1.0


def count_change_positions(table) -> np.ndarray:
    """Positions on the wheel (m, each wheel in its own profile coordinates) where the number of contact
    patches changes between neighbouring shifts of a contact table: the patch that appears (or disappears),
    i.e. the one of the larger set farthest from every patch of the smaller set. Sorted, both wheels."""
    out = []
    for _, side in table.groupby("side", sort=True):
        per_shift = [g["y_wheel"].to_numpy(dtype=float) for _, g in side.groupby("shift", sort=True)]
        for a, b in zip(per_shift[:-1], per_shift[1:]):
            if a.size == b.size:
                continue
            big, small = (a, b) if a.size > b.size else (b, a)
            if small.size == 0:
                out.extend(big.tolist())
                continue
            far = np.min(np.abs(big[:, None] - small[None, :]), axis=1)
            out.append(float(big[int(np.argmax(far))]))
    return np.sort(np.asarray(out, dtype=float))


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
    metrics: Mapping[str, Any], settings: UpdateSettings, iteration: int, max_iterations: int,
    no_next_simulation: str = "",
) -> tuple[str, str, list[str]]:
    """(status, reason, limits_reached) from the metrics of an update and the update settings.

    ``no_next_simulation``: why the next iteration cannot be simulated (empty: it can); a step that would
    ``continue`` then ends the cascade with status ``no-dynamics`` and this reason."""
    st, lim = settings.stability, settings.limits
    if not metrics.get("valid", True):
        return "unstable", str(metrics.get("reason") or "the update was refused"), []
    if metrics.get("flange_metrics_error"):
        return "unstable", f"the flange metrics cannot be measured: {metrics['flange_metrics_error']}", []
    kmax = metrics.get("max_curvature_per_m")
    if kmax is not None and kmax > st.max_curvature:
        return (
            "unstable",
            f"curvature spike: {kmax / 1e3:.3f} 1/mm at y = {metrics['max_curvature_y_m'] * 1e3:.2f} mm exceeds "
            f"stability.max_curvature_per_mm = {st.max_curvature / 1e3:g}",
            [],
        )
    kjump = metrics.get("curvature_growth_per_m")
    if kjump is not None and kjump > st.curvature_jump:
        return (
            "unstable",
            f"curvature spike: the curvature grew by {kjump / 1e3:.3f} 1/mm in one step at y = "
            f"{metrics['curvature_growth_y_m'] * 1e3:.2f} mm, above stability.curvature_jump_per_mm = "
            f"{st.curvature_jump / 1e3:g}",
            [],
        )
    ripple = metrics.get("ripple_index")
    if ripple is not None and ripple > st.ripple_index:
        return (
            "unstable",
            f"ripple: the radius of curvature at y = {metrics['ripple_y_m'] * 1e3:.2f} mm is "
            f"{1.0 / ripple:.2f} x the lateral semi-axis of the contact patches there (ripple index {ripple:.2f} "
            f"above stability.ripple_index = {st.ripple_index:g})",
            [],
        )
    balance = metrics.get("area_balance")
    if balance is not None and abs(balance) > st.area_balance:
        return (
            "unstable",
            f"area balance: the update removed {balance:+.1%} more area than the worn area it applied "
            f"(|balance| above stability.area_balance = {st.area_balance:g})",
            [],
        )
    reached = []
    checks = (
        ("Sd", "Sd_m", lambda v: v <= lim.Sd_min, f"Sd <= {lim.Sd_min * 1e3:g} mm", 1e3, "mm"),
        ("Sh", "Sh_m", lambda v: v >= lim.Sh_max, f"Sh >= {lim.Sh_max * 1e3:g} mm", 1e3, "mm"),
        ("qR", "qR_m", lambda v: v <= lim.qR_min, f"qR <= {lim.qR_min * 1e3:g} mm", 1e3, "mm"),
        ("conicity", "conicity_3mm", lambda v: v >= lim.conicity_max, f"conicity >= {lim.conicity_max:g}", 1.0, ""),
    )
    texts = []
    for name, key, hit, text, factor, unit in checks:
        value = metrics.get(key)
        if value is not None and hit(value):
            reached.append(name)
            texts.append(f"{name} = {value * factor:.3f}{(' ' + unit) if unit else ''} ({text})")
    if reached:
        return "limit-reached", "maintenance limit reached: " + "; ".join(texts), reached
    distance = metrics.get("cumulative_distance_m")
    if distance is not None and distance >= settings.max_distance:
        return ("max-distance", f"cumulative distance {distance / 1e3:,.0f} km reached update.max_distance_km = "
                f"{settings.max_distance / 1e3:,.0f} without a maintenance limit", [])
    if iteration >= max_iterations - 1:
        return "last-iteration", f"iteration {iteration} is the last of max_iterations = {max_iterations}", []
    if no_next_simulation:
        return "no-dynamics", no_next_simulation, []
    return "continue", "", []


def is_stopped(metrics: IterationMetrics | Mapping[str, Any] | None) -> bool:
    """True when a cascade must not update any more after an iteration with these metrics."""
    if metrics is None:
        return False
    status = metrics.status if isinstance(metrics, IterationMetrics) else metrics.get("status")
    return status in STOPPING_STATUSES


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


@dataclass(frozen=True)
class IterationMetrics:
    """The record of one cascade iteration: its step, the new profile's metrics and the decision (SI; every key
    names its unit). Written to ``metrics.json`` (:func:`write_metrics`), read back by :func:`read_metrics`.

    Status (module docstring): ``continue``, ``limit-reached``, ``unstable``, ``last-iteration`` or, after a stop,
    ``stopped``. ``valid`` is False when the update was refused (the profile is then unchanged).
    """

    iteration: int
    max_iterations: int
    status: str
    reason: str = ""
    valid: bool = True
    # the step
    wheel: str | None = None
    wheel_columns: tuple[str, ...] = ()
    step_control: str | None = None
    smoothing_cutoff_m: float | None = None
    mission_distance_m: float | None = None
    mission_max_depth_m: float | None = None
    mission_max_depth_y_m: float | None = None
    mission_worn_area_m2: float | None = None
    mission_area_outside_zone_m2: float | None = None
    smoothing_area_change: float | None = None
    wear_peak_to_mean: float | None = None
    wear_peak_to_mean_smoothed: float | None = None
    scale: float = 0.0
    start_distance_m: float = 0.0
    step_distance_m: float = 0.0
    cumulative_distance_m: float = 0.0
    attempted_step_distance_m: float | None = None
    max_depth_m: float = 0.0
    max_depth_y_m: float | None = None
    worn_area_m2: float = 0.0
    masked_area_m2: float = 0.0
    unstable_at_y_m: float | None = None
    step_zone: str | None = None  # "flange" or "tread": where the deepest point that sized the step lies
    step_distance_ratio: float | None = None  # this step's distance over the previous step's
    step_jump: bool = False  # the ratio beyond update.stability.step_distance_jump (either way)
    step_limited: bool = False  # update.max_step_growth shortened this step
    step_depth_m: float | None = None  # the depth the step control asked for (adaptive: from step_error)
    step_error: float | None = None  # adaptive: the previous step's estimated local error / its depth
    worn_band_width_m: float | None = None  # arc length of the mission wear's band (> 0.1 % of its peak)
    wear_rate_m2_per_m: float | None = None  # mission worn area per distance run (m^2 per m)
    area_balance: float | None = None  # removed area (between the profiles) / applied worn area - 1
    peak_to_count_change_m: float | None = None  # mission wear peak to the nearest patch-count change (m)
    simulation_failed: bool = False
    # the profile after the step
    Sd_m: float | None = None
    Sh_m: float | None = None
    qR_m: float | None = None
    flange_metrics_error: str | None = None
    max_curvature_per_m: float | None = None
    max_curvature_y_m: float | None = None
    curvature_growth_per_m: float | None = None
    curvature_growth_y_m: float | None = None
    rms_change_m: float | None = None
    ripple_index: float | None = None  # max of covering patch semi-axis x |curvature| (> 1: ripple)
    ripple_y_m: float | None = None
    patch_semi_axis_max_m: float | None = None  # largest lateral semi-axis of the mission's patches
    # contact geometry: of the new profile ("new") or, where it could not be built, of the current one
    contact_table_profile: str | None = None
    conicity_3mm: float | None = None
    conicity_note: str = ""
    conicity_distance_m: float | None = None
    contact_point_jumps: int | None = None
    contact_count_changes: int | None = None  # shifts where the patch count changes (both wheels)
    rolling_radius_difference_3mm_m: float | None = None  # r_left - r_right at a 3 mm lateral shift
    conicity_3mm_current: float | None = None
    contact_point_jumps_current: int | None = None
    # the decision
    limits_reached: tuple[str, ...] = ()
    stopped_at_iteration: int | None = None
    stop_reason: str | None = None

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"IterationMetrics.status = {self.status!r}; expected one of {list(STATUSES)}")

    @property
    def stopped(self) -> bool:
        """The cascade does not update after this iteration (limit reached, unstable, or already stopped)."""
        return self.status in STOPPING_STATUSES

    def get(self, key: str, default: Any = None) -> Any:
        """Mapping-style access by field name (for tables and figures that read metrics generically)."""
        return getattr(self, key, default)

    def __getitem__(self, key: str) -> Any:
        if key not in _FIELD_NAMES:
            raise KeyError(key)
        return getattr(self, key)

    def replace(self, **changes: Any) -> IterationMetrics:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (lists for tuples, plain floats); non-finite numbers are an error."""
        return _jsonable({f.name: getattr(self, f.name) for f in dataclasses.fields(self)})

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "metrics") -> IterationMetrics:
        """The record from its JSON form; unknown keys or a missing iteration/status are an error."""
        unknown = sorted(set(data) - _FIELD_NAMES)
        if unknown:
            raise ValueError(f"{source}: unknown metrics key(s) {unknown}")
        missing = [k for k in ("iteration", "max_iterations", "status") if k not in data]
        if missing:
            raise ValueError(f"{source}: metrics lack {missing}")
        values = dict(data)
        for key in ("wheel_columns", "limits_reached"):
            if key in values:
                values[key] = tuple(values[key] or ())
        return cls(**values)


_FIELD_NAMES = frozenset(f.name for f in dataclasses.fields(IterationMetrics))


def write_metrics(metrics: IterationMetrics | Mapping[str, Any], path: str | os.PathLike[str]) -> None:
    """Write the metrics (a record, or its dict form, checked by building the record) to ``path`` as key-sorted
    JSON, atomically; non-finite numbers are an error."""
    record = metrics if isinstance(metrics, IterationMetrics) else IterationMetrics.from_dict(metrics)
    write_json_atomic(path, record.to_dict())


def read_metrics(path: str | os.PathLike[str]) -> IterationMetrics:
    """Read a ``metrics.json``; a clear error names the file when it is not a metrics record."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{p}: cannot read metrics JSON: {exc}") from exc
    if not isinstance(data, dict) or data.get("status") not in STATUSES:
        raise ValueError(f"{p}: not a wearlib metrics file (expected an object with status in {list(STATUSES)})")
    return IterationMetrics.from_dict(data, str(p))

"""The ``update`` section of the campaign configuration: defaults and validation.

``DEFAULT_UPDATE_CONFIG`` is the ``update:`` block of ``config/config.yaml`` (the workflow copies it). Values a
user types are in the units their names carry (mm, km, 1/mm); the update code converts them to SI once, in
:func:`validate_update_config`, so nothing downstream sees millimetres.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

__all__ = [
    "DEFAULT_UPDATE_CONFIG",
    "UpdateConfigError",
    "WHEEL_CHOICES",
    "STEP_CONTROLS",
    "validate_update_config",
]

#: Ways of choosing the wear distribution that drives the profile update (see docs/update.md).
WHEEL_CHOICES = ("ws1-mean", "ws1_left", "ws1_right", "max", "all-mean")
#: Step control modes.
STEP_CONTROLS = ("max-depth", "distance")

DEFAULT_UPDATE_CONFIG: dict[str, Any] = {
    # Which wheel's wear drives the update: the leading wheelset's two wheels averaged in their own profile
    # coordinates (the paper evaluates the leading wheelset, left and right overlap on its symmetric
    # track); "max" = the single most-worn wheel; "all-mean" = every wheel averaged; or one column name.
    "wheel": "ws1-mean",
    # "max-depth": scale the mission wear so that its (smoothed) maximum equals max_depth_per_step_mm;
    # "distance": scale it to distance_per_step_km of running.
    "step_control": "max-depth",
    "max_depth_per_step_mm": 0.1,
    "distance_per_step_km": 1000.0,
    # Gaussian low-pass (ISO 16610-21 weighting) along the profile's arc length; 50 % transmission at the
    # cutoff wavelength.
    "smoothing_cutoff_mm": 5.0,
    # Optional smoothing of the profile change (new - current) after the update, same filter.
    "smooth_profile": False,
    "profile_smoothing_cutoff_mm": 2.0,
    # Nothing is removed at y below this (the flange back and the back of the flange tip) ...
    "flange_back_limit_mm": -60.0,
    # ... nor at y above this (the outer field side chamfer). Profile coordinates (EN 13715), mm.
    "field_side_limit_mm": 50.0,
    # Maintenance limits (EN 15313-style; reference/geometry.md) and a conicity limit.
    "limits": {
        "Sd_min_mm": 22.0,
        "Sh_max_mm": 36.0,
        "qR_min_mm": 6.5,
        "conicity_max": 0.4,
    },
    # Instability thresholds: a profile whose curvature exceeds max_curvature_per_mm anywhere in the worn
    # zone (a radius below 1/value mm), or whose curvature grows in one step by more than
    # curvature_jump_per_mm beyond the largest curvature within 0.5 mm before, is unstable; so is a profile
    # that folds or self-intersects.
    "stability": {
        "max_curvature_per_mm": 0.25,
        "curvature_jump_per_mm": 0.1,
    },
}

_TOP_TYPES: dict[str, tuple[type, ...]] = {
    "wheel": (str,),
    "step_control": (str,),
    "max_depth_per_step_mm": (int, float),
    "distance_per_step_km": (int, float),
    "smoothing_cutoff_mm": (int, float),
    "smooth_profile": (bool,),
    "profile_smoothing_cutoff_mm": (int, float),
    "flange_back_limit_mm": (int, float),
    "field_side_limit_mm": (int, float),
    "limits": (Mapping,),
    "stability": (Mapping,),
}
_POSITIVE = {
    "max_depth_per_step_mm",
    "distance_per_step_km",
    "smoothing_cutoff_mm",
    "profile_smoothing_cutoff_mm",
}
_LIMIT_KEYS = {"Sd_min_mm", "Sh_max_mm", "qR_min_mm", "conicity_max"}
_STABILITY_KEYS = {"max_curvature_per_mm", "curvature_jump_per_mm"}


class UpdateConfigError(ValueError):
    """The ``update`` configuration is invalid; the message names the key, the value and what was expected."""


def _check_number(where: str, value: Any, positive: bool) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UpdateConfigError(f"{where} = {value!r}: expected a number, got {type(value).__name__}")
    if not math.isfinite(value):
        raise UpdateConfigError(f"{where} = {value!r}: expected a finite number")
    if positive and value <= 0:
        raise UpdateConfigError(f"{where} = {value!r}: expected a positive number")
    return float(value)


def validate_update_config(config: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Merge ``config`` over the defaults, check every key, and return the validated config with SI values.

    The returned dict holds the user keys (as given, merged with defaults) plus an ``"si"`` sub-dict with the
    values the update code uses: ``max_depth_per_step`` (m), ``distance_per_step`` (m), ``smoothing_cutoff``
    (m), ``profile_smoothing_cutoff`` (m), ``flange_back_limit`` / ``field_side_limit`` (m), ``Sd_min``,
    ``Sh_max``, ``qR_min`` (m), ``conicity_max`` (-), ``max_curvature`` and ``curvature_jump`` (1/m).
    Unknown keys, wrong types and non-positive sizes raise :class:`UpdateConfigError` naming the key.
    """
    user = dict(config or {})
    merged = copy.deepcopy(DEFAULT_UPDATE_CONFIG)
    for key, value in user.items():
        if key == "si":
            continue  # an already validated config passed back in
        if key not in DEFAULT_UPDATE_CONFIG:
            raise UpdateConfigError(
                f"update.{key}: unknown key; expected one of {sorted(DEFAULT_UPDATE_CONFIG)}"
            )
        if not isinstance(value, _TOP_TYPES[key]) or (key != "smooth_profile" and isinstance(value, bool)):
            expected = " or ".join(t.__name__ for t in _TOP_TYPES[key])
            raise UpdateConfigError(f"update.{key} = {value!r}: expected {expected}")
        if key in ("limits", "stability"):
            allowed = _LIMIT_KEYS if key == "limits" else _STABILITY_KEYS
            for sub in value:
                if sub not in allowed:
                    raise UpdateConfigError(f"update.{key}.{sub}: unknown key; expected one of {sorted(allowed)}")
            merged[key].update(value)
        else:
            merged[key] = value

    for key in ("max_depth_per_step_mm", "distance_per_step_km", "smoothing_cutoff_mm",
                "profile_smoothing_cutoff_mm", "flange_back_limit_mm", "field_side_limit_mm"):
        _check_number(f"update.{key}", merged[key], key in _POSITIVE)
    for sub in _LIMIT_KEYS:
        _check_number(f"update.limits.{sub}", merged["limits"][sub], True)
    for sub in _STABILITY_KEYS:
        _check_number(f"update.stability.{sub}", merged["stability"][sub], True)

    if merged["step_control"] not in STEP_CONTROLS:
        raise UpdateConfigError(
            f"update.step_control = {merged['step_control']!r}: expected one of {list(STEP_CONTROLS)}"
        )
    wheel = merged["wheel"]
    if wheel not in WHEEL_CHOICES and not _is_wheel_column(wheel):
        raise UpdateConfigError(
            f"update.wheel = {wheel!r}: expected one of {list(WHEEL_CHOICES)} or a wheel column such as "
            "'ws2_left'"
        )
    if merged["flange_back_limit_mm"] >= merged["field_side_limit_mm"]:
        raise UpdateConfigError(
            f"update.flange_back_limit_mm = {merged['flange_back_limit_mm']} must be below "
            f"update.field_side_limit_mm = {merged['field_side_limit_mm']}"
        )
    lim, stab = merged["limits"], merged["stability"]
    merged["si"] = {
        "max_depth_per_step": merged["max_depth_per_step_mm"] * 1e-3,
        "distance_per_step": merged["distance_per_step_km"] * 1e3,
        "smoothing_cutoff": merged["smoothing_cutoff_mm"] * 1e-3,
        "profile_smoothing_cutoff": merged["profile_smoothing_cutoff_mm"] * 1e-3,
        "flange_back_limit": merged["flange_back_limit_mm"] * 1e-3,
        "field_side_limit": merged["field_side_limit_mm"] * 1e-3,
        "Sd_min": lim["Sd_min_mm"] * 1e-3,
        "Sh_max": lim["Sh_max_mm"] * 1e-3,
        "qR_min": lim["qR_min_mm"] * 1e-3,
        "conicity_max": float(lim["conicity_max"]),
        "max_curvature": stab["max_curvature_per_mm"] * 1e3,
        "curvature_jump": stab["curvature_jump_per_mm"] * 1e3,
    }
    return merged


def _is_wheel_column(name: str) -> bool:
    """True for names of the form ``ws<k>_left`` / ``ws<k>_right`` (k >= 1)."""
    head, _, side = name.partition("_")
    return side in ("left", "right") and head.startswith("ws") and head[2:].isdigit() and int(head[2:]) >= 1

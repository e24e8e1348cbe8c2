"""Profile update and stability (DESIGN.md 4.8): step control, smoothing, material removal, metrics.

The workflow's update script calls :func:`update_iteration` (or :func:`pass_through` after a stop) and
:func:`write_metrics`; the pieces are importable for tests and notebooks. See docs/update.md.
"""

from wearlib.update.cascade import (
    conicity_metrics,
    grid_arc_length,
    pass_through,
    stability_metrics,
    update_iteration,
)
from wearlib.update.config import DEFAULT_UPDATE_CONFIG, UpdateConfigError, validate_update_config
from wearlib.update.metrics import (
    STATUSES,
    STOPPING_STATUSES,
    decide_status,
    is_stopped,
    profile_curvature,
    read_metrics,
    wear_peak_to_mean,
    write_metrics,
)
from wearlib.update.profile_update import ProfileUpdate, inward_normal, remove_wear, remove_wear_arrays
from wearlib.update.smoothing import gaussian_sigma, gaussian_transmission, smooth_distribution, worn_area
from wearlib.update.step import StepScale, select_wheel_wear, step_scale

__all__ = [
    "DEFAULT_UPDATE_CONFIG",
    "ProfileUpdate",
    "STATUSES",
    "STOPPING_STATUSES",
    "StepScale",
    "UpdateConfigError",
    "conicity_metrics",
    "decide_status",
    "gaussian_sigma",
    "gaussian_transmission",
    "grid_arc_length",
    "inward_normal",
    "is_stopped",
    "pass_through",
    "profile_curvature",
    "read_metrics",
    "remove_wear",
    "remove_wear_arrays",
    "select_wheel_wear",
    "smooth_distribution",
    "stability_metrics",
    "step_scale",
    "update_iteration",
    "validate_update_config",
    "wear_peak_to_mean",
    "worn_area",
    "write_metrics",
]

"""Step control: which wheel's wear drives the update, and how far the mission wear is scaled.

A cascade iteration simulates one mission (say 20 km) and gets a wear depth far too small to change the
dynamics; the update scales it to a *step*: so that the maximum depth removed equals a depth chosen by the
error control (``adaptive``, the default), or a fixed one (``max-depth``), or to a chosen running distance
(``distance``). Wear is proportional to distance at fixed profile (Archard's law is linear in sliding distance),
so a step of scale k represents k x mission distance of running; the cascade sums these into the cumulative
distance.

The cascade is an explicit (forward Euler) integration of the profile in running distance: each step wears at
the rate of the profile it starts from. ``adaptive`` controls its local error as an ODE integrator does. Over
the previous step of distance D the rate r(y) (depth per metre) changed by dr(y); the error of that step is
about 0.5 D max|dr| (the rate's change the step ignored, linear in distance), i.e. ``step_error`` = 0.5
max|dr| / max r_prev of the step's depth d = D max r_prev. That relative error grows linearly with the step, so
the next depth is d x 0.9 tol / error, the factor kept within 0.5 ... 2 and the depth within
min_depth_per_step ... max_depth_per_step; the first step takes the smallest depth. A fast-changing rate (a
pressure peak wearing itself off, as the local strategies' flange root does under the KTH map) keeps the steps
small; a steady one lets them grow to the largest.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from wearlib.settings import UpdateSettings

__all__ = ["StepScale", "adaptive_depth", "select_wheel_wear", "step_error", "step_scale", "wheel_columns"]

#: Bounds of one change of the adaptive step depth, and the safety factor on the error ratio.
ADAPT_SHRINK, ADAPT_GROW, ADAPT_SAFETY = 0.5, 2.0, 0.9


@dataclass(frozen=True)
class StepScale:
    """The scale of one step: applied depth = ``scale`` x mission depth.

    ``mission_distance``, ``step_distance`` (= scale x mission distance) and ``cumulative_distance`` (all steps
    so far including this one) are in metres.
    """

    scale: float
    mission_distance: float
    step_distance: float
    cumulative_distance: float
    mode: str
    limited: bool = False  # update.max_step_growth cut this step down to that factor x the previous step


def wheel_columns(depth: Mapping[str, Any]) -> list[str]:
    """The wheel columns (``ws<k>_<side>``) of a wear-depth table, in wheelset then left/right order."""
    cols = []
    for name in depth.keys():
        head, _, side = str(name).partition("_")
        if side in ("left", "right") and head.startswith("ws") and head[2:].isdigit():
            cols.append(str(name))
    return sorted(cols, key=lambda c: (int(c.split("_")[0][2:]), c.split("_")[1] != "left"))


def select_wheel_wear(depth: Mapping[str, Any], wheel: str = "ws1-mean") -> tuple[np.ndarray, list[str]]:
    """The wear distribution (m, on the wear grid) that drives the update, and the columns it came from.

    ``depth`` maps wheel names (``ws1_left``, ``ws1_right``, ...; a pandas DataFrame works) to depth arrays
    on one grid, each wheel in its own profile coordinates (so left and right are averaged point by point).
    ``wheel``: ``"ws1-mean"`` (default: mean of the leading wheelset's wheels present), ``"all-mean"`` (mean of
    every wheel), ``"max"`` (the single wheel with the largest maximum depth) or a column name.
    """
    cols = wheel_columns(depth)
    if not cols:
        raise ValueError(
            f"wear depth table has no wheel columns (expected names like 'ws1_left'); got {list(depth.keys())}"
        )
    if wheel == "ws1-mean":
        chosen = [c for c in cols if c.startswith("ws1_")]
        if not chosen:
            raise ValueError(f"update.wheel = 'ws1-mean' but the wear table has no ws1 columns; has {cols}")
    elif wheel == "all-mean":
        chosen = cols
    elif wheel == "max":
        peaks = [float(np.max(np.asarray(depth[c], dtype=float))) for c in cols]
        chosen = [cols[int(np.argmax(peaks))]]  # first of equal maxima: deterministic
    else:
        if wheel not in cols:
            raise ValueError(f"update.wheel = {wheel!r} is not a column of the wear table; it has {cols}")
        chosen = [wheel]
    stack = np.vstack([np.asarray(depth[c], dtype=float) for c in chosen])
    if not np.all(np.isfinite(stack)):
        bad = [c for c in chosen if not np.all(np.isfinite(np.asarray(depth[c], dtype=float)))]
        raise ValueError(f"wear depth of {bad} holds non-finite values")
    if np.any(stack < 0):
        bad = [c for c in chosen if np.any(np.asarray(depth[c], dtype=float) < 0)]
        raise ValueError(f"wear depth of {bad} holds negative values (depth is material removed, >= 0)")
    return stack.mean(axis=0), chosen


def step_error(rate: np.ndarray, previous_rate: np.ndarray) -> float:
    """The previous step's estimated local error relative to its depth: 0.5 max|rate - previous_rate| /
    max(previous_rate), the two wear-rate distributions (depth per metre, same grid) sized the previous step and
    this one. 0 when the rate did not change; raises ``ValueError`` for mismatched or empty distributions."""
    r, p = np.asarray(rate, dtype=float), np.asarray(previous_rate, dtype=float)
    if r.shape != p.shape or r.size == 0:
        raise ValueError(f"step error: the wear rates have shapes {r.shape} and {p.shape}; expected the same grid")
    peak = float(np.max(p))
    if not np.isfinite(peak) or peak <= 0.0:
        raise ValueError("step error: the previous wear rate has no positive maximum")
    return 0.5 * float(np.max(np.abs(r - p))) / peak


def adaptive_depth(settings: UpdateSettings, previous_depth: float | None = None,
                   error: float | None = None) -> float:
    """The depth (m) of an ``adaptive`` step: ``min_depth_per_step`` for the first step (``previous_depth``
    None), else ``previous_depth`` x 0.9 ``step_tolerance`` / ``error``, the factor within 0.5 ... 2, the depth
    within ``min_depth_per_step`` ... ``max_depth_per_step``."""
    lo, hi = settings.min_depth_per_step, settings.max_depth_per_step
    if previous_depth is None or not np.isfinite(previous_depth) or previous_depth <= 0.0 or error is None:
        return lo
    factor = ADAPT_GROW if error <= 0.0 else ADAPT_SAFETY * settings.step_tolerance / error
    factor = min(max(factor, ADAPT_SHRINK), ADAPT_GROW)
    return float(min(max(previous_depth * factor, lo), hi))


def step_scale(
    max_mission_depth: float,
    mission_distance: float,
    settings: UpdateSettings,
    cumulative_before: float = 0.0,
    previous_step_distance: float | None = None,
    depth: float | None = None,
) -> StepScale:
    """Scale factor of this step from the update settings (``step_control`` and its size).

    ``max_mission_depth`` (m) is the maximum of the distribution the step is sized on (the smoothed one, so
    that the depth actually removed peaks at ``max_depth_per_step``); ``mission_distance`` (m) is the distance
    the simulated mission covers; ``cumulative_before`` (m) the distance of the previous steps.
    ``previous_step_distance`` (m, None or 0 for the first step): with ``max_step_growth`` set, a max-depth or
    adaptive step is at most that factor times it, its depth scaled down in proportion (``limited``): Archard wear is
    linear in distance at a fixed profile, so the shorter step removes proportionally less. ``depth`` (m): the
    ``adaptive`` step's depth (:func:`adaptive_depth`; None: its first step's).
    Raises ``ValueError`` for a non-positive mission distance or, in the depth modes, zero wear.
    """
    if not np.isfinite(mission_distance) or mission_distance <= 0:
        raise ValueError(f"mission distance = {mission_distance!r} m: expected a positive distance")
    if not np.isfinite(max_mission_depth) or max_mission_depth < 0:
        raise ValueError(f"maximum mission wear depth = {max_mission_depth!r} m: expected a finite value >= 0")
    mode = settings.step_control
    if mode in ("max-depth", "adaptive"):
        if max_mission_depth <= 0:
            raise ValueError(f"the mission produced no wear (maximum depth 0): a {mode} step cannot be sized")
        target = settings.max_depth_per_step if mode == "max-depth" else (
            adaptive_depth(settings) if depth is None else depth)
        scale = target / max_mission_depth
    elif mode == "distance":
        scale = settings.distance_per_step / mission_distance
    else:  # UpdateSettings rejects this earlier
        raise ValueError(f"update.step_control = {mode!r}: expected 'adaptive', 'max-depth' or 'distance'")
    limited = False
    growth = settings.max_step_growth
    if (mode in ("max-depth", "adaptive") and growth is not None and previous_step_distance is not None
            and previous_step_distance > 0 and scale * mission_distance > growth * previous_step_distance):
        scale, limited = growth * previous_step_distance / mission_distance, True
    step_distance = scale * mission_distance
    return StepScale(
        scale=float(scale),
        mission_distance=float(mission_distance),
        step_distance=float(step_distance),
        cumulative_distance=float(cumulative_before + step_distance),
        mode=mode,
        limited=limited,
    )

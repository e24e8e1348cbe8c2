"""A cascade run outside Snakemake, and cascades of different step sizes compared at equal distances.

:func:`run_cascade` chains the campaign's own steps (``wearlib.steps``: simulate -> wear -> update, the same
functions the workflow's rules call, on files in a folder) for one strategy until a distance, a stop or a step
count; :func:`prepare_initial` writes the shared iteration 0 (track, profiles, contact table, simulation).
:func:`compare_step_sizes` interpolates each run's maintenance metrics and worn profile at common distances
and compares them with the finest step: the step-size convergence study (benchmarks/step_study.py) and its
test use them. Nothing here decides anything the workflow does not: a run is the workflow's cascade, minus the
figures.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from wearlib.update.metrics import IterationMetrics, read_metrics

__all__ = ["CascadeRun", "InitialFiles", "prepare_initial", "run_cascade", "worn_state_at", "compare_step_sizes",
           "STEP_STUDY_COLUMNS"]

_REAL_STEPS = ("continue", "last-iteration", "limit-reached", "max-distance", "no-dynamics")


@dataclass(frozen=True)
class InitialFiles:
    """The shared iteration 0 of a campaign in ``folder``: track, profiles, contact table and simulation."""

    folder: Path

    def __getattr__(self, name: str) -> Path:
        files = {"track": "track.csv", "wheel": "wheel.csv", "rail": "rail.csv",
                 "table": "contact_table.parquet", "contacts": "contacts.parquet", "states": "states.parquet",
                 "simulation": "simulation.json"}
        if name in files:
            return self.folder / files[name]
        raise AttributeError(name)


def prepare_initial(settings, folder: str | os.PathLike[str]) -> InitialFiles:
    """Write iteration 0 of the campaign ``settings`` (a ``CampaignSettings``) into ``folder`` (files that
    exist are kept: the folder is a cache shared by the cascades of one study)."""
    from wearlib.steps import contact_table_step, profiles_step, simulate_step, track_step

    init = InitialFiles(Path(folder))
    init.folder.mkdir(parents=True, exist_ok=True)
    if not init.track.exists():
        track_step(settings.track, init.track)
    if not (init.wheel.exists() and init.rail.exists()):
        profiles_step(settings.profiles, init.wheel, init.rail)
    if not init.table.exists():
        contact_table_step(init.wheel, init.rail, settings.vehicle, settings.contact, init.table)
    if not init.simulation.exists():
        simulate_step(table=init.table, wheel=init.wheel, rail=init.rail, track=init.track,
                      vehicle=settings.vehicle, materials=settings.materials, fastsim=settings.fastsim,
                      simulation=settings.simulation, out_contacts=init.contacts, out_states=init.states,
                      out_status=init.simulation)
    return init


@dataclass
class CascadeRun:
    """One cascade: the metrics of each iteration and the worn profile file it wrote."""

    strategy: str
    max_depth_per_step_m: float
    metrics: list[IterationMetrics] = field(default_factory=list)
    control: str = "max-depth"  # the step control: "max-depth", "distance" or "adaptive tol <t>"
    profiles: list[Path] = field(default_factory=list)

    @property
    def distance_m(self) -> float:
        return self.metrics[-1].cumulative_distance_m if self.metrics else 0.0


def run_cascade(settings, strategy: str, folder: str | os.PathLike[str], initial: InitialFiles, *,
                until_distance_m: float | None = None, max_steps: int = 50) -> CascadeRun:
    """Run the cascade of ``strategy`` with the campaign ``settings`` in ``folder`` (``iter_NNN/`` as in the
    workflow), starting from ``initial`` (:func:`prepare_initial`), until its cumulative distance reaches
    ``until_distance_m``, the cascade stops (limit, instability, update.max_distance) or ``max_steps`` steps
    ran (the last is then ``last-iteration``). Iteration 0's wear is cached in the initial folder per strategy
    (it does not depend on the step). Returns the iterations' metrics and profile files."""
    from wearlib.steps import simulate_step, update_step, wear_step

    if max_steps < 1:
        raise ValueError(f"max_steps = {max_steps}: expected >= 1")
    root = Path(folder)
    u = settings.update
    run = CascadeRun(strategy, u.max_depth_per_step,
                     control=f"adaptive tol {u.step_tolerance:g}" if u.step_control == "adaptive" else u.step_control)
    for i in range(max_steps):
        here = root / f"iter_{i:03d}"
        here.mkdir(parents=True, exist_ok=True)
        prev = root / f"iter_{i - 1:03d}" if i else None
        wheel = initial.wheel if i == 0 else prev / "profile_worn.csv"
        table = initial.table if i == 0 else prev / "contact_table_worn.parquet"
        # the previous iteration's mission wear (iteration 0's is cached in the initial folder)
        previous_wear = None if i == 0 else (initial.folder / f"wear_{strategy}.csv") if i == 1 else prev / "wear.csv"
        if i == 0:
            wear = initial.folder / f"wear_{strategy}.csv"
            stats = initial.folder / f"wear_stats_{strategy}.json"
            if not (wear.exists() and stats.exists()):
                wear_step(contacts=initial.contacts, simulation=initial.simulation, wheel=wheel, strategy=strategy,
                          wear=settings.wear, materials=settings.materials, fastsim=settings.fastsim,
                          out_wear=wear, out_stats=stats)
            sim_status = initial.simulation
        else:
            psim = initial if i == 1 else root / f"iter_{i - 1:03d}"
            simulate_step(table=table, wheel=wheel, rail=initial.rail, track=initial.track, vehicle=settings.vehicle,
                          materials=settings.materials, fastsim=settings.fastsim, simulation=settings.simulation,
                          out_contacts=here / "contacts.parquet", out_states=here / "states.parquet",
                          out_status=here / "simulation.json", previous_metrics=prev / "metrics.json",
                          previous_contacts=psim.contacts if i == 1 else psim / "contacts.parquet",
                          previous_states=psim.states if i == 1 else psim / "states.parquet")
            sim_status = here / "simulation.json"
            wear, stats = here / "wear.csv", here / "wear_stats.json"
            wear_step(contacts=here / "contacts.parquet", simulation=sim_status, wheel=wheel, strategy=strategy,
                      wear=settings.wear, materials=settings.materials, fastsim=settings.fastsim, out_wear=wear,
                      out_stats=stats, previous_metrics=prev / "metrics.json", previous_wear=previous_wear,
                      previous_stats=(initial.folder / f"wear_stats_{strategy}.json") if i == 1
                      else prev / "wear_stats.json")
        update_step(wheel=wheel, table=table, wear=wear, wear_stats=stats, simulation=sim_status, rail=initial.rail,
                    vehicle=settings.vehicle, update=settings.update, contact=settings.contact, iteration=i,
                    max_iterations=max_steps, out_profile=here / "profile_worn.csv",
                    out_table=here / "contact_table_worn.parquet", out_metrics=here / "metrics.json",
                    previous_metrics=prev / "metrics.json" if prev else None,
                    contacts=initial.contacts if i == 0 else here / "contacts.parquet",
                    previous_wear=previous_wear)
        m = read_metrics(here / "metrics.json")
        run.metrics.append(m)
        run.profiles.append(here / "profile_worn.csv")
        if m.stopped or (until_distance_m is not None and m.cumulative_distance_m >= until_distance_m):
            break
    return run


def _load_profile(p):
    from wearlib.profiles import Profile, read_profile

    return p if isinstance(p, Profile) else read_profile(p)


def worn_state_at(run: CascadeRun, initial_profile, distances: Sequence[float], y: np.ndarray
                  ) -> dict[str, np.ndarray]:
    """A cascade's state interpolated linearly in distance between the iterations that bracket each of
    ``distances`` (m; NaN beyond its last step): Sd, qR (m), conicity at 3 mm and the vertical worn depth below
    the initial profile on ``y`` (m; one row per distance). The initial profile is the state at 0 (its Sd, qR;
    the conicity of the first iteration's current table)."""
    from wearlib.update.metrics import flange_metrics_si

    init = _load_profile(initial_profile)
    # every applied step: also one judged unstable for its curvature (its profile is real, the cascade stops)
    steps = [(m, p) for m, p in zip(run.metrics, run.profiles)
             if m.status in _REAL_STEPS + ("unstable",) and m.valid and m.step_distance_m > 0.0]
    d0 = flange_metrics_si(init)
    x = np.array([0.0] + [m.cumulative_distance_m for m, _ in steps])
    sd = np.array([d0["Sd_m"]] + [m.Sd_m for m, _ in steps], dtype=float)
    qr = np.array([d0["qR_m"]] + [m.qR_m for m, _ in steps], dtype=float)
    con0 = run.metrics[0].conicity_3mm_current if run.metrics else None
    con = np.array([math.nan if con0 is None else con0] + [math.nan if m.conicity_3mm is None else m.conicity_3mm
                                                          for m, _ in steps], dtype=float)
    z0 = init.z_at(y)
    depth = np.array([np.zeros_like(y)] + [z0 - _load_profile(p).z_at(y) for _, p in steps])
    d = np.asarray(distances, dtype=float)
    out = {"distance_m": d}
    for key, v in (("Sd_m", sd), ("qR_m", qr), ("conicity_3mm", con)):
        out[key] = np.interp(d, x, v, right=np.nan)
    rows = np.full((d.size, y.size), np.nan)
    for k, dk in enumerate(d):
        if dk <= x[-1]:
            j = int(np.clip(np.searchsorted(x, dk), 1, x.size - 1)) if x.size > 1 else 0
            if x.size == 1:
                rows[k] = depth[0]
            else:
                w = (dk - x[j - 1]) / (x[j] - x[j - 1]) if x[j] > x[j - 1] else 1.0
                rows[k] = (1.0 - w) * depth[j - 1] + w * depth[j]
    out["depth_m"] = rows
    return out


#: Columns of the step-size comparison (:func:`compare_step_sizes`).
STEP_STUDY_COLUMNS = (
    "strategy", "control", "step_mm", "distance_km", "steps_to_distance", "Sd_mm", "qR_mm", "conicity_3mm", "worn_area_mm2",
    "max_depth_mm", "Sd_vs_finest_um", "qR_vs_finest_um", "conicity_vs_finest", "worn_area_vs_finest",
    "profile_vs_finest_max_um",
)


def compare_step_sizes(runs: Sequence[CascadeRun], initial_profile, distances: Sequence[float],
                       y: np.ndarray | None = None) -> pd.DataFrame:
    """Cascades of one strategy (or several: grouped by strategy) with different step controls compared at
    ``distances`` (m): Sd, qR, conicity, worn area (integral of the worn depth over y) and maximum depth, and
    their differences to the reference, the fixed max-depth run with the smallest step of the same strategy
    (profile: the largest |difference| of the worn depth, um). ``step_mm`` is the run's max_depth_per_step (the
    fixed step, or the adaptive control's largest). Rows: adaptive runs first, then the fixed steps from the
    largest. Table units: mm, km, um as the column names say (a documentation table)."""
    y = np.arange(-0.045, 0.040 + 1e-12, 1e-4) if y is None else np.asarray(y, dtype=float)
    rows = []
    by_strategy: dict[str, list[CascadeRun]] = {}
    for r in runs:
        by_strategy.setdefault(r.strategy, []).append(r)
    for strategy, group in by_strategy.items():
        group = sorted(group, key=lambda r: (r.control == "max-depth", -r.max_depth_per_step_m))
        fixed = [r for r in group if r.control == "max-depth"] or group
        states = {id(r): worn_state_at(r, initial_profile, distances, y) for r in group}
        fine = states[id(min(fixed, key=lambda r: r.max_depth_per_step_m))]
        for r in group:
            st = states[id(r)]
            xs = np.array([m.cumulative_distance_m for m in r.metrics])
            for k, d in enumerate(st["distance_m"]):
                depth, fdepth = st["depth_m"][k], fine["depth_m"][k]
                area = float(np.trapezoid(depth, y)) if np.all(np.isfinite(depth)) else math.nan
                farea = float(np.trapezoid(fdepth, y)) if np.all(np.isfinite(fdepth)) else math.nan
                rows.append({
                    "strategy": strategy, "control": r.control, "step_mm": r.max_depth_per_step_m * 1e3,
                    "distance_km": d / 1e3,
                    "steps_to_distance": int(np.searchsorted(xs, d * (1 - 1e-9)) + 1),
                    "Sd_mm": st["Sd_m"][k] * 1e3, "qR_mm": st["qR_m"][k] * 1e3,
                    "conicity_3mm": st["conicity_3mm"][k], "worn_area_mm2": area * 1e6,
                    "max_depth_mm": float(np.max(depth)) * 1e3 if np.all(np.isfinite(depth)) else math.nan,
                    "Sd_vs_finest_um": (st["Sd_m"][k] - fine["Sd_m"][k]) * 1e6,
                    "qR_vs_finest_um": (st["qR_m"][k] - fine["qR_m"][k]) * 1e6,
                    "conicity_vs_finest": st["conicity_3mm"][k] - fine["conicity_3mm"][k],
                    "worn_area_vs_finest": area / farea - 1.0 if farea > 0 else math.nan,
                    "profile_vs_finest_max_um": float(np.max(np.abs(depth - fdepth))) * 1e6,
                })
    return pd.DataFrame(rows, columns=list(STEP_STUDY_COLUMNS))


def settings_with_step(settings, max_depth_per_step_m: float, extra_update: Mapping[str, Any] | None = None):
    """A copy of the campaign ``settings`` with a fixed step, ``update.step_control: max-depth`` with
    ``update.max_depth_per_step`` (m), and optional other update settings (configuration keys, e.g.
    ``{"step_control": "adaptive"}``) replaced, validated again."""
    from wearlib.settings import UpdateSettings

    cfg = settings.update.to_config()
    cfg["step_control"] = "max-depth"
    cfg["max_depth_per_step_mm"] = max_depth_per_step_m * 1e3
    cfg.update(extra_update or {})
    return settings.replace(update=UpdateSettings.from_config(cfg))

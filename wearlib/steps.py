"""The campaign's steps on files: what each workflow rule does, callable without Snakemake.

Each function reads its input files, calls the library, and writes its outputs atomically; settings come as
``wearlib.settings`` sections (or their configuration mappings). The cascade's decisions (compute, carry the
previous files forward after a stop, record a failed simulation) are taken by ``wearlib.update.iteration_action``
from the files the step is given, never from files it was not given.

File layout of one cascade iteration i (the workflow's folders; docs/workflow.md):
``wheel`` (the profile it runs with), ``contact_table`` (that profile's table), ``contacts``/``states``/
``simulation`` (the simulation), ``wear``/``wear_stats``, ``profile_worn`` + ``contact_table_worn`` (the updated
profile and its table: what iteration i + 1 runs with) and ``metrics``.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
from collections.abc import Mapping, Sequence
from typing import Any

from wearlib._io import atomic_output
from wearlib.settings import (
    ContactSettings,
    FastsimSettings,
    Materials,
    ProfileSettings,
    SimulationSettings,
    TrackSettings,
    UpdateSettings,
    WearSettings,
)

__all__ = [
    "CampaignInputError",
    "build_contact_table",
    "check_campaign_inputs",
    "comparison_step",
    "contact_table_step",
    "import_contacts_step",
    "imported_stop_reason",
    "profiles_step",
    "report_iteration_step",
    "simulate_step",
    "summary_step",
    "track_step",
    "update_step",
    "wear_step",
]

log = logging.getLogger("wearlib.steps")
Path_ = str | os.PathLike[str]


def _copy(src: Path_, dst: Path_) -> None:
    with atomic_output(dst) as tmp:
        shutil.copyfile(src, tmp)
    log.info("carried forward %s -> %s", src, dst)


def _previous(path: Path_ | None):
    """The previous iteration's metrics (None for iteration 0)."""
    if path is None:
        return None
    from wearlib.update import read_metrics

    return read_metrics(path)


def _action(previous_metrics: Path_ | None, simulation: Path_ | Any | None = None) -> str:
    """The iteration's action; ``simulation``: its simulation.json, or a SimulationStatus already read."""
    from wearlib.update import CARRY_FAILED, CARRY_STOPPED, iteration_action, read_simulation_status

    prev = _previous(previous_metrics)
    status = (read_simulation_status(simulation) if isinstance(simulation, str | os.PathLike) else simulation)
    action = iteration_action(prev, status)
    if action == CARRY_STOPPED:
        log.info("the cascade stopped before this iteration (iteration %d: %s): carrying forward", prev.iteration,
                 prev.reason)
    elif action == CARRY_FAILED:
        log.info("this iteration's simulation failed: %s", status.reason)
    return action


# ------------------------------------------------------------------------------------------ before any job
class CampaignInputError(ValueError):
    """A file the campaign names is missing or invalid (the message names the file and the problem)."""


def check_campaign_inputs(settings) -> None:
    """Read and validate every file the campaign names before any job runs: the vehicle file, the profile files
    and the track CSV. Raises CampaignInputError with one message naming the setting, the file and the problem.
    """
    from wearlib.profiles import ProfileError, read_profile
    from wearlib.track import Track
    from wearlib.vehicle import VehicleError, load_vehicle

    from wearlib.settings import DYNAMICS_PATCH_METHODS

    if settings.contact.patch not in DYNAMICS_PATCH_METHODS:
        raise CampaignInputError(
            f"contact.patch = {settings.contact.patch!r}: the dynamics (wearlib.vehicle) computes "
            f"{list(DYNAMICS_PATCH_METHODS)} patches")
    try:
        load_vehicle(settings.vehicle)
    except VehicleError as exc:
        raise CampaignInputError(f"vehicle: {exc}") from None
    from wearlib.profiles import s1002

    p = settings.profiles
    try:
        wheel = s1002() if p.wheel.upper() == "S1002" else read_profile(p.wheel, kind="wheel")
        if p.rail.upper() != "UIC60":
            read_profile(p.rail, kind="rail", inclination=p.rail_file_inclination)
    except (ProfileError, OSError) as exc:
        raise CampaignInputError(f"profiles: {exc}") from None
    # the update's worn zone must hold some of the wheel profile (else every update fails after the wear)
    u, step = settings.update, settings.wear.grid_step
    lo, hi = max(u.flange_back_limit, float(wheel.y[0])), min(u.field_side_limit, float(wheel.y[-1]))
    if hi - lo < 3 * step:
        raise CampaignInputError(
            f"update.flange_back_limit_mm ... field_side_limit_mm = {u.flange_back_limit * 1e3:g} ... "
            f"{u.field_side_limit * 1e3:g} leaves less than 3 wear grid steps ({3 * step * 1e3:g} mm) of the wheel "
            f"profile {p.wheel} ({wheel.y[0] * 1e3:g} ... {wheel.y[-1] * 1e3:g} mm) to update; expected limits "
            "around the tread and flange in the profile's coordinates (mm, from the taping line)")
    if settings.track.source != "reference":
        try:
            Track.from_csv(settings.track.source)
        except (ValueError, OSError) as exc:
            raise CampaignInputError(f"track.source: {exc}") from None
    if settings.simulation.imported:
        check_imported_contacts(settings)


def check_imported_contacts(settings) -> None:
    """The contacts file ``simulation.source`` names: valid (wearlib.contacts), every patch on the initial
    wheel profile, and the wheel ``update.wheel`` names among its wheels. Raises CampaignInputError."""
    import numpy as np

    from wearlib.contacts import ContactsError, read_contacts
    from wearlib.profiles import ProfileError, read_profile, s1002

    source = settings.simulation.source
    try:
        df = read_contacts(source)
    except (ContactsError, OSError) as exc:
        raise CampaignInputError(f"simulation.source: {exc}") from None
    p = settings.profiles
    try:
        wheel = s1002() if p.wheel.upper() == "S1002" else read_profile(p.wheel, kind="wheel")
    except (ProfileError, OSError) as exc:  # pragma: no cover - checked before
        raise CampaignInputError(f"profiles: {exc}") from None
    half = df["b"].to_numpy() * np.cos(df["delta"].to_numpy())
    lo, hi = df["y_wheel"].to_numpy() - half, df["y_wheel"].to_numpy() + half
    y0, y1 = float(wheel.y[0]), float(wheel.y[-1])
    tol = settings.wear.grid_step
    bad = (lo < y0 - tol) | (hi > y1 + tol)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise CampaignInputError(
            f"simulation.source: {source}: {int(bad.sum())} patches lie outside the wheel profile "
            f"profiles.wheel = {p.wheel} ({y0 * 1e3:.1f} ... {y1 * 1e3:.1f} mm); the first is row {i}: y_wheel = "
            f"{df['y_wheel'].iat[i] * 1e3:.2f} mm +- {half[i] * 1e3:.2f} mm; expected y_wheel in the coordinates "
            "of the wheel profile the contacts were computed with (profiles.wheel names it)")
    wheels = {f"ws{w}_{s}" for w, s in zip(df["wheelset"], df["side"])}
    wanted = settings.update.wheel
    if wanted.startswith("ws1-"):
        missing = sorted({"ws1_left", "ws1_right"} - wheels)
    elif wanted.startswith("ws"):
        missing = [] if wanted in wheels else [wanted]
    else:
        missing = []
    if missing:
        raise CampaignInputError(
            f"simulation.source: {source} has no contacts of {', '.join(missing)}, which update.wheel = "
            f"{wanted!r} needs; its wheels are {sorted(wheels)}")


def imported_stop_reason(source: str) -> str:
    """The recorded reason why a cascade on imported contacts stops after iteration 0."""
    return (f"iteration 0 ran on the contacts imported from {source} (simulation.source); simulating the worn "
            "profile needs the in-house dynamics (simulation.source: simulate), so the cascade stops here")


def import_contacts_step(source: Path_, out_contacts: Path_, out_states: Path_, out_status: Path_) -> None:
    """Iteration 0 from a contacts file (``simulation.source``): the validated contacts as contacts.parquet,
    the states that are known (distinct t, s, V: an imported run has no body states) and simulation.json
    with status ``imported`` naming the file."""
    from wearlib.contacts import read_contacts, write_contacts
    from wearlib.update import SimulationStatus, write_simulation_status
    from wearlib.vehicle import write_states

    df = read_contacts(source)
    states = df[["t", "s", "V"]].drop_duplicates("t").sort_values("t", kind="stable").reset_index(drop=True)
    log.info("imported %d contact rows (%d time samples, %d wheelsets) from %s", len(df), len(states),
             df["wheelset"].nunique(), source)
    write_contacts(df, out_contacts)
    write_states(states, out_states)
    write_simulation_status(SimulationStatus("imported", f"contacts imported from {source}"), out_status)


# ------------------------------------------------------------------------------------------ mission, profiles
#: The irregularities are generated this far beyond both ends of the track (m): the wheelsets run up to half
#: the vehicle's wheelbase beyond the carbody centre's range.
IRREGULARITY_MARGIN_M = 50.0


def track_step(track: TrackSettings | Mapping[str, Any], out_track: Path_,
               out_irregularities: Path_ | None = None) -> None:
    """The mission as a track CSV: the paper's reference track, or the user's track CSV validated and rewritten;
    and its irregularities (``track.irregularities``) as a CSV (wearlib.track.write_irregularities: no rows when
    off), generated from IRREGULARITY_MARGIN_M before the start to as far beyond the end."""
    from wearlib.track import Track, reference_track

    cfg = TrackSettings.coerce(track)
    source = cfg.source
    result = reference_track() if source == "reference" else Track.from_csv(source)
    log.info("track %s: length %.1f m, running time %.1f s", source, result.length, result.duration)
    result.to_csv(out_track)
    if out_irregularities is not None:
        _write_irregularities(result, cfg, out_irregularities)


def irregularities_step(track: Path_, settings: TrackSettings | Mapping[str, Any], out_irregularities: Path_) -> None:
    """The irregularities of the mission ``track`` (a track CSV of ``track_step``) with the track settings of
    one load case (whose ``track.irregularities`` may override the campaign's), as ``track_step`` writes them."""
    from wearlib.track import Track

    _write_irregularities(Track.from_csv(track), TrackSettings.coerce(settings), out_irregularities)


def _write_irregularities(result, cfg: TrackSettings, out_irregularities: Path_) -> None:
    from wearlib.track import generate_irregularities, write_irregularities

    irr_settings = cfg.irregularities
    irr = None
    if not irr_settings.off:
        irr = generate_irregularities(result.length + 2.0 * IRREGULARITY_MARGIN_M, irr_settings,
                                      start=result.start - IRREGULARITY_MARGIN_M)
        std = irr.std()
        log.info("irregularities %s x %g, seed %d, %g-%g m: %d nodes; std lateral %.2f mm, cross level %.2f mm, "
                 "gauge %.2f mm", irr_settings.spectrum, irr_settings.level, irr_settings.seed,
                 irr_settings.wavelength_min, irr_settings.wavelength_max, irr.s.size, 1e3 * std["lateral"],
                 1e3 * std["cross_level"], 1e3 * std["gauge"])
    else:
        log.info("irregularities off: the smooth design track")
    write_irregularities(irr, irr_settings, out_irregularities)


def profiles_step(profiles: ProfileSettings | Mapping[str, Any], out_wheel: Path_, out_rail: Path_) -> None:
    """The initial profiles: generated (S1002, UIC60 as drawn) or read from the files named; the rail de-inclined."""
    from wearlib.profiles import read_profile, s1002, uic60, write_profile

    cfg = ProfileSettings.coerce(profiles)
    wheel = s1002() if cfg.wheel.upper() == "S1002" else read_profile(cfg.wheel, kind="wheel")
    if cfg.rail.upper() == "UIC60":
        rail = uic60()
    else:
        rail = read_profile(cfg.rail, kind="rail", inclination=cfg.rail_file_inclination).deinclined()
    log.info("wheel: %s; rail: %s (stored inclination %s)", cfg.wheel, cfg.rail, cfg.rail_file_inclination)
    write_profile(wheel, out_wheel)
    write_profile(rail, out_rail)


# ------------------------------------------------------------------------------------------ contact table
def build_contact_table(wheel, rail, contact: ContactSettings | Mapping[str, Any], wheel_radius: float):
    """The contact table of a wheel/rail pair with the campaign's contact settings (wearlib.contact.geometry)."""
    from wearlib.contact.geometry import contact_table

    return contact_table(wheel, rail, **ContactSettings.coerce(contact).table_options(), wheel_radius=wheel_radius)


def contact_table_step(wheel: Path_, rail: Path_, vehicle: Path_, contact: ContactSettings | Mapping[str, Any],
                       out_table: Path_) -> None:
    """The contact table of the initial profile pair (later iterations get theirs from the update)."""
    from wearlib.contact.geometry import save_contact_table
    from wearlib.profiles import read_profile
    from wearlib.vehicle import load_vehicle

    table = build_contact_table(read_profile(wheel), read_profile(rail), contact, load_vehicle(vehicle).wheel_radius)
    log.info("%d shifts, %d rows", table["shift"].nunique(), len(table))
    save_contact_table(table, out_table)


# ------------------------------------------------------------------------------------------ simulation
def _scaled_speeds(track, factor: float):
    """The track with every node speed times ``factor`` (simulation.speed_factor; 1: the track itself)."""
    if factor == 1.0:
        return track
    from wearlib.track import Track

    log.info("speed factor %g: the mission's speeds times %g (top speed %.1f km/h)", factor, factor,
             float(track.speed.max()) * factor * 3.6)
    return Track(track.s, track.curvature, track.cant, track.speed * factor, name=f"{track.name} x{factor:g} speed",
                 rail_distance=track.rail_distance, source=f"{track.name} with simulation.speed_factor = {factor:g}")


def simulate_step(*, table: Path_, wheel: Path_, rail: Path_, track: Path_, vehicle: Path_,
                  materials: Materials | Mapping[str, Any], fastsim: FastsimSettings | Mapping[str, Any],
                  simulation: SimulationSettings | Mapping[str, Any], out_contacts: Path_, out_states: Path_,
                  out_status: Path_, previous_metrics: Path_ | None = None, previous_contacts: Path_ | None = None,
                  previous_states: Path_ | None = None, irregularities: Path_ | None = None,
                  contact: ContactSettings | Mapping[str, Any] | None = None) -> None:
    """Simulate the mission with this iteration's profile: contacts, states and ``simulation.json``. The track's
    speeds are scaled by ``simulation.speed_factor`` (a load case's override; 1 by default).

    ``irregularities``: the track's irregularities CSV (of ``track_step``; None or no rows: smooth track).
    ``contact``: the campaign's contact section, whose patch model the dynamics uses (None: the defaults).

    After a stop the previous iteration's files are carried forward (status ``carried``). A physical failure
    (wearlib.vehicle.SimulationError) with a worn profile is a result: status ``failed`` with its message, the
    previous files carried. The shared iteration-0 simulation (no previous files) has nothing to fall back on:
    there a failure is an error.
    """
    from wearlib.update import CARRY_STOPPED, SimulationStatus, write_simulation_status

    if _action(previous_metrics) == CARRY_STOPPED:
        _copy(previous_contacts, out_contacts)
        _copy(previous_states, out_states)
        write_simulation_status(SimulationStatus("carried", "the cascade stopped before"), out_status)
        return
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile
    from wearlib.track import Track, read_irregularities
    from wearlib.vehicle import SimulationError, decimate_states, load_vehicle, simulate, write_simulation

    settings = SimulationSettings.coerce(simulation)
    mission = _scaled_speeds(Track.from_csv(track), settings.speed_factor)
    if irregularities is not None:
        mission = mission.with_irregularities(read_irregularities(irregularities))
    try:
        result = simulate(load_vehicle(vehicle), mission, read_profile(wheel), read_profile(rail),
                          materials=Materials.coerce(materials), fastsim=FastsimSettings.coerce(fastsim),
                          contact=load_contact_table(table), settings=settings,
                          patch=ContactSettings.coerce(contact) if contact is not None else None)
    except SimulationError as exc:
        if previous_contacts is None:
            raise
        log.error("physical failure with this iteration's profile: %s", exc)
        _copy(previous_contacts, out_contacts)
        _copy(previous_states, out_states)
        write_simulation_status(SimulationStatus("failed", str(exc), exc.t, exc.s, exc.wheelset, exc.side),
                                out_status)
        return
    result = decimate_states(result, settings.states_decimation)
    log.info("%d contact rows, %d state rows (1 in %d output samples)", len(result.contacts), len(result.states),
             settings.states_decimation)
    write_simulation(result, out_contacts, out_states, precision=settings.output_precision)
    write_simulation_status(SimulationStatus("ok"), out_status)


# ------------------------------------------------------------------------------------------ wear
def wear_step(*, contacts: Path_ | None = None, simulation: Path_ | None = None, wheel: Path_, strategy: str,
              wear: WearSettings | Mapping[str, Any], materials: Materials | Mapping[str, Any],
              fastsim: FastsimSettings | Mapping[str, Any], out_wear: Path_, out_stats: Path_,
              previous_metrics: Path_ | None = None, previous_wear: Path_ | None = None,
              previous_stats: Path_ | None = None, load_cases: Sequence[Mapping[str, Any]] = (),
              out_status: Path_ | None = None, contact: ContactSettings | Mapping[str, Any] | None = None,
              rail: Path_ | None = None, table: Path_ | None = None) -> None:
    """The mission wear of this iteration with the cascade's strategy; carried forward after a stop or a
    failed simulation (the update then passes the profile through or marks the cascade unstable). ``contact``:
    the campaign's contact section (its patch model); ``rail``, ``table``: the rail profile and the contact
    table the dynamics ran with, which the kik-piotrowski local wear needs (wearlib.wear.compute_wear).

    ``load_cases``: the mission's weighted load cases, each ``{name, weight, contacts, simulation, materials,
    overrides}`` (its simulation's files, its materials, its overrides for the record; a key left out takes the
    argument of that name): each case's wear is computed with its own materials, and the mission wear is their
    weighted sum (wearlib.wear.combine_wear), with each case's record in wear_stats.json (not for one case
    without overrides: the files are then those of its wear alone). Empty: one case ``nominal`` of weight 1 on
    ``contacts``. A failed simulation in any case fails the iteration.
    ``out_status``: where to write the iteration's simulation status combined over the cases (what the update
    reads when there are several)."""
    from wearlib.update import COMPUTE, read_simulation_status, write_simulation_status

    cases = [dict(c) for c in load_cases] or [{"name": "nominal", "weight": 1.0}]
    for case in cases:
        case.setdefault("contacts", contacts)
        case.setdefault("simulation", simulation)
        case.setdefault("materials", materials)
        case.setdefault("overrides", {})
    statuses = [read_simulation_status(c["simulation"]) for c in cases]
    status = statuses[0] if len(cases) == 1 else _combined_status(statuses, [c["name"] for c in cases])
    if out_status is not None:
        write_simulation_status(status, out_status)
    if _action(previous_metrics, status) != COMPUTE:
        _copy(previous_wear, out_wear)
        _copy(previous_stats, out_stats)
        return
    from wearlib.profiles import read_profile
    from wearlib.wear import combine_wear, compute_wear, write_wear

    profile, wear_settings, fastsim_settings = read_profile(wheel), WearSettings.coerce(wear), \
        FastsimSettings.coerce(fastsim)
    patch_inputs = _patch_inputs(contact, rail, table)
    results = []
    for case in cases:
        results.append(compute_wear(case["contacts"], strategy, profile, wear_settings,
                                    materials=Materials.coerce(case["materials"]), fastsim=fastsim_settings,
                                    **patch_inputs))
        log.info("load case %s (weight %g): strategy %s, wear computed in %.2f s", case["name"], case["weight"],
                 strategy, results[-1].seconds)
    if len(cases) == 1 and not cases[0]["overrides"]:  # the default mission: today's files, byte for byte
        result = results[0]
    else:
        result = combine_wear(results, [c["weight"] for c in cases], [c["name"] for c in cases],
                              [c["overrides"] for c in cases])
    if len(cases) > 1:
        log.info("mission wear = the weighted sum of %d load cases; shares of the worn area: %s", len(cases),
                 ", ".join(f"{r['name']} {r['worn_area_share']:.3f}" for r in result.load_cases))
    write_wear(result, out_wear, out_stats)


def _combined_status(statuses: Sequence[Any], names: Sequence[str]):
    """The iteration's simulation status over its load cases: ``failed`` when a case failed (the first failed
    case's message, naming it, and where), else the cases' common status (``ok``, ``carried``)."""
    from wearlib.update import SimulationStatus

    failed = [(n, st) for n, st in zip(names, statuses) if st.status == "failed"]
    if failed:
        name, st = failed[0]
        more = f" (and {len(failed) - 1} more load case(s): {', '.join(n for n, _ in failed[1:])})" if len(
            failed) > 1 else ""
        return SimulationStatus("failed", f"load case {name}: {st.reason}{more}", st.t_s, st.s_m, st.wheelset,
                                st.side)
    kinds = sorted({st.status for st in statuses})
    if len(kinds) == 1:
        return SimulationStatus(kinds[0], statuses[0].reason)
    return SimulationStatus("ok", "; ".join(f"load case {n}: {st.status}" for n, st in zip(names, statuses)))


def _patch_inputs(contact, rail: Path_ | None, table: Path_ | None) -> dict[str, Any]:
    """compute_wear's ``contact``, ``rail_profile`` and ``contact_table`` from the step's arguments."""
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile

    return {"contact": None if contact is None else ContactSettings.coerce(contact),
            "rail_profile": None if rail is None else read_profile(rail),
            "contact_table": None if table is None else load_contact_table(table)}


def comparison_step(*, contacts: Path_, wheel: Path_, strategies: Sequence[str],
                    wear: WearSettings | Mapping[str, Any], materials: Materials | Mapping[str, Any],
                    fastsim: FastsimSettings | Mapping[str, Any], out_areas: Path_, out_peaks: Path_,
                    out_depth: Path_, out_timings: Path_, out_figure_global: Path_, out_figure_local: Path_,
                    contact: ContactSettings | Mapping[str, Any] | None = None, rail: Path_ | None = None,
                    table: Path_ | None = None) -> None:
    """The paper's experiment: every strategy on the same iteration-0 simulation, its tables and Figures 2, 3
    (``contact``, ``rail``, ``table``: as for ``wear_step``)."""
    from wearlib.profiles import read_profile
    from wearlib.report.wear import plot_global_vs_local, plot_local_strategies
    from wearlib.wear.compare import compare_strategies, write_comparison

    comparison = compare_strategies(contacts, read_profile(wheel), WearSettings.coerce(wear),
                                    materials=Materials.coerce(materials), fastsim=FastsimSettings.coerce(fastsim),
                                    strategies=list(strategies), **_patch_inputs(contact, rail, table))
    log.info("worn area per strategy (leading wheelset, left wheel):\n%s", comparison.areas.to_string())
    log.info("wall time per strategy:\n%s", comparison.timings.to_string())
    log.info("%d global-wear peaks", len(comparison.peaks))
    write_comparison(comparison, out_areas, out_peaks, out_depth, out_timings)
    plot_global_vs_local(comparison, out_figure_global)
    plot_local_strategies(comparison, out_figure_local)


# ------------------------------------------------------------------------------------------ update
def update_step(*, wheel: Path_, table: Path_, wear: Path_, wear_stats: Path_, simulation: Path_, rail: Path_,
                vehicle: Path_, update: UpdateSettings | Mapping[str, Any],
                contact: ContactSettings | Mapping[str, Any], iteration: int, max_iterations: int,
                out_profile: Path_, out_table: Path_, out_metrics: Path_, previous_metrics: Path_ | None = None,
                no_next_simulation: str = "", contacts: Path_ | None = None,
                previous_wear: Path_ | None = None) -> None:
    """Scale and smooth the mission wear, remove it from the profile, build the new profile's contact table (the
    next iteration's), record the metrics; after a stop pass through, after a failed simulation mark unstable.
    ``previous_wear``: the previous iteration's wear.csv (iteration >= 1), which sizes an adaptive step.
    ``no_next_simulation``: why the next iteration cannot be simulated (imported contacts): a step that would
    continue stops the cascade (status ``no-dynamics``) with this reason. ``contacts``: the mission's contacts
    file, whose patch semi-axes the new profile's ripple index is measured against."""
    from wearlib.contact.geometry import load_contact_table, save_contact_table
    from wearlib.profiles import read_profile, write_profile
    from wearlib.update import (
        CARRY_FAILED,
        CARRY_STOPPED,
        failed_simulation_update,
        pass_through,
        read_simulation_status,
        update_iteration,
        write_metrics,
    )
    from wearlib.wear import read_wear

    settings = UpdateSettings.coerce(update)
    previous = _previous(previous_metrics)
    action = _action(previous_metrics, simulation)
    profile = read_profile(wheel)
    current_table = load_contact_table(table)
    if action == CARRY_STOPPED:
        result = pass_through(profile, previous, iteration, current_table)
    elif action == CARRY_FAILED:
        result = failed_simulation_update(profile, previous, read_simulation_status(simulation).reason,
                                          iteration=iteration, max_iterations=max_iterations, settings=settings,
                                          contact_table=current_table)
    else:
        from wearlib.vehicle import load_vehicle

        rail_profile = read_profile(rail)
        wheel_radius = load_vehicle(vehicle).wheel_radius
        wear_table = read_wear(wear)
        with open(wear_stats, encoding="utf-8") as f:
            mission_distance = float(json.load(f)["track_length_m"])  # the distance the mission wear covers
        patches = None
        if contacts is not None:
            import pandas as pd

            patches = pd.read_parquet(contacts, columns=["wheelset", "side", "y_wheel", "b"])
        result = update_iteration(
            profile, wear_table.grid, wear_table.depth, mission_distance, iteration=iteration,
            max_iterations=max_iterations, settings=settings, previous_metrics=previous,
            contact_table=current_table,
            new_contact_table=lambda p: build_contact_table(p, rail_profile, contact, wheel_radius),
            no_next_simulation=no_next_simulation, contacts=patches,
            previous_wear_depth=read_wear(previous_wear).depth if previous_wear is not None else None)
    log.info("status %s %s", result.metrics.status, result.metrics.reason)
    write_profile(result.profile, out_profile)
    save_contact_table(result.contact_table if result.contact_table is not None else current_table, out_table)
    write_metrics(result.metrics, out_metrics)


# ------------------------------------------------------------------------------------------ reports
def report_iteration_step(*, wheel: Path_, profile_worn: Path_, wear: Path_, table: Path_, metrics: Path_,
                          update: UpdateSettings | Mapping[str, Any], title: str, out_png: Path_, out_svg: Path_,
                          wear_stats: Path_ | None = None) -> None:
    """The per-iteration figure (wearlib.report.iteration); with ``wear_stats`` its load cases, their weights
    and shares of the worn area."""
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile
    from wearlib.report.iteration import write_iteration_report
    from wearlib.update import read_metrics
    from wearlib.wear import read_wear

    wear_table = read_wear(wear)
    m = read_metrics(metrics)
    load_cases = None
    if wear_stats is not None:
        with open(wear_stats, encoding="utf-8") as f:
            load_cases = json.load(f).get("load_cases")
    write_iteration_report([out_png, out_svg], current=read_profile(wheel), new=read_profile(profile_worn),
                           wear_grid=wear_table.grid, wear_depth=wear_table.depth,
                           contact_table=load_contact_table(table), metrics=m,
                           update_settings=UpdateSettings.coerce(update), title=f"{title} ({m.status})",
                           load_cases=load_cases)


def summary_step(*, metrics: Sequence[Path_], profiles: Sequence[Path_], initial: Path_, track: Path_,
                 benchmarks: Sequence[Path_], benchmark_root: Path_, update: UpdateSettings | Mapping[str, Any],
                 outputs: Mapping[str, Path_], out_track_figure: Path_, wear_stats: Sequence[Path_] = (),
                 initial_dir: Path_ | None = None) -> None:
    """Campaign tables and figures (wearlib.report.summary) and the track figure (wearlib.report.track)."""
    from wearlib.profiles import read_profile
    from wearlib.report.summary import write_summary
    from wearlib.report.track import plot_track
    from wearlib.track import Track

    tables = write_summary(outputs, metrics_paths=list(metrics), profile_paths=list(profiles),
                           initial_profile=read_profile(initial), benchmark_paths=list(benchmarks),
                           benchmark_root=benchmark_root, update_settings=UpdateSettings.coerce(update),
                           wear_stats_paths=list(wear_stats), initial_dir=initial_dir)
    log.info("distance to the first limit:\n%s", tables["limits"].to_string())
    log.info("stability of the updated profiles:\n%s", tables["stability"].to_string())
    log.info("strategies at equal distance:\n%s", tables["equal_distance"].to_string())
    log.info("timings:\n%s", tables["timings"].to_string())
    disk = tables["disk"]
    if len(disk):
        total = disk.iloc[-1]
        log.info("disk: %.1f MB in %d folders, %.2f MB per simulated km", total["mb"], len(disk) - 1,
                 total["mb_per_simulated_km"])
    plot_track(Track.from_csv(track), out_track_figure)

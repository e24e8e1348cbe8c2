"""Rule update: scale and smooth the mission wear, remove it from the profile, record the stability metrics
(wearlib.update.update_iteration; after a stop, its pass-through).

If this iteration's simulation failed physically (simulation.json, see simulate.py) the profile is not
changed and the cascade stops as ``unstable`` with the simulation's message; the metrics of the unchanged
profile are recorded as for a refused update (wearlib.update.decide_status).
"""

import json

from _wf import build_contact_table, run, simulation_failed


def _failed_simulation_metrics(profile, table, previous, reason, iteration, max_iterations, update_cfg):
    """metrics.json of an iteration whose simulation failed: no step, the profile unchanged, unstable."""
    from wearlib.update import decide_status, is_stopped, stability_metrics, validate_update_config

    if is_stopped(previous):  # cannot happen: a stopped cascade does not simulate
        raise RuntimeError("simulation failed in a stopped cascade")
    cfg = validate_update_config(update_cfg)
    cumulative = float(previous["cumulative_distance_m"]) if previous else 0.0
    metrics = {
        "iteration": iteration, "max_iterations": max_iterations, "valid": False,
        "reason": f"simulation failed with this profile: {reason}",
        "scale": 0.0, "step_distance_m": 0.0, "cumulative_distance_m": cumulative,
        "start_distance_m": cumulative, "max_depth_m": 0.0, "max_depth_y_m": None, "worn_area_m2": 0.0,
        "simulation_failed": True, **stability_metrics(profile, profile, update_cfg, table),
    }
    status, why, reached = decide_status(metrics, cfg, iteration, max_iterations)
    metrics.update({"status": status, "reason": why, "limits_reached": reached,
                    "stopped_at_iteration": iteration if status in ("unstable", "limit-reached") else None})
    return metrics


def main(sm, log):
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile, write_profile
    from wearlib.update import is_stopped, read_metrics, update_iteration, write_metrics
    from wearlib.vehicle import load_vehicle
    from wearlib.wear import read_wear

    previous = read_metrics(sm.input.previous_metrics) if "previous_metrics" in sm.input.keys() else None
    profile = read_profile(sm.input.wheel)
    table = load_contact_table(sm.input.table)
    failure = None if is_stopped(previous) else simulation_failed(sm, log)
    if failure is not None:
        new = profile
        metrics = _failed_simulation_metrics(profile, table, previous, failure, sm.params.iteration,
                                             sm.params.max_iterations, sm.params.update_cfg)
    else:
        rail = read_profile(sm.input.rail)
        wheel_radius = load_vehicle(sm.input.vehicle).wheel_radius
        wear = read_wear(sm.input.wear)
        with open(sm.input.stats, encoding="utf-8") as f:
            mission_distance = float(json.load(f)["track_length_m"])  # the distance the mission wear covers
        new, metrics = update_iteration(
            profile,
            wear.grid,
            wear.depth,
            mission_distance,
            iteration=sm.params.iteration,
            max_iterations=sm.params.max_iterations,
            config=sm.params.update_cfg,
            previous_metrics=previous,
            contact_table=table,
            contact_table_profile="current",
            # conicity and contact-point jumps of the *new* profile, with the campaign's contact settings
            new_contact_table=lambda p: build_contact_table(p, rail, sm.params.contact, wheel_radius),
        )
    log.info("status %s %s", metrics["status"], metrics.get("reason", ""))
    write_profile(new, sm.output.profile)
    write_metrics(metrics, sm.output.metrics)


run(snakemake, main)  # noqa: F821

"""Rule update: scale and smooth the mission wear, remove it from the profile, record the stability metrics
(wearlib.update.update_iteration; after a stop, its pass-through)."""

import json

from _wf import run


def main(sm, log):
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile, write_profile
    from wearlib.update import read_metrics, update_iteration, write_metrics
    from wearlib.wear import read_wear

    previous = read_metrics(sm.input.previous_metrics) if "previous_metrics" in sm.input.keys() else None
    wear = read_wear(sm.input.wear)
    with open(sm.input.stats, encoding="utf-8") as f:
        mission_distance = float(json.load(f)["track_length_m"])  # the distance the mission wear covers
    new, metrics = update_iteration(
        read_profile(sm.input.wheel),
        wear.grid,
        wear.depth,
        mission_distance,
        iteration=sm.params.iteration,
        max_iterations=sm.params.max_iterations,
        config=sm.params.update_cfg,
        previous_metrics=previous,
        contact_table=load_contact_table(sm.input.table),
        contact_table_profile="current",
    )
    log.info("status %s %s", metrics["status"], metrics.get("reason", ""))
    write_profile(new, sm.output.profile)
    write_metrics(metrics, sm.output.metrics)


run(snakemake, main)  # noqa: F821

"""Rule update: scale, smooth and remove the mission wear, build the new profile's contact table, record the
metrics and the decision (wearlib.steps.update_step)."""

from _wf import optional, run

from wearlib.update.carry import carry_update


def main(sm):
    if carry_update(previous_metrics=optional(sm, "previous_metrics"), wheel=sm.input.wheel, table=sm.input.table,
                    iteration=sm.params.iteration, out_profile=sm.output.profile, out_table=sm.output.table,
                    out_metrics=sm.output.metrics):
        return  # the cascade stopped before: profile and table passed through, metrics "stopped"
    from wearlib.steps import update_step

    update_step(wheel=sm.input.wheel, table=sm.input.table, wear=sm.input.wear, wear_stats=sm.input.stats,
                simulation=sm.input.simulation, rail=sm.input.rail, vehicle=sm.input.vehicle,
                update=sm.params.update_settings, contact=sm.params.contact, iteration=sm.params.iteration,
                max_iterations=sm.params.max_iterations, out_profile=sm.output.profile, out_table=sm.output.table,
                out_metrics=sm.output.metrics, previous_metrics=optional(sm, "previous_metrics"),
                no_next_simulation=sm.params.no_next_simulation, contacts=sm.input.contacts,
                previous_wear=optional(sm, "previous_wear"))


run(snakemake, main)  # noqa: F821

"""Rule contact_table: the contact table of this iteration's wheel profile on the rail."""

from _wf import build_contact_table, carry_forward, cascade_stopped, run


def main(sm, log):
    if cascade_stopped(sm, log):
        carry_forward(sm.input.previous, sm.output.table, log)
        return
    from wearlib.contact.geometry import save_contact_table
    from wearlib.profiles import read_profile
    from wearlib.vehicle import load_vehicle

    table = build_contact_table(read_profile(sm.input.wheel), read_profile(sm.input.rail), sm.params.contact,
                                load_vehicle(sm.input.vehicle).wheel_radius)
    log.info("%d shifts, %d rows", table["shift"].nunique(), len(table))
    save_contact_table(table, sm.output.table)


run(snakemake, main)  # noqa: F821

"""Rule contact_table: the contact table of this iteration's wheel profile on the rail."""

from _wf import carry_forward, cascade_stopped, run


def main(sm, log):
    if cascade_stopped(sm, log):
        carry_forward(sm.input.previous, sm.output.table, log)
        return
    import numpy as np

    from wearlib.contact.geometry import contact_table, save_contact_table
    from wearlib.profiles import read_profile
    from wearlib.vehicle import load_vehicle

    c = sm.params.contact
    wheel = read_profile(sm.input.wheel)
    rail = read_profile(sm.input.rail)
    vehicle = load_vehicle(sm.input.vehicle)
    n = int(round((c["shift_max_m"] - c["shift_min_m"]) / c["shift_step_m"])) + 1
    shifts = np.linspace(c["shift_min_m"], c["shift_max_m"], n)
    table = contact_table(
        wheel,
        rail,
        gauge=c["gauge_m"],
        flange_back_distance=c["flange_back_distance_m"],
        inclination=c["rail_inclination"],
        shifts=shifts,
        wheel_radius=vehicle.wheel_radius,
    )
    log.info("%d shifts, %d rows", n, len(table))
    save_contact_table(table, sm.output.table)


run(snakemake, main)  # noqa: F821

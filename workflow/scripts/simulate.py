"""Rule simulate: the mission with this iteration's profile (wearlib.vehicle.simulate)."""

from pathlib import Path

from _wf import carry_forward, cascade_stopped, run


def main(sm, log):
    if cascade_stopped(sm, log):
        carry_forward(sm.input.previous, sm.output.contacts, log)
        carry_forward(Path(sm.input.previous).with_name("states.parquet"), sm.output.states, log)
        return
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile
    from wearlib.track import Track
    from wearlib.vehicle import load_vehicle, simulate, write_simulation

    vehicle = load_vehicle(sm.input.vehicle)
    track = Track.from_csv(sm.input.track)
    result = simulate(
        vehicle,
        track,
        read_profile(sm.input.wheel),
        read_profile(sm.input.rail),
        contact=load_contact_table(sm.input.table),
        output_rate_hz=sm.params.simulation["output_rate_hz"],
    )
    log.info("%d contact rows, %d state rows", len(result.contacts), len(result.states))
    write_simulation(result, sm.output.contacts, sm.output.states)


run(snakemake, main)  # noqa: F821

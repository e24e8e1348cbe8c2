"""Rule simulate: the mission with this iteration's profile (wearlib.vehicle.simulate).

Writes contacts.parquet, states.parquet and simulation.json (``status``: "ok", "carried" after a stop, or
"failed"). A physical failure (wearlib.vehicle.SimulationError: derailment, loss of contact, ...) with a
worn profile (iteration >= 1) does not kill the workflow: it is recorded in simulation.json, the previous
iteration's files are carried forward, and the update marks the cascade unstable with the failure's message.
The shared iteration-0 simulation has nothing to fall back on: there a failure is an error.
"""

from pathlib import Path

from _wf import carry_forward, cascade_stopped, run

from wearlib._io import write_json_atomic


def _carry(sm, log):
    carry_forward(sm.input.previous, sm.output.contacts, log)
    carry_forward(Path(sm.input.previous).with_name("states.parquet"), sm.output.states, log)


def main(sm, log):
    if cascade_stopped(sm, log):
        _carry(sm, log)
        write_json_atomic(sm.output.status, {"status": "carried", "reason": "the cascade stopped before"})
        return
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile
    from wearlib.track import Track
    from wearlib.vehicle import SimulationError, load_vehicle, simulate, write_simulation

    vehicle = load_vehicle(sm.input.vehicle)
    track = Track.from_csv(sm.input.track)
    try:
        result = simulate(
            vehicle,
            track,
            read_profile(sm.input.wheel),
            read_profile(sm.input.rail),
            contact=load_contact_table(sm.input.table),
            output_rate_hz=sm.params.simulation["output_rate_hz"],
        )
    except SimulationError as exc:
        if "previous" not in sm.input.keys():
            raise
        log.error("physical failure with this iteration's profile: %s", exc)
        _carry(sm, log)
        write_json_atomic(sm.output.status, {
            "status": "failed", "reason": str(exc), "t_s": exc.t, "s_m": exc.s,
            "wheelset": exc.wheelset, "side": exc.side,
        })
        return
    log.info("%d contact rows, %d state rows", len(result.contacts), len(result.states))
    write_simulation(result, sm.output.contacts, sm.output.states)
    write_json_atomic(sm.output.status, {"status": "ok", "reason": ""})


run(snakemake, main)  # noqa: F821

"""Rule wear: the mission wear of this iteration with the cascade's strategy (wearlib.wear.compute_wear).

After a stop, or when this iteration's simulation failed, the previous iteration's wear is carried forward
(the update then passes the profile through or marks the cascade unstable).
"""

from _wf import carry_forward, cascade_stopped, run, simulation_failed


def main(sm, log):
    if cascade_stopped(sm, log) or simulation_failed(sm, log):
        carry_forward(sm.input.previous, sm.output.wear, log)
        carry_forward(sm.input.previous.replace("wear.csv", "wear_stats.json"), sm.output.stats, log)
        return
    from wearlib.contacts import read_contacts
    from wearlib.profiles import read_profile
    from wearlib.wear import compute_wear, write_wear

    result = compute_wear(
        read_contacts(sm.input.contacts), sm.wildcards.strategy, read_profile(sm.input.wheel), sm.params.wear_cfg
    )
    log.info("strategy %s: wear computed in %.2f s", sm.wildcards.strategy, result.seconds)
    write_wear(result, sm.output.wear, sm.output.stats)


run(snakemake, main)  # noqa: F821

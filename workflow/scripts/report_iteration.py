"""Rule report_iteration: the per-iteration figure (wearlib.report.iteration.write_iteration_report)."""

from _wf import run


def main(sm, log):
    from wearlib.contact.geometry import load_contact_table
    from wearlib.profiles import read_profile
    from wearlib.report.iteration import write_iteration_report
    from wearlib.update import read_metrics
    from wearlib.wear import read_wear

    wear = read_wear(sm.input.wear)
    metrics = read_metrics(sm.input.metrics)
    write_iteration_report(
        [sm.output.png, sm.output.svg],
        current=read_profile(sm.input.wheel),
        new=read_profile(sm.input.profile),
        wear_grid=wear.grid,
        wear_depth=wear.depth,
        contact_table=load_contact_table(sm.input.table),
        metrics=metrics,
        update_config=sm.params.update_cfg,
        title=f"{sm.params.campaign}: {sm.wildcards.strategy}, iteration {int(sm.wildcards.iteration)} "
        f"({metrics['status']})",
    )


run(snakemake, main)  # noqa: F821

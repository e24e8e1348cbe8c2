"""Rule comparison: the paper's experiment, every strategy on the same iteration-0 simulation
(wearlib.wear.compare.compare_strategies; figures from wearlib.report.wear)."""

from _wf import run


def main(sm, log):
    from wearlib.profiles import read_profile
    from wearlib.report.wear import plot_global_vs_local, plot_local_strategies
    from wearlib.wear.compare import compare_strategies, write_comparison

    comparison = compare_strategies(
        sm.input.contacts, read_profile(sm.input.wheel), sm.params.wear_cfg, strategies=sm.params.strategies
    )
    log.info("worn area per strategy (leading wheelset, left wheel):\n%s", comparison.areas.to_string())
    log.info("%d global-wear peaks", len(comparison.peaks))
    write_comparison(comparison, sm.output.areas, sm.output.peaks, sm.output.depth)
    plot_global_vs_local(comparison, sm.output.figure_global)
    plot_local_strategies(comparison, sm.output.figure_local)


run(snakemake, main)  # noqa: F821

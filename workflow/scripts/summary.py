"""Rule summary: campaign tables and figures (wearlib.report.summary.write_summary) and the track figure
(wearlib.report.track.plot_track)."""

from _wf import run


def main(sm, log):
    from wearlib.profiles import read_profile
    from wearlib.report.summary import write_summary
    from wearlib.report.track import plot_track
    from wearlib.track import Track

    tables = write_summary(
        {k: sm.output[k] for k in ("metrics", "limits", "timings", "evolution", "metrics_figure",
                                   "limits_figure", "timings_figure")},
        metrics_paths=list(sm.input.metrics),
        profile_paths=list(sm.input.profiles),
        initial_profile=read_profile(sm.input.initial),
        benchmark_paths=list(sm.input.benchmarks),
        benchmark_root=sm.params.benchmark_root,
        update_config=sm.params.update_cfg,
    )
    log.info("distance to the first limit:\n%s", tables["limits"].to_string())
    log.info("timings:\n%s", tables["timings"].to_string())
    plot_track(Track.from_csv(sm.input.track), sm.output.track_figure)


run(snakemake, main)  # noqa: F821

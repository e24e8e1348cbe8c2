"""Rule summary: campaign tables and figures (wearlib.steps.summary_step)."""

from _wf import run

from wearlib.steps import summary_step


def main(sm):
    outputs = {k: sm.output[k] for k in ("metrics", "limits", "stability", "equal_distance", "rail_wear", "timings",
                                         "disk", "evolution", "metrics_figure", "limits_figure", "timings_figure")}
    summary_step(metrics=list(sm.input.metrics), profiles=list(sm.input.profiles), initial=sm.input.initial,
                 wear_stats=list(sm.input.wear_stats),
                 track=sm.input.track, benchmarks=list(sm.input.benchmarks), benchmark_root=sm.params.benchmark_root,
                 initial_dir=sm.params.initial_dir,
                 update=sm.params.update_settings, outputs=outputs, out_track_figure=sm.output.track_figure)


run(snakemake, main)  # noqa: F821

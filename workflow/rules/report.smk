# Figures: per iteration (wearlib.report.iteration), campaign summary (wearlib.report.summary), track.


def previous_figures(wildcards) -> dict:
    """For iteration >= 1: the previous iteration's figures (previous_png, previous_svg)."""
    it = int(wildcards.iteration)
    if it == 0:
        return {}
    prev = iteration_dir(wildcards.strategy, it - 1)
    return {"previous_png": f"{prev}/figures/iteration.png", "previous_svg": f"{prev}/figures/iteration.svg"}


rule report_iteration:
    """Profile overlay, wear per wheel of the leading wheelset, contact-point map, rolling radius difference,
    metrics of one iteration of one cascade."""
    input:
        # the previous iteration's figure: copied after a stop (nothing changed since the stopping iteration)
        unpack(previous_figures),
        wheel=lambda w: wheel_profile_of(w.strategy, int(w.iteration)),
        profile=f"{ITER}/profile_worn.csv",
        wear=f"{ITER}/wear.csv",
        wear_stats=f"{ITER}/wear_stats.json",
        table=lambda w: contact_table_of(w.strategy, int(w.iteration)),
        metrics=f"{ITER}/metrics.json",
    output:
        png=report(
            f"{ITER}/figures/iteration.png",
            caption="../report/iteration.rst",
            category="Iterations",
            subcategory="{strategy}",
            labels={"strategy": "{strategy}", "iteration": "{iteration}"},
        ),
        svg=f"{ITER}/figures/iteration.svg",
    params:
        campaign=CAMPAIGN,
        update_settings=CFG["update"],
    log:
        log_of("report_iteration", "{strategy}/iter_{iteration}"),
    benchmark:
        bench_of("report_iteration", "{strategy}/iter_{iteration}")
    threads: 1
    resources:
        **RES["report"],
    script:
        "../scripts/report_iteration.py"


rule summary:
    """Campaign summary: profile evolution per strategy, metrics against distance with the maintenance limits,
    predicted distance to the first limit, the track, and the timing table from the benchmark files."""
    input:
        metrics=all_metrics(),
        profiles=[f"{iteration_dir(s, i)}/profile_worn.csv" for s in STRATEGIES for i in range(N_ITERATIONS)],
        wear_stats=[f"{iteration_dir(s, i)}/wear_stats.json" for s in STRATEGIES for i in range(N_ITERATIONS)],
        initial=f"{INITIAL}/wheel.csv",
        track=f"{RESULTS}/track.csv",
        benchmarks=all_benchmarks(),
    output:
        metrics=report(f"{RESULTS}/summary/metrics.csv", caption="../report/table_metrics.rst",
                       category="Summary tables"),
        limits=report(f"{RESULTS}/summary/distance_to_limit.csv", caption="../report/table_limits.rst",
                      category="Summary tables"),
        stability=report(f"{RESULTS}/summary/stability.csv", caption="../report/table_stability.rst",
                         category="Summary tables"),
        equal_distance=report(f"{RESULTS}/summary/strategies_at_equal_distance.csv",
                              caption="../report/table_equal.rst", category="Summary tables"),
        rail_wear=report(f"{RESULTS}/summary/wear_per_iteration.csv", caption="../report/table_rail.rst",
                         category="Summary tables"),
        timings=f"{RESULTS}/summary/timings.csv",
        disk=report(f"{RESULTS}/summary/disk.csv", caption="../report/table_disk.rst", category="Summary tables"),
        evolution=report(
            f"{RESULTS}/summary/profile_evolution.png",
            caption="../report/profile_evolution.rst",
            category="Summary",
        ),
        metrics_figure=report(
            f"{RESULTS}/summary/metrics.png",
            caption="../report/metrics.rst",
            category="Summary",
        ),
        limits_figure=report(
            f"{RESULTS}/summary/distance_to_limit.png",
            caption="../report/distance_to_limit.rst",
            category="Summary",
        ),
        timings_figure=report(
            f"{RESULTS}/summary/timings.png",
            caption="../report/timings.rst",
            category="Summary",
        ),
        track_figure=report(
            f"{RESULTS}/summary/track.png",
            caption="../report/track.rst",
            category="Summary",
        ),
    params:
        benchmark_root=BENCH,
        initial_dir=INITIAL,
        update_settings=CFG["update"],
    log:
        log_of("summary", "summary"),
    benchmark:
        bench_of("summary", "summary")
    threads: 1
    resources:
        **RES["report"],
    script:
        "../scripts/summary.py"

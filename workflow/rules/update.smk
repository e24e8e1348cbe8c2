# Step control, smoothing, profile update and stability metrics of one iteration (wearlib.update).


rule update:
    """Scale and smooth the mission wear, remove it from the profile, record the stability metrics."""
    input:
        unpack(previous_iteration),
        wheel=lambda w: wheel_profile_of(w.strategy, int(w.iteration)),
        wear=f"{ITER}/wear.csv",
        stats=f"{ITER}/wear_stats.json",
        simulation=lambda w: f"{simulation_dir(w.strategy, int(w.iteration))}/simulation.json",
        table=lambda w: f"{simulation_dir(w.strategy, int(w.iteration))}/contact_table.parquet",
        rail=f"{INITIAL}/rail.csv",
        vehicle=config["vehicle"],
    output:
        profile=f"{ITER}/profile_worn.csv",
        metrics=f"{ITER}/metrics.json",
    params:
        update_cfg=config["update"],
        contact=config["contact"],
        iteration=lambda w: int(w.iteration),
        max_iterations=N_ITERATIONS,
    log:
        log_of("update", "{strategy}/iter_{iteration}"),
    benchmark:
        bench_of("update", "{strategy}/iter_{iteration}")
    threads: 1
    resources:
        **RES["light"],
    script:
        "../scripts/update.py"

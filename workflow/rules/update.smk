# Step control, smoothing, profile update and stability metrics of one iteration (wearlib.update).


rule update:
    """Scale and smooth the mission wear, remove it from the profile, build the new profile's contact table (the
    next iteration's), record the metrics and the decision."""
    input:
        # the previous iteration's metrics and mission wear (the adaptive step control sizes on the rate's change)
        unpack(lambda w: previous_iteration(w, "wear.csv")),
        wheel=lambda w: wheel_profile_of(w.strategy, int(w.iteration)),
        table=lambda w: contact_table_of(w.strategy, int(w.iteration)),
        wear=f"{ITER}/wear.csv",
        stats=f"{ITER}/wear_stats.json",
        simulation=lambda w: simulation_status_of(w.strategy, int(w.iteration)),
        contacts=lambda w: simulation_contacts_of(w.strategy, int(w.iteration)),
        rail=f"{INITIAL}/rail.csv",
        vehicle=SETTINGS.vehicle,
    output:
        profile=f"{ITER}/profile_worn.csv",
        table=f"{ITER}/contact_table_worn.parquet",
        metrics=f"{ITER}/metrics.json",
    params:
        update_settings=CFG["update"],
        contact=CFG["contact"],
        iteration=lambda w: int(w.iteration),
        max_iterations=N_ITERATIONS,
        # imported contacts (simulation.source): the cascade stops after iteration 0, with this reason
        no_next_simulation=lambda w: NO_NEXT_SIMULATION if int(w.iteration) == 0 else "",
    log:
        log_of("update", "{strategy}/iter_{iteration}"),
    benchmark:
        bench_of("update", "{strategy}/iter_{iteration}")
    threads: 1
    resources:
        **RES["contact_table"],
    script:
        "../scripts/update.py"

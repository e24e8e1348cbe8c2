# Mission wear of one iteration with the cascade's strategy, and the single-pass comparison of every strategy.
# With several load cases the wear job reads every case's simulation, computes each case's wear with its
# settings and writes their weighted sum, and the iteration's simulation status combined over the cases.

# the load cases as the wear step takes them (without their files: the script adds each case's inputs)
WEAR_CASES = [{"name": c.name, "weight": c.weight, "overrides": dict(c.overrides),
               "materials": CASE_CFG[c.name]["materials"]} for c in LOAD_CASES]
WEAR_STATUS = {"status": f"{ITER}/simulation.json"} if MULTI_CASE else {}
# the comparison (the paper's experiment) runs on the first load case's iteration-0 simulation
COMPARISON_SIM = f"{INITIAL}/case_{CASE_NAMES[0]}" if MULTI_CASE else INITIAL


rule wear:
    """Archard wear of the mission with this cascade's strategy (wearlib.wear.compute_wear)."""
    input:
        unpack(lambda w: previous_iteration(w, "wear.csv", "wear_stats.json")),
        unpack(lambda w: case_files(simulation_dir(w.strategy, int(w.iteration)), "contacts.parquet")),
        unpack(lambda w: case_files(simulation_dir(w.strategy, int(w.iteration)), "simulation.json")),
        wheel=lambda w: wheel_profile_of(w.strategy, int(w.iteration)),
        rail=f"{INITIAL}/rail.csv",
        table=lambda w: contact_table_of(w.strategy, int(w.iteration)),
    output:
        wear=f"{ITER}/wear.csv",
        stats=f"{ITER}/wear_stats.json",
        **WEAR_STATUS,
    params:
        load_cases=WEAR_CASES,
        wear=CFG["wear"],
        materials=CFG["materials"],
        fastsim=CFG["fastsim"],
        contact=CFG["contact"],
    log:
        log_of("wear", "{strategy}/iter_{iteration}"),
    benchmark:
        bench_of("wear", "{strategy}/iter_{iteration}")
    threads: 2
    resources:
        **RES["wear"],
    script:
        "../scripts/wear.py"


rule comparison:
    """The paper's experiment: every strategy on the same iteration-0 simulation (wearlib.wear.compare)."""
    input:
        contacts=f"{COMPARISON_SIM}/contacts.parquet",
        wheel=f"{INITIAL}/wheel.csv",
        rail=f"{INITIAL}/rail.csv",
        table=f"{INITIAL}/contact_table.parquet",
    output:
        areas=f"{RESULTS}/comparison/areas.csv",
        peaks=f"{RESULTS}/comparison/peaks.csv",
        depth=f"{RESULTS}/comparison/depth_leading_left.csv",
        timings=f"{RESULTS}/comparison/timings.csv",
        figure_global=report(
            f"{RESULTS}/comparison/global_vs_local.png",
            caption="../report/comparison_global.rst",
            category="Comparison of strategies",
        ),
        figure_local=report(
            f"{RESULTS}/comparison/local_strategies.png",
            caption="../report/comparison_local.rst",
            category="Comparison of strategies",
        ),
    params:
        wear=CFG["wear"],
        materials=CASE_CFG[CASE_NAMES[0]]["materials"],
        fastsim=CFG["fastsim"],
        contact=CFG["contact"],
        strategies=list(ALL_STRATEGIES),
    log:
        log_of("comparison", "comparison"),
    benchmark:
        bench_of("comparison", "comparison")
    threads: 2
    resources:
        **RES["wear"],
    script:
        "../scripts/comparison.py"

# The vehicle-track simulation of one iteration (wearlib.vehicle): iteration 0 once for every strategy.


rule simulate:
    """Run the mission with this iteration's profile: contacts.parquet (the wear's input) and states.parquet."""
    input:
        unpack(lambda w: previous_of_simdir(w, "contacts.parquet")),
        table=f"{RESULTS}/{{simdir}}/contact_table.parquet",
        wheel=wheel_of_simdir,
        rail=f"{INITIAL}/rail.csv",
        track=f"{RESULTS}/track.csv",
        vehicle=config["vehicle"],
    output:
        contacts=f"{RESULTS}/{{simdir}}/contacts.parquet",
        states=f"{RESULTS}/{{simdir}}/states.parquet",
        status=f"{RESULTS}/{{simdir}}/simulation.json",
    params:
        simulation=config["simulation"],
    log:
        log_of("simulate", "{simdir}"),
    benchmark:
        bench_of("simulate", "{simdir}")
    threads: 1
    resources:
        **RES["simulate"],
    script:
        "../scripts/simulate.py"

# The mission, the initial profiles and the contact tables.


rule track:
    """The mission as a CSV: the paper's reference track, or the user's track CSV validated and rewritten."""
    input:
        **({} if config["track"]["source"] == "reference" else {"source": config["track"]["source"]}),
    output:
        track=f"{RESULTS}/track.csv",
    params:
        track=config["track"],
    log:
        log_of("track", "track"),
    benchmark:
        bench_of("track", "track")
    threads: 1
    resources:
        **RES["light"],
    script:
        "../scripts/track.py"


rule profiles:
    """The initial wheel and rail profiles: generated (S1002, UIC60) or read from the files config names."""
    input:
        **profile_source_files(),
    output:
        wheel=f"{INITIAL}/wheel.csv",
        rail=f"{INITIAL}/rail.csv",
    params:
        profiles=config["profiles"],
    log:
        log_of("profiles", "profiles"),
    benchmark:
        bench_of("profiles", "profiles")
    threads: 1
    resources:
        **RES["light"],
    script:
        "../scripts/profiles.py"


rule contact_table:
    """Contact table of the wheel profile of one iteration on the rail (wearlib.contact.geometry)."""
    input:
        unpack(lambda w: previous_of_simdir(w, "contact_table.parquet")),
        wheel=wheel_of_simdir,
        rail=f"{INITIAL}/rail.csv",
        vehicle=config["vehicle"],
    output:
        table=f"{RESULTS}/{{simdir}}/contact_table.parquet",
    params:
        contact=config["contact"],
    log:
        log_of("contact_table", "{simdir}"),
    benchmark:
        bench_of("contact_table", "{simdir}")
    threads: 1
    resources:
        **RES["contact_table"],
    script:
        "../scripts/contact_table.py"

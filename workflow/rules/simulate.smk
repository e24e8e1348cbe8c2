# The vehicle-track simulation of one iteration (wearlib.vehicle): iteration 0 once for every strategy, or
# imported from the contacts file simulation.source names. With several load cases, one simulation per case in
# the folder's case_{case}/ (each with its case's settings: friction, speed factor, ...).

SIM = f"{RESULTS}/{{simdir}}/case_{{case}}" if MULTI_CASE else f"{RESULTS}/{{simdir}}"
SIM_TAG = "{simdir}/case_{case}" if MULTI_CASE else "{simdir}"


rule simulate:
    """Run the mission with this iteration's profile: contacts.parquet (the wear's input), states.parquet and
    simulation.json (ok / carried after a stop / failed with the message)."""
    input:
        unpack(simulation_inputs),
        rail=f"{INITIAL}/rail.csv",
        track=f"{RESULTS}/track.csv",
        irregularities=(f"{RESULTS}/case_{{case}}/irregularities.csv" if MULTI_CASE
                        else f"{RESULTS}/irregularities.csv"),
        vehicle=SETTINGS.vehicle,
    output:
        contacts=f"{SIM}/contacts.parquet",
        states=f"{SIM}/states.parquet",
        status=f"{SIM}/simulation.json",
    params:
        materials=lambda w: case_cfg(w)["materials"],
        fastsim=lambda w: case_cfg(w)["fastsim"],
        simulation=lambda w: case_cfg(w)["simulation"],
        contact=lambda w: case_cfg(w)["contact"],
    log:
        log_of("simulate", SIM_TAG),
    benchmark:
        bench_of("simulate", SIM_TAG)
    threads: 1
    resources:
        **RES["simulate"],
    script:
        "../scripts/simulate.py"


if MULTI_CASE:

    rule case_irregularities:
        """One load case's irregularities: the mission's with the case's track settings (its overrides of
        track.irregularities: seed, level, spectrum), as the track rule writes them."""
        input:
            track=f"{RESULTS}/track.csv",
        output:
            irregularities=f"{RESULTS}/case_{{case}}/irregularities.csv",
        params:
            track=lambda w: CASE_CFG[w.case]["track"],
        log:
            log_of("case_irregularities", "case_{case}"),
        benchmark:
            bench_of("case_irregularities", "case_{case}")
        threads: 1
        resources:
            **RES["light"],
        script:
            "../scripts/case_irregularities.py"


if IMPORTED:

    rule import_contacts:
        """Iteration 0 from the contacts file simulation.source names (validated when the Snakefile was parsed):
        contacts.parquet, the known states (t, s, V) and simulation.json (status imported)."""
        input:
            source=SETTINGS.simulation.source,
        output:
            contacts=f"{INITIAL}/contacts.parquet",
            states=f"{INITIAL}/states.parquet",
            status=f"{INITIAL}/simulation.json",
        log:
            log_of("import_contacts", "initial"),
        benchmark:
            bench_of("import_contacts", "initial")
        threads: 1
        resources:
            **RES["light"],
        script:
            "../scripts/import_contacts.py"

"""Rule profiles: the initial wheel and rail profiles, generated (S1002, UIC60) or read from files."""

from _wf import run


def main(sm, log):
    from wearlib.profiles import read_profile, s1002, uic60, write_profile

    cfg = sm.params.profiles
    if cfg["wheel"].upper() == "S1002":
        wheel = s1002()
        log.info("wheel: analytic S1002 (EN 13715)")
    else:
        wheel = read_profile(cfg["wheel"], kind="wheel")
        log.info("wheel: read from %s", cfg["wheel"])
    if cfg["rail"].upper() == "UIC60":
        rail = uic60()
        log.info("rail: analytic UIC60 (60E1), as drawn")
    else:
        rail = read_profile(cfg["rail"], kind="rail", inclination=cfg["rail_file_inclination"]).deinclined()
        log.info("rail: read from %s (stored inclination %s), de-inclined", cfg["rail"],
                 cfg["rail_file_inclination"])
    write_profile(wheel, sm.output.wheel)
    write_profile(rail, sm.output.rail)


run(snakemake, main)  # noqa: F821

# Paths, wildcard constraints and input functions shared by every rule (docs/workflow.md, "Layout").
#
# results/{campaign}/
#   track.csv                          the mission (reference track or the user's CSV, as a CSV)
#   initial/                           iteration 0, shared by every strategy (identical input, simulated once):
#     wheel.csv rail.csv contact_table.parquet contacts.parquet states.parquet
#   {strategy}/iter_{NNN}/             one cascade per strategy:
#     contact_table.parquet contacts.parquet states.parquet   (NNN >= 001; iteration 0 reads initial/)
#     wear.csv wear_stats.json         the mission wear of this iteration's profile
#     profile_worn.csv metrics.json    the updated profile (input of iteration NNN+1) and its stability metrics
#     figures/                         per-iteration report figures
#   comparison/                        all strategies on the iteration-0 simulation (the paper's experiment)
#   summary/                           campaign figures and tables
#   logs/ benchmarks/                  one log and one benchmark file per job

import re

CAMPAIGN = config["campaign"]
RESULTS = f"results/{CAMPAIGN}"
STRATEGIES = list(config["strategies"])
N_ITERATIONS = int(config["max_iterations"])
ITERATIONS = [f"{i:03d}" for i in range(N_ITERATIONS)]
INITIAL = f"{RESULTS}/initial"
LOGS = f"{RESULTS}/logs"
BENCH = f"{RESULTS}/benchmarks"
ITER = f"{RESULTS}/{{strategy}}/iter_{{iteration}}"

if len(set(STRATEGIES)) != len(STRATEGIES):
    raise ValueError(f"config 'strategies': each strategy may appear once, got {STRATEGIES}")

_STRATEGY_RE = "|".join(re.escape(s) for s in STRATEGIES)

wildcard_constraints:
    strategy=_STRATEGY_RE,
    iteration=r"\d{3}",
    # Where a simulation lives: the shared iteration 0, or one cascade's iteration >= 1.
    simdir=rf"initial|(?:{_STRATEGY_RE})/iter_(?!000)\d{{3}}",


def iteration_dir(strategy: str, iteration: int) -> str:
    return f"{RESULTS}/{strategy}/iter_{iteration:03d}"


def simulation_dir(strategy: str, iteration: int) -> str:
    """Folder of the contact table and simulation used by (strategy, iteration): iteration 0 is shared."""
    return INITIAL if iteration == 0 else iteration_dir(strategy, iteration)


def wheel_profile_of(strategy: str, iteration: int) -> str:
    """The wheel profile that iteration `iteration` runs with: the new one, or the previous iteration's result."""
    if iteration == 0:
        return f"{INITIAL}/wheel.csv"
    return f"{iteration_dir(strategy, iteration - 1)}/profile_worn.csv"


def parse_simdir(simdir: str) -> tuple[str | None, int]:
    if simdir == "initial":
        return None, 0
    m = re.fullmatch(r"(.+)/iter_(\d{3})", simdir)
    return m.group(1), int(m.group(2))


def previous_of_simdir(wildcards, name: str) -> dict:
    """For iteration >= 1: the previous iteration's `name` file and metrics (a stopped cascade carries forward)."""
    strategy, it = parse_simdir(wildcards.simdir)
    if strategy is None:
        return {}
    return {
        "previous": f"{simulation_dir(strategy, it - 1)}/{name}",
        "previous_metrics": f"{iteration_dir(strategy, it - 1)}/metrics.json",
    }


def wheel_of_simdir(wildcards) -> str:
    strategy, it = parse_simdir(wildcards.simdir)
    return f"{INITIAL}/wheel.csv" if strategy is None else wheel_profile_of(strategy, it)


def previous_iteration(wildcards, name: str | None = None) -> dict:
    """For iteration >= 1 of a cascade: the previous iteration's metrics (and its `name` file, if given)."""
    it = int(wildcards.iteration)
    if it == 0:
        return {}
    files = {"previous_metrics": f"{iteration_dir(wildcards.strategy, it - 1)}/metrics.json"}
    if name is not None:
        files["previous"] = f"{iteration_dir(wildcards.strategy, it - 1)}/{name}"
    return files


def profile_source_files() -> dict:
    """The profile files the config names (none for the generated S1002 / UIC60), as inputs of `profiles`."""
    files = {}
    if config["profiles"]["wheel"].upper() != "S1002":
        files["wheel_file"] = config["profiles"]["wheel"]
    if config["profiles"]["rail"].upper() != "UIC60":
        files["rail_file"] = config["profiles"]["rail"]
    return files


def log_of(rule: str, *parts: str) -> str:
    return f"{LOGS}/{rule}/{'/'.join(parts)}.log"


def bench_of(rule: str, *parts: str) -> str:
    return f"{BENCH}/{rule}/{'/'.join(parts)}.tsv"


def all_metrics() -> list[str]:
    return [f"{iteration_dir(s, i)}/metrics.json" for s in STRATEGIES for i in range(N_ITERATIONS)]


def all_iteration_figures() -> list[str]:
    return [f"{iteration_dir(s, i)}/figures/iteration.png" for s in STRATEGIES for i in range(N_ITERATIONS)]


def all_benchmarks() -> list[str]:
    """Every benchmark file of the jobs the summary depends on (for its timing table)."""
    files = [bench_of("track", "track"), bench_of("profiles", "profiles"), bench_of("comparison", "comparison")]
    files.append(bench_of("contact_table", "initial"))
    files.append(bench_of("simulate", "initial"))
    for s in STRATEGIES:
        for i in range(N_ITERATIONS):
            tag = f"{s}/iter_{i:03d}"
            if i > 0:
                files.append(bench_of("contact_table", tag))
                files.append(bench_of("simulate", tag))
            files += [bench_of("wear", tag), bench_of("update", tag), bench_of("report_iteration", tag)]
    return files


def all_targets() -> list[str]:
    return [
        f"{RESULTS}/summary/metrics.csv",
        f"{RESULTS}/comparison/areas.csv",
        *all_iteration_figures(),
    ]


# Threads and resources per rule (mem_mb, runtime in minutes); a cluster profile may override them
# (workflow/profiles/slurm/config.yaml, set-resources).
RES = {
    "light": dict(mem_mb=1000, runtime=10),
    "contact_table": dict(mem_mb=1500, runtime=10),
    "simulate": dict(mem_mb=4000, runtime=60),
    "wear": dict(mem_mb=4000, runtime=30),
    "report": dict(mem_mb=2000, runtime=10),
}

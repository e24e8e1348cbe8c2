"""The Snakemake workflow end to end on the tiny campaign (tests/workflow/config.yaml).

Each test works in a temporary copy of the repository's workflow files (Snakefile, config/, workflow/, the tiny
config and track) and runs ``python -m snakemake`` there. The full workflow runs once per session
(``tiny_run``); a second run, killed mid-write and resumed with the documented command (``resumed_run``), must
end with the same numbers.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.workflow

REPO = Path(__file__).resolve().parents[2]
CAMPAIGN = "tiny"
STRATEGIES = ("global", "local-three")
N_ITER = 2
RESULTS = Path("results") / CAMPAIGN
TIMEOUT = 600  # s, per snakemake call


def make_copy(dest: Path) -> Path:
    """Copy what a user's clone needs to run the workflow into ``dest``."""
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(REPO / "Snakefile", dest / "Snakefile")
    shutil.copy2(REPO / "Makefile", dest / "Makefile")
    shutil.copytree(REPO / "workflow", dest / "workflow", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(REPO / "config", dest / "config", ignore=shutil.ignore_patterns("__pycache__"))
    (dest / "tests" / "workflow").mkdir(parents=True)
    for name in ("config.yaml", "track.csv"):
        shutil.copy2(REPO / "tests" / "workflow" / name, dest / "tests" / "workflow" / name)
    return dest


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    return env


def snakemake_cmd(*args: str, configfiles: tuple[str, ...] = ("tests/workflow/config.yaml",)) -> list[str]:
    # Targets and options first: --configfile takes every following word up to the next option.
    return [sys.executable, "-m", "snakemake", *args, "--cores", "2", "--configfile", *configfiles]


def run_snakemake(cwd: Path, *args: str, check: bool = True, **kw) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        snakemake_cmd(*args, **kw), cwd=cwd, env=_env(), capture_output=True, text=True, timeout=TIMEOUT
    )
    if check and proc.returncode != 0:
        pytest.fail(f"snakemake {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr[-6000:]}")
    return proc


def job_counts(output: str) -> dict[str, int]:
    """The 'Job stats' table of a snakemake (dry) run: rule -> number of jobs."""
    counts: dict[str, int] = {}
    block = output.split("Job stats:", 1)
    if len(block) < 2:
        return counts
    for line in block[1].splitlines()[3:]:
        m = re.match(r"^(\S+)\s+(\d+)$", line.strip())
        if not m:
            break
        if m.group(1) != "total":
            counts[m.group(1)] = int(m.group(2))
    return counts


def metrics_files(root: Path) -> dict[str, bytes]:
    out = {}
    for s in STRATEGIES:
        for i in range(N_ITER):
            p = root / RESULTS / s / f"iter_{i:03d}" / "metrics.json"
            out[str(p.relative_to(root))] = p.read_bytes()
    return out


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory) -> Path:
    """The tiny campaign run once, to the end."""
    root = make_copy(tmp_path_factory.mktemp("run1"))
    run_snakemake(root)
    return root


def make_env() -> dict[str, str]:
    """The environment of a `make` call in a copy: the running virtual environment (no install step)."""
    env = _env()
    env["VIRTUAL_ENV"] = sys.prefix
    return env


RESUME = ["make", "resume", "CONFIG=tests/workflow/config.yaml"]  # the documented resume (README, Makefile)


@pytest.fixture(scope="session")
def resumed_run(tmp_path_factory) -> Path:
    """A second run of the tiny campaign, killed with SIGKILL to its whole process tree (snakemake and the job
    it runs: a power cut, kill -9) while a job writes an output, then resumed with the one documented command
    (`make resume CONFIG=...`: the dead run's lock removed, the missing and incomplete files rerun).

    The kill comes the moment the shared simulation's temporary contacts or states file appears (the job
    mid-write); should the polling miss that moment, the run is killed when the fourth job has finished (the
    comparison or a wear job is running)."""
    root = make_copy(tmp_path_factory.mktemp("run2"))
    results = root / RESULTS
    proc = subprocess.Popen(
        snakemake_cmd(), cwd=root, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True,
    )
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)  # type: ignore[arg-type]
    reader.start()
    caught: list[Path] = []
    deadline = time.monotonic() + TIMEOUT
    while proc.poll() is None and time.monotonic() < deadline:
        initial = results / "initial"
        caught = [*initial.glob(".contacts.parquet.*.tmp"), *initial.glob(".states.parquet.*.tmp")]
        if caught or any(re.match(r"^4 of \d+ steps", line) for line in list(lines)):
            os.killpg(proc.pid, signal.SIGKILL)
            break
        time.sleep(0.01)
    proc.wait(timeout=60)
    reader.join(timeout=60)
    log = "".join(lines)
    assert proc.returncode == -signal.SIGKILL, f"the run ended before it could be killed:\n{log[-3000:]}"
    how = f"mid-write of {[p.name for p in caught]}" if caught else "after the fourth job (no temporary file seen)"
    (root / "killed.txt").write_text(how + "\n")  # for the curious: how the kill came
    assert not (results / "summary" / "metrics.csv").exists()
    assert list((root / ".snakemake" / "locks").iterdir()), "the killed run should have left its lock"
    # the plain command refuses to run on the dead run's lock: that is why the resume command unlocks first
    blocked = run_snakemake(root, check=False)
    assert blocked.returncode != 0 and "LockException" in blocked.stdout + blocked.stderr
    resume = subprocess.run(RESUME, cwd=root, env=make_env(), capture_output=True, text=True, timeout=TIMEOUT)
    assert resume.returncode == 0, f"{' '.join(RESUME)} failed:\n{resume.stdout[-3000:]}\n{resume.stderr[-6000:]}"
    leftovers = sorted(str(p.relative_to(root)) for p in results.rglob("*.tmp"))
    assert not leftovers, f"temporary files of the killed writer left behind: {leftovers} (caught {caught})"
    return root


def test_dry_run_plans_the_static_dag(tmp_path):
    root = make_copy(tmp_path / "dry")
    proc = run_snakemake(root, "-n")
    counts = job_counts(proc.stdout + proc.stderr)
    n_s = len(STRATEGIES)
    assert counts == {
        "track": 1,
        "profiles": 1,
        "contact_table": 1,  # the initial pair's; every later table is written by the update before it
        "simulate": 1 + n_s * (N_ITER - 1),  # iteration 0 shared by every strategy
        "wear": n_s * N_ITER,
        "update": n_s * N_ITER,
        "report_iteration": n_s * N_ITER,
        "comparison": 1,
        "summary": 1,
        "all": 1,
    }
    assert not (root / "results").exists(), "a dry run must not write results"


def test_full_run_outputs_are_valid(tiny_run):
    import numpy as np

    from wearlib.contact.geometry import equivalent_conicity, load_contact_table
    from wearlib.contacts import read_contacts
    from wearlib.profiles import flange_metrics, read_profile
    from wearlib.settings import UpdateSettings
    from wearlib.update import read_metrics, read_simulation_status
    from wearlib.wear import read_wear

    res = tiny_run / RESULTS
    # Iteration 0 is simulated once, in initial/, and shared.
    contacts0 = read_contacts(res / "initial" / "contacts.parquet")
    assert len(contacts0) > 0 and contacts0["N"].gt(0).all()
    assert set(contacts0["wheelset"]) == {1, 2, 3, 4} and set(contacts0["side"]) == {"left", "right"}
    assert len(load_contact_table(res / "initial" / "contact_table.parquet")) > 0
    assert read_simulation_status(res / "initial" / "simulation.json").status == "ok"
    initial = read_profile(res / "initial" / "wheel.csv")
    for s in STRATEGIES:
        assert not (res / s / "iter_000" / "contacts.parquet").exists()
        previous_distance, previous_profile = 0.0, initial
        for i in range(N_ITER):
            d = res / s / f"iter_{i:03d}"
            if i > 0:
                assert len(read_contacts(d / "contacts.parquet")) > 0
                # the tiny campaign runs to its end: every simulation succeeds, nothing is carried
                assert read_simulation_status(d / "simulation.json").status == "ok", (s, i)
            wear = read_wear(d / "wear.csv")
            assert list(wear.depth.columns[:2]) == ["ws1_left", "ws1_right"] and len(wear.depth.columns) == 8
            assert wear.depth.to_numpy().min() >= 0.0 and wear.depth["ws1_left"].max() > 0.0
            assert wear.grid[0] >= previous_profile.y[0] - 1e-4 and wear.grid[-1] <= previous_profile.y[-1] + 1e-4
            stats = json.loads((d / "wear_stats.json").read_text())
            assert stats["strategy"] == s and stats["track_length_m"] == pytest.approx(780.0, rel=0.01)
            assert "seconds" not in stats  # no timing inside results
            profile = read_profile(d / "profile_worn.csv")
            m = read_metrics(d / "metrics.json")
            # every iteration of the tiny campaign is a real, valid step; the last one says so
            assert m.status == ("last-iteration" if i == N_ITER - 1 else "continue"), (s, i, m.status, m.reason)
            assert m.valid and m.iteration == i
            assert m.cumulative_distance_m > previous_distance
            # the default adaptive step control: the smallest depth first, then the error estimate's choice
            u = UpdateSettings()
            assert m.step_depth_m == pytest.approx(m.max_depth_m, rel=1e-9)
            if i == 0:
                assert m.max_depth_m == pytest.approx(u.min_depth_per_step, rel=1e-9) and m.step_error is None
            else:
                assert u.min_depth_per_step <= m.max_depth_m * (1 + 1e-9) <= u.max_depth_per_step * (1 + 1e-9)
                assert m.step_error is not None and m.step_error >= 0
            # the profile written is the one the metrics describe, and it lost material
            assert flange_metrics(profile).Sd == pytest.approx(m.Sd_m, abs=1e-12)
            assert np.all(profile.z <= previous_profile.z + 1e-12) and np.any(profile.z < previous_profile.z)
            # the update wrote the new profile's contact table: the next iteration runs with it
            table = load_contact_table(d / "contact_table_worn.parquet")
            assert m.contact_table_profile == "new"
            assert equivalent_conicity(table, amplitude=0.003) == pytest.approx(m.conicity_3mm, rel=1e-12)
            for fig in ("iteration.png", "iteration.svg"):
                assert (d / "figures" / fig).stat().st_size > 1000
            previous_distance, previous_profile = m.cumulative_distance_m, profile
    for name in ("areas.csv", "peaks.csv", "timings.csv", "global_vs_local.png", "local_strategies.png"):
        assert (res / "comparison" / name).stat().st_size > 0
    for name in ("metrics.csv", "distance_to_limit.csv", "stability.csv", "strategies_at_equal_distance.csv",
                 "wear_per_iteration.csv", "timings.csv", "profile_evolution.png", "metrics.png",
                 "distance_to_limit.png", "timings.png", "track.png"):
        assert (res / "summary" / name).stat().st_size > 0
    import pandas as pd

    verdict = pd.read_csv(res / "summary" / "stability.csv").set_index("strategy")
    assert sorted(verdict.index) == sorted(STRATEGIES) and set(verdict["verdict"]) == {"stable"}
    assert set(verdict["steps"]) == {N_ITER}
    equal = pd.read_csv(res / "summary" / "strategies_at_equal_distance.csv")
    assert set(equal["strategy"]) == set(STRATEGIES) and equal["Sd_m"].notna().all()
    rail = pd.read_csv(res / "summary" / "wear_per_iteration.csv")
    assert len(rail) == len(STRATEGIES) * N_ITER and (rail["rail_left_area_per_pass_m2"] > 0).all()
    leftovers = [p for p in res.rglob("*.tmp")]
    assert not leftovers, f"temporary files left behind: {leftovers}"
    # Every job logged to its own file.
    assert (res / "logs" / "simulate" / "initial.log").read_text().strip()


def test_forced_wear_rerun_rebuilds_only_its_dependents(tiny_run, tmp_path):
    root = tmp_path / "rerun"
    shutil.copytree(tiny_run, root, symlinks=True)
    target = f"{RESULTS}/global/iter_001/wear.csv"
    before = {p: p.stat().st_mtime_ns for p in (root / RESULTS).rglob("*") if p.is_file()}
    # What would `snakemake -f <wear>` followed by a full run redo? Only the wear and what depends on it.
    plan = run_snakemake(root, "-n", "--forcerun", target)
    counts = job_counts(plan.stdout + plan.stderr)
    assert counts == {"wear": 1, "update": 1, "report_iteration": 1, "summary": 1, "all": 1}, counts
    # Rerun that one step for real: exactly one job runs, nothing else is touched.
    run_snakemake(root, target, "-f")
    changed = sorted(str(p.relative_to(root)) for p, t in before.items() if p.stat().st_mtime_ns != t)
    allowed = {target, f"{RESULTS}/global/iter_001/wear_stats.json", f"{RESULTS}/logs/wear/global/iter_001.log",
               f"{RESULTS}/benchmarks/wear/global/iter_001.tsv"}
    assert set(changed) <= allowed and target in changed, changed
    # The rerun wear is identical (deterministic), so the downstream results would not change.
    assert (root / target).read_bytes() == (tiny_run / target).read_bytes()


def test_killed_run_resumes_with_one_command_to_the_same_numbers(tiny_run, resumed_run):
    assert metrics_files(resumed_run).keys() == metrics_files(tiny_run).keys()
    for name, data in metrics_files(tiny_run).items():
        assert metrics_files(resumed_run)[name] == data, f"{name} differs after the killed run resumed"
    # Nothing left to do after the resume.
    proc = run_snakemake(resumed_run, "-n")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_two_runs_give_identical_metrics_and_wear(tiny_run, resumed_run):
    # The second run recomputed every simulation, wear and update (it was killed while the first simulation
    # wrote its outputs, or just after it), so these are two independent computations of the same config.
    for s in STRATEGIES:
        for i in range(N_ITER):
            rel = RESULTS / s / f"iter_{i:03d}"
            for name in ("metrics.json", "wear.csv", "profile_worn.csv"):
                assert (tiny_run / rel / name).read_bytes() == (resumed_run / rel / name).read_bytes(), rel / name
    assert (tiny_run / RESULTS / "summary" / "metrics.csv").read_bytes() == (
        resumed_run / RESULTS / "summary" / "metrics.csv"
    ).read_bytes()


BAD_CONFIGS = {
    # case: (config text merged over the tiny config, what the error must say)
    "unknown key": ("update:\n  max_depth_per_step: 0.1\n", "unknown configuration key update.max_depth_per_step;"),
    "unknown top-level key": ("iterations: 3\n", "unknown configuration key iterations;"),
    "wrong type": ("fastsim:\n  nx: twenty\n", "fastsim.nx = 'twenty': expected a number"),
    "negative value": ("update:\n  max_depth_per_step_mm: -0.1\n",
                       "update.max_depth_per_step_mm = -0.1: expected a value > 0"),
    "negative nested value": ("update:\n  limits:\n    Sd_min_mm: -1\n", "update.limits.Sd_min_mm = -1"),
    "unknown strategy": ("strategies: [global, local-cubic]\n", "'local-cubic' is not a strategy"),
    "friction in the wear section": ("wear:\n  mu: 0.4\n", "unknown configuration key wear.mu"),
    "inconsistent rail grid": ("wear:\n  rail_grid_min_mm: 70\n", "must exceed wear.rail_grid_min_mm = 70"),
    "wheel beyond the vehicle": ("update:\n  wheel: ws5_left\n", "update.wheel = 'ws5_left'"),
    "swapped update limits": ("update:\n  flange_back_limit_mm: 50\n  field_side_limit_mm: -60\n",
                              "update.flange_back_limit_mm = 50 must be below update.field_side_limit_mm = -60"),
    "update zone beside the wheel": ("update:\n  flange_back_limit_mm: 70\n  field_side_limit_mm: 90\n",
                                     "leaves less than 3 wear grid steps"),
    "rail inclination of a generated rail": ("profiles:\n  rail_file_inclination: 0.025\n",
                                             "profiles.rail_file_inclination = 0.025 applies to a rail profile file"),
    "missing vehicle file": ("vehicle: config/vehicles/nope.yaml\n", "invalid campaign input: vehicle:"),
}


@pytest.mark.parametrize("case", sorted(BAD_CONFIGS))
def test_bad_config_fails_before_any_job_naming_the_key(tmp_path, case):
    text, key = BAD_CONFIGS[case]
    root = make_copy(tmp_path / "bad")
    (root / "bad.yaml").write_text(text)
    proc = run_snakemake(root, configfiles=("tests/workflow/config.yaml", "bad.yaml"), check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert key in out, out[-3000:]
    assert "Traceback" not in out and "message: None" not in out, out[-3000:]
    assert not (root / "results").exists(), "a job ran despite the invalid config"


def test_report_html(tiny_run, tmp_path):
    root = tmp_path / "report"
    shutil.copytree(tiny_run, root, symlinks=True)
    run_snakemake(root, "--report", "report.html")
    html = (root / "report.html").read_text(errors="replace")
    assert len(html) > 10_000 and "iteration.png" in html
    # the front page: the campaign, where to look, its configuration; the summary tables attached
    for text in ("wearlib wear campaign", "Summary tables", "stability.csv", "distance_to_limit.csv",
                 "max_iterations"):
        assert text in html, text


# ------------------------------------------------------------------------------------------ imported contacts
IMPORTED_SOURCE = "imported/contacts.csv"


def write_imported_contacts(root: Path) -> Path:
    """A contacts CSV such as another multibody code would export (four wheelsets, both sides, tread and flange
    patches; wearlib.wear.synthetic), for simulation.source."""
    from wearlib.contacts import write_contacts
    from wearlib.wear.synthetic import random_contacts

    path = root / IMPORTED_SOURCE
    path.parent.mkdir(parents=True, exist_ok=True)
    write_contacts(random_contacts(800, seed=2, n_wheelsets=4), path)
    return path


@pytest.fixture(scope="session")
def imported_run(tmp_path_factory) -> Path:
    """The tiny campaign with iteration 0's contacts imported from a file (simulation.source)."""
    root = make_copy(tmp_path_factory.mktemp("imported"))
    write_imported_contacts(root)
    (root / "imported.yaml").write_text(f"simulation:\n  source: {IMPORTED_SOURCE}\n")
    run_snakemake(root, configfiles=("tests/workflow/config.yaml", "imported.yaml"))
    return root


def test_imported_contacts_run_the_comparison_and_a_first_update(imported_run):
    import numpy as np

    from wearlib.contacts import read_contacts
    from wearlib.profiles import read_profile, s1002
    from wearlib.settings import UpdateSettings
    from wearlib.update import read_metrics, read_simulation_status
    from wearlib.wear import compute_wear, read_wear

    res = imported_run / RESULTS
    source = imported_run / IMPORTED_SOURCE
    # iteration 0 is the imported file, not a simulation
    assert not (res / "logs" / "simulate" / "initial.log").exists()
    assert (res / "benchmarks" / "import_contacts" / "initial.tsv").is_file()
    assert read_contacts(res / "initial" / "contacts.parquet").equals(read_contacts(source))
    status = read_simulation_status(res / "initial" / "simulation.json")
    assert status.status == "imported" and IMPORTED_SOURCE in status.reason
    for s in STRATEGIES:
        wear = read_wear(res / s / "iter_000" / "wear.csv")
        expected = compute_wear(source, s, s1002())
        for wheel in expected.wheels:
            np.testing.assert_allclose(wear.depth[wheel], expected.depth[wheel], rtol=1e-9, atol=0)
        m0 = read_metrics(res / s / "iter_000" / "metrics.json")
        # a real first update, then the stop: a worn profile cannot be simulated without the dynamics
        assert m0.valid and m0.max_depth_m == pytest.approx(UpdateSettings().min_depth_per_step, rel=1e-9)
        assert m0.cumulative_distance_m > 0
        assert m0.status == "no-dynamics" and m0.stopped_at_iteration == 0
        assert "imported" in m0.reason and "simulation.source" in m0.reason
        m1 = read_metrics(res / s / "iter_001" / "metrics.json")
        assert m1.status == "stopped" and m1.stopped_at_iteration == 0
        assert m1.cumulative_distance_m == m0.cumulative_distance_m
        assert read_simulation_status(res / s / "iter_001" / "simulation.json").status == "carried"
        assert (read_profile(res / s / "iter_001" / "profile_worn.csv").z
                == read_profile(res / s / "iter_000" / "profile_worn.csv").z).all()
    assert (res / "comparison" / "areas.csv").stat().st_size > 0
    assert (res / "summary" / "metrics.csv").stat().st_size > 0


def test_imported_contacts_report_says_so(imported_run, tmp_path):
    root = tmp_path / "report"
    shutil.copytree(imported_run, root, symlinks=True)
    run_snakemake(root, "--report", "report.html", configfiles=("tests/workflow/config.yaml", "imported.yaml"))
    html = (root / "report.html").read_text(errors="replace")
    assert "ran on contacts imported from" in html and IMPORTED_SOURCE in html


def _off_the_wheel(path: Path) -> None:
    """Tread patches moved beyond the field-side end of the S1002 profile: contacts of another wheel profile."""
    from wearlib.contacts import read_contacts, write_contacts
    from wearlib.profiles import s1002

    df = read_contacts(path)
    tread = df["delta"] < 0.6
    df.loc[tread, "y_wheel"] += float(s1002().y[-1]) - 0.012
    write_contacts(df, path)


def _edit(old: str, new: str):
    def spoil(path: Path) -> None:
        path.write_text(path.read_text().replace(old, new))

    return spoil


BAD_SOURCES = {
    # case: (how the contacts file is spoiled, what the error must say)
    "missing file": (Path.unlink, "simulation.source: imported/contacts.csv: contact file not found"),
    "units line says mm over metres": (_edit("r=m,", "r=mm,"), "column 'r'"),
    "semicolon-separated": (_edit(",", ";"), "semicolon-separated"),
    "contacts of another wheel profile": (_off_the_wheel, "patches lie outside the wheel profile profiles.wheel"),
}


@pytest.mark.parametrize("case", sorted(BAD_SOURCES))
def test_bad_imported_contacts_fail_before_any_job(tmp_path, case):
    spoil, message = BAD_SOURCES[case]
    root = make_copy(tmp_path / "bad")
    spoil(write_imported_contacts(root))
    (root / "imported.yaml").write_text(f"simulation:\n  source: {IMPORTED_SOURCE}\n")
    proc = run_snakemake(root, "-n", configfiles=("tests/workflow/config.yaml", "imported.yaml"), check=False)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "invalid campaign input: simulation.source" in out and message in out, out[-3000:]
    assert "Traceback" not in out

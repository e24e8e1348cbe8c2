"""The cascade outside Snakemake and the step-size comparison (wearlib/update/driver.py), on the tiny campaign
(tests/workflow/config.yaml: a 780 m track of two curves, merged over config/config.yaml).

One module-scoped run: iteration 0 shared, then the global and the local-three cascades with the default step
control (adaptive, update.min/max_depth_per_step_mm) for three steps, and with both depths halved to the same
distance (a few seconds per iteration)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
STRATEGIES = ("global", "local-three")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    from wearlib.settings import UpdateSettings, load_config
    from wearlib.update.driver import prepare_initial, run_cascade

    here = os.getcwd()
    os.chdir(REPO)  # the campaign files name paths relative to the repository
    try:
        base = load_config("config/config.yaml", "tests/workflow/config.yaml")
        u = base.update
        assert u.step_control == "adaptive"  # the default
        half = base.replace(update=UpdateSettings.from_config({
            **u.to_config(), "min_depth_per_step_mm": 0.5e3 * u.min_depth_per_step,
            "max_depth_per_step_mm": 0.5e3 * u.max_depth_per_step}))
        root = tmp_path_factory.mktemp("step_study")
        initial = prepare_initial(base, root / "initial")
        out = {}
        for strategy in STRATEGIES:
            coarse = run_cascade(base, strategy, root / strategy / "coarse", initial, max_steps=3)
            fine = run_cascade(half, strategy, root / strategy / "fine", initial, until_distance_m=coarse.distance_m,
                               max_steps=12)
            out[strategy] = (coarse, fine)
    finally:
        os.chdir(here)
    return u, initial, out


@pytest.fixture(scope="module")
def study(runs):
    """The global cascade's pair of runs."""
    step, initial, out = runs
    return (initial, *out["global"])


def test_the_runs_are_the_workflow_cascade(study):
    initial, coarse, fine = study
    assert [m.iteration for m in fine.metrics] == list(range(len(fine.metrics)))
    from wearlib.settings import UpdateSettings

    first = coarse.metrics[0].max_depth_m
    assert first == pytest.approx(UpdateSettings().min_depth_per_step, rel=1e-9)  # the adaptive first step
    assert fine.metrics[0].max_depth_m == pytest.approx(0.5 * first, rel=1e-9)
    assert all(m.step_error is not None for m in coarse.metrics[1:])
    # iteration 0 wears the same initial profile: the half step stands for half the distance
    assert fine.metrics[0].step_distance_m == pytest.approx(0.5 * coarse.metrics[0].step_distance_m, rel=1e-9)
    assert fine.distance_m >= coarse.distance_m  # ran to the coarse run's distance
    # cumulative distances are the sums of the steps
    assert fine.distance_m == pytest.approx(sum(m.step_distance_m for m in fine.metrics), rel=1e-12)


def test_the_interpolated_state_matches_the_iterations(study):
    from wearlib.profiles import read_profile
    from wearlib.update.driver import worn_state_at

    initial, coarse, fine = study
    y = np.arange(-0.045, 0.040 + 1e-12, 1e-4)
    ends = [m.cumulative_distance_m for m in fine.metrics]
    st = worn_state_at(fine, initial.wheel, [0.0, *ends], y)
    np.testing.assert_allclose(st["Sd_m"][1:], [m.Sd_m for m in fine.metrics], rtol=0, atol=1e-12)
    np.testing.assert_allclose(st["depth_m"][0], 0.0, atol=0)
    # the worn cross-section at the end is the worn areas the steps applied (area balance, < 1 %)
    area = np.trapezoid(st["depth_m"][-1], y)
    assert area == pytest.approx(sum(m.worn_area_m2 for m in fine.metrics), rel=0.01)
    last = read_profile(fine.profiles[-1])
    np.testing.assert_allclose(st["depth_m"][-1], read_profile(initial.wheel).z_at(y) - last.z_at(y), atol=1e-12)
    # half-way through the first coarse step the worn depth is half of that step's, linear in distance
    half = worn_state_at(coarse, initial.wheel, [0.5 * coarse.metrics[0].cumulative_distance_m], y)["depth_m"][0]
    np.testing.assert_allclose(2 * half, st["depth_m"][0] + (read_profile(initial.wheel).z_at(y)
                                                              - read_profile(coarse.profiles[0]).z_at(y)), atol=1e-12)
    beyond = worn_state_at(fine, initial.wheel, [2 * fine.distance_m], y)
    assert np.isnan(beyond["Sd_m"][0]) and np.all(np.isnan(beyond["depth_m"][0]))


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_halving_the_step_changes_the_worn_area_by_at_most_5_percent(runs, strategy):
    """Three steps of the default adaptive control against the same control with its smallest and largest depths
    halved, on the tiny campaign, at the coarse run's distance: the worn area within 5 %, for the global and the
    local-three cascade (fixed 0.025 mm steps on this campaign: local-three +16 % against 0.00625 mm;
    docs/update.md has the default mission's study)."""
    from wearlib.update.driver import compare_step_sizes

    u, initial, out = runs
    coarse, fine = out[strategy]
    table = compare_step_sizes([coarse, fine], initial.wheel, [coarse.distance_m])
    row = table[np.isclose(table["step_mm"], u.max_depth_per_step * 1e3)].iloc[0]
    assert abs(row["worn_area_vs_finest"]) <= 0.05

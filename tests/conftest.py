"""Shared test fixtures.

Tests that compare against the published reference material read it from ``../shared/reference`` (beside the
clone, as CI lays it out). A user's clone has no ``../shared``: those tests skip with a clear reason.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

# Property tests draw their examples deterministically (the same examples on every run, so CI cannot flake);
# no deadline, since the first example of a test may include numba compilation.
settings.register_profile("wearlib", derandomize=True, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "wearlib"))

REPO_ROOT = Path(__file__).resolve().parents[1]
REFERENCE_DIR = Path(os.environ.get("WEARLIB_REFERENCE_DIR", REPO_ROOT.parent / "shared" / "reference"))


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    """The folder of reference data (``../shared/reference``); skips the test where it is absent."""
    if not REFERENCE_DIR.is_dir():
        pytest.skip(f"reference data not found at {REFERENCE_DIR} (it lies beside the clone in CI only)")
    return REFERENCE_DIR


@pytest.fixture(scope="session")
def manchester_profiles(reference_dir: Path) -> Path:
    """The Manchester benchmark profile folder; skips where it is absent."""
    folder = reference_dir / "profiles"
    if not (folder / "MBench_S1002_v3.prw").is_file():
        pytest.skip(f"Manchester benchmark profiles not found in {folder}")
    return folder

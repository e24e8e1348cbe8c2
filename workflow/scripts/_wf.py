"""Shared plumbing of the workflow scripts: logging to the rule's log file, thread count, stopped cascades.

No physics here (DESIGN.md section 2: rules know nothing of physics). Each script defines ``main(sm, log)``
and ends with ``run(snakemake, main)``.
"""

from __future__ import annotations

import logging
import os
import shutil
import sys
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

from wearlib._io import atomic_output


def _logger(sm: Any) -> logging.Logger:
    log = logging.getLogger(f"wearlib.workflow.{sm.rule}")
    log.setLevel(logging.INFO)
    log.propagate = False
    if sm.log:
        Path(sm.log[0]).parent.mkdir(parents=True, exist_ok=True)
        handler: logging.Handler = logging.FileHandler(sm.log[0], mode="w", encoding="utf-8")
    else:
        handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    log.addHandler(handler)
    # wearlib's own loggers write to the same file.
    lib = logging.getLogger("wearlib")
    lib.setLevel(logging.INFO)
    lib.addHandler(handler)
    return log


def _set_threads(threads: int) -> None:
    try:
        import numba

        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    except ImportError:  # pragma: no cover - numba is a dependency
        pass


def run(sm: Any, main: Callable[[Any, logging.Logger], None]) -> None:
    """Run ``main(sm, log)`` with the log file set up; a failure is logged with its traceback and re-raised."""
    log = _logger(sm)
    _set_threads(sm.threads)
    tag = ", ".join(f"{k}={v}" for k, v in sm.wildcards.items())
    log.info("rule %s (%s), %d thread(s)", sm.rule, tag or "no wildcards", sm.threads)
    start = time.perf_counter()
    try:
        main(sm, log)
    except BaseException:
        log.error("failed:\n%s", traceback.format_exc())
        raise
    log.info("done in %.2f s", time.perf_counter() - start)


def cascade_stopped(sm: Any, log: logging.Logger) -> bool:
    """True if the previous iteration stopped the cascade (wearlib.update.is_stopped on its metrics.json);
    iteration 0 has no predecessor and never stops."""
    if "previous_metrics" not in sm.input.keys():
        return False
    from wearlib.update import is_stopped, read_metrics

    previous = read_metrics(sm.input.previous_metrics)
    if not is_stopped(previous):
        return False
    log.info("cascade stopped before this iteration (previous status %s: %s): carrying forward",
             previous["status"], previous.get("reason", ""))
    return True


def simulation_failed(sm: Any, log: logging.Logger) -> str | None:
    """The failure message if this iteration's simulation failed physically (simulation.json), else None."""
    import json

    with open(sm.input.simulation, encoding="utf-8") as f:
        status = json.load(f)
    if status["status"] != "failed":
        return None
    log.info("this iteration's simulation failed: %s", status["reason"])
    return str(status["reason"])


def carry_forward(src: str | os.PathLike[str], dst: str | os.PathLike[str], log: logging.Logger) -> None:
    """Copy the previous iteration's output unchanged (a stopped cascade computes nothing new)."""
    with atomic_output(dst) as tmp:
        shutil.copyfile(src, tmp)
    log.info("carried forward %s -> %s", src, dst)


def build_contact_table(wheel: Any, rail: Any, contact: dict, wheel_radius: float) -> Any:
    """wearlib.contact.geometry.contact_table with the campaign's `contact` config section (SI keys)."""
    import numpy as np

    from wearlib.contact.geometry import contact_table

    n = int(round((contact["shift_max_m"] - contact["shift_min_m"]) / contact["shift_step_m"])) + 1
    return contact_table(
        wheel,
        rail,
        gauge=contact["gauge_m"],
        flange_back_distance=contact["flange_back_distance_m"],
        inclination=contact["rail_inclination"],
        shifts=np.linspace(contact["shift_min_m"], contact["shift_max_m"], n),
        wheel_radius=wheel_radius,
    )


def write_table_atomic(frame: Any, path: str | os.PathLike[str]) -> None:
    """Write a pandas DataFrame as CSV atomically (deterministic float formatting)."""
    with atomic_output(path) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.10g")

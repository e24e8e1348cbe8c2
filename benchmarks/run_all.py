"""Run every benchmark in this folder (``bench_*.py``) in its own process and print their figures.

Usage: ``make bench`` (or ``python benchmarks/run_all.py [name-filter]``). Each benchmark prints its own
figures and targets; this driver reports which ones ran and exits non-zero if one of them failed to run.
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path


def main(argv: list[str]) -> int:
    here = Path(__file__).resolve().parent
    pattern = argv[1] if len(argv) > 1 else ""
    scripts = sorted(p for p in here.glob("bench_*.py") if pattern in p.stem)
    failed = []
    for script in scripts:
        print(f"\n=== {script.stem} ===", flush=True)
        t0 = time.perf_counter()
        rc = subprocess.call([sys.executable, str(script)])
        print(f"--- {script.stem}: exit {rc}, {time.perf_counter() - t0:.1f} s wall", flush=True)
        if rc != 0:
            failed.append(script.stem)
    if not scripts:
        print("no benchmarks found")
    if failed:
        print(f"\nfailed: {', '.join(failed)}")
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))

"""Step-size study of the cascade: is the max-depth step small enough that the worn profile does not depend on it?

Runs the campaign's cascade (the workflow's own steps, wearlib.update.driver) for each strategy with fixed
max-depth steps (``--steps-mm``): the reference step for ``--coarse-steps`` iterations, the others until they
reach its distance, and with ``--adaptive-tolerances`` the adaptive step control to the same distance; then
compares Sd, qR, equivalent conicity and the worn profile (worn area, maximum depth, largest profile
difference) at equal distances, interpolated linearly between the iterations that bracket each distance,
against the finest fixed step. Prints the table (Markdown), writes it to
``<out>/step_study.csv`` and ``.md``, and with ``--write-docs`` into docs/update.md between its markers.

    make step-study                                    # = the command below
    nice -n 5 python benchmarks/step_study.py --write-docs
    python benchmarks/step_study.py --config config/config.yaml tests/workflow/config.yaml --coarse-steps 2

Everything in ``<out>`` (default results/step_study) is recomputed on every run: the physics may have changed.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
BEGIN, END = "<!-- step-study:begin -->", "<!-- step-study:end -->"


def _markdown(table, header: str) -> str:
    cols = ["strategy", "control", "step_mm", "distance_km", "steps_to_distance", "Sd_mm", "qR_mm", "conicity_3mm",
            "worn_area_mm2", "max_depth_mm", "Sd_vs_finest_um", "qR_vs_finest_um", "conicity_vs_finest",
            "worn_area_vs_finest", "profile_vs_finest_max_um"]
    fmt = {"step_mm": "{:.3g}", "distance_km": "{:.0f}", "steps_to_distance": "{:d}", "Sd_mm": "{:.4f}",
           "qR_mm": "{:.4f}", "conicity_3mm": "{:.4f}", "worn_area_mm2": "{:.3f}", "max_depth_mm": "{:.3f}",
           "Sd_vs_finest_um": "{:+.1f}", "qR_vs_finest_um": "{:+.1f}", "conicity_vs_finest": "{:+.4f}",
           "worn_area_vs_finest": "{:+.1%}", "profile_vs_finest_max_um": "{:.1f}"}
    lines = [header, "", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, row in table.iterrows():
        cells = []
        for c in cols:
            v = row[c]
            if isinstance(v, float) and not np.isfinite(v):
                cells.append("-")
            else:
                cells.append(fmt.get(c, "{}").format(int(v) if c == "steps_to_distance" else v)
                             if c not in ("strategy", "control") else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", nargs="+", default=["config/config.yaml"],
                    help="campaign files merged in order (default: config/config.yaml)")
    ap.add_argument("--strategies", nargs="+", default=["global", "local-three"])
    ap.add_argument("--steps-mm", nargs="+", type=float, default=[0.2, 0.1, 0.05])
    ap.add_argument("--coarse-steps", type=int, default=3,
                    help="iterations of the reference step; the others run to its distance (default 3)")
    ap.add_argument("--reference-step-mm", type=float, default=None,
                    help="the step whose --coarse-steps iterations set the distance (default: the coarsest)")
    ap.add_argument("--adaptive-tolerances", nargs="*", type=float, default=[],
                    help="also run the adaptive step control (update.step_control: adaptive, the campaign's "
                         "min/max depths) with each update.step_tolerance, to the reference distance")
    ap.add_argument("--max-step-growth", type=float, default=None,
                    help="update.max_step_growth for every run (default: the campaign's)")
    ap.add_argument("--points", type=int, default=3, help="compared distances, equally spaced (default 3)")
    ap.add_argument("--out", default="results/step_study")
    ap.add_argument("--write-docs", action="store_true", help="put the table into docs/update.md")
    args = ap.parse_args(argv)

    os.chdir(REPO)
    from wearlib.settings import load_config
    from wearlib.update.driver import compare_step_sizes, prepare_initial, run_cascade, settings_with_step

    base = load_config(*args.config)
    out = Path(args.out)
    if out.exists():
        shutil.rmtree(out)
    t0, c0 = time.perf_counter(), time.process_time()
    initial = prepare_initial(base, out / "initial")
    steps = sorted(args.steps_mm, reverse=True)
    ref_step = steps[0] if args.reference_step_mm is None else args.reference_step_mm
    if ref_step not in steps:
        ap.error(f"--reference-step-mm {ref_step:g} is not one of --steps-mm {steps}")
    order = [ref_step] + [s for s in steps if s != ref_step]
    runs = []
    notes: list[str] = []
    distances = {}
    for strategy in args.strategies:
        coarse = None
        for step in order:
            extra = {} if args.max_step_growth is None else {"max_step_growth": args.max_step_growth}
            settings = settings_with_step(base, step * 1e-3, extra)
            folder = out / strategy / f"step_{step:g}mm"
            ts = time.perf_counter()
            if coarse is None:
                run = run_cascade(settings, strategy, folder, initial, max_steps=args.coarse_steps)
                coarse = run.distance_m
            else:
                cap = int(np.ceil(args.coarse_steps * ref_step / step * 2.5)) + 2
                run = run_cascade(settings, strategy, folder, initial, until_distance_m=coarse, max_steps=cap)
            runs.append(run)
            last = run.metrics[-1]
            note = (f"{strategy}, {step:g} mm: {len(run.metrics)} iterations to {run.distance_m / 1e3:,.1f} km, last "
                    f"status {last.status}" + (f" ({last.reason})" if last.status == "unstable" else ""))
            notes.append(note)
            print(f"{note}; {time.perf_counter() - ts:.0f} s", flush=True)
        for tol in args.adaptive_tolerances:
            extra = {"step_control": "adaptive", "step_tolerance": tol}
            if args.max_step_growth is not None:
                extra["max_step_growth"] = args.max_step_growth
            u = base.update
            settings = settings_with_step(base, u.max_depth_per_step, extra)
            folder = out / strategy / f"adaptive_tol{tol:g}"
            ts = time.perf_counter()
            cap = int(np.ceil(coarse / 1e3)) + 2  # far more than needed: a step covers >= 1 km
            run = run_cascade(settings, strategy, folder, initial, until_distance_m=coarse, max_steps=min(cap, 200))
            runs.append(run)
            last = run.metrics[-1]
            depths = ", ".join(f"{m.max_depth_m * 1e3:.4g}" for m in run.metrics)
            note = (f"{strategy}, adaptive tol {tol:g} ({u.min_depth_per_step * 1e3:g} ... "
                    f"{u.max_depth_per_step * 1e3:g} mm): {len(run.metrics)} iterations to "
                    f"{run.distance_m / 1e3:,.1f} km, depths {depths} mm, last status {last.status}"
                    + (f" ({last.reason})" if last.status == "unstable" else ""))
            notes.append(note)
            print(f"{note}; {time.perf_counter() - ts:.0f} s", flush=True)
        distances[strategy] = coarse
    tables = []
    for strategy in args.strategies:
        group = [r for r in runs if r.strategy == strategy]
        # compared up to the reference run's distance; a run that stopped earlier shows "-" beyond its end
        reach = distances[strategy]
        d = reach * np.arange(1, args.points + 1) / args.points
        tables.append(compare_step_sizes(group, initial.wheel, d))
    import pandas as pd

    table = pd.concat(tables, ignore_index=True)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    table.to_csv(out / "step_study.csv", index=False, float_format="%.6g")
    header = (f"`python benchmarks/step_study.py --config {' '.join(args.config)} --strategies "
              f"{' '.join(args.strategies)} --steps-mm {' '.join(f'{s:g}' for s in steps)} --coarse-steps "
              f"{args.coarse_steps}{f' --reference-step-mm {ref_step:g}' if args.reference_step_mm else ''}"
              f"{' --adaptive-tolerances ' + ' '.join(f'{t:g}' for t in args.adaptive_tolerances) if args.adaptive_tolerances else ''}"
              f"{f' --max-step-growth {args.max_step_growth:g}' if args.max_step_growth else ''} --points "
              f"{args.points}` ({wall:.0f} s wall, {cpu:.0f} s CPU of the main process)")
    text = _markdown(table, header) + "\n" + "".join(f"- {n}\n" for n in notes)
    (out / "step_study.md").write_text(text, encoding="utf-8")
    print(text)
    if args.write_docs:
        doc = REPO / "docs" / "update.md"
        body = doc.read_text(encoding="utf-8")
        if BEGIN not in body or END not in body:
            print(f"docs/update.md has no {BEGIN} ... {END} block", file=sys.stderr)
            return 1
        new = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: f"{BEGIN}\n{text}{END}", body,
                     flags=re.S)
        tmp = doc.with_suffix(".md.tmp")
        tmp.write_text(new, encoding="utf-8")
        tmp.replace(doc)
        print("wrote the table into docs/update.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

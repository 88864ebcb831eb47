"""`iceload paper` from end to end: plan the study's runs, execute them, write the report, then
the sensitivity runs and the report again. Kept apart from paper.py (the study's definition and
its runs) and report.py (which reads both), so that neither imports the other's caller."""
from __future__ import annotations

import time

from .paper import differing_methods, execute, plan, sensitivity_plan
from .report import write_report


def run_paper(out_dir="results/paper", shapes=None, methods=None, overrides=None,
              workers: int = 2, scheduler: str | None = None, progress=print,
              sensitivity=(), study_setting=True, force=False):
    """Plan, execute and report, then the sensitivity runs (names from SENSITIVITY) of the
    formulations that differ from the study and the report again; returns (outcomes with
    the sensitivity runs after the study's, path of report.md)."""
    t0 = time.perf_counter()
    specs = plan(shapes, methods, overrides, study_setting)
    outcomes = execute(specs, out_dir, workers, scheduler, progress=progress, force=force)
    report = write_report(out_dir, outcomes, overrides or {}, time.perf_counter() - t0)
    extra = sensitivity_plan(list(sensitivity), outcomes, overrides) if sensitivity else []
    if extra:
        progress(f"sensitivity: {len(extra)} runs for "
                 f"{', '.join(differing_methods(outcomes))}")
        outcomes = outcomes + execute(extra, out_dir, workers, scheduler, progress=progress,
                                      force=force)
        report = write_report(out_dir, outcomes, overrides or {}, time.perf_counter() - t0)
    return outcomes, report

"""``iceload verify``: every verification case for every formulation, as a table of computed
against expected values with pass/fail, written with plots to the output directory."""
from __future__ import annotations

import csv
import json
import time
from pathlib import Path

import numpy as np

from .beams import ice_cantilever, oscillating_plate, three_point_bending
from .common import Check
from .floating import floating_beam, floating_cantilever, floating_sheet
from .impact import bar_checks
from ..config.methods import VERIFIED_METHODS
from .indentation import indentation_checks, rate_checks
from .patch import conservation_checks, patch_checks

# the SPH formulations the suite checks (registry entries with verified = True)
METHODS = VERIFIED_METHODS

# (name, quick parameters, full parameters)
CASES = [
    ("patch", lambda m, q: patch_checks(m)),
    ("conservation", lambda m, q: conservation_checks(m)),
    ("bar", lambda m, q: bar_checks(m, 3, 0.025 if q else 0.0125)),
    ("plate", lambda m, q: oscillating_plate(m, dx=0.001 if q else 0.0008)),
    ("cantilever", lambda m, q: [ice_cantilever(m, dx=0.00625 if q else 0.005, periods=1.6,
                                                 n_width=2)]),
    ("bending", lambda m, q: [three_point_bending(m, dx=0.00625 if q else 0.1 / 24,
                                                  n_width=2)]),
    ("indentation", lambda m, q: indentation_checks(m, dx=0.05 if q else 0.025)),
    ("rate", lambda m, q: rate_checks(m, dx=0.1 if q else 0.05)),
    ("floating", lambda m, q: floating_sheet(m, dx=0.125 if q else 0.0625)
     + [floating_beam(m, dx=0.0625 if q else 0.05, b=0.125 if q else 0.1),
        floating_cantilever(m, dx=0.03125 if q else 0.025)]),
]


def available_methods() -> list[str]:
    from ..sph.formulations import formulation_class
    out = []
    for m in METHODS:
        try:
            formulation_class(m)
            out.append(m)
        except (ImportError, AttributeError):
            pass
    return out


def run_suite(out_dir, quick=True, methods=None, cases=None, progress=print) -> list[Check]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    methods = methods or available_methods()
    checks: list[Check] = []
    timing = {}
    for method in methods:
        for name, fn in CASES:
            if cases and name not in cases:
                continue
            t0 = time.perf_counter()
            try:
                res = fn(method, quick)
            except Exception as exc:  # a case that crashes is a failed check, not a crash
                res = [Check(name, method, "completed", np.nan, 1.0, 0.0, f"error: {exc}")]
            timing[f"{name}/{method}"] = time.perf_counter() - t0
            for c in res:
                checks.append(c)
                progress(_row(c))
    _write(out, checks, timing, quick)
    return checks


def _row(c: Check) -> str:
    err = f"<= {c.tolerance:.0e}" if c.expected == 0 else f"{100 * c.error:+8.2f} %"
    return (f"{c.case:30s} {c.method:17s} {c.quantity:28s} {c.computed:12.5g} "
            f"{c.expected:12.5g} {err:>10s} {'pass' if c.passed else 'FAIL':5s}")


def header() -> str:
    return (f"{'case':30s} {'formulation':17s} {'quantity':28s} {'computed':>12s} "
            f"{'expected':>12s} {'error':>10s} {'':5s}")


def _write(out: Path, checks, timing, quick):
    with open(out / "verification.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "formulation", "quantity", "computed", "expected", "error",
                    "tolerance", "passed", "note"])
        for c in checks:
            w.writerow([c.case, c.method, c.quantity, f"{c.computed:.9g}", f"{c.expected:.9g}",
                        f"{c.error:.6g}", c.tolerance, c.passed, c.note])
    (out / "verification.json").write_text(json.dumps({
        "quick": quick, "passed": sum(c.passed for c in checks), "total": len(checks),
        "wall_time_s": timing}, indent=2))
    _plots(out, checks)


def _plots(out: Path, checks):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    series = [c for c in checks if c.series]
    for case in sorted({c.case for c in series}):
        fig, ax = plt.subplots(figsize=(8, 4))
        for c in series:
            if c.case != case:
                continue
            keys = [k for k in c.series if k != "time"]
            ax.plot(c.series["time"], c.series[keys[0]], lw=1, label=f"{c.method}")
            ax.set_ylabel(keys[0])
        ax.set_xlabel("time (s)")
        ax.set_title(case)
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fname = case.split(" (")[0].replace(" ", "_") + ".png"
        fig.savefig(out / fname, dpi=110)
        plt.close(fig)

"""Calibrate the one fitted parameter of the crushed-ice model, its residual strength q_r
(``ice.crushed.residual_strength``), on the smooth column against ISO 19906.

The target is the sustained crushing load of the study's problem (``paper-smooth``: 0.5 m ice
at 1.5 m/s on the 2 m column) equal to ISO 19906's global crushing load with C_R = 2.4 MPa
(F = p_G w h, p_G = C_R (h/h1)^n (w/h)^m: 2.54 MN here). "Sustained" is the run's mean
horizontal load over its steady part (summary.json ``mean_horizontal_force``: from the time
the nominal contact width reaches 90 % of the column's diameter to the end). Everything else
in the model comes from the literature (docs/crushing.md); nothing is fitted on the add-ons.

Procedure: run paper-smooth at each trial q_r, fit F = a + b q_r by least squares (the load
is close to linear in q_r over the range: the crushed layer's strength is q_r + M p), solve
for the target, run once more at that value and report its load. Output: a JSON record and a
Markdown table in --out (docs/calibration/ holds the committed one).

    python scripts/calibrate_crushed.py --out docs/calibration --spacing 0.25 \\
        --trial 0.8e6 1.2e6 1.6e6

Runs go one after the other with all threads (--threads); --method picks the formulation
(symmetric by default, the built-in cases' method).
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import iceload
from iceload.references import iso19906_crushing


def run_at(q_r, args, out: Path):
    case = iceload.load_case("paper-smooth", {
        "ice.spacing": args.spacing, "method.name": args.method,
        "ice.crushed.residual_strength": float(q_r), "time.snapshot_interval": 0.0,
        # ISO 19906's global crushing pressure is for a stiff structure: the rigid column
        # (the study case's elastic one adds its own dynamics to the load)
        "structure.model": "rigid",
        "time.cfl": 0.3,           # the step factor the calibration was made with
        **dict(args.set)})
    res = iceload.run(case, out / f"qr-{q_r / 1e6:.3f}MPa", threads=args.threads)
    s = res.summary
    if s["status"] != "completed":
        raise SystemExit(f"run at q_r = {q_r:g} Pa ended {s['status']}: {s['message']}")
    return {"residual_strength": float(q_r), "mean_horizontal_force": s["mean_horizontal_force"],
            "peak_horizontal_force": s["peak_horizontal_force"],
            "steady_window": s["steady_window"], "wall_time_s": s["wall_time_s"]}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="results/calibration")
    p.add_argument("--spacing", type=float, default=0.25)
    p.add_argument("--method", default="symmetric")
    p.add_argument("--trial", type=float, nargs="+", default=[0.8e6, 1.2e6, 1.6e6],
                   help="trial residual strengths (Pa)")
    p.add_argument("--c-r", type=float, default=2.4e6, help="ISO 19906 C_R (Pa)")
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("--set", nargs=2, action="append", default=[], metavar=("KEY", "VALUE"),
                   help="another case key for every run (value as TOML would read it)")
    args = p.parse_args(argv)
    args.set = [(k, json.loads(v) if v[:1] in "[{0123456789-" else v) for k, v in args.set]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    case = iceload.load_case("paper-smooth")
    target = iso19906_crushing(case.structure.diameter, case.ice.thickness, args.c_r)
    t0 = time.perf_counter()
    trials = [run_at(q, args, out) for q in args.trial]
    q = np.array([r["residual_strength"] for r in trials])
    f = np.array([r["mean_horizontal_force"] for r in trials])
    b, a = np.polyfit(q, f, 1)
    q_star = (target - a) / b
    check = run_at(q_star, args, out)
    record = {"target_N": target, "C_R_Pa": args.c_r, "spacing_m": args.spacing,
              "method": args.method, "fit": {"intercept_N": a, "slope_N_per_Pa": b},
              "residual_strength_Pa": q_star, "trials": trials, "check": check,
              "check_error": check["mean_horizontal_force"] / target - 1.0,
              "extra_keys": dict(args.set), "wall_time_s": time.perf_counter() - t0,
              "version": iceload.__version__}
    (out / "calibration.json").write_text(json.dumps(record, indent=2))
    lines = ["| q_r (MPa) | steady mean (MN) | crushing peak (MN) | steady window (s) |",
             "|---|---|---|---|"]
    for r in trials + [check]:
        w = r["steady_window"]
        lines.append(f"| {r['residual_strength'] / 1e6:.3f} | "
                     f"{r['mean_horizontal_force'] / 1e6:.3f} | "
                     f"{r['peak_horizontal_force'] / 1e6:.3f} | {w[0]:.3f}-{w[1]:.3f} |")
    lines += ["", f"Target: ISO 19906, C_R = {args.c_r / 1e6:g} MPa: {target / 1e6:.3f} MN. "
              f"Fit F = {a / 1e6:.3f} MN + {b:.3f} q_r; q_r = {q_star / 1e6:.3f} MPa; the check "
              f"run gives {check['mean_horizontal_force'] / 1e6:.3f} MN "
              f"({100 * record['check_error']:+.1f} %)."]
    (out / "calibration.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

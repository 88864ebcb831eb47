"""Calibrate the one fitted parameter of the crushed-ice model, its residual strength q_r
(``ice.crushed.residual_strength``), at one point: the smooth rigid 2 m column in 0.5 m ice at
1.5 m/s, against ISO 19906:2019 with C_R = 2.4 MPa (3.49 MN).

The run is the validation matrix's point (h, w/h, v) = (0.5 m, 4, 1.5 m/s) at the study's own
resolution, four particles through the ice (0.125 m; src/iceload/studies/validation.py sizes
the sheet and the run: a half model 4 w wide, no gravity, twelve thicknesses of steady
travel). "Sustained" is the run's steady mean (summary.json ``mean_horizontal_force``, from
when the nominal contact width reaches 90 % of the column's diameter to the end) with its
standard error. Everything else in the model comes from the literature or from verification
cases (docs/crushing.md); nothing is fitted on the add-ons or at any other point.

Procedure: run the point at each trial q_r (in parallel, one thread each, through the study
executor: finished runs are reused, killed ones resumed), fit F = a + b q_r by least squares
(the load is close to linear in q_r: the crushed layer's strength is q_r + M p), solve for the
target, round it to 0.01 MPa (the value shipped as the default), run once more at that value
and report its load beside the target and its error.
The record (JSON and Markdown) goes to --out with every numerical coefficient of the runs.

    python scripts/calibrate_crushed.py --out docs/calibration --runs results/calibration \\
        --trial 1.3e6 1.6e6 --workers 2

``--check-only Q`` runs the calibration point once at Q (Pa): the check that a later change
of the physics or numerics left the load within its standard error of the target.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import iceload
from iceload.references import ISO_EDITION, iso19906_crushing
from iceload.studies.paper import execute
from iceload.studies.sweep import SweepPoint
from iceload.studies.validation import BASE, COMMON, indentation_overrides

POINT = (0.5, 2.0, 1.5)          # h (m), w (m), v (m/s)
ROUND = 1.0e4                    # Pa: the solved q_r is shipped to 0.01 MPa


def spec(q_r: float, args, index: int) -> SweepPoint:
    fixed = {**COMMON, **indentation_overrides(*POINT, per_h=args.per_h),
             "method.name": args.method, **dict(args.set)}
    return SweepPoint(BASE, (("ice.crushed.residual_strength", float(q_r)),),
                      tuple(fixed.items()), index)


def run_all(qs, args, first_index=0) -> list[dict]:
    specs = [spec(q, args, first_index + i) for i, q in enumerate(qs)]
    outcomes = execute(specs, Path(args.runs), workers=args.workers, threads=args.threads)
    out = []
    for q, o in zip(qs, outcomes):
        s = o.summary or {}
        if not o.ok:
            raise SystemExit(f"run at q_r = {q:g} Pa ended {o.status}: {o.message}")
        out.append({"residual_strength": float(q), "run": o.spec.name,
                    "mean_horizontal_force": s["mean_horizontal_force"],
                    "mean_horizontal_force_stderr": s.get("mean_horizontal_force_stderr"),
                    "steady_independent_samples": s.get("steady_independent_samples"),
                    "peak_horizontal_force": s["peak_horizontal_force"],
                    "steady_window": s["steady_window"], "steady_halves": s.get("steady_halves"),
                    "particles": s["particles"], "steps": s["steps"],
                    "wall_time_s": s["wall_time_s"], "warnings": s.get("warnings", [])})
    return out


def coefficients(case) -> dict:
    """Every numerical coefficient the fit was made with (the resolved case's method, time and
    contact sections, and the crushed law's other parameters)."""
    d = json.loads(case.model_dump_json())
    keep = {"method": d["method"], "time": {k: d["time"][k] for k in ("cfl", "ramp", "startup",
                                                                       "load_filter")},
            "contact": d["contact"], "ice.crushed": d["ice"]["crushed"],
            "ice.spacing": d["ice"]["spacing"], "ice.boundary_layers": d["ice"]["boundary_layers"]}
    keep["ice.crushed"].pop("residual_strength", None)
    return keep


def _flat(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat(v, key + "."))
        else:
            out[key] = v
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="results/calibration", help="record (JSON, Markdown)")
    p.add_argument("--runs", default=None, help="where the run folders go (default: results/calibration)")
    p.add_argument("--per-h", type=int, default=4, help="particles through the ice")
    p.add_argument("--method", default="symmetric")
    p.add_argument("--trial", type=float, nargs="+", default=[1.3e6, 1.6e6],
                   help="trial residual strengths (Pa)")
    p.add_argument("--check-only", type=float, default=None, metavar="Q")
    p.add_argument("--c-r", type=float, default=2.4e6, help="ISO 19906 C_R (Pa)")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--threads", type=int, default=1, help="threads per run")
    p.add_argument("--set", nargs=2, action="append", default=[], metavar=("KEY", "VALUE"),
                   help="another case key for every run (value as JSON would read it)")
    args = p.parse_args(argv)
    args.set = [(k, json.loads(v) if v[:1] in "[{0123456789-" else v) for k, v in args.set]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    args.runs = args.runs or "results/calibration"
    h, w, _ = POINT
    target = iso19906_crushing(w, h, args.c_r)
    case = spec(args.trial[0], args, 0).case()
    t0 = time.perf_counter()
    if args.check_only is not None:
        check = run_all([args.check_only], args, len(args.trial) + 1)[0]
        err = check["mean_horizontal_force"] / target - 1.0
        line = (f"check at q_r = {args.check_only / 1e6:.3f} MPa: "
                f"{check['mean_horizontal_force'] / 1e6:.3f} +- "
                f"{(check['mean_horizontal_force_stderr'] or 0) / 1e6:.3f} MN against "
                f"ISO 19906:{ISO_EDITION} {target / 1e6:.3f} MN ({100 * err:+.1f} %)")
        record = {"target_N": target, "iso19906_edition": ISO_EDITION, "C_R_Pa": args.c_r,
                  "overrides": dict(spec(args.check_only, args, 0).fixed), "base": BASE,
                  "method": args.method, "check": check, "check_error": err,
                  "coefficients": coefficients(case),
                  "wall_time_s": time.perf_counter() - t0, "version": iceload.__version__}
        (out / "check.json").write_text(json.dumps(record, indent=2))
        (out / "check.md").write_text(line + "\n")
        print(line)
        return
    trials = run_all(args.trial, args)
    q = np.array([r["residual_strength"] for r in trials])
    f = np.array([r["mean_horizontal_force"] for r in trials])
    b, a = np.polyfit(q, f, 1)
    q_solved = (target - a) / b
    q_star = round(q_solved / ROUND) * ROUND     # the value shipped as the default
    check = run_all([q_star], args, len(args.trial))[0]
    record = {"target_N": target, "iso19906_edition": ISO_EDITION, "C_R_Pa": args.c_r,
              "point": {"thickness_m": h, "diameter_m": w, "drift_m_s": POINT[2],
                        "particles_through_ice": args.per_h},
              "overrides": dict(spec(q_star, args, 0).fixed),
              "base": BASE, "method": args.method,
              "fit": {"intercept_N": a, "slope_N_per_Pa": b},
              "residual_strength_solved_Pa": q_solved, "residual_strength_Pa": q_star,
              "trials": trials, "check": check,
              "check_error": check["mean_horizontal_force"] / target - 1.0,
              "coefficients": coefficients(case),
              "wall_time_s": time.perf_counter() - t0, "version": iceload.__version__}
    (out / "calibration.json").write_text(json.dumps(record, indent=2))
    mn = lambda x: "–" if x is None else f"{x / 1e6:.3f}"  # noqa: E731
    lines = ["| q_r (MPa) | steady mean (MN) | +- std. error (MN) | independent samples | "
             "crushing peak (MN) | steady window (s) | particle-steps |", "|---" * 7 + "|"]
    for r in trials + [check]:
        win = r["steady_window"]
        lines.append(f"| {r['residual_strength'] / 1e6:.3f} | {mn(r['mean_horizontal_force'])} | "
                     f"{mn(r['mean_horizontal_force_stderr'])} | "
                     f"{r['steady_independent_samples'] or 0:.1f} | "
                     f"{mn(r['peak_horizontal_force'])} | {win[0]:.3f}-{win[1]:.3f} | "
                     f"{r['particles'] * r['steps']:.3g} |")
    lines += ["", f"Target: ISO 19906:{ISO_EDITION}, C_R = {args.c_r / 1e6:g} MPa, "
              f"h = {h} m, w = {w} m: {target / 1e6:.3f} MN. Fit F = {a / 1e6:.3f} MN + "
              f"{b:.3f} q_r; q_r = {q_solved / 1e6:.4f} MPa, shipped as {q_star / 1e6:.2f} MPa "
              "(`ice.crushed.residual_strength`); the check run at that value gives "
              f"{check['mean_horizontal_force'] / 1e6:.3f} +- "
              f"{(check['mean_horizontal_force_stderr'] or 0) / 1e6:.3f} MN "
              f"({100 * record['check_error']:+.1f} %). A standard error of the steady mean "
              f"moves the solved q_r by +- {(check['mean_horizontal_force_stderr'] or 0) / b / 1e6:.3f}"
              " MPa."]
    lines += ["", "The numerical coefficients of the fit (a later change to any of them calls for the "
              "check run, `--check-only`):", "", "| key | value |", "|---|---|"]
    lines += [f"| `{k}` | {v} |" for k, v in _flat(record["coefficients"]).items()]
    (out / "calibration.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

"""The smooth column's crushing load against the particle spacing (the crushed-ice model's resolution check).

Runs ``paper-smooth`` (the study's ice and column, crushed-ice model) for each formulation and
spacing, one run after the other with all threads, reusing a finished run of the same case in
--out, and writes a Markdown table and a JSON record: the steady mean with its standard error
(summary.json ``mean_horizontal_force_stderr``, from the load's integrated autocorrelation
time), the crushing peak, and each spacing's departure from the finest one.

The check is the one asked of it: the steady mean and the crushing peak within +-15 % across the
spacings, read here as every spacing within +-15 % of the finest one (the best estimate). Because a crushing load fluctuates in correlated cycles, the table also says whether
each departure is larger than twice the combined standard error (significant) or not (the
runs cannot tell the spacings apart at that length): a 1 s run at 0.25 m has about a dozen
independent samples of its load, and its mean is uncertain by about 10 %.

    python scripts/resolution_study.py --out results/resolution --end 2.0 \\
        --spacing 0.25 0.167 0.125 --method symmetric
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from iceload.studies.paper import RunSpec, reusable, run_one

TOLERANCE = 0.15      # the +-15 % target


def spec_for(method: str, spacing: float, end: float, extra) -> RunSpec:
    return RunSpec("smooth", method, (("ice.spacing", spacing), ("time.end", end),
                                      ("time.snapshot_interval", 0.0), *extra))


def late_mean(run_dir: Path, t0: float, t1: float):
    """Mean horizontal load (N) over [t0, t1] from the run's 1 ms loads.csv rows."""
    from iceload.studies.report import window_mean
    return window_mean(run_dir / "loads.csv", t0, t1)


def row_error(run_dir: Path, s) -> tuple:
    """(stderr, independent samples): the summary's, or - for a run written before these
    figures existed - the same estimate from its loads.csv rows (means over the output
    interval, the estimator's bins)."""
    if s.get("mean_horizontal_force_stderr") is not None:
        return s["mean_horizontal_force_stderr"], s.get("steady_independent_samples")
    import numpy as np

    from iceload.io.csv import read_csv
    from iceload.simulation.load_history import mean_uncertainty
    d = read_csv(run_dir / "loads.csv")
    t = np.asarray(d["time"])
    f = np.hypot(d["Fx"], d["Fy"])
    impulse = np.concatenate([[0.0], np.cumsum(f[1:] * np.diff(t))])
    t0, t1 = s["steady_window"]
    err, _, n_ind = mean_uncertainty(t, impulse, t0, t1, float(np.median(np.diff(t))))
    return err, n_ind


def row(method, spacing, s, run_dir: Path) -> dict:
    err, n_ind = row_error(run_dir, s)
    t1 = s.get("end_time") or 0.0
    return {"method": method, "spacing": spacing, "particles": s.get("particles"),
            "mean": s.get("mean_horizontal_force"),
            "stderr": err, "independent_samples": n_ind,
            "mean_second_half_s": late_mean(run_dir, 0.5 * t1, t1) if t1 >= 1.0 else None,
            "peak": s.get("peak_horizontal_force"), "time_of_peak": s.get("time_of_peak"),
            "steady_window": s.get("steady_window"), "wall_time_s": s.get("wall_time_s")}


def compare(rows):
    """Each row's departure from the finest spacing of its method, and its significance."""
    for method in {r["method"] for r in rows}:
        mine = [r for r in rows if r["method"] == method]
        ref = min(mine, key=lambda r: r["spacing"])
        for r in mine:
            r["mean_vs_finest"] = r["mean"] / ref["mean"] - 1.0
            r["peak_vs_finest"] = r["peak"] / ref["peak"] - 1.0
            both = math.hypot(r["stderr"] or 0.0, ref["stderr"] or 0.0) if r is not ref else 0.0
            r["mean_significant"] = (abs(r["mean"] - ref["mean"]) > 2.0 * both) if both else None
    return rows


def markdown(rows, iso) -> str:
    mn = lambda v: f"{v / 1e6:.3f}"  # noqa: E731
    out = ["| method | spacing (m) | particles | steady mean (MN) | +- std. error | independent "
           "samples | mean vs finest | significant (> 2 errors) | mean over the run's second "
           "half (MN) | crushing peak (MN) | peak vs finest |", "|---" * 11 + "|"]
    for r in sorted(rows, key=lambda r: (r["method"], -r["spacing"])):
        sig = "-" if r["mean_significant"] is None else ("yes" if r["mean_significant"] else "no")
        out.append(f"| {r['method']} | {r['spacing']:g} | {r['particles']} | {mn(r['mean'])} | "
                   f"{mn(r['stderr'] or 0.0)} | {r['independent_samples'] or 0:.1f} | "
                   f"{r['mean_vs_finest']:+.1%} | {sig} | "
                   f"{mn(r['mean_second_half_s']) if r['mean_second_half_s'] else '-'} | "
                   f"{mn(r['peak'])} | "
                   f"{r['peak_vs_finest']:+.1%} |")
    out.append("")
    for method in sorted({r["method"] for r in rows}):
        m = max(abs(r["mean_vs_finest"]) for r in rows if r["method"] == method)
        pk = max(abs(r["peak_vs_finest"]) for r in rows if r["method"] == method)
        out.append(f"- {method}: largest departure from the finest spacing: steady mean "
                   f"{m:.1%}, crushing peak {pk:.1%}; within +-{TOLERANCE:.0%}: "
                   f"mean {'pass' if m <= TOLERANCE else 'fail'}, "
                   f"peak {'pass' if pk <= TOLERANCE else 'fail'}")
    out.append(f"- ISO 19906:2019 for this ice and column: {' / '.join(mn(v) for v in iso)} MN "
               "(C_R = 1.8 / 2.4 / 2.8 MPa)")
    return "\n".join(out) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="results/resolution")
    p.add_argument("--spacing", type=float, nargs="+", default=[0.25, 0.167, 0.125])
    p.add_argument("--method", nargs="+", default=["symmetric"])
    p.add_argument("--end", type=float, default=2.0, help="simulated time per run (s)")
    p.add_argument("--threads", type=int, default=None)
    p.add_argument("--set", nargs=2, action="append", default=[], metavar=("KEY", "VALUE"),
                   help="another case key for every run (value as TOML would read it)")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    extra = tuple((k, json.loads(v) if v[:1] in "[{0123456789-" else v) for k, v in args.set)
    rows = []
    iso = None
    for method in args.method:
        for spacing in args.spacing:
            spec = spec_for(method, spacing, args.end, extra)
            run_dir = out / f"{method}-{spacing:g}"
            s = reusable(spec, run_dir)
            if s is None:
                o = run_one(spec, str(run_dir), threads=args.threads)
                if not o.ok:
                    raise SystemExit(f"{run_dir}: {o.status}: {o.message}")
                s = o.summary
            print(f"{method:18s} {spacing:6g} m  mean {s['mean_horizontal_force'] / 1e6:.3f} "
                  f"+- {(s.get('mean_horizontal_force_stderr') or 0) / 1e6:.3f} MN, "
                  f"peak {s['peak_horizontal_force'] / 1e6:.3f} MN  ({run_dir})", flush=True)
            rows.append(row(method, spacing, s, run_dir))
            iso = sorted((s.get("iso19906_crushing") or {}).values())
    compare(rows)
    (out / "resolution.json").write_text(json.dumps({"end": args.end, "rows": rows}, indent=2))
    (out / "resolution.md").write_text(markdown(rows, iso))
    print(markdown(rows, iso))


if __name__ == "__main__":
    main()

"""The crushing validation matrix (src/iceload/studies/validation.py): write its sweep file, or
turn a finished (or partly finished) sweep into the page's table and figure.

    python scripts/validation_matrix.py write docs/validation/validation-crushing.toml
    iceload sweep docs/validation/validation-crushing.toml --out results/validation --workers 2
    python scripts/validation_matrix.py table results/validation --out docs/validation
    python scripts/validation_matrix.py sensitivity docs/validation/sensitivity-crushing.toml
    iceload sweep docs/validation/sensitivity-crushing.toml --out results/sensitivity
    python scripts/validation_matrix.py sensitivity-table results/sensitivity --out docs/validation

``table`` reads every finished run's ``summary.json`` under ``runs/`` of each folder given (a
sweep may still be running), adds them to the points finished before (``points.json`` in the
output folder: the matrix costs more than one sitting, so its points are kept as they finish;
a point run again takes its new run), and writes ``points.json``, ``table.md`` (one row per point: the model's
sustained pressure F / (w h) with its standard error beside ISO 19906:2019 and 2010 at
C_R = 2.4 MPa, and the ratios) and ``pressure.png`` (pressure against w/h).
"""
from __future__ import annotations

import argparse
import json
import tomllib
from pathlib import Path

from iceload.studies.validation import (markdown_table, merge_points, plot_pressure,
                                        sensitivity_markdown, sensitivity_rows,
                                        sensitivity_toml, sweep_toml, table_rows)

POINTS_ABOUT = ("The validation matrix's finished points, one table row each (pressures in "
                "Pa). Written by scripts/validation_matrix.py table, which adds the runs of "
                "the sweep folders it is given to these and takes a rerun point from its run.")


def finished_runs(sweep_dir: Path) -> list[tuple[dict, dict]]:
    """(resolved case, summary) of every run under ``runs/`` that has a summary."""
    out = []
    for run in sorted((sweep_dir / "runs").glob("*")):
        try:
            out.append((tomllib.loads((run / "case.toml").read_text()),
                        json.loads((run / "summary.json").read_text())))
        except (OSError, ValueError):
            continue
    return out

def rows_from_runs(sweep_dir: Path) -> list[dict]:
    """Every finished run's summary under ``runs/`` with its point's keys (the summaries hold
    more than sweep.csv, and a sweep still running has no sweep.csv yet)."""
    out = []
    for run in sorted((sweep_dir / "runs").glob("*")):
        try:
            s = json.loads((run / "summary.json").read_text())
            case = tomllib.loads((run / "case.toml").read_text())
        except (OSError, ValueError):
            continue
        ice, st = case["ice"], case["structure"]
        out.append({"ice.thickness": ice["thickness"], "structure.diameter": st["diameter"],
                    "ice.spacing": ice["spacing"], "ice.drift_velocity": ice["drift_velocity"],
                    **s})
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("write", help="write the matrix's sweep file")
    w.add_argument("path")
    w2 = sub.add_parser("sensitivity", help="write the coefficient sensitivity sweep file")
    w2.add_argument("path")
    t = sub.add_parser("table", help="table.md, pressure.png and points.json from sweep "
                                     "folders and the points finished before")
    t.add_argument("sweep_dir", nargs="+")
    t.add_argument("--out", default="docs/validation")
    st = sub.add_parser("sensitivity-table", help="sensitivity.md from the sensitivity sweep")
    st.add_argument("sweep_dir")
    st.add_argument("--out", default="docs/validation")
    args = p.parse_args(argv)
    if args.cmd == "sensitivity-table":
        lines = sensitivity_markdown(sensitivity_rows(finished_runs(Path(args.sweep_dir))))
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "sensitivity.md").write_text("\n".join(lines) + "\n")
        print("\n".join(lines))
        return
    if args.cmd in ("write", "sensitivity"):
        Path(args.path).write_text(sweep_toml() if args.cmd == "write" else sensitivity_toml())
        print(f"wrote {args.path}")
        return
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    points = out / "points.json"
    kept = json.loads(points.read_text())["points"] if points.exists() else []
    new = [{**t, "from": f"a run of the sweep {Path(d).name}"}
           for d in args.sweep_dir for t in table_rows(rows_from_runs(Path(d)))]
    table = merge_points(kept, new)
    points.write_text(json.dumps({"about": POINTS_ABOUT, "points": table}, indent=1) + "\n")
    lines = markdown_table(table)
    (out / "table.md").write_text("\n".join(lines) + "\n")
    plot_pressure(out / "pressure.png", [t for t in table if t["p"] is not None])
    print("\n".join(lines))


if __name__ == "__main__":
    main()

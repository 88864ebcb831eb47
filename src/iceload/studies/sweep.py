"""`iceload sweep SWEEP.toml`: one base case, parameters to vary, every run on Dask as
`iceload paper` runs its own (finished runs reused, killed ones resumed, failed ones reported
with their message), then one table, plots of the load against each varied key, and a report.

The definition (any case key may be varied, including the add-on geometry, the ice and the
method)::

    [sweep]
    name = "ring-angle"           # folder name of the report's title
    base = "paper-ring"           # a built-in case or a TOML file (relative to this file)
    mode = "grid"                 # "grid": every combination; "zip": the i-th of each list

    [sweep.set]                   # overrides applied to every run
    "ice.spacing" = 0.5
    "time.end" = 0.3

    [sweep.vary]                  # a list of values, or a range
    "structure.ring.upper_angle" = [30.0, 45.0, 60.0]
    "ice.thickness" = { start = 0.3, stop = 1.0, num = 2 }    # num values, ends included
    # or { start = 0.3, stop = 1.0, step = 0.35 }

Outputs in the sweep's folder: ``runs/<point>/`` (each run's own folder), ``sweep.csv``
(one row per point: the varied keys, the run's status and message, and its summary figures),
``sweep.json`` (the same with the definition), ``load-vs-<key>.png`` for every varied key,
``report.md``. (No Parquet: pandas is not in the project's dependencies.)
"""
from __future__ import annotations

import csv
import itertools
import json
import math
import re
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from ..config.schema import SAFE_NAME
from ..errors import CaseError

MODES = ("grid", "zip")
# the most points a sweep may have: a grid over it is refused before any point is built (a
# 1e10-point grid grew to 24 GB and was killed); a study of more is several sweeps
MAX_POINTS = 10_000
# the summary figures of the table, in order
FIGURES = ("peak_horizontal_force", "time_of_peak", "mean_horizontal_force",
           "mean_horizontal_force_stderr", "steady_independent_samples", "peak_first_contact",
           "crushed_load_fraction", "failed_fraction", "energy_balance_error", "particles",
           "steps", "wall_time_s", "particle_steps_per_s")


@dataclass(frozen=True)
class SweepPoint:
    """One run of a sweep, duck-typed as the paper's RunSpec (name, case()) for its
    executor: ``varied`` the point's own values, ``fixed`` the sweep's common overrides."""
    base: str
    varied: tuple                  # ((key, value), ...) in the definition's key order
    fixed: tuple = ()
    index: int = 0

    @property
    def name(self) -> str:
        parts = [f"{k.split('.')[-1]}={_short(v, compact=True)}" for k, v in self.varied]
        return "runs/" + f"{self.index:03d}_" + re.sub(r"[^A-Za-z0-9=.,_+-]", "-",
                                                     "_".join(parts))[:120]

    @property
    def overrides(self) -> dict:
        return {**dict(self.fixed), **dict(self.varied)}

    def case(self):
        from ..config.loader import load_case
        return load_case(self.base, self.overrides)


def _short(v, compact: bool = False) -> str:
    if isinstance(v, (list, tuple)):
        inner = ("," if compact else ", ").join(_short(x, compact) for x in v)
        return inner if compact else f"[{inner}]"
    return f"{v:g}" if isinstance(v, float) else str(v)


@dataclass
class Sweep:
    name: str
    base: str
    mode: str
    fixed: dict
    vary: dict                     # key -> list of values
    source: str = ""
    points: list = field(default_factory=list)

    def keys(self) -> list[str]:
        return list(self.vary)


def _values(key, spec) -> list:
    try:
        return _range_values(key, spec)
    except (TypeError, ValueError, OverflowError) as exc:
        raise CaseError(f"sweep.vary.{key} = {spec!r}: {exc}") from None


def _range_values(key, spec) -> list:
    if isinstance(spec, list):
        if not spec:
            raise CaseError(f"sweep.vary.{key}: an empty list")
        _check_count(f"sweep.vary.{key}: a list of {len(spec):,} values", len(spec))
        return spec
    if isinstance(spec, dict) and "start" in spec and "stop" in spec:
        a, b = float(spec["start"]), float(spec["stop"])
        if "num" in spec and "step" not in spec:
            n = int(spec["num"])
            if n < 1:
                raise CaseError(f"sweep.vary.{key}: num = {n} must be >= 1")
            _check_count(f"sweep.vary.{key}: num = {n}", n)
            return [a] if n == 1 else [a + (b - a) * i / (n - 1) for i in range(n)]
        if "step" in spec and "num" not in spec:
            s = float(spec["step"])
            if not s > 0.0 or b < a:
                raise CaseError(f"sweep.vary.{key}: step must be > 0 and stop >= start")
            n = (b - a) / s + 1.0
            _check_count(f"sweep.vary.{key}: {{start = {a:g}, stop = {b:g}, step = {s:g}}} "
                         f"({n:.3g} values)", n)
            n = int(math.floor((b - a) / s + 1e-9)) + 1
            return [a + s * i for i in range(n)]
    raise CaseError(f"sweep.vary.{key} = {spec!r}: a list of values, or "
                    "{start, stop, num} or {start, stop, step}")


def _check_count(what: str, n: float) -> None:
    if not n <= MAX_POINTS:
        raise CaseError(f"{what}: more than the {MAX_POINTS:,} points a sweep may have; split "
                        "it into several sweeps")


def point_count(mode: str, vary: dict) -> int:
    """How many points the definition makes, without making them."""
    lengths = [len(v) for v in vary.values()]
    return lengths[0] if mode == "zip" and len(set(lengths)) == 1 else math.prod(lengths)


def load_sweep(path) -> Sweep:
    """Read and check a sweep definition; every point's case is validated here (a bad key or
    value fails before anything runs, naming the point)."""
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8-sig"))
    except FileNotFoundError:
        raise CaseError(f"sweep file {str(p)!r} not found") from None
    except (tomllib.TOMLDecodeError, RecursionError) as exc:
        raise CaseError(f"{p.name}: not valid TOML: "
                        f"{exc if isinstance(exc, tomllib.TOMLDecodeError) else 'nested too deep'}"
                        ) from None
    except UnicodeDecodeError as exc:
        raise CaseError(f"sweep file {str(p)!r}: not UTF-8 text (byte {exc.start})") from None
    except IsADirectoryError:
        raise CaseError(f"sweep file {str(p)!r} is a folder") from None
    sw = data.get("sweep")
    if not isinstance(sw, dict):
        raise CaseError(f"{p.name}: no [sweep] table")
    unknown = set(sw) - {"name", "base", "mode", "set", "vary"}
    if unknown:
        raise CaseError(f"{p.name}: unknown key(s) in [sweep]: {', '.join(sorted(unknown))}")
    base = str(sw.get("base", "demo"))
    if base.endswith(".toml") and not Path(base).is_absolute():
        base = str((p.parent / base).resolve())
    mode = str(sw.get("mode", "grid"))
    if mode not in MODES:
        raise CaseError(f"sweep.mode = {mode!r}: one of {', '.join(MODES)}")
    if not isinstance(sw.get("vary") or {}, dict):
        raise CaseError(f"sweep.vary = {sw.get('vary')!r}: a table of case keys and their values")
    vary = {k: _values(k, v) for k, v in (sw.get("vary") or {}).items()}
    if not vary:
        raise CaseError(f"{p.name}: [sweep.vary] names no key to vary")
    name = str(sw.get("name", p.stem))
    if not re.fullmatch(SAFE_NAME, name):
        raise CaseError(f"sweep.name = {name!r}: a folder name (letters, digits, '.', '_', "
                        "'-'; no path), since it names the output folder results/sweeps/<name>")
    if mode == "grid":
        _check_count(f"sweep.mode = 'grid' of {' x '.join(str(len(v)) for v in vary.values())} "
                     f"values ({point_count(mode, vary):,} points)", point_count(mode, vary))
    if not isinstance(sw.get("set") or {}, dict):
        raise CaseError(f"sweep.set = {sw.get('set')!r}: a table of case keys and values")
    s = Sweep(name, base, mode, dict(sw.get("set") or {}), vary, str(p))
    s.points = plan_points(s)
    for pt in s.points:
        try:
            pt.case()
        except CaseError as exc:
            raise CaseError(f"sweep point {dict(pt.varied)}: {exc}") from None
    return s


def plan_points(s: Sweep) -> list[SweepPoint]:
    keys = s.keys()
    lists = [s.vary[k] for k in keys]
    if s.mode == "zip":
        n = {len(v) for v in lists}
        if len(n) != 1:
            raise CaseError("sweep.mode = 'zip': every varied key needs as many values ("
                            + ", ".join(f"{k}: {len(v)}" for k, v in zip(keys, lists)) + ")")
        combos = list(zip(*lists))
    else:
        combos = list(itertools.product(*lists))
    fixed = tuple(s.fixed.items())
    return [SweepPoint(s.base, tuple(zip(keys, c)), fixed, i) for i, c in enumerate(combos)]


def cost(points, threads: int = 1) -> tuple[float, list]:
    """(estimated wall seconds of all points run one after the other on ``threads``, the
    estimates) from the cases (particles x steps over the method's measured rate)."""
    from ..simulation.estimate import estimate
    ests = [estimate(p.case(), threads) for p in points]
    return sum(e.wall_s for e in ests), ests


def rows(sweep: Sweep, outcomes) -> list[dict]:
    out = []
    for o in outcomes:
        s = o.summary or {}
        row = {k: v for k, v in o.spec.varied}
        row.update(status=o.status, message=o.message or "", run=o.spec.name)
        for f in FIGURES:
            row[f] = s.get(f)
        row.update(_iso_columns(s))
        out.append(row)
    return out


def _iso_columns(summary: dict) -> dict:
    """ISO 19906's crushing load at the middle regional coefficient (C_R = 2.4 MPa), the
    summary's edition (2019) and the 2010 one, for every row (None where a run gave none)."""
    key = "C_R=2.4MPa"
    return {"iso19906_crushing": (summary.get("iso19906_crushing") or {}).get(key),
            "iso19906_crushing_2010": (summary.get("iso19906_crushing_2010") or {}).get(key),
            "iso19906_edition": summary.get("iso19906_edition")}


def write_table(path: Path, table: list[dict]) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]))
        w.writeheader()
        for r in table:
            w.writerow({k: ("" if v is None else v) for k, v in r.items()})


def plot_against(path: Path, sweep: Sweep, table: list[dict], key: str) -> None:
    """Crushing peak and steady mean (+- 2 standard errors) against ``key``, one line per
    combination of the other varied keys."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    others = [k for k in sweep.keys() if k != key]
    groups: dict = {}
    for r in table:
        groups.setdefault(tuple(_short(r[k]) for k in others), []).append(r)
    numeric = all(isinstance(r[key], (int, float)) and not isinstance(r[key], bool)
                  for r in table)
    cats = [] if numeric else sorted({_short(r[key]) for r in table})
    fig, ax = plt.subplots(figsize=(6.5, 4.0))
    for i, (g, rs) in enumerate(sorted(groups.items())):
        rs = [r for r in rs if r["status"] in ("completed", "reused")]
        if not rs:
            continue
        rs.sort(key=lambda r: r[key] if numeric else cats.index(_short(r[key])))
        x = [r[key] if numeric else cats.index(_short(r[key])) for r in rs]
        label = ", ".join(f"{k.split('.')[-1]} = {v}" for k, v in zip(others, g))
        c = f"C{i % 10}"
        ax.plot(x, [(r["peak_horizontal_force"] or 0.0) / 1e6 for r in rs], "v--", color=c,
                label=("peak" + (f", {label}" if label else "")))
        mean = [(r["mean_horizontal_force"] or 0.0) / 1e6 for r in rs]
        err = [2.0 * (r["mean_horizontal_force_stderr"] or 0.0) / 1e6 for r in rs]
        ax.errorbar(x, mean, yerr=err, fmt="o-", color=c, capsize=3,
                    label=("steady mean +- 2 s.e." + (f", {label}" if label else "")))
    if cats:
        ax.set_xticks(range(len(cats)), cats, fontsize=7)
    ax.set_xlabel(key)
    ax.set_ylabel("horizontal load (MN)")
    ax.set_title(f"{sweep.name}: load against {key}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_report(out: Path, sweep: Sweep, table: list[dict], wall_s: float, est_s: float):
    mn = lambda v: "–" if v is None else f"{v / 1e6:.3f}"  # noqa: E731
    keys = sweep.keys()
    lines = [f"# Sweep `{sweep.name}`", "",
             f"Base case `{Path(sweep.base).name}`, mode `{sweep.mode}`, {len(table)} runs "
             f"({sum(r['status'] in ('completed', 'reused') for r in table)} finished); "
             f"wall {wall_s:.0f} s (estimated beforehand: {est_s:.0f} s of one core).", "",
             "Common overrides: " + (", ".join(f"`{k} = {v}`" for k, v in sweep.fixed.items())
                                     or "none") + ".", "",
             "| " + " | ".join(keys) + " | status | crushing peak (MN) | steady mean (MN) | "
             "+- (MN) | first contact (MN) | wall (s) | message |",
             "|---" * (len(keys) + 7) + "|"]
    for r in table:
        lines.append("| " + " | ".join(_short(r[k]) for k in keys) + f" | {r['status']} | "
                     f"{mn(r['peak_horizontal_force'])} | {mn(r['mean_horizontal_force'])} | "
                     f"{mn(r['mean_horizontal_force_stderr'])} | {mn(r['peak_first_contact'])} "
                     f"| {r['wall_time_s'] or 0:.0f} | {r['message']} |")
    lines += ["", "+-: the standard error of the steady mean (summary.json "
              "`mean_horizontal_force_stderr`).", ""]
    for k in keys:
        lines.append(f"![load against {k}](load-vs-{_file_key(k)}.png)")
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return out / "report.md"


def _file_key(key: str) -> str:
    return key.replace(".", "-")


def run_sweep(path, out_dir=None, workers: int = 2, scheduler: str | None = None,
              progress=print, threads: int = 1, force: bool = False):
    """Load, estimate, execute (paper's executor: reuse, Dask, failures as outcomes), then
    the table, the plots and the report. Returns (sweep, table rows, report path)."""
    from .paper import execute
    sweep = load_sweep(path)
    out = Path(out_dir or Path("results") / "sweeps" / sweep.name)
    out.mkdir(parents=True, exist_ok=True)
    est_s, _ = cost(sweep.points, 1)
    progress(f"sweep {sweep.name}: {len(sweep.points)} runs, estimated {est_s:.3g} s on one "
             f"core ({est_s / max(1, workers):.3g} s on {workers} workers; an order of "
             "magnitude, from particles x steps and the method's measured rate)")
    t0 = time.perf_counter()
    bar = None
    try:
        from tqdm import tqdm
        bar = tqdm(total=len(sweep.points), unit="run", dynamic_ncols=True)
    except ImportError:                       # pragma: no cover
        pass

    def tick(line):
        if bar is not None:
            bar.update(1)
            bar.write(line)
        else:
            progress(line)

    try:
        outcomes = execute(sweep.points, out, workers, scheduler, threads=threads,
                           progress=tick, force=force)
    finally:
        if bar is not None:
            bar.close()
    table = rows(sweep, outcomes)
    write_table(out / "sweep.csv", table)
    (out / "sweep.json").write_text(json.dumps(
        {"name": sweep.name, "base": Path(sweep.base).name, "mode": sweep.mode,
         "set": sweep.fixed, "vary": sweep.vary, "rows": table}, indent=2, default=str))
    for k in sweep.keys():
        plot_against(out / f"load-vs-{_file_key(k)}.png", sweep, table, k)
    report = write_report(out, sweep, table, time.perf_counter() - t0, est_s)
    return sweep, table, report

"""The crushing validation matrix: the smooth rigid column over ice thickness, aspect ratio and
drift speed, each run's sustained load beside ISO 19906 (2019 and 2010), none of it fitted
(docs/validation/README.md).

One rule sizes every run from (h, w, v) so that the points differ only where the physics
does (``indentation_overrides``):

- the spacing is h / n with n particles through the ice (3 in the matrix, 4 at the
  calibration point);
- the sheet is 4 w wide (a half model of 2 w beside the symmetry plane y = 0), wide enough
  that it does not split globally ahead of the column;
- the run pushes the ice STEADY_TRAVEL_H thicknesses past the indentation at which the nominal
  contact width reaches 90 % of w (0.282 w for a circle), so that every point's steady mean
  rests on about the same number of crushing cycles (they scale with the spacing, h / n);
- the sheet is as long as that travel plus intact ice behind it (max(2 w, 8 h));
- the column is rigid and there is no gravity: a dry sheet held on three edges fails under
  its own weight once its free span is wide (docs/validation/README.md), which is not the
  crushing the standard describes.

``matrix_points`` is the matrix; ``sweep_toml`` writes it as an ``iceload sweep`` file.
``table_rows`` and ``plot_pressure`` read the sweep's rows back into the page's table and
figure.
"""
from __future__ import annotations

import math

STEADY_TRAVEL_H = 12.0      # ice thicknesses pushed through the column in the steady part
FULL_CONTACT = 0.5 * (1.0 - math.sqrt(1.0 - 0.9 ** 2))   # indentation / w at 90 % width
WIDTH_PER_W = 4.0           # sheet width / column diameter
BASE = "paper-smooth"
COMMON = {"structure.model": "rigid", "environment.gravity": 0.0, "case.symmetry": "xz",
          "time.snapshot_interval": 1.0}

# (h in m, w/h, drift speed in m/s): thickness and aspect ratio at the study's speed, the
# widest only at the study's thickness (it costs as much as the rest of its row), and the
# study's point again at a third of the speed; the cheap ones first (a sweep stopped part way
# has the most points), the two dearest last
MATRIX = ([(h, r, 1.5) for r in (1.0, 2.0, 4.0) for h in (0.5, 0.25, 1.0)]
          + [(0.5, 8.0, 1.5), (0.5, 4.0, 0.5)])


def indentation_overrides(h: float, w: float, v: float, per_h: int = 3,
                          ramp: float = 0.1) -> dict:
    """The case keys (over ``COMMON`` on ``BASE``) of one run: ice h thick at v m/s on a
    rigid column of diameter w, n = ``per_h`` particles through the ice (module docstring)."""
    spacing = h / per_h
    travel = FULL_CONTACT * w + STEADY_TRAVEL_H * h
    return {"ice.thickness": h, "structure.diameter": w, "ice.spacing": spacing,
            "ice.width": WIDTH_PER_W * w,
            "ice.length": _on_lattice(travel + max(2.0 * w, 8.0 * h), spacing),
            "ice.drift_velocity": [v, 0.0, 0.0],
            "time.end": round(ramp + travel / v, 3)}


def _on_lattice(length: float, spacing: float) -> float:
    """``length`` rounded up to a whole number of spacings (the sheet's lattice)."""
    return round(math.ceil(length / spacing - 1e-9) * spacing, 6)


def matrix_points(per_h: int = 3) -> list[dict]:
    return [indentation_overrides(h, r * h, v, per_h) for h, r, v in MATRIX]


def sweep_toml(name: str = "validation-crushing", per_h: int = 3) -> str:
    """The matrix as an ``iceload sweep`` definition (zip mode: one list per key)."""
    return _sweep_file(name, [
        "The crushing validation matrix (src/iceload/studies/validation.py writes this",
        "file: python scripts/validation_matrix.py write). Smooth rigid column, no",
        "gravity, half model; every point a prediction (q_r was fitted once, at the",
        "calibration point: docs/calibration/)."], COMMON, matrix_points(per_h))


# the numerical coefficients that can move the crushing load, each halved and doubled (the
# smoothing factor, limited to 1-2, to 1.0 and 1.5; the drive band to 1 and 4 layers), on the
# symmetric formulation at the calibration point's (h, w, v) with 2 particles through the ice
# (a fifth of the work of 3: fifteen runs at 3 would cost more than the matrix)
SENSITIVITY = {"method.symmetric.crushed_stabilization": (0.1, 0.05, 0.2),
               "method.viscosity_alpha": (0.06, 0.03, 0.12),
               "method.viscosity_beta": (1.5, 0.75, 3.0),
               "contact.penalty_scale": (1.0, 0.5, 2.0),
               "contact.damping": (0.1, 0.05, 0.2),
               "method.smoothing_factor": (1.2, 1.0, 1.5),
               "ice.boundary_layers": (2, 1, 4)}


def sensitivity_toml(name: str = "sensitivity-crushing", per_h: int = 2) -> str:
    """One coefficient off its default at a time (zip mode; the first point all defaults)."""
    base = {k: v[0] for k, v in SENSITIVITY.items()}
    points = [base] + [{**base, k: v} for k, vs in SENSITIVITY.items() for v in vs[1:]]
    return _sweep_file(name, [
        "Numerical coefficients against the sustained crushing load (src/iceload/studies/",
        "validation.py writes this file: python scripts/validation_matrix.py sensitivity).",
        "The symmetric formulation at the calibration point's ice and column (0.5 m,",
        f"2 m, 1.5 m/s) with {per_h} particles through the ice; one coefficient off its",
        "default at a time, halved and doubled."],
        {**COMMON, **indentation_overrides(0.5, 2.0, 1.5, per_h)}, points)


def _sweep_file(name: str, comment: list[str], fixed: dict, points: list[dict]) -> str:
    """An ``iceload sweep`` definition in zip mode: ``fixed`` for every run, one list per
    varied key (the keys of the first point)."""
    lines = [f"# {c}" for c in comment]
    lines += ["[sweep]", f'name = "{name}"', f'base = "{BASE}"', 'mode = "zip"', "",
              "[sweep.set]"]
    lines += [f'"{k}" = {_toml(v)}' for k, v in fixed.items()]
    lines += ["", "[sweep.vary]"]
    lines += [f'"{k}" = [{", ".join(_toml(p[k]) for p in points)}]' for k in points[0]]
    return "\n".join(lines) + "\n"


def _toml(v) -> str:
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def table_rows(rows: list[dict]) -> list[dict]:
    """Per finished point: h, w, w/h, v, particles through h, the model's sustained pressure
    p = F / (w h) with its standard error, ISO 19906 2019 / 2010 at C_R = 2.4 MPa and the
    model's ratio to each."""
    from ..references import iso19906_crushing
    out = []
    for r in rows:
        h, w = float(r["ice.thickness"]), float(r["structure.diameter"])
        v = _speed(r["ice.drift_velocity"])
        f = _num(r.get("mean_horizontal_force"))
        err = _num(r.get("mean_horizontal_force_stderr"))
        i19, i10 = iso19906_crushing(w, h, 2.4e6), iso19906_crushing(w, h, 2.4e6, "2010")
        ok = r.get("status") in ("completed", "reused") and f is not None
        out.append({"h": h, "w": w, "ratio": w / h, "v": v,
                    "per_h": h / float(r["ice.spacing"]), "status": r.get("status"),
                    "p": f / (w * h) if ok else None,
                    "p_err": err / (w * h) if ok and err is not None else None,
                    "iso2019": i19 / (w * h), "iso2010": i10 / (w * h),
                    "to2019": f / i19 if ok else None, "to2010": f / i10 if ok else None,
                    "samples": _num(r.get("steady_independent_samples")),
                    "halves": [h_ / (w * h) for h_ in r["steady_halves"]]
                    if ok and isinstance(r.get("steady_halves"), list) else None,
                    "particles": _num(r.get("particles")), "steps": _num(r.get("steps")),
                    "particle_steps": (_num(r.get("particles")) or 0.0)
                    * (_num(r.get("steps")) or 0.0),
                    "wall_s": _num(r.get("wall_time_s"))})
    return out


def point_key(t: dict) -> tuple:
    """A matrix point's identity in a table row: (h, w, v), rounded to a micrometre."""
    return tuple(round(float(t[k]), 6) for k in ("h", "w", "v"))


def merge_points(kept: list[dict], new: list[dict]) -> list[dict]:
    """The table's rows from points finished earlier (``kept``, the committed points.json)
    and from the runs at hand (``new``): a point in both takes the new run; the rows in the
    matrix's order (matrix_points), points outside it after them. A new run that did not
    finish (no pressure) does not replace a finished one."""
    by = {point_key(t): t for t in kept}
    for t in new:
        if t["p"] is not None or point_key(t) not in by:
            by[point_key(t)] = t
    order = [point_key({"h": p["ice.thickness"], "w": p["structure.diameter"],
                        "v": _speed(p["ice.drift_velocity"])}) for p in matrix_points()]
    rank = {k: i for i, k in enumerate(order)}
    return sorted(by.values(), key=lambda t: (rank.get(point_key(t), len(rank)),
                                              point_key(t)))


def _case_value(case: dict, key: str):
    """The value of a dotted key in a run's resolved case.toml (a dict)."""
    v = case
    for part in key.split("."):
        v = v[part]
    return v


def sensitivity_rows(runs: list[tuple[dict, dict]]) -> list[dict]:
    """The coefficient sensitivity table from ``runs``, (resolved case, summary) pairs: the
    run with every SENSITIVITY key at its default is the baseline; every other run is named
    by the one key off its default. Per run: the key, its value and default, the sustained
    load and standard error, its ratio to the baseline's and the difference in combined
    standard errors, sqrt(se^2 + se_0^2)."""
    defaults = {k: v[0] for k, v in SENSITIVITY.items()}
    base, others = None, []
    for case, s in runs:
        off = [k for k in defaults if float(_case_value(case, k)) != float(defaults[k])]
        if len(off) > 1:
            continue
        f = _num(s.get("mean_horizontal_force")) if s.get("status") in ("completed",
                                                                        "reused") else None
        row = {"key": off[0] if off else None,
               "value": float(_case_value(case, off[0])) if off else None,
               "default": float(defaults[off[0]]) if off else None,
               "force": f, "err": _num(s.get("mean_horizontal_force_stderr")),
               "peak": _num(s.get("peak_horizontal_force")), "status": s.get("status")}
        if off:
            others.append(row)
        else:
            base = row
    order = list(SENSITIVITY)
    others.sort(key=lambda r: (order.index(r["key"]), r["value"]))
    for r in others:
        ok = base is not None and base["force"] and r["force"] is not None
        r["to_base"] = r["force"] / base["force"] if ok else None
        se = math.hypot(r["err"] or 0.0, base["err"] or 0.0) if ok else 0.0
        r["in_se"] = (r["force"] - base["force"]) / se if ok and se > 0.0 else None
    return ([base] if base is not None else []) + others


def sensitivity_markdown(rows: list[dict]) -> list[str]:
    mn = lambda x: "–" if x is None else f"{x / 1e6:.3f}"  # noqa: E731
    lines = ["| coefficient | value (default) | sustained load (MN) | +- | peak (MN) | "
             "/ baseline | difference / combined s.e. |", "|---" * 7 + "|"]
    for r in rows:
        name = "baseline (all defaults)" if r["key"] is None else f"`{r['key']}`"
        value = "–" if r["key"] is None else f"{r['value']:g} ({r['default']:g})"
        to = "–" if r.get("to_base") is None else f"{r['to_base']:.3f}"
        dz = "–" if r.get("in_se") is None else f"{r['in_se']:+.1f}"
        lines.append(f"| {name} | {value} | {mn(r['force'])} | {mn(r['err'])} | "
                     f"{mn(r['peak'])} | {to} | {dz} |")
    return lines


def _num(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _speed(v) -> float:
    if isinstance(v, str):
        v = [float(x) for x in v.strip("[]() ").split(",")]
    return float(math.hypot(v[0], v[1]))


def markdown_table(table: list[dict]) -> list[str]:
    mpa = lambda x: "–" if x is None else f"{x / 1e6:.2f}"  # noqa: E731
    lines = ["| h (m) | w (m) | w/h | v (m/s) | model p (MPa) | +- | halves (MPa) | "
             "ISO 2019 (MPa) | ISO 2010 (MPa) | model / 2019 | model / 2010 | "
             "indep. samples | particle-steps |", "|---" * 13 + "|"]
    ratio = lambda x: "–" if x is None else f"{x:.2f}"  # noqa: E731
    for t in table:
        work = t["particle_steps"]
        samples = "–" if t["samples"] is None else f"{t['samples']:.0f}"
        halves = "–" if not t["halves"] else " / ".join(mpa(x) for x in t["halves"])
        lines.append(f"| {t['h']:g} | {t['w']:g} | {t['ratio']:g} | {t['v']:g} | "
                     f"{mpa(t['p'])} | {mpa(t['p_err'])} | {halves} | {mpa(t['iso2019'])} | "
                     f"{mpa(t['iso2010'])} | {ratio(t['to2019'])} | {ratio(t['to2010'])} | "
                     f"{samples} | {work:.3g} |")
    return lines


def plot_pressure(path, table: list[dict]) -> None:
    """Sustained pressure against w/h: the model's points (+- 2 standard errors) per
    thickness and speed, ISO 19906:2019 and 2010 (C_R = 2.4 MPa) as curves per thickness."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from ..references import iso19906_pressure
    fig, ax = plt.subplots(figsize=(7.0, 4.5))
    hs = sorted({t["h"] for t in table})
    ratios = np.geomspace(0.8, 10.0, 60)
    for i, h in enumerate(hs):
        c = f"C{i}"
        ax.plot(ratios, [iso19906_pressure(r * h, h, 2.4e6) / 1e6 for r in ratios], "-",
                color=c, lw=1.0, label=f"ISO 19906:2019, h = {h:g} m")
        ax.plot(ratios, [iso19906_pressure(r * h, h, 2.4e6, "2010") / 1e6 for r in ratios],
                ":", color=c, lw=1.0, label=f"ISO 19906:2010, h = {h:g} m")
        for fast, marker in ((True, "o"), (False, "s")):
            pts = [t for t in table if t["h"] == h and t["p"] is not None
                   and (t["v"] >= 1.0) == fast]
            if pts:
                ax.errorbar([t["ratio"] for t in pts], [t["p"] / 1e6 for t in pts],
                            yerr=[2.0 * (t["p_err"] or 0.0) / 1e6 for t in pts], fmt=marker,
                            color=c, capsize=3, ms=6, mfc="none" if not fast else c,
                            label=f"model, h = {h:g} m, v = "
                                  + ", ".join(sorted({f"{t['v']:g}" for t in pts})) + " m/s")
    ax.set_xscale("log")
    ax.set_xlabel("aspect ratio w / h")
    ax.set_ylabel("global pressure F / (w h) (MPa)")
    ax.set_title("Sustained crushing pressure, smooth rigid column (C_R = 2.4 MPa)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

"""Matplotlib figures of a run: load history and plan view of the displacement."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _thin(n: int, limit: int = 6000) -> slice:
    return slice(None, None, max(1, n // limit))


def plot_loads(loads: dict, path: Path, title: str, references: dict | None = None,
               series=None, figures: dict | None = None, reference_name: str = "ISO 19906"):
    """Load history: the filtered horizontal resultant of every step (``series`` from
    simulation.load_history.LoadHistory.series) over the output rows' components, the
    start-up window shaded, the crushing peak and the steady mean marked, and the reference
    band (``references``: label -> N, named ``reference_name`` with its edition) drawn without
    setting the axis (the axis is scaled to the computed load)."""
    t = loads["time"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    top = []
    for key, style in (("Fx", "C0-"), ("Fy", "C1-"), ("Fz", "C2-")):
        ax.plot(t, loads[key] / 1e6, style, lw=0.6, alpha=0.7, label=f"{key} (row means)")
        top.append(np.abs(loads[key]).max() if loads[key].size else 0.0)
    figures = figures or {}
    if series is not None and len(series[0]):
        ts, _, _, fh, _ = series
        k = _thin(len(ts))
        width = figures.get("load_filter_width_s", 0.0)
        ax.plot(ts[k], fh[k] / 1e6, "k-", lw=1.3,
                label=f"horizontal resultant ({width * 1e3:g} ms moving average)")
        top.append(fh.max())
    else:
        fh_rows = np.hypot(loads["Fx"], loads["Fy"])
        ax.plot(t, fh_rows / 1e6, "k-", lw=1.3, label="horizontal resultant")
        top.append(fh_rows.max() if fh_rows.size else 0.0)
    ymax = 1.15 * max(max(top), 1e-9) / 1e6
    ymin = min(0.0, min((loads[k].min() for k in ("Fx", "Fy", "Fz") if loads[k].size),
                        default=0.0) / 1e6 * 1.1)
    ts0 = figures.get("crushing_window_start")
    if ts0:
        ax.axvspan(0.0, ts0, color="0.93", zorder=0, label="start-up window")
    if figures.get("peak_horizontal_force"):
        ax.plot([figures["time_of_peak"]], [figures["peak_horizontal_force"] / 1e6], "rv",
                ms=8, label=f"crushing peak {figures['peak_horizontal_force'] / 1e6:.2f} MN")
    win = figures.get("steady_window")
    if win and figures.get("mean_horizontal_force"):
        m = figures["mean_horizontal_force"] / 1e6
        err = (figures.get("mean_horizontal_force_stderr") or 0.0) / 1e6
        ax.plot(win, [m, m], "r--", lw=1.5,
                label=f"steady mean {m:.2f} MN" + (f" +- {err:.2f} (std. error)" if err else ""))
        if err:
            ax.fill_between(win, [m - 2 * err] * 2, [m + 2 * err] * 2, color="r", alpha=0.1,
                            lw=0, zorder=0)
    if references:
        vals = sorted(references.values())
        lo, hi = vals[0] / 1e6, vals[-1] / 1e6
        label = f"{reference_name} crushing {lo:.2f}-{hi:.2f} MN"
        if lo > ymax:
            label += " (above the axis)"
        ax.axhspan(lo, hi, color="C3", alpha=0.12, zorder=0, label=label)
    ax.set_ylim(ymin, ymax)
    ax.set_xlim(0.0, float(t[-1]) if t.size and t[-1] > 0.0 else 1.0)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("support reaction (MN)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_displacement(model, state, path: Path, title: str, outline=None, drift=None,
                      crushed=None, column_radius: float = 1.0, column_centre=(0.0, 0.0)):
    """Plan view at the end: (left) the displacement relative to the drive's rigid drift
    ``drift`` (3,), which shows how the ice deformed; (right) where it failed (crushed ice in
    the crushed mode) over the intact ice. The structure: its waterline ``outline``
    (segments, where it now is), else a column of ``column_radius`` at ``column_centre``
    (in 2D, the wall at x = centre - radius)."""
    x = state.position
    rel = state.position - model.position0
    if drift is not None:
        rel = rel - np.asarray(drift)[None, :]
    u = np.linalg.norm(rel, axis=1)
    failed = np.zeros(len(x), dtype=bool) if crushed is None else np.asarray(crushed) != 0
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.5), sharex=True, sharey=True)
    b = 1                             # plan view (3D: y) or the section's height (2D: y)
    if model.dim == 3:
        order = np.argsort(x[:, 2])       # top layer drawn last
    else:
        order = np.arange(len(x))
    ax = axes[0]
    sc = ax.scatter(x[order, 0], x[order, b], c=u[order], s=4, cmap="viridis", marker="s",
                    linewidths=0)
    fig.colorbar(sc, ax=ax, label="displacement relative to the drift (m)")
    ax.set_title("displacement relative to the drift")
    ax = axes[1]
    intact = order[~failed[order]]
    ax.scatter(x[intact, 0], x[intact, b], c="0.75", s=4, marker="s", linewidths=0,
               label=f"intact ({len(intact)})")
    crushed_idx = order[failed[order]]
    if len(crushed_idx):
        c = x[crushed_idx, 2] if model.dim == 3 else np.zeros(len(crushed_idx))
        sc2 = ax.scatter(x[crushed_idx, 0], x[crushed_idx, b], c=c, s=5, cmap="magma",
                         marker="o", linewidths=0, label=f"failed / crushed ({len(crushed_idx)})")
        if model.dim == 3:
            fig.colorbar(sc2, ax=ax, label="height z of the failed ice (m)")
    ax.set_title("where the ice failed")
    ax.legend(loc="upper left", fontsize=7, markerscale=3)
    for ax in axes:
        if model.dim == 3:
            if outline is not None and len(outline):
                from matplotlib.collections import LineCollection
                ax.add_collection(LineCollection(outline, colors="0.1", linewidths=1.5,
                                                 zorder=3))
            else:
                ax.add_patch(plt.Circle(tuple(column_centre), column_radius, color="0.4",
                                        zorder=3))
            ax.set_aspect("equal")
        else:
            ax.axvline(column_centre[0] - column_radius, color="0.4", lw=3)
        ax.set_xlabel("x (m)")
    axes[0].set_ylabel("y (m)" if model.dim == 3 else "height (m)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

"""Matplotlib figures of a run: load history and plan view of the displacement."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def plot_loads(loads: dict, path: Path, title: str, references: dict | None = None):
    t = loads["time"]
    fh = np.hypot(loads["Fx"], loads["Fy"])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, fh / 1e6, "k-", lw=1.4, label="horizontal resultant")
    for key, style in (("Fx", "C0-"), ("Fy", "C1-"), ("Fz", "C2-")):
        ax.plot(t, loads[key] / 1e6, style, lw=0.8, label=key)
    if references:
        vals = sorted(references.values())
        ax.axhspan(vals[0] / 1e6, vals[-1] / 1e6, color="0.85", zorder=0,
                   label=f"ISO 19906 crushing {vals[0] / 1e6:.2f}-{vals[-1] / 1e6:.2f} MN")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("support reaction (MN)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_displacement(model, state, path: Path, title: str, outline=None):
    u = np.linalg.norm(state.position - model.position0, axis=1)
    x = state.position
    fig, ax = plt.subplots(figsize=(7, 6))
    if model.dim == 3:
        order = np.argsort(x[:, 2])       # top layer drawn last
        sc = ax.scatter(x[order, 0], x[order, 1], c=u[order], s=4, cmap="viridis",
                        marker="s", linewidths=0)
        if outline is not None and len(outline):
            from matplotlib.collections import LineCollection
            ax.add_collection(LineCollection(outline, colors="0.2", linewidths=1.5, zorder=3))
        else:
            ax.add_patch(plt.Circle((0, 0), model.column_radius, color="0.4", zorder=3))
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")
    else:
        sc = ax.scatter(x[:, 0], x[:, 1], c=u, s=6, cmap="viridis", linewidths=0)
        ax.axvline(-model.column_radius, color="0.4", lw=3)
        ax.set_ylabel("z (m)")
    fig.colorbar(sc, ax=ax, label="total displacement (m)")
    ax.set_xlabel("x (m)")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

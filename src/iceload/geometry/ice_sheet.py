"""Level-ice sheet sampled on a cubic lattice (particle at each cell centre).

3D: x in [x_front - length, x_front], y in [-width/2, width/2], z over the thickness
(centred on the waterline, or at the hydrostatic draft when floating). 2D plane strain:
a vertical section, x along the drift, y up, z = 0.
The particles of ``boundary_layers`` lattice layers along the back edge (and the side
edges in 3D) carry the prescribed drift velocity.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Lattice:
    position: np.ndarray   # (N, 3)
    boundary: np.ndarray   # (N,) uint8, 1 on the prescribed-velocity band
    shape: tuple[int, ...]
    spacing: float


def sample_sheet(length, width, thickness, spacing, x_front, z_bottom, boundary_layers, dim):
    nx = max(1, int(round(length / spacing)))
    nt = max(1, int(round(thickness / spacing)))
    ix = np.arange(nx)
    xs = x_front - (nx - ix - 0.5) * spacing
    if dim == 2:
        ys = z_bottom + (np.arange(nt) + 0.5) * spacing
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        pos = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
        I = np.meshgrid(ix, np.arange(nt), indexing="ij")[0].ravel()
        bc = I < boundary_layers
        shape = (nx, nt)
    else:
        ny = max(1, int(round(width / spacing)))
        ys = (np.arange(ny) - 0.5 * (ny - 1)) * spacing
        zs = z_bottom + (np.arange(nt) + 0.5) * spacing
        X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
        pos = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
        I, J, _ = np.meshgrid(ix, np.arange(ny), np.arange(nt), indexing="ij")
        I = I.ravel()
        J = J.ravel()
        bc = (I < boundary_layers) | (J < boundary_layers) | (J >= ny - boundary_layers)
        shape = (nx, ny, nt)
    return Lattice(np.ascontiguousarray(pos), bc.astype(np.uint8), shape, spacing)

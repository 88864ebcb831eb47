"""Verlet neighbor list with a skin, in CSR form (offsets, indices), shared by every pass.

``allocate(x)`` builds the list with radius = support + skin by a two-pass count/fill over
the cell list, so its capacity is exact and nothing overflows. ``update(x, nlist)``
rebuilds only when some particle moved more than skin/2 since the last build (then no pair
closer than the support can be missing). Pairs exclude i == j.
"""
from __future__ import annotations

from dataclasses import dataclass

import math

import numpy as np
from numba import njit, prange

from ..errors import SimulationBlowup
from .cell_list import build_cell_list


@dataclass
class NeighborList:
    offsets: np.ndarray            # (N+1,) int64
    indices: np.ndarray            # (offsets[-1],) int32 (half the memory traffic), by i then cell
    reference_position: np.ndarray  # (N, 3) positions at the last build
    radius: float                  # support + skin (m)
    skin: float                    # m
    builds: int = 1

    @property
    def num_pairs(self) -> int:
        return int(self.offsets[-1])

    def neighbors_of(self, i: int) -> np.ndarray:
        return self.indices[self.offsets[i]:self.offsets[i + 1]]


@njit(cache=True, parallel=True)
def _pairs(x, radius, origin, dims, cell_size, cell_start, cell_particles, offsets, indices,
           fill):
    """Visit the 27 cells around each particle: count its pairs into offsets[i] (fill False)
    or write them at indices[offsets[i]:] (fill True, offsets being the prefix sums)."""
    r2 = radius * radius
    n = x.shape[0]
    for i in prange(n):
        cx = min(int((x[i, 0] - origin[0]) / cell_size), dims[0] - 1)
        cy = min(int((x[i, 1] - origin[1]) / cell_size), dims[1] - 1)
        cz = min(int((x[i, 2] - origin[2]) / cell_size), dims[2] - 1)
        k = offsets[i] if fill else 0
        for iz in range(max(cz - 1, 0), min(cz + 2, dims[2])):
            for iy in range(max(cy - 1, 0), min(cy + 2, dims[1])):
                for ix in range(max(cx - 1, 0), min(cx + 2, dims[0])):
                    c = (iz * dims[1] + iy) * dims[0] + ix
                    for p in range(cell_start[c], cell_start[c + 1]):
                        j = cell_particles[p]
                        if j == i:
                            continue
                        d0 = x[j, 0] - x[i, 0]
                        d1 = x[j, 1] - x[i, 1]
                        d2 = x[j, 2] - x[i, 2]
                        if d0 * d0 + d1 * d1 + d2 * d2 < r2:
                            if fill:
                                indices[k] = j
                            k += 1
        if not fill:
            offsets[i] = k


@njit(cache=True, parallel=True)
def max_displacement(x, x_ref):
    """max_i |x_i - x_ref_i| (a prange max-reduction: no allocation in the time loop)."""
    n = x.shape[0]
    d2max = 0.0
    for i in prange(n):
        a = x[i, 0] - x_ref[i, 0]
        b = x[i, 1] - x_ref[i, 1]
        c = x[i, 2] - x_ref[i, 2]
        d2max = max(d2max, a * a + b * b + c * c)
    return math.sqrt(d2max)


MAX_SPAN = 1.0e9     # search radii along one axis: beyond it the cell arithmetic is not exact


def build_csr(x: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """All pairs (i, j != i) with |x_i - x_j| < radius, as CSR (offsets, indices)."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    n = x.shape[0]
    if not np.isfinite(x).all():        # a NaN or inf would make the cell list meaningless
        bad = int((~np.isfinite(x).all(axis=1)).sum())
        raise SimulationBlowup(f"non-finite positions of {bad} particles reached the neighbour "
                               "search")
    if n:
        # finite but astronomically far apart (a blow-up within one step: gravity 1e100 put
        # particles 1e90 m away and the cell arithmetic overflowed into a segfault): a span
        # of more than MAX_SPAN search radii along an axis is no ice sheet
        span = float((x.max(axis=0) - x.min(axis=0)).max())
        if span > MAX_SPAN * radius:
            raise SimulationBlowup(f"particles spread over {span:.3g} m (more than {MAX_SPAN:.0e} "
                                   f"neighbour radii of {radius:.3g} m) reached the neighbour "
                                   "search")
    if n >= 2 ** 31:
        raise ValueError(f"{n} particles: the neighbor list holds int32 indices (< 2^31)")
    origin, dims, cell_size, cell_start, cell_particles = build_cell_list(x, radius)
    counts = np.zeros(n, dtype=np.int64)
    none = np.empty(0, dtype=np.int32)
    _pairs(x, radius, origin, dims, cell_size, cell_start, cell_particles, counts, none, False)
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    indices = np.empty(offsets[-1], dtype=np.int32)
    _pairs(x, radius, origin, dims, cell_size, cell_start, cell_particles, offsets, indices, True)
    return offsets, indices


class VerletSearch:
    """Neighbor search with radius ``support`` + ``skin``."""

    def __init__(self, support: float, skin: float):
        if support <= 0 or skin < 0:
            raise ValueError("support must be > 0 and skin >= 0")
        self.support = float(support)
        self.skin = float(skin)

    @property
    def radius(self) -> float:
        return self.support + self.skin

    def allocate(self, x: np.ndarray) -> NeighborList:
        offsets, indices = build_csr(x, self.radius)
        return NeighborList(offsets, indices, np.array(x, dtype=np.float64, copy=True),
                            self.radius, self.skin)

    def needs_rebuild(self, x: np.ndarray, nlist: NeighborList) -> bool:
        return max_displacement(x, nlist.reference_position) > 0.5 * self.skin

    def update(self, x: np.ndarray, nlist: NeighborList) -> NeighborList:
        """Rebuild in place if needed; returns the (possibly rebuilt) list."""
        if self.needs_rebuild(x, nlist):
            nlist.offsets, nlist.indices = build_csr(x, self.radius)
            nlist.reference_position[:] = x
            nlist.builds += 1
        return nlist

"""Buffers of the per-step support list (sph/loops.py docstring), owned by a formulation.

The first pair pass of a step writes, for each particle i, the neighbours inside the kernel
support at pair_j[offsets[i] : offsets[i] + pair_n[i]] (offsets: the Verlet list's) and, if
the formulation asks for it, one kernel factor per pair in pair_f; the later pair passes of the
step read them instead of re-testing (and re-evaluating) every Verlet entry. One slot per Verlet entry; the buffers grow
with 25 % headroom when a rebuilt list outgrows them, so a rebuild rarely allocates.
"""
from __future__ import annotations

import numpy as np


class SupportList:
    def __init__(self, num_particles: int, factor: bool = True):
        self.pair_n = np.zeros(num_particles, dtype=np.int64)
        self.pair_j = np.empty(0, dtype=np.int32)
        self.pair_f = np.empty(0, dtype=np.float64)
        self.factor = factor

    def arrays(self, nlist):
        """(pair_j, pair_f, pair_n) with room for every entry of ``nlist``."""
        need = nlist.indices.shape[0]
        if self.pair_j.shape[0] < need:
            cap = int(need * 1.25) + 16
            self.pair_j = np.empty(cap, dtype=np.int32)
            self.pair_f = np.empty(cap if self.factor else 0, dtype=np.float64)
        return self.pair_j, self.pair_f, self.pair_n

    @property
    def nbytes(self) -> int:
        return self.pair_n.nbytes + self.pair_j.nbytes + self.pair_f.nbytes

"""Buffers of the per-step support list (sph/loops.py docstring), owned by a formulation.

The first pair pass of a step writes, for each particle i, the neighbours inside the kernel
support at pair_j[offsets[i] : offsets[i] + pair_n[i]] (offsets: the Verlet list's); the later
pair passes of the step read them instead of re-testing every Verlet entry. One int32 slot per
Verlet entry; the buffer grows with 25 % headroom when a rebuilt list outgrows it, so a rebuild
rarely allocates.
"""
from __future__ import annotations

import numpy as np


class SupportList:
    def __init__(self, num_particles: int):
        self.pair_n = np.zeros(num_particles, dtype=np.int64)
        self.pair_j = np.empty(0, dtype=np.int32)

    def arrays(self, nlist):
        """(pair_j, pair_n) with room for every entry of ``nlist``."""
        need = nlist.indices.shape[0]
        if self.pair_j.shape[0] < need:
            self.pair_j = np.empty(int(need * 1.25) + 16, dtype=np.int32)
        return self.pair_j, self.pair_n

    @property
    def nbytes(self) -> int:
        return self.pair_n.nbytes + self.pair_j.nbytes

"""The support list: the neighbour pairs the SPH sums of a step run over, kept between steps.

The Verlet list (neighbors/verlet.py, radius support + skin, skin 0.2 h by default) is the
outer list; this is an inner one, built from it with the radius support + SUPPORT_SKIN h:
for particle i, the neighbours j within that radius that take part (j not skipped; for the
updated-Lagrangian forms also r > 0) at pair_j[offsets[i] : offsets[i] + pair_n[i]] (offsets:
the Verlet list's; one int32 slot per Verlet entry). It is rebuilt only when the Verlet list
was rebuilt, when the skip mask changed (a particle failed in the ``remove`` mode or a TL bond
was cut), or when some particle moved more than SUPPORT_SKIN h / 2 since its last build: no
pair closer than the support can then be missing. Pairs in the list beyond the support add
exactly zero (W and dW/dr vanish there), so the sums do not depend on when it was built.

Pairs at the support itself (|r - support| < SUPPORT_TIE support: on a cubic lattice with
h = 1.5 dx or h = dx a whole shell of neighbours, 30 a particle for 2h = 3 dx) are left out of
the list and kept apart, at the end of each particle's slots (``tie_n`` of them): their kernel
value and gradient are below float64's resolution of the sums (both kernels: |dW/dr| falls
as (support - r)^2, here below 1e-17 of its largest value), yet carrying them would make a
lattice's pair sums a third dearer. While the list is kept, each step checks these pairs
alone; when one of them has come closer than the band, the list is rebuilt and it is in.

Why: with the list the pair loops need no distance test (a loop with neither a branch nor a
store; sph/drivers.py).
The test-and-compact fill is itself a branchy scalar loop over the Verlet list, which costs
about a third of a step: done every step it was 15-20 % of the symmetric step time.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..neighbors.verlet import max_displacement

SUPPORT_SKIN = 0.02        # fraction of h: about 6 % more pairs than the support holds
SUPPORT_TIE = 1e-9         # relative half-width of the band at the support left out of the list


@njit(cache=True, parallel=True)
def fill_support_list(x, offsets, indices, skip, rows_skip, radius, tie_lo, tie_hi, positive,
                      pair_j, pair_n, tie_n):
    """pair_j/pair_n of every particle i: the Verlet entries j with |x_i - x_j| < radius, j not
    skipped (and r > 0 if ``positive``), except those with tie_lo <= r < tie_hi; these are put
    at the end of i's slots, tie_n[i] of them. None for an i in ``rows_skip`` (the skipped
    particles and, with a symmetry plane, the mirror particles, whose own sums are not
    formed)."""
    r2max = radius * radius
    r2lo = tie_lo * tie_lo
    r2hi = tie_hi * tie_hi
    for i in prange(x.shape[0]):
        k = offsets[i]
        t = offsets[i + 1]
        if not rows_skip[i]:
            xi0 = x[i, 0]
            xi1 = x[i, 1]
            xi2 = x[i, 2]
            for p in range(offsets[i], offsets[i + 1]):
                j = indices[p]
                d0 = xi0 - x[j, 0]
                d1 = xi1 - x[j, 1]
                d2 = xi2 - x[j, 2]
                r2 = d0 * d0 + d1 * d1 + d2 * d2
                if r2 < r2max and not skip[j] and (r2 > 0.0 or not positive):
                    if r2lo <= r2 < r2hi:
                        t -= 1
                        pair_j[t] = j
                    else:
                        pair_j[k] = j
                        k += 1
        pair_n[i] = k - offsets[i]
        tie_n[i] = offsets[i + 1] - t


@njit(cache=True, parallel=True)
def ties_entered(x, offsets, pair_j, tie_n, tie_lo):
    """How many of the set-apart pairs (the last tie_n[i] slots of each i) are now closer than
    ``tie_lo``."""
    r2lo = tie_lo * tie_lo
    count = 0
    for i in prange(x.shape[0]):
        xi0 = x[i, 0]
        xi1 = x[i, 1]
        xi2 = x[i, 2]
        c = 0
        for p in range(offsets[i + 1] - tie_n[i], offsets[i + 1]):
            j = pair_j[p]
            d0 = xi0 - x[j, 0]
            d1 = xi1 - x[j, 1]
            d2 = xi2 - x[j, 2]
            c += d0 * d0 + d1 * d1 + d2 * d2 < r2lo
        count += c
    return count


@njit(cache=True)
def _mask_changed(mask, last):
    """True if ``mask`` differs from ``last``; ``last`` becomes a copy of ``mask``."""
    changed = False
    for i in range(mask.shape[0]):
        if mask[i] != last[i]:
            changed = True
            last[i] = mask[i]
    return changed


class SupportList:
    """Owned by a formulation; ``update`` returns (pair_j, pair_n) valid for this step.

    ``radius``: the support plus the inner skin (m); ``moving`` False for a list over fixed
    (reference) positions, rebuilt only when the skip mask changes (TL bonds); ``positive``:
    leave out coincident pairs (r = 0)."""

    def __init__(self, num_particles: int, support: float, h: float, moving: bool = True,
                 positive: bool = True):
        self.skin = SUPPORT_SKIN * h if moving else 0.0
        self.radius = support + self.skin
        self.tie_lo = support * (1.0 - SUPPORT_TIE)
        self.tie_hi = support * (1.0 + SUPPORT_TIE)
        self.moving = moving
        self.positive = positive
        self.pair_n = np.zeros(num_particles, dtype=np.int64)
        self.pair_j = np.empty(0, dtype=np.int32)
        self.tie_n = np.zeros(num_particles, dtype=np.int64)
        self.ties = 0                 # pairs set apart at the support in the last build
        self.reference_position = np.zeros((num_particles, 3))
        self.builds = 0
        self._indices = None          # the Verlet list's index array of the last build
        self._skip = np.zeros(num_particles, dtype=np.uint8)   # skip mask of the last build

    def update(self, x, nlist, skip, rows_skip=None):
        """``skip``: the particles out of the sums, as neighbours and as rows; ``rows_skip``
        (default ``skip``): the rows that get no pairs, ``skip`` and the mirror particles of a
        symmetry plane (sph/symmetry.row_mask; it changes only where ``skip`` does)."""
        if rows_skip is None:
            rows_skip = skip
        skip_changed = _mask_changed(skip, self._skip)
        if (nlist.indices is not self._indices or skip_changed
                or (self.moving and max_displacement(x, self.reference_position)
                    > 0.5 * self.skin)
                or (self.moving and self.ties
                    and ties_entered(x, nlist.offsets, self.pair_j, self.tie_n, self.tie_lo))):
            need = nlist.indices.shape[0]
            if self.pair_j.shape[0] < need:
                self.pair_j = np.empty(int(need * 1.25) + 16, dtype=np.int32)
            fill_support_list(x, nlist.offsets, nlist.indices, skip, rows_skip, self.radius,
                              self.tie_lo, self.tie_hi, self.positive, self.pair_j, self.pair_n,
                              self.tie_n)
            self.ties = int(self.tie_n.sum())
            self.reference_position[:] = x
            self._indices = nlist.indices
            self.builds += 1
        return self.pair_j, self.pair_n

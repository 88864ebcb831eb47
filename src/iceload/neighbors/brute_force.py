"""O(N^2) reference neighbor search (tests only)."""
from __future__ import annotations

import numpy as np


def brute_force_pairs(x: np.ndarray, radius: float) -> set[tuple[int, int]]:
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=-1)
    i, j = np.nonzero(d < radius)
    return {(int(a), int(b)) for a, b in zip(i, j) if a != b}

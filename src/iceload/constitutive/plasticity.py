"""J2 plasticity with linear isotropic hardening (LS-DYNA MAT_003, BETA = 1), radial return.

Yield: sqrt(3/2 S:S) <= sigma_y0 + E_p eps_p, E_p = E E_t / (E - E_t).
Trial S*; f = vm* - sigma_y; if f > 0: d eps_p = f / (3G + E_p), S = S* (1 - 3G d eps_p / vm*).
"""
from __future__ import annotations

import math

from numba import njit


def plastic_modulus(E: float, Et: float) -> float:
    return E * Et / (E - Et)


@njit(cache=True, inline="always")
def von_mises(s) -> float:
    p = (s[0, 0] + s[1, 1] + s[2, 2]) / 3.0
    acc = 0.0
    for a in range(3):
        for b in range(3):
            d = s[a, b] - (p if a == b else 0.0)
            acc += d * d
    return math.sqrt(1.5 * acc)


@njit(cache=True, inline="always")
def radial_return(s, eps_p, sy0, Ep, G):
    """In place on the trial stress s; returns the plastic strain increment (>= 0)."""
    vm = von_mises(s)
    f = vm - (sy0 + Ep * eps_p)
    if f <= 0.0:
        return 0.0
    deps = f / (3.0 * G + Ep)
    scale = 1.0 - 3.0 * G * deps / vm
    p = (s[0, 0] + s[1, 1] + s[2, 2]) / 3.0
    for a in range(3):
        for b in range(3):
            if a == b:
                s[a, b] = p + (s[a, b] - p) * scale
            else:
                s[a, b] *= scale
    return deps

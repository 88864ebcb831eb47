"""Penalty contact with Coulomb friction: pure functions of one particle.

Normal: f_n = max(0, k delta - c v_n), delta = r_c - d the penetration of the particle's
contact sphere (radius r_c) into the surface, c = 2 zeta sqrt(k m).
Friction: opposes the tangential slip velocity v_t, |f_t| = min(mu f_n, m |v_t| / dt)
(the cap stops the friction from reversing the slip within one step: sticking).
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def penalty_force(d, n0, n1, n2, v0, v1, v2, m, k, zeta, mu, r_c, dt):
    """Force on the particle (f0, f1, f2); zero when the particle is clear of the surface."""
    delta = r_c - d
    if delta <= 0.0:
        return 0.0, 0.0, 0.0
    vn = v0 * n0 + v1 * n1 + v2 * n2
    fn = k * delta - 2.0 * zeta * math.sqrt(k * m) * vn
    if fn <= 0.0:
        return 0.0, 0.0, 0.0
    t0 = v0 - vn * n0
    t1 = v1 - vn * n1
    t2 = v2 - vn * n2
    vt = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
    f0 = fn * n0
    f1 = fn * n1
    f2 = fn * n2
    if vt > 0.0 and mu > 0.0:
        ft = min(mu * fn, m * vt / dt) / vt
        f0 -= ft * t0
        f1 -= ft * t1
        f2 -= ft * t2
    return f0, f1, f2


def penalty_stiffness(scale: float, youngs_modulus: float, spacing: float) -> float:
    """k = scale * E * dx (N/m): the axial stiffness E A / L of a particle's cube, A = dx^2, L = dx."""
    return scale * youngs_modulus * spacing

"""Penalty contact with Coulomb friction: pure functions of one particle.

Normal: f_n = max(0, k delta - c v_n), delta = r_c - d the penetration of the particle's
contact sphere (radius r_c) into the surface, c = 2 zeta sqrt(k m), v_n the normal relative
velocity. Friction opposes the tangential slip velocity v_t: the force that would stop the slip
within one step is f_stick = m |v_t| / dt; if f_stick <= mu_s f_n the particle sticks
(f_t = f_stick), otherwise it slides with f_t = mu_d f_n.
Stiffness rule: k = scale * E * dx per particle (the axial stiffness E A / L of the particle's
cube); with m = rho dx^3 this gives sqrt(k/m) dt = sqrt(scale) * cfl * 0.36 c_p/c_bar... i.e.
about 0.3 sqrt(scale) at cfl 0.3, inside the explicit limit of 2 (contact_stable_dt checks it).
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def penalty_force(d, n0, n1, n2, v0, v1, v2, m, law, dt):
    """Force on the particle (f0, f1, f2) for relative velocity v; zero when clear.
    ``law`` a records.Penalty (stiffness k, damping zeta, static / dynamic friction mu_s /
    mu_d, contact distance r_c)."""
    k = law.stiffness
    zeta = law.damping
    mu_s = law.static_friction
    mu_d = law.friction
    delta = law.distance - d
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
    if vt > 0.0 and (mu_s > 0.0 or mu_d > 0.0):
        stick = m * vt / dt
        ft = stick if stick <= mu_s * fn else mu_d * fn
        ft /= vt
        f0 -= ft * t0
        f1 -= ft * t1
        f2 -= ft * t2
    return f0, f1, f2


def penalty_stiffness(scale: float, youngs_modulus: float, spacing: float) -> float:
    """k = scale * E * dx (N/m): the axial stiffness E A / L of a particle's cube, A = dx^2, L = dx."""
    return scale * youngs_modulus * spacing


def contact_stable_dt(stiffness: float, mass: float, zeta: float) -> float:
    """Explicit limit of a damped penalty spring: dt < 2 (sqrt(1 + zeta^2) - zeta) / omega."""
    omega = math.sqrt(stiffness / mass)
    return 2.0 * (math.sqrt(1.0 + zeta * zeta) - zeta) / omega

"""Contact loop driver: every particle against the structure's signed-distance function."""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..geometry.cylinder import cylinder_sdf
from .penalty import penalty_force


@njit(cache=True, parallel=True)
def contact_pass(x, v, mass, ignore, radius, dim, k, zeta, mu, r_c, dt, force, point):
    """force[i] = contact force on particle i (N); point[i] = its surface point (m).

    ``ignore[i]`` excludes a particle (failed particles when failed_contact is off).
    """
    n = x.shape[0]
    for i in prange(n):
        force[i, 0] = 0.0
        force[i, 1] = 0.0
        force[i, 2] = 0.0
        if ignore[i]:
            continue
        d, n0, n1, n2 = cylinder_sdf(x[i, 0], x[i, 1], x[i, 2], radius, dim)
        if d >= r_c:
            continue
        f0, f1, f2 = penalty_force(d, n0, n1, n2, v[i, 0], v[i, 1], v[i, 2], mass[i], k, zeta,
                                   mu, r_c, dt)
        force[i, 0] = f0
        force[i, 1] = f1
        force[i, 2] = f2
        point[i, 0] = x[i, 0] - d * n0
        point[i, 1] = x[i, 1] - d * n1
        point[i, 2] = x[i, 2] - d * n2


@njit(cache=True)
def support_reaction(force, point, base):
    """Total reaction on the structure (Fx, Fy, Fz, Mx, My, Mz): minus the sum of the contact
    forces on the ice, moments about ``base`` of the forces applied at the surface points."""
    out = np.zeros(6)
    for i in range(force.shape[0]):
        f0 = -force[i, 0]
        f1 = -force[i, 1]
        f2 = -force[i, 2]
        if f0 == 0.0 and f1 == 0.0 and f2 == 0.0:
            continue
        r0 = point[i, 0] - base[0]
        r1 = point[i, 1] - base[1]
        r2 = point[i, 2] - base[2]
        out[0] += f0
        out[1] += f1
        out[2] += f2
        out[3] += r1 * f2 - r2 * f1
        out[4] += r2 * f0 - r0 * f2
        out[5] += r0 * f1 - r1 * f0
    return out

"""Exact signed distance of the smooth vertical column (axis z through x = y = 0).

3D: d = sqrt(x^2 + y^2) - R, outward normal (x, y, 0)/rho.
2D (plane strain section in the x-y plane, y up): the column's front face is the wall
x = -R facing -x; d = -R - x, normal (-1, 0, 0). Positive d is outside (in the ice).
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def cylinder_sdf(x0, x1, x2, radius, dim):
    """Return (d, n0, n1, n2)."""
    if dim == 2:
        return -radius - x0, -1.0, 0.0, 0.0
    rho = math.sqrt(x0 * x0 + x1 * x1)
    if rho < 1e-12:
        return -radius, 1.0, 0.0, 0.0
    return rho - radius, x0 / rho, x1 / rho, 0.0

"""The study's discrete SPH approximations, eqs. (11)-(13), as pure functions of one particle
and one pair (sph/approximations.py runs them; sph/passes.py declares their passes):

(11) function value     <f>_i      = sum_j V_j f_j W_ij (with the self term V_i f_i W(0))
(12) derivative         <grad f>_i = sum_j V_j f_j grad_i W_ij
(13) symmetric gradient <grad f>_i = sum_j V_j (f_j - f_i) grad_i W_ij (``difference``)
"""
from __future__ import annotations

import math

from numba import njit

from ..kernels import kernel_dwdr, kernel_w


@njit(cache=True, inline="always")
def self_value(i, vol, f, h, kind, dim):
    """The self term V_i f_i W(0) of eq. (11)."""
    value = vol[i] * f[i] * kernel_w(0.0, h, kind, dim)
    return value


@njit(cache=True, inline="always")
def value_pair(i, j, x, vol, f, h, kind, dim):
    """V_j f_j W_ij."""
    r = math.sqrt((x[i, 0] - x[j, 0]) ** 2 + (x[i, 1] - x[j, 1]) ** 2
                  + (x[i, 2] - x[j, 2]) ** 2)
    return vol[j] * f[j] * kernel_w(r, h, kind, dim)


@njit(cache=True, inline="always")
def store_value(i, value, out):
    out[i] = value


@njit(cache=True, inline="always")
def gradient_pair(i, j, x, vol, f, h, kind, dim, difference):
    """V_j f_j grad_i W_ij, or V_j (f_j - f_i) grad_i W_ij; nothing for a coincident pair."""
    d0 = x[i, 0] - x[j, 0]
    d1 = x[i, 1] - x[j, 1]
    d2 = x[i, 2] - x[j, 2]
    r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    if r == 0.0:
        return 0.0, 0.0, 0.0
    fac = vol[j] * (f[j] - f[i] if difference else f[j]) * kernel_dwdr(r, h, kind, dim) / r
    return fac * d0, fac * d1, fac * d2


@njit(cache=True, inline="always")
def store_vector(i, g0, g1, g2, out):
    out[i, 0] = g0
    out[i, 1] = g1
    out[i, 2] = g2

"""The study's discrete SPH approximations, eqs. (11)-(14), over a CSR neighbor list.

(11) function value     <f>_i   = sum_j V_j f_j W_ij
(12) derivative         <grad f>_i = sum_j V_j f_j grad_i W_ij
(13) symmetric gradient <grad f>_i = sum_j V_j (f_j - f_i) grad_i W_ij
     (the difference form, zero for a constant field; with the renormalization
     matrix it is exact for linear fields)
(14) density summation  rho_i   = sum_j m_j W_ij (+ the self term m_i W(0))
The self term j = i is included in (11) and (14); it carries no gradient.
Fields f are (N,) scalars.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .kernels import kernel_dwdr, kernel_w


@njit(cache=True, parallel=True)
def interpolate(x, vol, f, h, offsets, indices, kind, dim):
    n = x.shape[0]
    out = np.empty(n)
    for i in prange(n):
        acc = vol[i] * f[i] * kernel_w(0.0, h, kind, dim)
        for p in range(offsets[i], offsets[i + 1]):
            j = indices[p]
            r = math.sqrt((x[i, 0] - x[j, 0]) ** 2 + (x[i, 1] - x[j, 1]) ** 2
                          + (x[i, 2] - x[j, 2]) ** 2)
            acc += vol[j] * f[j] * kernel_w(r, h, kind, dim)
        out[i] = acc
    return out


@njit(cache=True, parallel=True)
def _gradient(x, vol, f, h, offsets, indices, kind, dim, difference):
    n = x.shape[0]
    out = np.zeros((n, 3))
    for i in prange(n):
        for p in range(offsets[i], offsets[i + 1]):
            j = indices[p]
            d0 = x[i, 0] - x[j, 0]
            d1 = x[i, 1] - x[j, 1]
            d2 = x[i, 2] - x[j, 2]
            r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if r == 0.0:
                continue
            fac = vol[j] * (f[j] - f[i] if difference else f[j]) * kernel_dwdr(r, h, kind, dim) / r
            out[i, 0] += fac * d0
            out[i, 1] += fac * d1
            out[i, 2] += fac * d2
    return out


def derivative(x, vol, f, h, offsets, indices, kind, dim):
    """Eq. (12)."""
    return _gradient(x, vol, f, h, offsets, indices, kind, dim, False)


def symmetric_gradient(x, vol, f, h, offsets, indices, kind, dim):
    """Eq. (13)."""
    return _gradient(x, vol, f, h, offsets, indices, kind, dim, True)


def summation_density(x, mass, h, offsets, indices, kind, dim):
    """Eq. (14): rho_i = sum_j m_j W_ij including j = i."""
    return interpolate(x, np.ones_like(mass), mass, h, offsets, indices, kind, dim)

"""Zero-energy-mode control of crushed ice in the symmetric formulation, as pure functions of
one particle and one pair: the MLS formulation's rate form on the symmetric formulation's
velocity gradient L, with x_ij = x_j - x_i,

    delta_ij = (v_j - v_i) - 0.5 (L_i + L_j) x_ij,
    eta_ij = max(w_i, w_j) coef V_i V_j W_ij / (|x_ij|^2 + CRUSHED_ETA2 h^2),

w the per-particle weight (1 for crushed particles, 0 for intact ones, so that intact ice
keeps the plain formulation). The force is minus the gradient of the dissipation function
Phi = 1/4 sum_ij eta_ij |delta_ij|^2: its pair part f_i = sum_j eta_ij delta_ij (written as
f_i / m_i, m/s^2) and T_i = sum_j eta_ij delta_ij (x) x_ij (N m), which the momentum pass
carries as the stress sigma_i - T_i / (2 V_i) (the adjoint of L, as V_i sigma_i is);
power_i = 1/2 sum_j eta_ij |delta_ij|^2 >= 0 (W) is its dissipation. Zero for every linear
velocity field; linear and angular momentum are conserved. A particle with no weight in its
support is left at zero (a first sweep finds out, a second is the sum).
"""
from __future__ import annotations

import math

from numba import njit

from ..kernels import kernel_constants, shape_w
from .mls import velocity_deviation

# r^2 + CRUSHED_ETA2 h^2 in the coefficient: crushed particles pressed closer than h/2 do not
# raise it further (with the MLS form's 0.01 h^2 its explicit stability limit fell below the
# step where crushed ice was compacted, and a 3D run blew up)
CRUSHED_ETA2 = 0.25


@njit(cache=True, inline="always")
def stabilization_constants(h, kind, dim):
    """1/h and the kernel value's constant (the pass groups them as kc = (1/h, cw, kind, h,
    coef))."""
    inv_h, _, cw, _ = kernel_constants(h, kind, dim)
    return inv_h, cw


@njit(cache=True, inline="always")
def stabilization_state(i, vol, weight, L9):
    """What particle i carries into its pairs besides x_i and v_i: V_i, w_i, its L_i row, and
    the start of the largest weight in its support (its own)."""
    voli = vol[i]
    wi = weight[i]
    Li = L9[i]
    wmax = wi
    return voli, wi, Li, wmax


@njit(cache=True, inline="always")
def neighbour_weight(j, weight):
    """w_j, for the largest weight in i's support."""
    wj = weight[j]
    return wj


@njit(cache=True, inline="always")
def stabilization_pair(j, x, v, vol, weight, L9, xi, vi, voli, wi, Li, kc):
    """The increments of f_i (3), T_i (9, row-major) and sum_j eta_ij |delta_ij|^2."""
    inv_h, cw, kind, h, coef = kc
    d0 = x[j, 0] - xi[0]
    d1 = x[j, 1] - xi[1]
    d2 = x[j, 2] - xi[2]
    r2 = d0 * d0 + d1 * d1 + d2 * d2
    q = math.sqrt(r2) * inv_h
    eta = max(wi, weight[j]) * coef * voli * vol[j] * cw * shape_w(q, kind) / (
        r2 + CRUSHED_ETA2 * h * h)
    e0, e1, e2 = velocity_deviation(v[j, 0] - vi[0], v[j, 1] - vi[1], v[j, 2] - vi[2],
                                    d0, d1, d2, Li, L9[j], 0)
    g0 = eta * e0
    g1 = eta * e1
    g2 = eta * e2
    return (g0, g1, g2, g0 * d0, g0 * d1, g0 * d2, g1 * d0, g1 * d1, g1 * d2,
            g2 * d0, g2 * d1, g2 * d2, g0 * e0 + g1 * e1 + g2 * e2)


@njit(cache=True, inline="always")
def stabilization_out(i, FT, mass, T_out, a_out, power):
    """T_i, f_i / m_i and half the dissipation sum into particle i's entries."""
    T = T_out[i]
    T[0, 0] = FT[3]
    T[0, 1] = FT[4]
    T[0, 2] = FT[5]
    T[1, 0] = FT[6]
    T[1, 1] = FT[7]
    T[1, 2] = FT[8]
    T[2, 0] = FT[9]
    T[2, 1] = FT[10]
    T[2, 2] = FT[11]
    a_out[i, 0] = FT[0] / mass[i]
    a_out[i, 1] = FT[1] / mass[i]
    a_out[i, 2] = FT[2] / mass[i]
    power[i] = 0.5 * FT[12]

"""Loop drivers of the updated-Lagrangian SPH passes (gather form, one thread per particle).

Drivers own ``prange`` and the neighbor traversal; physics comes from pure functions
(kernels, physics/*, constitutive/ice). Each thread writes only its own particle i, so the
results do not depend on thread scheduling. ``skip`` marks particles that left the sums
(failed particles in the ``remove`` mode).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..constitutive.ice import update_ice_stress
from ..model.materials import MAT_C, MAT_EP, MAT_YIELD
from .kernels import kernel_dwdr, kernel_w
from .physics.artificial_stress import artificial_stress_tensor
from .physics.gradient import invert_correction
from .physics.viscosity import monaghan_pi


@njit(cache=True, inline="always")
def _contract(s, L):
    acc = 0.0
    for a in range(3):
        for b in range(3):
            acc += s[a, b] * L[a, b]
    return acc


@njit(cache=True, parallel=True, fastmath=True)
def deformation_stress_pass(x, v, mass, rho, h, kind, dim, offsets, indices, skip,
                            sigma, eps_p, failed, mat, mode, dt,
                            C_out, e_int, e_plastic, newly_failed):
    """Per particle: correction matrix, velocity gradient, density, stress update, failure.

    L_i = sum_j V_j (v_j - v_i) (x) C_i grad_i W_ij, C_i = M_i^{-T} (physics/gradient.py);
    rho_i <- rho_i exp(-tr(D_i) dt); sigma_i from constitutive/ice.update_ice_stress.
    Accumulates the stress work V_i sigma:D dt in e_int and plastic work in e_plastic (J).
    """
    n = x.shape[0]
    for i in prange(n):
        M = np.zeros((3, 3))
        Lr = np.zeros((3, 3))
        L = np.zeros((3, 3))
        if not skip[i]:
            for p in range(offsets[i], offsets[i + 1]):
                j = indices[p]
                if skip[j]:
                    continue
                d0 = x[i, 0] - x[j, 0]
                d1 = x[i, 1] - x[j, 1]
                d2 = x[i, 2] - x[j, 2]
                r = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
                fw = kernel_dwdr(r, h, kind, dim)
                if fw == 0.0 or r == 0.0:
                    continue
                vj = mass[j] / rho[j] * fw / r
                g0 = vj * d0
                g1 = vj * d1
                g2 = vj * d2
                u0 = v[j, 0] - v[i, 0]
                u1 = v[j, 1] - v[i, 1]
                u2 = v[j, 2] - v[i, 2]
                M[0, 0] -= d0 * g0
                M[0, 1] -= d0 * g1
                M[0, 2] -= d0 * g2
                M[1, 0] -= d1 * g0
                M[1, 1] -= d1 * g1
                M[1, 2] -= d1 * g2
                M[2, 0] -= d2 * g0
                M[2, 1] -= d2 * g1
                M[2, 2] -= d2 * g2
                Lr[0, 0] += u0 * g0
                Lr[0, 1] += u0 * g1
                Lr[0, 2] += u0 * g2
                Lr[1, 0] += u1 * g0
                Lr[1, 1] += u1 * g1
                Lr[1, 2] += u1 * g2
                Lr[2, 0] += u2 * g0
                Lr[2, 1] += u2 * g1
                Lr[2, 2] += u2 * g2
        C = C_out[i]
        invert_correction(M, dim, C)
        # L = Lr C^T  (L_ab = sum Lr_ac C_bc)
        for a in range(3):
            for b in range(3):
                L[a, b] = Lr[a, 0] * C[b, 0] + Lr[a, 1] * C[b, 1] + Lr[a, 2] * C[b, 2]
        s = sigma[i]
        vol = mass[i] / rho[i]
        work0 = _contract(s, L)
        y0 = mat[MAT_YIELD] + mat[MAT_EP] * eps_p[i]
        deps, trd, newly = update_ice_stress(s, L, dt, eps_p[i], failed[i] != 0, mat, mode)
        e_int[i] += 0.5 * dt * vol * (work0 + _contract(s, L))
        if deps > 0.0:
            eps_p[i] += deps
            e_plastic[i] += vol * (y0 + 0.5 * mat[MAT_EP] * deps) * deps
        if newly:
            failed[i] = 1
            newly_failed[i] = 1
        rho[i] *= math.exp(-trd * dt)


@njit(cache=True, parallel=True)
def corrected_stress_pass(sigma, C, Q):
    """Q_i = sigma_i C_i (the stress carried into the variationally consistent pair term)."""
    for i in prange(sigma.shape[0]):
        for a in range(3):
            for b in range(3):
                Q[i, a, b] = (sigma[i, a, 0] * C[i, 0, b] + sigma[i, a, 1] * C[i, 1, b]
                              + sigma[i, a, 2] * C[i, 2, b])


@njit(cache=True, parallel=True, fastmath=True)
def momentum_pass(x, v, mass, rho, Q, h, kind, dim, offsets, indices, skip, mat,
                  alpha, beta, art_eps, art_n, w_dp, R, acc, visc_power):
    """Per particle, with e_ij = grad_i W_ij and Q = sigma C (corrected_stress_pass):

    a_i = sum_j m_j [ (Q_i + Q_j) e_ij / (rho_i rho_j) - Pi_ij e_ij + (R_i + R_j) f_ij^n e_ij ].

    The stress term is the adjoint of the renormalized velocity gradient of
    deformation_stress_pass (Bonet & Lok 1999): it is antisymmetric in (i, j), so linear
    momentum is conserved, and its power equals minus the stress power sum V sigma:D, so the
    semi-discrete energy balance is exact. The viscosity uses the plain kernel gradient, so
    visc_power_i = 0.5 m_i sum_j m_j Pi_ij v_ij . e_ij >= 0 (W) is always a dissipation.
    """
    n = x.shape[0]
    c0 = mat[MAT_C]
    for i in prange(n):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        pv = 0.0
        if not skip[i]:
            for p in range(offsets[i], offsets[i + 1]):
                j = indices[p]
                if skip[j]:
                    continue
                d0 = x[i, 0] - x[j, 0]
                d1 = x[i, 1] - x[j, 1]
                d2 = x[i, 2] - x[j, 2]
                r2 = d0 * d0 + d1 * d1 + d2 * d2
                r = math.sqrt(r2)
                fw = kernel_dwdr(r, h, kind, dim)
                if fw == 0.0 or r == 0.0:
                    continue
                fw /= r
                e0 = fw * d0
                e1 = fw * d1
                e2 = fw * d2
                u0 = v[i, 0] - v[j, 0]
                u1 = v[i, 1] - v[j, 1]
                u2 = v[i, 2] - v[j, 2]
                pi_ij = monaghan_pi(u0 * d0 + u1 * d1 + u2 * d2, r2, h, c0,
                                    0.5 * (rho[i] + rho[j]), alpha, beta)
                w = 1.0 / (rho[i] * rho[j])
                q00 = (Q[i, 0, 0] + Q[j, 0, 0]) * w - pi_ij
                q01 = (Q[i, 0, 1] + Q[j, 0, 1]) * w
                q02 = (Q[i, 0, 2] + Q[j, 0, 2]) * w
                q10 = (Q[i, 1, 0] + Q[j, 1, 0]) * w
                q11 = (Q[i, 1, 1] + Q[j, 1, 1]) * w - pi_ij
                q12 = (Q[i, 1, 2] + Q[j, 1, 2]) * w
                q20 = (Q[i, 2, 0] + Q[j, 2, 0]) * w
                q21 = (Q[i, 2, 1] + Q[j, 2, 1]) * w
                q22 = (Q[i, 2, 2] + Q[j, 2, 2]) * w - pi_ij
                if art_eps > 0.0:
                    f = (kernel_w(r, h, kind, dim) / w_dp) ** art_n
                    q00 += f * (R[i, 0, 0] + R[j, 0, 0])
                    q01 += f * (R[i, 0, 1] + R[j, 0, 1])
                    q02 += f * (R[i, 0, 2] + R[j, 0, 2])
                    q10 += f * (R[i, 1, 0] + R[j, 1, 0])
                    q11 += f * (R[i, 1, 1] + R[j, 1, 1])
                    q12 += f * (R[i, 1, 2] + R[j, 1, 2])
                    q20 += f * (R[i, 2, 0] + R[j, 2, 0])
                    q21 += f * (R[i, 2, 1] + R[j, 2, 1])
                    q22 += f * (R[i, 2, 2] + R[j, 2, 2])
                mj = mass[j]
                a0 += mj * (q00 * e0 + q01 * e1 + q02 * e2)
                a1 += mj * (q10 * e0 + q11 * e1 + q12 * e2)
                a2 += mj * (q20 * e0 + q21 * e1 + q22 * e2)
                pv += mj * pi_ij * (u0 * e0 + u1 * e1 + u2 * e2)
        acc[i, 0] = a0
        acc[i, 1] = a1
        acc[i, 2] = a2
        visc_power[i] = 0.5 * mass[i] * pv


@njit(cache=True, parallel=True)
def artificial_stress_pass(sigma, rho, eps, R):
    for i in prange(sigma.shape[0]):
        artificial_stress_tensor(sigma[i], rho[i], eps, R[i])

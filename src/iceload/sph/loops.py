"""Loop drivers of the updated-Lagrangian SPH passes (gather form, one thread per particle).

Drivers own ``prange`` and the neighbor traversal; physics comes from pure functions
(kernels, physics/*, constitutive/ice). Each thread writes only its own particle i, so the
results do not depend on thread scheduling. ``skip`` marks particles that left the sums
(failed particles in the ``remove`` mode).
"""
from __future__ import annotations

import math

from numba import njit, prange

from ..constitutive.ice import advance_particle_stress
from ..model.materials import MAT_C
from .kernels import kernel_constants, shape_dw, shape_w
from .physics.artificial_stress import artificial_stress_tensor
from .physics.gradient import invert_correction
from .physics.viscosity import monaghan_pi


@njit(cache=True, parallel=True, fastmath=True)
def deformation_stress_pass(x, v, mass, rho, h, kind, dim, offsets, indices, skip,
                            sigma, eps_p, failed, mat, mode, dt,
                            C_out, L_out, e_int, e_plastic, newly_failed):
    """Per particle: correction matrix, velocity gradient, density, stress update, failure.

    M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij, C_i = M_i^{-T} (physics/gradient.py),
    L_i = sum_j V_j (v_j - v_i) (x) C_i grad_i W_ij,
    sigma_i from constitutive/ice.update_ice_stress. Accumulates the stress work
    V_i sigma:D dt in e_int and the plastic work in e_plastic (J). The density is advanced
    afterwards, in corrected_stress_pass, so that every particle here reads start-of-step
    volumes (no dependence on the order of the threads).
    """
    n = x.shape[0]
    inv_h, cg, _, rs2 = kernel_constants(h, kind, dim)
    for i in prange(n):
        m00 = m01 = m02 = m10 = m11 = m12 = m20 = m21 = m22 = 0.0
        l00 = l01 = l02 = l10 = l11 = l12 = l20 = l21 = l22 = 0.0
        if not skip[i]:
            xi0 = x[i, 0]
            xi1 = x[i, 1]
            xi2 = x[i, 2]
            vi0 = v[i, 0]
            vi1 = v[i, 1]
            vi2 = v[i, 2]
            for p in range(offsets[i], offsets[i + 1]):
                j = indices[p]
                d0 = xi0 - x[j, 0]
                d1 = xi1 - x[j, 1]
                d2 = xi2 - x[j, 2]
                r2 = d0 * d0 + d1 * d1 + d2 * d2
                if r2 >= rs2 or r2 == 0.0 or skip[j]:
                    continue
                r = math.sqrt(r2)
                f = mass[j] / rho[j] * cg * shape_dw(r * inv_h, kind) / r
                g0 = f * d0
                g1 = f * d1
                g2 = f * d2
                u0 = v[j, 0] - vi0
                u1 = v[j, 1] - vi1
                u2 = v[j, 2] - vi2
                m00 -= d0 * g0
                m01 -= d0 * g1
                m02 -= d0 * g2
                m10 -= d1 * g0
                m11 -= d1 * g1
                m12 -= d1 * g2
                m20 -= d2 * g0
                m21 -= d2 * g1
                m22 -= d2 * g2
                l00 += u0 * g0
                l01 += u0 * g1
                l02 += u0 * g2
                l10 += u1 * g0
                l11 += u1 * g1
                l12 += u1 * g2
                l20 += u2 * g0
                l21 += u2 * g1
                l22 += u2 * g2
        C = C_out[i]
        invert_correction(m00, m01, m02, m10, m11, m12, m20, m21, m22, dim, C)
        # L = Lraw C^T  (L_ab = sum_c Lraw_ac C_bc)
        L = L_out[i]
        for b in range(3):
            L[0, b] = l00 * C[b, 0] + l01 * C[b, 1] + l02 * C[b, 2]
            L[1, b] = l10 * C[b, 0] + l11 * C[b, 1] + l12 * C[b, 2]
            L[2, b] = l20 * C[b, 0] + l21 * C[b, 1] + l22 * C[b, 2]
        advance_particle_stress(i, sigma, L, dt, mass[i] / rho[i], eps_p, failed, mat, mode,
                                e_int, e_plastic, newly_failed)


@njit(cache=True, parallel=True)
def corrected_stress_pass(sigma, C, L, mass, rho, dt, Q, vol):
    """Density rho_i <- rho_i exp(-tr(L_i) dt), volume V_i = m_i / rho_i and
    Q_i = sigma_i C_i (the stress carried into the variationally consistent pair term)."""
    for i in prange(sigma.shape[0]):
        rho[i] *= math.exp(-(L[i, 0, 0] + L[i, 1, 1] + L[i, 2, 2]) * dt)
        vol[i] = mass[i] / rho[i]
        for a in range(3):
            for b in range(3):
                Q[i, a, b] = (sigma[i, a, 0] * C[i, 0, b] + sigma[i, a, 1] * C[i, 1, b]
                              + sigma[i, a, 2] * C[i, 2, b])


@njit(cache=True, parallel=True, fastmath=True)
def momentum_pass(x, v, mass, rho, vol, Q, h, kind, dim, offsets, indices, skip, mat,
                  alpha, beta, art_eps, art_n, w_dp, R, acc, visc_power):
    """Per particle, with e_ij = grad_i W_ij and Q = sigma C (corrected_stress_pass):

    a_i = sum_j [ V_j (Q_i + Q_j) e_ij / rho_i - m_j Pi_ij e_ij + m_j (R_i + R_j) f_ij^n e_ij ]

    (V_j / rho_i = m_j / (rho_i rho_j)). The stress term is the adjoint of the renormalized
    velocity gradient of deformation_stress_pass (Bonet & Lok 1999): antisymmetric in (i, j),
    so linear momentum is conserved, and its power is minus the stress power sum V sigma:D, so
    the semi-discrete energy balance is exact. The viscosity uses the plain kernel gradient:
    visc_power_i = 0.5 m_i sum_j m_j Pi_ij v_ij . e_ij >= 0 (W) is always a dissipation.
    """
    n = x.shape[0]
    c0 = mat[MAT_C]
    inv_h, cg, cw, rs2 = kernel_constants(h, kind, dim)
    for i in prange(n):
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        pv = 0.0
        if not skip[i]:
            xi0 = x[i, 0]
            xi1 = x[i, 1]
            xi2 = x[i, 2]
            vi0 = v[i, 0]
            vi1 = v[i, 1]
            vi2 = v[i, 2]
            rhoi = rho[i]
            inv_rhoi = 1.0 / rhoi
            qi00 = Q[i, 0, 0]
            qi01 = Q[i, 0, 1]
            qi02 = Q[i, 0, 2]
            qi10 = Q[i, 1, 0]
            qi11 = Q[i, 1, 1]
            qi12 = Q[i, 1, 2]
            qi20 = Q[i, 2, 0]
            qi21 = Q[i, 2, 1]
            qi22 = Q[i, 2, 2]
            for p in range(offsets[i], offsets[i + 1]):
                j = indices[p]
                d0 = xi0 - x[j, 0]
                d1 = xi1 - x[j, 1]
                d2 = xi2 - x[j, 2]
                r2 = d0 * d0 + d1 * d1 + d2 * d2
                if r2 >= rs2 or r2 == 0.0 or skip[j]:
                    continue
                r = math.sqrt(r2)
                fw = cg * shape_dw(r * inv_h, kind) / r
                e0 = fw * d0
                e1 = fw * d1
                e2 = fw * d2
                u0 = vi0 - v[j, 0]
                u1 = vi1 - v[j, 1]
                u2 = vi2 - v[j, 2]
                vdx = u0 * d0 + u1 * d1 + u2 * d2
                mj = mass[j]
                w = vol[j] * inv_rhoi
                a0 += w * ((qi00 + Q[j, 0, 0]) * e0 + (qi01 + Q[j, 0, 1]) * e1
                           + (qi02 + Q[j, 0, 2]) * e2)
                a1 += w * ((qi10 + Q[j, 1, 0]) * e0 + (qi11 + Q[j, 1, 1]) * e1
                           + (qi12 + Q[j, 1, 2]) * e2)
                a2 += w * ((qi20 + Q[j, 2, 0]) * e0 + (qi21 + Q[j, 2, 1]) * e1
                           + (qi22 + Q[j, 2, 2]) * e2)
                pi_ij = monaghan_pi(vdx, r2, h, c0, 0.5 * (rhoi + rho[j]), alpha, beta)
                if pi_ij != 0.0:
                    a0 -= mj * pi_ij * e0
                    a1 -= mj * pi_ij * e1
                    a2 -= mj * pi_ij * e2
                    pv += mj * pi_ij * (u0 * e0 + u1 * e1 + u2 * e2)
                if art_eps > 0.0:
                    f = mj * (cw * shape_w(r * inv_h, kind) / w_dp) ** art_n
                    a0 += f * ((R[i, 0, 0] + R[j, 0, 0]) * e0 + (R[i, 0, 1] + R[j, 0, 1]) * e1
                               + (R[i, 0, 2] + R[j, 0, 2]) * e2)
                    a1 += f * ((R[i, 1, 0] + R[j, 1, 0]) * e0 + (R[i, 1, 1] + R[j, 1, 1]) * e1
                               + (R[i, 1, 2] + R[j, 1, 2]) * e2)
                    a2 += f * ((R[i, 2, 0] + R[j, 2, 0]) * e0 + (R[i, 2, 1] + R[j, 2, 1]) * e1
                               + (R[i, 2, 2] + R[j, 2, 2]) * e2)
        acc[i, 0] = a0
        acc[i, 1] = a1
        acc[i, 2] = a2
        visc_power[i] = 0.5 * mass[i] * pv


@njit(cache=True, parallel=True)
def artificial_stress_pass(sigma, rho, eps, R):
    for i in prange(sigma.shape[0]):
        artificial_stress_tensor(sigma[i], rho[i], eps, R[i])

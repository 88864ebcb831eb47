"""The symmetric renormalized SPH (LS-DYNA FORM 3) as pure functions of one particle and one
pair: the renormalised deformation sums, the carried stress and the variationally consistent
momentum term (Bonet & Lok 1999). sph/passes.py composes them into passes and
sph/drivers.py owns their loops; the formulas are those of sph/formulations/symmetric.py.

Every function is inlined into its pass (``inline="always"``). Tuples group what a particle
carries into its pairs (the pass's groups: ``xi`` = x_i, ``vi`` = v_i, ``pi`` = (x_i, v_i,
rho_i)) and a pass's constants (``kc``), so that no function takes more than twelve
parameters. ``SB_*``: the columns of the neighbour record
that corrected_stress writes and the momentum pass gathers (18 numbers a pair's far end j:
from six arrays they lie on about eight cache lines, from one row on two or three).
"""
from __future__ import annotations

import math

from numba import njit

from ...constitutive.ice import advance_particle_stress
from ...constitutive.materials import max_sound_speed
from ..kernels import kernel_constants, shape_dw, shape_w
from .artificial_stress import artificial_stress_tensor
from .gradient import invert_correction
from .viscosity import monaghan_pi

SB_X = 0          # x (3)
SB_V = 3          # v (3)
SB_MASS = 6
SB_RHO = 7
SB_VOL = 8
SB_P = 9          # P = V Q, row-major (9)
SB_WIDTH = 18


@njit(cache=True, inline="always")
def gradient_constants(h, kind, dim):
    """1/h, the kernel gradient's constant and the r floor 1e-12 h (the pass groups them with
    the kernel code as kc): a pair that came to coincide after the list was built (r = 0) has
    x_i - x_j = 0 and adds nothing."""
    inv_h, cg, _, _ = kernel_constants(h, kind, dim)
    tiny = 1e-12 * h
    return inv_h, cg, tiny


@njit(cache=True, inline="always")
def position_velocity(i, x, v):
    """x_i and v_i, read once for all of i's pairs (the pass groups them as xi, vi)."""
    xi0 = x[i, 0]
    xi1 = x[i, 1]
    xi2 = x[i, 2]
    vi0 = v[i, 0]
    vi1 = v[i, 1]
    vi2 = v[i, 2]
    return xi0, xi1, xi2, vi0, vi1, vi2


@njit(cache=True, inline="always")
def deformation_pair(j, x, v, vol, xi, vi, kc):
    """The increments of M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij (nine, row-major) and of
    L_i^raw = sum_j V_j (v_j - v_i) (x) grad_i W_ij (nine)."""
    inv_h, cg, kind, tiny = kc
    d0 = xi[0] - x[j, 0]
    d1 = xi[1] - x[j, 1]
    d2 = xi[2] - x[j, 2]
    r = max(math.sqrt(d0 * d0 + d1 * d1 + d2 * d2), tiny)
    gw = cg * shape_dw(r * inv_h, kind) / r
    f = vol[j] * gw
    g0 = f * d0
    g1 = f * d1
    g2 = f * d2
    u0 = v[j, 0] - vi[0]
    u1 = v[j, 1] - vi[1]
    u2 = v[j, 2] - vi[2]
    return (-(d0 * g0), -(d0 * g1), -(d0 * g2), -(d1 * g0), -(d1 * g1), -(d1 * g2),
            -(d2 * g0), -(d2 * g1), -(d2 * g2),
            u0 * g0, u0 * g1, u0 * g2, u1 * g0, u1 * g1, u1 * g2, u2 * g0, u2 * g1, u2 * g2)


@njit(cache=True, inline="always")
def correction_and_gradient(i, M, dim, C_out, L_out):
    """C_i = M_i^{-T} (physics/gradient.py) and L_i = L_i^raw C_i^T (L_ab = sum_c Lraw_ac C_bc),
    written into C_out[i] and L_out[i]; M the pass's 18 sums (M_i then L_i^raw)."""
    C = C_out[i]
    invert_correction(M[0], M[1], M[2], M[3], M[4], M[5], M[6], M[7], M[8], dim, C)
    L = L_out[i]
    for b in range(3):
        L[0, b] = M[9] * C[b, 0] + M[10] * C[b, 1] + M[11] * C[b, 2]
        L[1, b] = M[12] * C[b, 0] + M[13] * C[b, 1] + M[14] * C[b, 2]
        L[2, b] = M[15] * C[b, 0] + M[16] * C[b, 1] + M[17] * C[b, 2]


@njit(cache=True, inline="always")
def stress_update(i, L_out, dt, vol, ice, law, work):
    """The constitutive update of particle i from its L_i (constitutive/ice.py), reading its
    start-of-step volume."""
    advance_particle_stress(i, ice, L_out[i], dt, vol[i], law, work)


@njit(cache=True, inline="always")
def updated_volume(i, L, mass, rho, dt, vol):
    """rho_i <- rho_i exp(-tr(L_i) dt), V_i = m_i / rho_i (written into vol); returns vi."""
    rho[i] *= math.exp(-(L[i, 0, 0] + L[i, 1, 1] + L[i, 2, 2]) * dt)
    vi = mass[i] / rho[i]
    vol[i] = vi
    return vi


@njit(cache=True, inline="always")
def carried_stress(i, vi, sigma, C, T, Q, nb):
    """Q_i = (sigma_i - T_i / (2 V_i)) C_i (T the stabilisation tensor; an empty T is none) and
    P_i = V_i Q_i into the neighbour record nb[i]."""
    with_t = T.shape[0] > 0
    half_inv_v = 0.5 / vi
    row = nb[i]
    for a in range(3):
        for b in range(3):
            q = (sigma[i, a, 0] * C[i, 0, b] + sigma[i, a, 1] * C[i, 1, b]
                 + sigma[i, a, 2] * C[i, 2, b])
            if with_t:
                q -= half_inv_v * (T[i, a, 0] * C[i, 0, b] + T[i, a, 1] * C[i, 1, b]
                                   + T[i, a, 2] * C[i, 2, b])
            Q[i, a, b] = q
            row[SB_P + 3 * a + b] = vi * q


@njit(cache=True, inline="always")
def neighbour_record(i, vi, x, v, mass, rho, nb):
    """x_i, v_i, m_i, rho_i, V_i into nb[i] (the SB_* columns)."""
    row = nb[i]
    for a in range(3):
        row[SB_X + a] = x[i, a]
        row[SB_V + a] = v[i, a]
    row[SB_MASS] = mass[i]
    row[SB_RHO] = rho[i]
    row[SB_VOL] = vi


@njit(cache=True, inline="always")
def momentum_constants(h, kind, dim, mat, art_n, w_dp):
    """The momentum pass's constants: 1/h, the kernel's gradient and value constants, the
    sound speed of the fastest material, the r floor, 1 / W(dp) and the artificial stress
    exponent's five binary digits as floats (the pass groups them: c = (h, 1/h, cg, kind, c0,
    alpha, beta, tiny), bits)."""
    inv_h, cg, cw, _ = kernel_constants(h, kind, dim)
    c0 = max_sound_speed(mat)
    tiny = 1e-12 * h
    inv_wdp = 1.0 / w_dp
    n0 = float(art_n & 1)
    n1 = float((art_n >> 1) & 1)
    n2 = float((art_n >> 2) & 1)
    n3 = float((art_n >> 3) & 1)
    n4 = float((art_n >> 4) & 1)
    return inv_h, cg, cw, c0, tiny, inv_wdp, n0, n1, n2, n3, n4


@njit(cache=True, inline="always")
def record_state(i, nb):
    """x_i, v_i, rho_i from the neighbour record (the pass groups them as pi)."""
    xi0 = nb[i, SB_X]
    xi1 = nb[i, SB_X + 1]
    xi2 = nb[i, SB_X + 2]
    vi0 = nb[i, SB_V]
    vi1 = nb[i, SB_V + 1]
    vi2 = nb[i, SB_V + 2]
    rhoi = nb[i, SB_RHO]
    return xi0, xi1, xi2, vi0, vi1, vi2, rhoi


@njit(cache=True, inline="always")
def momentum_terms(pi, rj, c):
    """One pair of the momentum pass: (r, e = grad_i W_ij, V_j e, P_j e, -m_j Pi_ij e, the
    viscous power m_j Pi_ij v_ij . e), branch-free but for monaghan_pi's receding-pair select.
    rj the neighbour record of j."""
    xi0, xi1, xi2, vi0, vi1, vi2, rhoi = pi
    h, inv_h, cg, kind, c0, alpha, beta, tiny = c
    d0 = xi0 - rj[SB_X]
    d1 = xi1 - rj[SB_X + 1]
    d2 = xi2 - rj[SB_X + 2]
    r2 = d0 * d0 + d1 * d1 + d2 * d2
    r = max(math.sqrt(r2), tiny)
    fw = cg * shape_dw(r * inv_h, kind) / r
    e0 = fw * d0
    e1 = fw * d1
    e2 = fw * d2
    vj = rj[SB_VOL]
    u0 = vi0 - rj[SB_V]
    u1 = vi1 - rj[SB_V + 1]
    u2 = vi2 - rj[SB_V + 2]
    vdx = u0 * d0 + u1 * d1 + u2 * d2
    f = rj[SB_MASS] * monaghan_pi(vdx, r2, h, c0, 0.5 * (rhoi + rj[SB_RHO]), alpha,
                                  beta)  # 0: receding
    return (r, e0, e1, e2, vj * e0, vj * e1, vj * e2,
            rj[SB_P] * e0 + rj[SB_P + 1] * e1 + rj[SB_P + 2] * e2,
            rj[SB_P + 3] * e0 + rj[SB_P + 4] * e1 + rj[SB_P + 5] * e2,
            rj[SB_P + 6] * e0 + rj[SB_P + 7] * e1 + rj[SB_P + 8] * e2,
            -f * e0, -f * e1, -f * e2, f * (u0 * e0 + u1 * e1 + u2 * e2))


@njit(cache=True, inline="always")
def momentum_pair(j, nb, pi, c):
    """The increments of (sum_j V_j e_ij (3), sum_j P_j e_ij (3), the viscous force (3), the
    viscous power)."""
    (r, e0, e1, e2, ds0, ds1, ds2, dt0, dt1, dt2, db0, db1, db2,
     dpv) = momentum_terms(pi, nb[j], c)
    return ds0, ds1, ds2, dt0, dt1, dt2, db0, db1, db2, dpv


@njit(cache=True, inline="always")
def _power(x, bits):
    """x ** n for an integer n in 0..31 given as its 5 binary digits ``bits`` (floats 0 or 1):
    prod_k (bits_k x^(2^k) + 1 - bits_k), each factor exactly x^(2^k) or 1; float arithmetic
    only (no library call, no branch, no integer test)."""
    y = 1.0
    b = x
    for k in range(5):
        y *= bits[k] * b + (1.0 - bits[k])
        b *= b
    return y


@njit(cache=True, inline="always")
def momentum_pair_with_art(j, nb, pi, c, cw, inv_wdp, bits, R):
    """momentum_pair's increments with Gray's artificial stress m_j R_j f_ij^n e_ij added to the
    force (f_ij = W_ij / W(dp)), and sum_j m_j f_ij^n e_ij (3) for the R_i term."""
    rj = nb[j]
    (r, e0, e1, e2, ds0, ds1, ds2, dt0, dt1, dt2, db0, db1, db2,
     dpv) = momentum_terms(pi, rj, c)
    f = rj[SB_MASS] * _power(cw * shape_w(r * c[1], c[3]) * inv_wdp, bits)
    fe0 = f * e0
    fe1 = f * e1
    fe2 = f * e2
    return (ds0, ds1, ds2, dt0, dt1, dt2,
            db0 + R[j, 0, 0] * fe0 + R[j, 0, 1] * fe1 + R[j, 0, 2] * fe2,
            db1 + R[j, 1, 0] * fe0 + R[j, 1, 1] * fe1 + R[j, 1, 2] * fe2,
            db2 + R[j, 2, 0] * fe0 + R[j, 2, 1] * fe1 + R[j, 2, 2] * fe2,
            dpv, fe0, fe1, fe2)


@njit(cache=True, inline="always")
def acceleration(i, S, F, pi, Q, R, art_eps, nb, acc, visc_power):
    """a_i = (Q_i sum_j V_j e_ij + sum_j P_j e_ij) / rho_i + the viscous and artificial-stress
    terms (R_i sum_j m_j f^n e_ij where art_eps > 0); visc_power_i = 0.5 m_i sum_j m_j Pi_ij
    v_ij . e_ij. S the pass's ten sums, F the three of the artificial stress."""
    s0, s1, s2, t0, t1, t2, b0, b1, b2, pv = S
    if art_eps > 0.0:
        f0, f1, f2 = F
        b0 += R[i, 0, 0] * f0 + R[i, 0, 1] * f1 + R[i, 0, 2] * f2
        b1 += R[i, 1, 0] * f0 + R[i, 1, 1] * f1 + R[i, 1, 2] * f2
        b2 += R[i, 2, 0] * f0 + R[i, 2, 1] * f1 + R[i, 2, 2] * f2
    inv_rhoi = 1.0 / pi[6]   # pi = (x_i, v_i, rho_i)
    acc[i, 0] = (Q[i, 0, 0] * s0 + Q[i, 0, 1] * s1 + Q[i, 0, 2] * s2 + t0) * inv_rhoi + b0
    acc[i, 1] = (Q[i, 1, 0] * s0 + Q[i, 1, 1] * s1 + Q[i, 1, 2] * s2 + t1) * inv_rhoi + b1
    acc[i, 2] = (Q[i, 2, 0] * s0 + Q[i, 2, 1] * s1 + Q[i, 2, 2] * s2 + t2) * inv_rhoi + b2
    visc_power[i] = 0.5 * nb[i, SB_MASS] * pv


@njit(cache=True, inline="always")
def artificial_stress(i, sigma, rho, eps, R):
    """Gray's artificial stress tensor R_i of particle i (physics/artificial_stress.py)."""
    artificial_stress_tensor(sigma[i], rho[i], eps, R[i])

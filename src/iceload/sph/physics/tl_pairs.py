"""The total Lagrangian SPH (LS-DYNA FORM 8) as pure functions of one particle and one
reference bond: the reference sums (M_i, the displacement and velocity gradients), the
deformation gradient and its rate, the stress carried into the force pass, and the force
pass's stress, viscosity and hourglass terms. sph/passes.py composes them into passes (its
docstrings hold the formulas).

Everything is evaluated on the reference bonds with the fixed reference kernel W0_ij =
W(|X_i - X_j|, h) and gradient g_ij = W'(r0) (X_i - X_j) / r0, recomputed from X in every
pass. Notation: V0_j = m_j / rho0_j, d = X_i - X_j, dx = x_i - x_j, u = x - X.

``NB_*``: the columns of the neighbour record that the pack pass writes and the force pass
reads (40 numbers of a bond's far end on five cache lines instead of about a dozen).
"""
from __future__ import annotations

import math

from numba import njit

from ...constitutive.ice import advance_particle_stress
from ...constitutive.materials import max_sound_speed
from ..kernels import kernel_constants, shape_dw, shape_w
from .gradient import invert_correction
from .mls import velocity_deviation
from .total_lagrangian import green_strain_norm, hourglass_coefficient, hourglass_weight, inverse3
from .viscosity import monaghan_pi

NB_Q = 0          # Q = P C, row-major (9)
NB_F = 9          # F (9)
NB_FD = 18        # dF (9)
NB_X = 27         # x (3)
NB_V = 30         # v (3)
NB_X0 = 33        # X (3)
NB_MASS = 36
NB_RHO = 37
NB_HG = 38        # the particle's hourglass weight (0-1; physics/total_lagrangian.py)
NB_V0 = 39        # reference volume m / rho0
NB_WIDTH = 40

# the hourglass coefficient's 1/r0^2 stops rising below r0 = HG_R_FLOOR h: after a reference
# update, crushed particles pressed closer than the lattice's spacing (>= h / 1.2) became
# bonds stiff enough to outrun the step (a 0.25 m pyramids run threw a particle out at
# 66 m/s, its energy balance off by 6 %); the t = 0 lattice never reaches the floor
HG_R_FLOOR = 0.5


@njit(cache=True, inline="always")
def gradient_constant(h, kind, dim):
    """1/h and the kernel gradient's constant."""
    inv_h, cg, _, _ = kernel_constants(h, kind, dim)
    return inv_h, cg


@njit(cache=True, inline="always")
def reference_start(i, X, x, v):
    """X_i, the displacement u_i = x_i - X_i and v_i."""
    Xi0 = X[i, 0]
    Xi1 = X[i, 1]
    Xi2 = X[i, 2]
    ui0 = x[i, 0] - Xi0
    ui1 = x[i, 1] - Xi1
    ui2 = x[i, 2] - Xi2
    vi0 = v[i, 0]
    vi1 = v[i, 1]
    vi2 = v[i, 2]
    return Xi0, Xi1, Xi2, ui0, ui1, ui2, vi0, vi1, vi2


@njit(cache=True, inline="always")
def reference_pair(j, X, x, v, mass, rho0, Xi, ui, vi, kc):
    """The increments of M = sum_j V0_j (X_j - X_i) (x) g_ij, U = sum_j V0_j (u_j - u_i) (x)
    g_ij and W = sum_j V0_j (v_j - v_i) (x) g_ij (nine each, row-major)."""
    inv_h, cg, kind = kc
    d0 = Xi[0] - X[j, 0]
    d1 = Xi[1] - X[j, 1]
    d2 = Xi[2] - X[j, 2]
    r0 = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    f = mass[j] / rho0[j] * cg * shape_dw(r0 * inv_h, kind) / r0
    g0 = f * d0
    g1 = f * d1
    g2 = f * d2
    e0 = x[j, 0] - X[j, 0] - ui[0]
    e1 = x[j, 1] - X[j, 1] - ui[1]
    e2 = x[j, 2] - X[j, 2] - ui[2]
    w0 = v[j, 0] - vi[0]
    w1 = v[j, 1] - vi[1]
    w2 = v[j, 2] - vi[2]
    # M: (X_j - X_i) = -d
    return (-(d0 * g0), -(d0 * g1), -(d0 * g2), -(d1 * g0), -(d1 * g1), -(d1 * g2),
            -(d2 * g0), -(d2 * g1), -(d2 * g2),
            e0 * g0, e0 * g1, e0 * g2, e1 * g0, e1 * g1, e1 * g2, e2 * g0, e2 * g1, e2 * g2,
            w0 * g0, w0 * g1, w0 * g2, w1 * g0, w1 * g1, w1 * g2, w2 * g0, w2 * g1, w2 * g2)


@njit(cache=True, inline="always")
def skipped_fields(i, skip, C_out, L_out, Q_out, Fd_out):
    """A skipped particle: C = I, zero L, Q and dF (F keeps its last value)."""
    if skip[i]:
        for a in range(3):
            for b in range(3):
                C_out[i, a, b] = 1.0 if a == b else 0.0
                L_out[i, a, b] = 0.0
                Q_out[i, a, b] = 0.0
                Fd_out[i, a, b] = 0.0


@njit(cache=True, inline="always")
def deformation_gradient(i, MUW, skip, dim, C_out, F_out):
    """C_i = M_i^{-T} and F_i = I + U C_i^T into C_out[i], F_out[i]; returns J = det F and
    F^{-1} (row-major), all zero for a skipped particle (its C and F are left alone)."""
    if skip[i]:
        z = 0.0
        return z, z, z, z, z, z, z, z, z, z
    C = C_out[i]
    invert_correction(MUW[0], MUW[1], MUW[2], MUW[3], MUW[4], MUW[5], MUW[6], MUW[7], MUW[8],
                      dim, C)
    c00 = C[0, 0]
    c01 = C[0, 1]
    c02 = C[0, 2]
    c10 = C[1, 0]
    c11 = C[1, 1]
    c12 = C[1, 2]
    c20 = C[2, 0]
    c21 = C[2, 1]
    c22 = C[2, 2]
    f00 = 1.0 + MUW[9] * c00 + MUW[10] * c01 + MUW[11] * c02
    f01 = MUW[9] * c10 + MUW[10] * c11 + MUW[11] * c12
    f02 = MUW[9] * c20 + MUW[10] * c21 + MUW[11] * c22
    f10 = MUW[12] * c00 + MUW[13] * c01 + MUW[14] * c02
    f11 = 1.0 + MUW[12] * c10 + MUW[13] * c11 + MUW[14] * c12
    f12 = MUW[12] * c20 + MUW[13] * c21 + MUW[14] * c22
    f20 = MUW[15] * c00 + MUW[16] * c01 + MUW[17] * c02
    f21 = MUW[15] * c10 + MUW[16] * c11 + MUW[17] * c12
    f22 = 1.0 + MUW[15] * c20 + MUW[16] * c21 + MUW[17] * c22
    F = F_out[i]
    F[0, 0] = f00
    F[0, 1] = f01
    F[0, 2] = f02
    F[1, 0] = f10
    F[1, 1] = f11
    F[1, 2] = f12
    F[2, 0] = f20
    F[2, 1] = f21
    F[2, 2] = f22
    J, i00, i01, i02, i10, i11, i12, i20, i21, i22 = inverse3(f00, f01, f02, f10, f11, f12,
                                                              f20, f21, f22)
    return J, i00, i01, i02, i10, i11, i12, i20, i21, i22


@njit(cache=True, inline="always")
def validity(i, J, skip, pair_n, jr, L_out, Q_out, Fd_out, sigma, cut, failed, newly_failed):
    """live = not skipped and valid. Invalid (no active bond left, or J outside (j_min, j_max)
    = jr): zero stress, L, Q and dF, cut[i] = 1, and failed (newly) if it was not."""
    if skip[i]:
        live = False
        return live
    if pair_n[i] == 0 or not (J > jr[0] and J < jr[1]):
        for a in range(3):
            for b in range(3):
                L_out[i, a, b] = 0.0
                Q_out[i, a, b] = 0.0
                Fd_out[i, a, b] = 0.0
                sigma[i, a, b] = 0.0
        cut[i] = 1
        if not failed[i]:
            failed[i] = 1
            newly_failed[i] = 1
        live = False
        return live
    live = True
    return live


@njit(cache=True, inline="always")
def deformation_rate(i, live, MUW, Finv, C_out, Fd_out, L_out):
    """dF_i = W C_i^T into Fd_out[i] and L_i = dF_i F_i^{-1} into L_out[i] (live particles)."""
    if live:
        C = C_out[i]
        Fd = Fd_out[i]
        L = L_out[i]
        for a in range(3):
            w0 = MUW[18 + 3 * a]
            w1 = MUW[19 + 3 * a]
            w2 = MUW[20 + 3 * a]
            for b in range(3):
                Fd[a, b] = w0 * C[b, 0] + w1 * C[b, 1] + w2 * C[b, 2]
        for a in range(3):
            for b in range(3):
                L[a, b] = Fd[a, 0] * Finv[b] + Fd[a, 1] * Finv[3 + b] + Fd[a, 2] * Finv[6 + b]


@njit(cache=True, inline="always")
def reference_stress_update(i, live, J, rho0, mass, rho, vol, L_out, ice, dt, law, work):
    """rho_i = rho0_i / J, V_i = m_i / rho_i, and the constitutive update from L_i."""
    if live:
        rho[i] = rho0[i] / J
        vi = mass[i] / rho[i]
        vol[i] = vi
        advance_particle_stress(i, ice, L_out[i], dt, vi, law, work)


@njit(cache=True, inline="always")
def carried_piola(i, live, J, Finv, sigma, C_out, Q_out):
    """P_i = J sigma_i F_i^{-T} (P_ab = J sum_c s_ac Finv_bc) and Q_i = P_i C_i."""
    if live:
        C = C_out[i]
        Q = Q_out[i]
        for a in range(3):
            sa0 = sigma[i, a, 0]
            sa1 = sigma[i, a, 1]
            sa2 = sigma[i, a, 2]
            p0 = J * (sa0 * Finv[0] + sa1 * Finv[1] + sa2 * Finv[2])
            p1 = J * (sa0 * Finv[3] + sa1 * Finv[4] + sa2 * Finv[5])
            p2 = J * (sa0 * Finv[6] + sa1 * Finv[7] + sa2 * Finv[8])
            Q[a, 0] = p0 * C[0, 0] + p1 * C[1, 0] + p2 * C[2, 0]
            Q[a, 1] = p0 * C[0, 1] + p1 * C[1, 1] + p2 * C[2, 1]
            Q[a, 2] = p0 * C[0, 2] + p1 * C[1, 2] + p2 * C[2, 2]


@njit(cache=True, inline="always")
def pack_kinematics(i, X, x, v, mass, rho, rho0, Q, F, Fd, nb):
    """Q_i, F_i, dF_i, x_i, v_i, X_i, m_i, rho_i and V0_i = m_i / rho0_i into nb[i]."""
    row = nb[i]
    for a in range(3):
        for b in range(3):
            row[NB_Q + 3 * a + b] = Q[i, a, b]
            row[NB_F + 3 * a + b] = F[i, a, b]
            row[NB_FD + 3 * a + b] = Fd[i, a, b]
        row[NB_X + a] = x[i, a]
        row[NB_V + a] = v[i, a]
        row[NB_X0 + a] = X[i, a]
    row[NB_MASS] = mass[i]
    row[NB_RHO] = rho[i]
    row[NB_V0] = mass[i] / rho0[i]


@njit(cache=True, inline="always")
def pack_hourglass(i, cut, sigma, eps_p, crush, failed, mat, ids, mode, stab, nb):
    """The hourglass weight into nb[i]: 0 where stab = 0 or i is cut, else
    physics/total_lagrangian.hourglass_weight of its state."""
    nb[i, NB_HG] = 0.0 if stab <= 0.0 or cut[i] else hourglass_weight(
        sigma[i], eps_p[i], crush[i, 0], failed[i], mat[ids[i]], mode)


@njit(cache=True, inline="always")
def bond_force_constants(h, kind, dim, mat):
    """1/h, the kernel's gradient and value constants, the fastest material's sound speed,
    the floors of r^2 (1e-24 h^2) and of the hourglass r0 (HG_R_FLOOR h)."""
    inv_h, cg, cw, _ = kernel_constants(h, kind, dim)
    c0 = max_sound_speed(mat)
    tiny = 1e-24 * h * h
    r_floor = HG_R_FLOOR * h
    return inv_h, cg, cw, c0, tiny, r_floor


@njit(cache=True, inline="always")
def bond_force_start(i, nb):
    """What particle i carries into its bonds, from its neighbour record: m_i, V0_i, 1/m_i,
    X_i, x_i, v_i, rho_i, its hourglass weight, and Q_i (nine)."""
    mi = nb[i, NB_MASS]
    v0i = nb[i, NB_V0]
    inv_mi = 1.0 / mi
    Xi0 = nb[i, NB_X0]
    Xi1 = nb[i, NB_X0 + 1]
    Xi2 = nb[i, NB_X0 + 2]
    xi0 = nb[i, NB_X]
    xi1 = nb[i, NB_X + 1]
    xi2 = nb[i, NB_X + 2]
    vi0 = nb[i, NB_V]
    vi1 = nb[i, NB_V + 1]
    vi2 = nb[i, NB_V + 2]
    rhoi = nb[i, NB_RHO]
    hg_i = nb[i, NB_HG]
    qi00 = nb[i, NB_Q]
    qi01 = nb[i, NB_Q + 1]
    qi02 = nb[i, NB_Q + 2]
    qi10 = nb[i, NB_Q + 3]
    qi11 = nb[i, NB_Q + 4]
    qi12 = nb[i, NB_Q + 5]
    qi20 = nb[i, NB_Q + 6]
    qi21 = nb[i, NB_Q + 7]
    qi22 = nb[i, NB_Q + 8]
    return (mi, v0i, inv_mi, Xi0, Xi1, Xi2, xi0, xi1, xi2, vi0, vi1, vi2, rhoi, hg_i,
            qi00, qi01, qi02, qi10, qi11, qi12, qi20, qi21, qi22)


@njit(cache=True, inline="always")
def bond_force_pair(j, nb, i, pi, qi, c, dt):
    """One bond of the force pass: the increments of the stress force (3), the viscous force
    (3), the viscous power sum, the hourglass force (3) and the hourglass power sum. pi = (m_i,
    V0_i, 1/m_i, X_i, x_i, v_i, rho_i, hg_i), qi = Q_i, c = (h, 1/h, cg, cw, kind, c0, alpha,
    beta, the r^2 floor, the hourglass r0 floor, stab, E)."""
    (mi, v0i, inv_mi, Xi0, Xi1, Xi2, xi0, xi1, xi2, vi0, vi1, vi2, rhoi, hg_i) = pi
    h, inv_h, cg, cw, kind, c0, alpha, beta, tiny, r_floor, stab, E = c
    ri = nb[i]
    rj = nb[j]
    d0 = Xi0 - rj[NB_X0]
    d1 = Xi1 - rj[NB_X0 + 1]
    d2 = Xi2 - rj[NB_X0 + 2]
    r0 = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    q0 = r0 * inv_h
    dw = cg * shape_dw(q0, kind)
    mj = rj[NB_MASS]
    v0j = rj[NB_V0]
    # stress: (V0_i / m_i) (Q_i + Q_j) V0_j g_ij
    f = v0i * inv_mi * v0j * dw / r0
    e0 = f * d0
    e1 = f * d1
    e2 = f * d2
    s0 = ((qi[0] + rj[NB_Q]) * e0 + (qi[1] + rj[NB_Q + 1]) * e1 + (qi[2] + rj[NB_Q + 2]) * e2)
    s1 = ((qi[3] + rj[NB_Q + 3]) * e0 + (qi[4] + rj[NB_Q + 4]) * e1
          + (qi[5] + rj[NB_Q + 5]) * e2)
    s2 = ((qi[6] + rj[NB_Q + 6]) * e0 + (qi[7] + rj[NB_Q + 7]) * e1
          + (qi[8] + rj[NB_Q + 8]) * e2)
    # current pair
    x0 = xi0 - rj[NB_X]
    x1 = xi1 - rj[NB_X + 1]
    x2 = xi2 - rj[NB_X + 2]
    u0 = vi0 - rj[NB_V]
    u1 = vi1 - rj[NB_V + 1]
    u2 = vi2 - rj[NB_V + 2]
    r2 = max(x0 * x0 + x1 * x1 + x2 * x2, tiny)
    vdx = u0 * x0 + u1 * x1 + u2 * x2
    pi_ij = monaghan_pi(vdx, r2, h, c0, 0.5 * (rhoi + rj[NB_RHO]), alpha, beta)
    fv = mj * pi_ij * dw / math.sqrt(r2)
    # hourglass, weighted by both ends' states (the pack pass)
    # eps = dx - Fbar d  (dx = x_i - x_j = -(x_j - x_i), d = X_i - X_j)
    ep0, ep1, ep2 = velocity_deviation(x0, x1, x2, d0, d1, d2, ri, rj, NB_F)
    w0 = cw * shape_w(q0, kind)
    kap = hg_i * rj[NB_HG] * hourglass_coefficient(stab, E, v0i, v0j, w0, max(r0, r_floor))
    # mid-step error eps - dt/2 deps, deps = (v_i - v_j) - 1/2 (dF_i + dF_j) d
    de0, de1, de2 = velocity_deviation(u0, u1, u2, d0, d1, d2, ri, rj, NB_FD)
    h0 = ep0 - 0.5 * dt * de0
    h1 = ep1 - 0.5 * dt * de1
    h2 = ep2 - 0.5 * dt * de2
    return (s0, s1, s2, -(fv * x0), -(fv * x1), -(fv * x2), fv * vdx,
            -(kap * inv_mi * ep0), -(kap * inv_mi * ep1), -(kap * inv_mi * ep2),
            kap * (h0 * u0 + h1 * u1 + h2 * u2))


@njit(cache=True, inline="always")
def bond_force_out(i, A, dt, nb, acc, hg_power, hg_work, visc_power):
    """a_i, the hourglass power 1/2 sum kappa eps . (v_i - v_j) and its work (dt times it,
    accumulated), and the dissipated power 1/2 m_i sum m_j Pi_ij v_ij . e_ij plus the
    hourglass power. A = (a_i (3), the viscous power sum, the hourglass power sum)."""
    acc[i, 0] = A[0]
    acc[i, 1] = A[1]
    acc[i, 2] = A[2]
    p_hg = 0.5 * A[4]
    hg_power[i] = p_hg
    hg_work[i] += dt * p_hg
    visc_power[i] = 0.5 * nb[i, NB_MASS] * A[3] + p_hg


@njit(cache=True, inline="always")
def strain_norm(i, F, skip, scratch):
    """The Green strain norm of particle i (0 if skipped) into scratch[i]."""
    scratch[i] = 0.0 if skip[i] else green_strain_norm(F[i])
